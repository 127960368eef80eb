// render::Overlays and render::EpisodeTrace without any OpenGL: the toggles,
// the geoms they add (kinds, colours, arrow lengths), the HUD text, the
// force mapping, the history sampling and the frame clock.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "conav/core/forces.hpp"
#include "conav/render/episode_trace.hpp"
#include "conav/render/overlays.hpp"

using namespace conav;
using render::OverlayState;
using render::OverlayToggles;

namespace {

// A scene without a model: addGeoms only appends to geoms[].
struct Scene {
  std::vector<mjvGeom> geoms;
  mjvScene scn;
  explicit Scene(int n) : geoms(static_cast<std::size_t>(n)) {
    mjv_defaultScene(&scn);
    scn.maxgeom = n;
    scn.geoms = geoms.data();
    scn.ngeom = 0;
  }
};

OverlayState busyState() {
  OverlayState s;
  s.pose = {0.5, 0.2, 0.3};
  s.start = {-2, 0, 0};
  s.goal = {2, 0.2, 0};
  s.has_arena = true;
  s.arena_xmin = s.arena_ymin = -2.5;
  s.arena_xmax = s.arena_ymax = 2.5;
  for (int i = 0; i < 900; ++i) s.path.push_back({0.5 + 0.005 * i, 0.2 + 0.3 * std::sin(0.03 * i), 0.0});
  for (int i = 0; i < 3000; ++i) s.trajectory.push_back({-2.0 + 0.0008 * i, 0.5 * std::sin(0.005 * i)});
  for (int i = 0; i < 500; ++i) s.force_marks.push_back({{-2.0 + 0.005 * i, 0.0}, {0.2, 0.1}});
  s.fc_world = {0.4, 0.0};
  s.fo_world = {0.0, -0.3};
  s.f_world = s.fc_world + s.fo_world;
  s.has_plan = true;
  s.extensions = 2;
  s.predicted_goal = {1.5, 0.4, 0.3};
  s.extended_goal = {1.8, 0.5, 0.3};
  return s;
}

int countColour(const mjvScene& scn, int type, const std::array<float, 4>& rgba) {
  int n = 0;
  for (int i = 0; i < scn.ngeom; ++i)
    if (scn.geoms[i].type == type && scn.geoms[i].rgba[0] == rgba[0] && scn.geoms[i].rgba[1] == rgba[1] &&
        scn.geoms[i].rgba[2] == rgba[2])
      ++n;
  return n;
}

}  // namespace

TEST(OverlayToggles, ParsesAllNoneAndEdits) {
  const OverlayToggles all = render::parseOverlayToggles("all");
  EXPECT_TRUE(all.path && all.goals && all.detection_radius && all.forces && all.trajectory && all.markers &&
              all.hud && all.force_plot);
  EXPECT_FALSE(all.force_marks);  // the summary still's, not the video's
  const OverlayToggles none = render::parseOverlayToggles("none");
  EXPECT_FALSE(none.path || none.goals || none.detection_radius || none.forces || none.trajectory ||
               none.markers || none.hud || none.force_plot || none.force_marks);
  const OverlayToggles some = render::parseOverlayToggles("none,path,forces");
  EXPECT_TRUE(some.path && some.forces);
  EXPECT_FALSE(some.hud || some.trajectory);
  const OverlayToggles minus = render::parseOverlayToggles("-hud,-force_plot");
  EXPECT_FALSE(minus.hud || minus.force_plot);
  EXPECT_TRUE(minus.path && minus.trajectory);
  try {
    render::parseOverlayToggles("path,arrows");
    FAIL() << "unknown overlay accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'arrows'"), std::string::npos) << m;
    EXPECT_NE(m.find("detection_radius"), std::string::npos) << m;  // lists the accepted names
  }
}

TEST(Overlays, CommandToWorldInvertsWorldToCommand) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 2000; ++i) {
    const core::Vec2 F(u(rng), u(rng));
    const double theta = u(rng), gain = 0.2 + std::abs(u(rng));
    const core::Vec2 back = core::commandToWorld(core::worldToCommand(F, theta, gain), theta, gain);
    ASSERT_NEAR((back - F).norm(), 0.0, 1e-12) << i;
  }
}

