// render::OffscreenRenderer on OSMesa: frames that are not blank and show the
// robot, the obstacles and the overlays where the state says (pixel colours
// at projected positions), the three cameras, and the option checks.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "conav/config/params_yaml.hpp"
#include "conav/render/offscreen.hpp"
#include "conav/io/scenario.hpp"

using namespace conav;
using render::Camera;

namespace {

struct Fixture {
  core::Params params = config::loadParams(CONAV_SOURCE_DIR "/configs/paper.yaml");
  io::Scenario scenario =
      io::loadScenario(CONAV_SOURCE_DIR "/configs/scenarios/showcase_gap.yaml", params);
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

render::OverlayState stateAt(const core::Pose2& pose) {
  render::OverlayState s;
  s.pose = pose;
  s.start = fixture().scenario.start;
  s.goal = fixture().scenario.goal;
  s.detection_radius = fixture().params.guidance.detection_radius;
  return s;
}

struct Rgb {
  int r, g, b;
};

Rgb pixelAt(const render::OffscreenRenderer& rr, const render::Image& img, Camera cam, double x, double y, double z) {
  double col = 0, row = 0;
  EXPECT_TRUE(rr.project(cam, x, y, z, col, row));
  const int c = static_cast<int>(std::lround(col)), r = static_cast<int>(std::lround(row));
  EXPECT_TRUE(c >= 0 && c < img.width && r >= 0 && r < img.height) << c << "," << r;
  const std::uint8_t* p = img.at(std::clamp(c, 0, img.width - 1), std::clamp(r, 0, img.height - 1));
  return {p[0], p[1], p[2]};
}

bool isOrange(const Rgb& p) { return p.r > 170 && p.g > 50 && p.g < 150 && p.b < 90; }
bool isDark(const Rgb& p) { return p.r + p.g + p.b < 200; }
bool isFloor(const Rgb& p) { return p.r > 150 && std::abs(p.r - p.g) < 12 && std::abs(p.r - p.b) < 12; }

}  // namespace

TEST(Offscreen, TopViewShowsRobotAndObstaclesWhereTheStateSays) {
  const auto& f = fixture();
  render::OffscreenRenderer rr(f.scenario, f.params.stylus, sim::physicsStep(f.params.sim), 320, 240);
  const render::OverlayToggles none = render::parseOverlayToggles("none");
  const core::Pose2 a{-1.2, 0.4, 0.7};
  rr.render(stateAt(a), Camera::Top, none);
  const render::Image img = rr.image();
  ASSERT_EQ(img.width, 320);
  ASSERT_EQ(img.height, 240);

  // Not blank: many distinct colours, not one flat fill.
  std::set<int> colours;
  for (std::size_t i = 0; i < img.rgb.size(); i += 3)
    colours.insert(img.rgb[i] << 16 | img.rgb[i + 1] << 8 | img.rgb[i + 2]);
  EXPECT_GT(colours.size(), 20u);

  // Every obstacle's top face (z = 0.3) is orange at its centre.
  for (const auto& o : f.scenario.obstacles) {
    const Rgb p = pixelAt(rr, img, Camera::Top, o.center.x(), o.center.y(), 0.3);
    EXPECT_TRUE(isOrange(p)) << o.center.transpose() << ": " << p.r << "," << p.g << "," << p.b;
  }
  // The robot (dark chassis, deck at z ≈ 0.09) where the state puts it; floor where it is not.
  const Rgb robot = pixelAt(rr, img, Camera::Top, a.x - 0.02, a.y, 0.09);
  EXPECT_TRUE(isDark(robot)) << robot.r << "," << robot.g << "," << robot.b;
  const Rgb empty = pixelAt(rr, img, Camera::Top, 1.8, -1.8, 0.0);
  EXPECT_TRUE(isFloor(empty)) << empty.r << "," << empty.g << "," << empty.b;

  // Moved: dark at the new place, floor at the old one.
  const core::Pose2 b{1.6, -1.7, -2.0};
  rr.render(stateAt(b), Camera::Top, none);
  const render::Image img2 = rr.image();
  EXPECT_TRUE(isDark(pixelAt(rr, img2, Camera::Top, b.x, b.y, 0.09)));
  EXPECT_TRUE(isFloor(pixelAt(rr, img2, Camera::Top, a.x - 0.02, a.y, 0.0)));
}

TEST(Offscreen, MarkersAndForceArrowsAppearInTheirColours) {
  const auto& f = fixture();
  render::OffscreenRenderer rr(f.scenario, f.params.stylus, sim::physicsStep(f.params.sim), 320, 240);
  render::OverlayState s = stateAt({0.0, -1.6, 0.0});
  s.fc_world = {1.0, 0.0};  // f_c alone, pointing +x: force_scale (0.5 m) of arrow
  render::OverlayToggles t = render::parseOverlayToggles("none,markers,forces");
  rr.render(s, Camera::Top, t);
  const render::Image img = rr.image();
  const auto& st = rr.overlays().style();
  auto near = [](const Rgb& p, const std::array<float, 4>& c) {
    // Emission brightens the colour; the hue ordering survives.
    return (c[2] > c[0] + 0.3f) ? p.b > p.r + 60 : (c[0] > c[2] + 0.3f) ? p.r > p.b + 60 : true;
  };
  const Rgb start = pixelAt(rr, img, Camera::Top, s.start.x, s.start.y, 0.004);
  EXPECT_TRUE(near(start, st.start)) << start.r << "," << start.g << "," << start.b;
  const Rgb goal = pixelAt(rr, img, Camera::Top, s.goal.x, s.goal.y, 0.004);
  EXPECT_TRUE(near(goal, st.goal)) << goal.r << "," << goal.g << "," << goal.b;
  const double mid = 0.5 * st.force_scale * 1.0;
  const Rgb arrow = pixelAt(rr, img, Camera::Top, s.pose.x + mid, s.pose.y, 0.13);
  EXPECT_TRUE(arrow.b > arrow.r + 60) << arrow.r << "," << arrow.g << "," << arrow.b;  // f_c is blue
  const Rgb tip = pixelAt(rr, img, Camera::Top, s.pose.x + 0.8 * st.force_scale, s.pose.y, 0.13);
  EXPECT_TRUE(tip.b > tip.r + 60) << tip.r << "," << tip.g << "," << tip.b;  // reaches its full length
  const Rgb beyond = pixelAt(rr, img, Camera::Top, s.pose.x + 1.3 * st.force_scale, s.pose.y, 0.0);
  EXPECT_TRUE(isFloor(beyond)) << beyond.r << "," << beyond.g << "," << beyond.b;  // and ends where it should

  // The same force as f_o is red.
  s.fc_world = {0.0, 0.0};
  s.fo_world = {1.0, 0.0};
  rr.render(s, Camera::Top, t);
  const Rgb red = pixelAt(rr, rr.image(), Camera::Top, s.pose.x + mid, s.pose.y, 0.13);
  EXPECT_TRUE(red.r > red.b + 60) << red.r << "," << red.g << "," << red.b;
}

TEST(Offscreen, ChaseAndStylusCamerasShowTheirSubjects) {
  const auto& f = fixture();
  render::OffscreenRenderer rr(f.scenario, f.params.stylus, sim::physicsStep(f.params.sim), 320, 240);
  const render::OverlayToggles none = render::parseOverlayToggles("none");
  render::OverlayState s = stateAt({-1.0, 0.0, 0.0});

  rr.render(s, Camera::Chase, none);
  const render::Image chase = rr.image();
  // The chase camera tracks the robot: it sits near the image centre.
  double col = 0, row = 0;
  ASSERT_TRUE(rr.project(Camera::Chase, s.pose.x, s.pose.y, 0.05, col, row));
  EXPECT_NEAR(col, 160, 40);
  EXPECT_NEAR(row, 120, 40);
  EXPECT_TRUE(isDark(pixelAt(rr, chase, Camera::Chase, s.pose.x, s.pose.y, 0.05)));

  // The stylus view: the yellow tip moves with the command (forward = +x travel).
  auto tipColumn = [&](double v) {
    s.command = {v, 0.0};
    rr.render(s, Camera::Stylus, none);
    const render::Image img = rr.image();
    double sum = 0;
    int n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const std::uint8_t* p = img.at(x, y);
        if (p[0] > 170 && p[1] > 120 && p[2] < 80) {  // the tip's gold
          sum += x;
          ++n;
        }
      }
    EXPECT_GT(n, 15) << "no stylus tip in view at v = " << v;
    return n > 0 ? sum / n : 0.0;
  };
  const double back = tipColumn(-1.5), ahead = tipColumn(1.5);
  EXPECT_GT(std::abs(ahead - back), 10.0);
  double sx = 0, sy = 0;
  rr.stylusTravel({1.0, -5.0}, sx, sy);
  EXPECT_NEAR(sx, 0.04, 1e-12);   // v / v_at_limit · 0.08 m
  EXPECT_NEAR(sy, -0.04, 1e-12);  // ω / ω_at_limit · 0.08 m
  rr.stylusTravel({100.0, 0.0}, sx, sy);
  EXPECT_NEAR(sx, 0.08, 1e-12);   // clipped to the travel
}