TEST(Overlays, EachToggleAddsItsGeomsAndNoneAddsNothing) {
  const OverlayState s = busyState();
  render::Overlays ov;
  Scene none(render::Overlays::maxGeoms());
  ov.addGeoms(s, render::parseOverlayToggles("none"), 480, &none.scn);
  EXPECT_EQ(none.scn.ngeom, 0);

  Scene all(render::Overlays::maxGeoms());
  OverlayToggles t = render::parseOverlayToggles("all");
  t.force_marks = true;
  ov.addGeoms(s, t, 480, &all.scn);
  EXPECT_GT(all.scn.ngeom, 150);
  EXPECT_LE(all.scn.ngeom, render::Overlays::maxGeoms());  // long paths and trajectories are decimated
  const auto& st = ov.style();
  EXPECT_GT(countColour(all.scn, mjGEOM_LINE, st.path), 20);
  EXPECT_GT(countColour(all.scn, mjGEOM_LINE, st.trajectory), 20);
  EXPECT_EQ(countColour(all.scn, mjGEOM_LINE, st.arena), 4);
  EXPECT_EQ(countColour(all.scn, mjGEOM_ARROW, st.fc), 1);
  EXPECT_EQ(countColour(all.scn, mjGEOM_ARROW, st.fo), 1);
  EXPECT_GE(countColour(all.scn, mjGEOM_ARROW, st.f), 2);  // f at the robot + marks
  EXPECT_EQ(countColour(all.scn, mjGEOM_BOX, st.goal), 2);  // the goal's cross

  // The trajectory ends at the current pose (s.pose is off the sampled curve: the last segment goes there).
  const mjvGeom* last = nullptr;
  for (int i = 0; i < all.scn.ngeom; ++i)
    if (all.scn.geoms[i].type == mjGEOM_LINE && all.scn.geoms[i].rgba[2] == st.trajectory[2] &&
        all.scn.geoms[i].rgba[0] == st.trajectory[0])
      last = &all.scn.geoms[i];
  ASSERT_NE(last, nullptr);
  EXPECT_NEAR(last->pos[0] + last->size[2] * last->mat[2], s.pose.x, 1e-3);  // a line runs from pos along its z axis
  EXPECT_NEAR(last->pos[1] + last->size[2] * last->mat[5], s.pose.y, 1e-3);
}

TEST(Overlays, LongPolylinesAreSimplifiedWithinTolerance) {
  render::Overlays ov;
  const OverlayToggles t = render::parseOverlayToggles("none,trajectory");
  // A straight run of 3000 points is one segment.
  OverlayState straight;
  for (int i = 0; i < 3000; ++i) straight.trajectory.push_back({0.001 * i, 0.0});
  straight.pose = {3.0, 0.0, 0.0};
  Scene a(render::Overlays::maxGeoms());
  ov.addGeoms(straight, t, 480, &a.scn);
  EXPECT_EQ(a.scn.ngeom, 1);
  // A 3000-point half circle: far fewer segments, and every point within 3 mm of them.
  OverlayState arc;
  for (int i = 0; i < 3000; ++i) {
    const double a_i = core::kPi * i / 2999.0;
    arc.trajectory.push_back({std::cos(a_i), std::sin(a_i)});
  }
  arc.pose = {-1.0, 0.0, 0.0};
  Scene b(render::Overlays::maxGeoms());
  ov.addGeoms(arc, t, 480, &b.scn);
  EXPECT_GT(b.scn.ngeom, 10);
  EXPECT_LT(b.scn.ngeom, 200);
  double worst = 0.0;
  for (const core::Vec2& p : arc.trajectory) {
    double best = 1e9;
    for (int i = 0; i < b.scn.ngeom; ++i) {
      const mjvGeom& g = b.scn.geoms[i];
      const core::Vec2 s0(g.pos[0], g.pos[1]);
      const core::Vec2 s1 = s0 + g.size[2] * core::Vec2(g.mat[2], g.mat[5]);
      const core::Vec2 d = s1 - s0;
      const double u = std::clamp((p - s0).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (s0 + u * d - p).norm());
    }
    worst = std::max(worst, best);
  }
  EXPECT_LT(worst, 0.0031);
}

TEST(Overlays, ForceArrowsShareOneScale) {
  OverlayState s;
  s.pose = {0, 0, 0};
  s.fc_world = {0.8, 0.0};
  s.fo_world = {0.0, 0.4};
  s.f_world = {0.8, 0.4};
  render::Overlays ov;
  Scene sc(16);
  ov.addGeoms(s, render::parseOverlayToggles("none,forces"), 480, &sc.scn);
  ASSERT_EQ(sc.scn.ngeom, 3);
  // size[2] is twice the drawn length: MuJoCo 2.2.2 draws arrows at half their size[2].
  const double scale = 2.0 * ov.style().force_scale;
  EXPECT_NEAR(sc.scn.geoms[0].size[2], scale * std::hypot(0.8, 0.4), 1e-6);  // f
  EXPECT_NEAR(sc.scn.geoms[1].size[2], scale * 0.4, 1e-6);                     // f_o
  EXPECT_NEAR(sc.scn.geoms[2].size[2], scale * 0.8, 1e-6);                     // f_c
  EXPECT_EQ(sc.scn.geoms[2].rgba[2], ov.style().fc[2]);
  EXPECT_GT(sc.scn.geoms[0].size[0], sc.scn.geoms[2].size[0]);  // nested: f widest, f_c thinnest on top
  EXPECT_GT(sc.scn.geoms[2].pos[2], sc.scn.geoms[0].pos[2]);
  // Zero forces draw no arrows.
  Scene empty(16);
  ov.addGeoms(OverlayState{}, render::parseOverlayToggles("none,forces"), 480, &empty.scn);
  EXPECT_EQ(empty.scn.ngeom, 0);
}

TEST(Overlays, AFullSceneIsNotOverrun) {
  render::Overlays ov;
  Scene sc(5);
  ov.addGeoms(busyState(), render::parseOverlayToggles("all"), 480, &sc.scn);
  EXPECT_EQ(sc.scn.ngeom, 5);
}

TEST(Overlays, HudTextAndPlotScale) {
  OverlayState s;
  s.t = 1.234;
  s.f_norm = 2.5;
  s.lambda_o = 0.4567;
  s.lambda_p = std::numeric_limits<double>::infinity();
  s.has_plan = true;
  s.plan_status = core::PlanStatus::NoPath;
  s.plans = 4;
  s.plan_failures = 1;
  std::string labels, values;
  render::Overlays::hudText(s, labels, values);
  EXPECT_NE(labels.find("lambda_o"), std::string::npos);
  EXPECT_NE(values.find("1.23 s"), std::string::npos) << values;
  EXPECT_NE(values.find("2.500"), std::string::npos) << values;
  EXPECT_NE(values.find("0.457 m"), std::string::npos) << values;
  EXPECT_NE(values.find("\n-\n"), std::string::npos) << values;  // λ_p without a path
  EXPECT_NE(values.find("no_path"), std::string::npos) << values;
  EXPECT_NE(values.find("4 (1 failed)"), std::string::npos) << values;

  EXPECT_DOUBLE_EQ(render::Overlays::plotTop(0.3), 1.0);
  EXPECT_DOUBLE_EQ(render::Overlays::plotTop(1.2), 2.0);
  EXPECT_DOUBLE_EQ(render::Overlays::plotTop(4.9), 5.0);
  EXPECT_DOUBLE_EQ(render::Overlays::plotTop(5.1), 10.0);
  EXPECT_DOUBLE_EQ(render::Overlays::plotTop(12.0), 20.0);
}

TEST(EpisodeTrace, SamplesHistoryOnStepsAndDistances) {
  io::Scenario sc;
  sc.start = {0, 0, 0};
  sc.goal = {3, 0, 0};
  core::Params p;  // dt = 1 ms
  render::TraceOptions o;
  render::EpisodeTrace trace(sc, p, o);
  io::PlanEvent plan;
  plan.status = core::PlanStatus::NoPath;
  trace.plan(plan);
  io::PathEvent path;
  path.poses = {{0, 0, 0}, {1, 0, 0}};
  trace.path(path);
  for (int i = 0; i <= 1000; ++i) {  // 1 s at 0.5 m/s, a force of 1 in f_v
    io::LogRow r;
    r.step = i;
    r.t = 0.001 * i;
    r.pose = {0.0005 * i, 0.0, 0.0};
    r.f = {1.0, 0.0};
    r.has_path = i < 500;
    trace.step(r);
  }
  const OverlayState& s = trace.state();
  EXPECT_EQ(s.plans, 1);
  EXPECT_EQ(s.plan_failures, 1);
  EXPECT_TRUE(s.path.empty());  // cleared once the log says there is no path
  EXPECT_EQ(s.plot_t.size(), 51u);                                  // every 20 ms, 0..1 s
  EXPECT_NEAR(static_cast<double>(s.trajectory.size()), 0.5 / o.trajectory_spacing + 1, 1.0);
  EXPECT_EQ(s.force_marks.size(), 5u);                              // every 0.25 s
  EXPECT_NEAR(s.f_world.x(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.t, 1.0);
}

TEST(FrameClock, FramesFollowTheFrameRateNotThePhysicsStep) {
  for (double fps : {10.0, 24.0, 30.0, 60.0, 2000.0}) {
    render::FrameClock clock(fps);
    std::int64_t frames = 0;
    double first_t = -1;
    for (int i = 0; i <= 1234; ++i) {
      const double t = 0.001 * i;
      const int due = clock.due(t);
      if (due > 0 && frames == 1 && first_t < 0) first_t = t;
      frames += due;
    }
    EXPECT_EQ(frames, render::FrameClock::frameCount(1.234, fps)) << fps;
    EXPECT_EQ(frames, static_cast<std::int64_t>(std::floor(1.234 * fps + 1e-9)) + 1) << fps;
    if (fps <= 1000) EXPECT_NEAR(first_t, std::ceil(1000.0 / fps) / 1000.0, 1e-9) << fps;  // frame 1 at the first row ≥ 1/fps
  }
}