TEST(Offscreen, ResolutionsOutsideTheLimitsAreRejectedByName) {
  for (auto [w, h] : std::vector<std::pair<int, int>>{{0, 480}, {640, 0}, {641, 480}, {100000, 480}, {640, -2}}) {
    try {
      render::checkResolution(w, h);
      FAIL() << w << "x" << h << " accepted";
    } catch (const render::RenderError& e) {
      const std::string m = e.what();
      const std::string bad = (w == 640) ? "--height " + std::to_string(h) : "--width " + std::to_string(w);
      EXPECT_NE(m.find(bad), std::string::npos) << m;
      EXPECT_NE(m.find("even"), std::string::npos) << m;
    }
  }
  EXPECT_NO_THROW(render::checkResolution(640, 480));
  EXPECT_NO_THROW(render::checkResolution(3840, 2160));
  EXPECT_THROW(render::OffscreenRenderer(fixture().scenario, fixture().params.stylus, sim::physicsStep(fixture().params.sim), 0, 480), render::RenderError);
  EXPECT_THROW(render::parseCamera("fisheye"), std::invalid_argument);
  EXPECT_EQ(render::parseCamera("stylus"), Camera::Stylus);
}

TEST(Offscreen, RenderingIsDeterministic) {
  const auto& f = fixture();
  render::OffscreenRenderer a(f.scenario, f.params.stylus, sim::physicsStep(f.params.sim), 160, 120);
  render::OffscreenRenderer b(f.scenario, f.params.stylus, sim::physicsStep(f.params.sim), 160, 120);
  render::OverlayState s = stateAt({0.3, 1.0, 1.0});
  s.f_world = {0.3, 0.2};
  s.plot_t = {0.0f, 0.5f, 1.0f};
  s.plot_f = {0.0f, 1.0f, 0.5f};
  s.t = 1.0;
  const render::OverlayToggles all = render::parseOverlayToggles("all");
  a.render(s, Camera::Top, all);
  b.render(s, Camera::Top, all);
  const render::Image ia = a.image();
  a.render(s, Camera::Top, all);  // again, after b used its own context
  EXPECT_EQ(ia.rgb, b.image().rgb);
  EXPECT_EQ(ia.rgb, a.image().rgb);
}
