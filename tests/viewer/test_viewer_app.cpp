// conav-view as a user runs it: a separate process with its own window, under
// Xvfb (tests/viewer/with_xvfb.sh). Screenshots are checked at pixels projected
// from the scenario through the scene's `top` camera; scripted key and mouse
// events go through the window's own handlers and are checked in the recorded
// log; quitting (Esc, window close, SIGTERM) must be prompt; bad input gives a
// clear message and an exit code, never a crash.
#include <gtest/gtest.h>
#include <lodepng.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "conav/config/params_yaml.hpp"
#include "conav/io/log_reader.hpp"
#include "conav/sim/mujoco_scene.hpp"
#include "conav/io/scenario.hpp"
#include "process.hpp"
#include "support/files.hpp"

using namespace conav;
namespace fs = std::filesystem;
using conav::test::ProcessOptions;
using conav::test::runProcess;
using conav::test::slurp;

namespace {

const std::string kSrc = CONAV_SOURCE_DIR;
const std::string kConfig = kSrc + "/configs/paper.yaml";
const std::string kGap = kSrc + "/configs/scenarios/showcase_gap.yaml";
/// Room to drive by hand: the scripted drives below stay clear of the one obstacle
/// whatever the frame timing (events fire at frame granularity).
const char* kOpenField =
    "start: [-2.0, 0.0, 0.0]\n"
    "goal: [2.0, 0.0, 0.0]\n"
    "obstacles:\n"
    "  - {x: 1.5, y: -1.8, radius: 0.3}\n"
    "arena: {xmin: -2.5, xmax: 2.5, ymin: -2.5, ymax: 2.5}\n";

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::path(CONAV_BINARY_DIR) / "test-viewer-app" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path writeFile(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

std::vector<std::string> view(std::vector<std::string> args) {
  args.insert(args.begin(), {CONAV_VIEW_EXE, "--config", kConfig, "--width", "640", "--height", "480"});
  return args;
}

struct Png {
  unsigned width = 0, height = 0;
  std::vector<unsigned char> rgb;
  const unsigned char* at(int x, int y) const { return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x); }
};

Png readPng(const fs::path& p) {
  Png img;
  unsigned char* data = nullptr;
  const unsigned err = lodepng_decode24_file(&data, &img.width, &img.height, p.c_str());
  if (err == 0) {
    img.rgb.assign(data, data + 3 * static_cast<std::size_t>(img.width) * img.height);
    std::free(data);
  }
  return img;
}

/// Where a world point appears in the `top` camera's image (the composed scene's own camera).
struct TopCamera {
  double cx = 0, cy = 0, cz = 0, f = 0;
  int w = 0, h = 0;
  TopCamera(const io::Scenario& sc, const core::Params& p, int width, int height) : w(width), h(height) {
    sim::MujocoScene scene(sc, sim::physicsStep(p.sim));
    const mjModel* m = scene.model();
    const int id = mj_name2id(m, mjOBJ_CAMERA, "top");
    cx = m->cam_pos[3 * id];
    cy = m->cam_pos[3 * id + 1];
    cz = m->cam_pos[3 * id + 2];
    f = 0.5 * height / std::tan(0.5 * m->cam_fovy[id] * M_PI / 180.0);
  }
  void project(double x, double y, double z, int& u, int& v) const {
    u = static_cast<int>(std::lround(0.5 * w + (x - cx) * f / (cz - z)));
    v = static_cast<int>(std::lround(0.5 * h - (y - cy) * f / (cz - z)));
  }
};

bool isOrange(const unsigned char* p) { return p[0] > 140 && p[0] > p[1] + 50 && p[1] > p[2] + 10; }
bool isDarkGreen(const unsigned char* p) { return p[1] > p[0] + 15 && p[1] > p[2] + 5 && p[0] < 100; }
bool isFloorGray(const unsigned char* p) {
  return std::abs(p[0] - p[1]) < 12 && std::abs(p[1] - p[2]) < 12 && p[0] > 150;
}

/// Counts pixels within `r` of (u, v) that pass `pred`.
template <class Pred>
int countNear(const Png& img, int u, int v, int r, Pred pred) {
  int n = 0;
  for (int y = std::max(0, v - r); y <= std::min<int>(img.height - 1, v + r); ++y)
    for (int x = std::max(0, u - r); x <= std::min<int>(img.width - 1, u + r); ++x)
      if (pred(img.at(x, y))) ++n;
  return n;
}

std::vector<io::LogRow> rowsBetween(const std::vector<io::LogRow>& rows, double t0, double t1) {
  std::vector<io::LogRow> out;
  for (const auto& r : rows)
    if (r.t >= t0 && r.t <= t1) out.push_back(r);
  return out;
}

std::string describe(const conav::test::ProcessResult& r) {
  return "exit " + std::to_string(r.exit_code) + (r.timed_out ? " (timed out)" : "") + " after " +
         std::to_string(r.wall_s) + " s; output:\n" + r.output;
}

}  // namespace

// ---- the window renders ------------------------------------------------------------------

TEST(Window, RendersTheRobotAndEveryObstacleWhereTheTopCameraSeesThem) {
  const fs::path dir = tempDir("window");
  const fs::path script = writeFile(dir / "script.txt", "f8 close\n");
  const auto r = runProcess(view({"--scenario", kGap, "--input", "pilot", "--paused", "--overlays", "none",
                                  "--input-script", script.string(), "--screenshot", (dir / "plain.png").string()}));
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const Png img = readPng(dir / "plain.png");
  ASSERT_EQ(img.width, 640u);
  ASSERT_EQ(img.height, 480u);

  const core::Params p = config::loadParams(kConfig);
  const io::Scenario sc = io::loadScenario(kGap, p);
  const TopCamera cam(sc, p, 640, 480);
  for (const auto& o : sc.obstacles) {
    int u = 0, v = 0;
    cam.project(o.center.x(), o.center.y(), 0.3, u, v);  // the cylinder's top face
    EXPECT_GE(countNear(img, u, v, 2, isOrange), 20) << "obstacle at " << o.center.transpose() << " (pixel " << u
                                                     << ", " << v << ")";
  }
  // The Jetbot's chassis (dark green) at the start pose, just behind the axle.
  int u = 0, v = 0;
  cam.project(sc.start.x - 0.02 * std::cos(sc.start.theta), sc.start.y - 0.02 * std::sin(sc.start.theta), 0.075, u,
              v);
  EXPECT_GE(countNear(img, u, v, 4, isDarkGreen), 8) << "robot at pixel " << u << ", " << v;
  // ... and not everywhere: the floor far from robot and obstacles is gray.
  cam.project(2.0, -2.0, 0.0, u, v);
  EXPECT_GE(countNear(img, u, v, 3, isFloorGray), 40);
  EXPECT_EQ(countNear(img, u, v, 3, isOrange), 0);
  EXPECT_EQ(countNear(img, u, v, 3, isDarkGreen), 0);
}

TEST(Window, DrawsTheOverlaysOnTopWhenTheyAreOn) {
  const fs::path dir = tempDir("overlays");
  const fs::path script = writeFile(dir / "script.txt", "f8 close\n");
  const auto r = runProcess(view({"--scenario", kGap, "--input", "pilot", "--paused", "--input-script",
                                  script.string(), "--screenshot", (dir / "all.png").string()}));
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const Png img = readPng(dir / "all.png");
  ASSERT_EQ(img.width, 640u);
  const core::Params p = config::loadParams(kConfig);
  const io::Scenario sc = io::loadScenario(kGap, p);
  const TopCamera cam(sc, p, 640, 480);
  // The goal marker: a red cross at the goal.
  int u = 0, v = 0;
  cam.project(sc.goal.x, sc.goal.y, 0.0, u, v);
  EXPECT_GE(countNear(img, u, v, 4, [](const unsigned char* q) { return q[0] > 150 && q[1] < 90 && q[2] < 90; }), 4);
  // The HUD box top left and the status box top right: dark translucent panels with text.
  EXPECT_LT(img.at(5, 5)[0], 150);
  EXPECT_LT(img.at(634, 5)[0], 150);
}

// ---- scripted input drives the robot --------------------------------------------------------

namespace {

/// conav-view on the open field, guidance off, the `input` device driven by the input script `script`, recorded
/// to DIR/rec until `seconds`.
auto runScripted(const fs::path& dir, const char* input, const char* script, const char* seconds) {
  const fs::path field = writeFile(dir / "open_field.yaml", kOpenField);
  const fs::path script_file = writeFile(dir / "script.txt", script);
  return runProcess(view({"--scenario", field.string(), "--input", input, "--condition", "none", "--input-script",
                          script_file.string(), "--record", (dir / "rec").string(), "--exit-after", seconds}));
}

}  // namespace

TEST(Input, ScriptedKeysDriveForwardThenTurnLeft) {
  const fs::path dir = tempDir("keys");
  const auto r = runScripted(dir, "keyboard",
                             "0.2 key_down UP\n"
                             "1.2 key_down LEFT\n"
                             "1.7 key_up LEFT\n"
                             "2.0 key_up UP\n",
                             "2.8");
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const auto rows = io::readLog(dir / "rec" / "log.csv");
  ASSERT_GT(rows.size(), 2500u);
  const core::Params p = config::loadParams(kConfig);
  for (const auto& row : rowsBetween(rows, 0.75, 1.15)) {  // forward only
    ASSERT_DOUBLE_EQ(row.user.v, p.pilot.speed) << row.t;
    ASSERT_DOUBLE_EQ(row.user.w, 0.0) << row.t;
  }
  int turning = 0;
  for (const auto& row : rowsBetween(rows, 1.2, 2.2)) turning += row.user.w == p.pilot.max_turn_rate ? 1 : 0;
  EXPECT_GT(turning, 200);  // about 0.5 s of left turn
  for (const auto& row : rowsBetween(rows, 2.55, 1e9)) {
    ASSERT_DOUBLE_EQ(row.user.v, 0.0) << row.t;
    ASSERT_DOUBLE_EQ(row.command.v, 0.0) << row.t;  // guidance off: command = intent
  }
  EXPECT_GT(rows.back().pose.x - rows.front().pose.x, 0.8);
  EXPECT_GT(rows.back().pose.theta, 0.8);
  const auto j = nlohmann::json::parse(slurp(dir / "rec" / "summary.json"));
  EXPECT_EQ(j["operator"], "keyboard");
  EXPECT_EQ(j["outcome"], "operator_stopped");
}

TEST(Input, ScriptedMouseDragIsTheStylus) {
  const fs::path dir = tempDir("mouse");
  // 75 px up = half the forward travel → v = v_at_limit / 2; 30 px left = 1/5 of the left travel.
  const auto r = runScripted(dir, "mouse",
                             "0.2 mouse_down 320 240\n"
                             "0.25 mouse_move 320 165\n"
                             "1.2 mouse_move 290 165\n"
                             "1.8 mouse_up\n",
                             "2.6");
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const auto rows = io::readLog(dir / "rec" / "log.csv");
  const core::Params p = config::loadParams(kConfig);
  for (const auto& row : rowsBetween(rows, 0.8, 1.15)) {
    ASSERT_NEAR(row.user.v, 0.5 * p.stylus.v_at_limit, 1e-9) << row.t;
    ASSERT_NEAR(row.user.w, 0.0, 1e-9) << row.t;
  }
  int turning = 0;
  for (const auto& row : rowsBetween(rows, 1.2, 2.0)) turning += std::abs(row.user.w - 0.2 * p.stylus.w_at_limit) < 1e-9;
  EXPECT_GT(turning, 200);
  for (const auto& row : rowsBetween(rows, 2.35, 1e9)) ASSERT_DOUBLE_EQ(row.user.v, 0.0) << row.t;  // released
  EXPECT_GT(rows.back().pose.x - rows.front().pose.x, 0.5);
  EXPECT_GT(rows.back().pose.theta, 0.5);
}

// ---- the controls --------------------------------------------------------------------------------

TEST(Controls, KeysSwitchGuidanceInputScenarioAndRecord) {
  const fs::path dir = tempDir("controls");
  const fs::path script = writeFile(dir / "script.txt",
                                    "0.2 key G              # guidance: proposed -> collision-only\n"
                                    "0.3 key R              # record (restarts the episode)\n"
                                    "0.6 key I              # input: mouse -> keyboard\n"
                                    "0.7 key EQUAL          # speed x2\n"
                                    "0.8 key C              # camera: chase\n"
                                    "0.8 key 1              # path overlay off\n"
                                    "0.9 key H              # help on\n"
                                    "1.2 key R              # stop the recording\n"
                                    "1.3 key RIGHT_BRACKET  # next scenario in the folder\n"
                                    "1.6 key R              # record again\n"
                                    "2.2 key ESCAPE         # quit: finishes the recording\n");
  const auto r = runProcess(view({"--scenario", kGap, "--input", "mouse", "--input-script", script.string(),
                                  "--record-dir", (dir / "recs").string()}),
                            {60.0});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  std::vector<fs::path> recs;
  for (const auto& e : fs::directory_iterator(dir / "recs")) recs.push_back(e.path());
  std::sort(recs.begin(), recs.end());
  ASSERT_EQ(recs.size(), 2u) << r.output;
  const auto first = nlohmann::json::parse(slurp(recs[0] / "summary.json"));
  const auto second = nlohmann::json::parse(slurp(recs[1] / "summary.json"));
  EXPECT_NE(recs[0].filename().string().find("showcase_gap"), std::string::npos);
  EXPECT_EQ(first["condition"], "collision-only");
  EXPECT_EQ(first["operator"], "mixed");  // mouse, then keyboard
  EXPECT_EQ(first["outcome"], "operator_stopped");
  EXPECT_NE(second["scenario"].get<std::string>().find("showcase_slalom"), std::string::npos) << second.dump();
  EXPECT_EQ(second["operator"], "keyboard");
  EXPECT_EQ(second["outcome"], "operator_stopped");
  EXPECT_GT(second["steps"].get<int>(), 0);
}

// ---- quitting is prompt ----------------------------------------------------------------------

TEST(Exit, EscapeQuitsPromptly) {
  const fs::path dir = tempDir("esc");
  const fs::path script = writeFile(dir / "script.txt", "w1.0 key ESCAPE\n");
  const auto r = runProcess(view({"--seed", "3", "--input-script", script.string()}), {30.0});
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_LT(r.wall_s, 15.0) << describe(r);
}

TEST(Exit, TheWindowsCloseButtonQuitsPromptly) {
  const fs::path dir = tempDir("close");
  const fs::path script = writeFile(dir / "script.txt", "w1.0 close\n");
  const auto r = runProcess(view({"--seed", "3", "--plant", "mujoco", "--input-script", script.string()}), {30.0});
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_LT(r.wall_s, 15.0) << describe(r);
}

TEST(Exit, SigtermQuitsWithinABoundedTimeAndFinishesTheRecording) {
  const fs::path dir = tempDir("sigterm");
  ProcessOptions o;
  o.timeout_s = 30.0;
  o.sigterm_after_s = 4.0;
  const auto r = runProcess(view({"--scenario", kGap, "--input", "mouse", "--record", (dir / "rec").string()}), o);
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_LT(r.wall_s, o.sigterm_after_s + 5.0) << describe(r);
  EXPECT_NE(r.output.find("SIGTERM"), std::string::npos) << r.output;
  ASSERT_TRUE(fs::exists(dir / "rec" / "summary.json")) << r.output;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "rec" / "summary.json"))["outcome"], "operator_stopped");
}

// ---- the pilot mode ---------------------------------------------------------------------------

TEST(Pilot, ReachesTheGoalOfShowcaseGapWithoutCollisionInRealTime) {
  const fs::path dir = tempDir("pilot");
  const auto r = runProcess(view({"--scenario", kGap, "--input", "pilot", "--record", (dir / "rec").string(),
                                  "--exit-on-end"}),
                            {120.0});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const auto j = nlohmann::json::parse(slurp(dir / "rec" / "summary.json"));
  EXPECT_EQ(j["outcome"], "reached_goal") << r.output;
  EXPECT_EQ(j["reached_goal"], true);
  EXPECT_EQ(j["collided"], false);
  EXPECT_GT(j["min_clearance"].get<double>(), 0.0);
  const core::Params p = config::loadParams(kConfig);
  EXPECT_LE(j["final_goal_distance"].get<double>(), p.pilot.stop_distance + 1e-9);
  EXPECT_EQ(j["operator"], "pilot");
  EXPECT_EQ(j["planner"], "nh-rrt*");
  EXPECT_GT(j["plans"].get<int>(), 10);  // the real-time planner thread delivered
  // Real time: the episode's sim duration took as long on the wall clock.
  EXPECT_GT(j["wall_s"].get<double>(), 0.95 * j["duration_s"].get<double>());
  EXPECT_LT(j["wall_s"].get<double>(), 1.10 * j["duration_s"].get<double>() + 0.5);
  EXPECT_TRUE(fs::exists(dir / "rec" / "log.csv"));
  for (const char* f : {"plans.csv", "paths.csv", "config.yaml"}) EXPECT_TRUE(fs::exists(dir / "rec" / f)) << f;
  EXPECT_TRUE(fs::exists(dir / "rec" / "scenario.yaml"));
  // The live session replays off-screen from its recording.
  const auto replay = runProcess({CONAV_EXE, "render", "--log", (dir / "rec").string(), "--fps", "10", "--width",
                                  "320", "--height", "240"},
                                 {120.0});
  EXPECT_EQ(replay.exit_code, 0) << describe(replay);
  EXPECT_TRUE(fs::exists(dir / "rec" / "episode.mp4")) << replay.output;
}

TEST(Pilot, DrivesTheMujocoPlantInRealTime) {
  // The outcome is not asserted: on showcase_gap the MuJoCo plant's a_max inertia makes the
  // outcome depend on the plans (docs/viewer.md, "Pacing").
  const fs::path dir = tempDir("pilot-mujoco");
  const auto r = runProcess(view({"--scenario", kGap, "--plant", "mujoco", "--input", "pilot", "--record",
                                  (dir / "rec").string(), "--exit-after", "1.5"}),
                            {120.0});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const auto j = nlohmann::json::parse(slurp(dir / "rec" / "summary.json"));
  EXPECT_EQ(j["plant"], "mujoco");
  EXPECT_GT(j["duration_s"].get<double>(), 1.0);
  EXPECT_GT(j["wall_s"].get<double>(), 0.95 * j["duration_s"].get<double>());
  const auto rows = io::readLog(dir / "rec" / "log.csv");
  ASSERT_FALSE(rows.empty());
  EXPECT_GT(rows.back().pose.x - rows.front().pose.x, 0.5);  // the pilot drove the Jetbot
}

TEST(Pilot, DeterministicScheduleRecordsConavRunsLogByteForByte) {
  const fs::path dir = tempDir("pilot-deterministic");
  const auto r = runProcess(view({"--scenario", kGap, "--seed", "4", "--input", "pilot", "--schedule",
                                  "deterministic", "--speed", "4", "--timeout", "60", "--record",
                                  (dir / "view").string(), "--exit-on-end"}),
                            {120.0});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const auto run = runProcess({CONAV_EXE, "run", "--config", kConfig, "--scenario", kGap, "--seed", "4", "--out",
                               (dir / "run").string()});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  EXPECT_TRUE(slurp(dir / "view" / "log.csv") == slurp(dir / "run" / "log.csv"));
  EXPECT_EQ(slurp(dir / "view" / "scenario.yaml"), slurp(dir / "run" / "scenario.yaml"));
  for (const char* f : {"plans.csv", "paths.csv", "config.yaml"})
    EXPECT_TRUE(slurp(dir / "view" / f) == slurp(dir / "run" / f)) << f;
}

// ---- bad input --------------------------------------------------------------------------------

TEST(BadInput, NoDisplayIsAClearMessageAndExit3) {
  ProcessOptions o;
  o.unset_display = true;
  const auto r = runProcess(view({"--scenario", kGap}), o);
  EXPECT_EQ(r.exit_code, 3) << describe(r);
  EXPECT_NE(r.output.find("cannot open a window"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("DISPLAY"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("xvfb-run"), std::string::npos) << r.output;
}

TEST(BadInput, MissingGamepadFallsBackToTheKeyboard) {
  const fs::path dir = tempDir("gamepad");
  const fs::path script = writeFile(dir / "script.txt", "0.2 key_down UP\n0.8 key_up UP\n");
  const auto r = runProcess(view({"--scenario", kGap, "--input", "gamepad", "--condition", "none", "--input-script",
                                  script.string(), "--record", (dir / "rec").string(), "--exit-after", "1.2"}));
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.output.find("no gamepad"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("falling back to the keyboard"), std::string::npos) << r.output;
  const auto rows = io::readLog(dir / "rec" / "log.csv");
  double vmax = 0.0;
  for (const auto& row : rows) vmax = std::max(vmax, row.user.v);
  EXPECT_GT(vmax, 0.5);  // the keyboard drives
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "rec" / "summary.json"))["operator"], "keyboard");
}

TEST(BadInput, BadScenarioConfigOrScriptIsAClearMessageAndExit2) {
  const fs::path dir = tempDir("bad");
  const fs::path inside = writeFile(dir / "inside.yaml",
                                    "start: [0, 0, 0]\ngoal: [2, 0, 0]\nobstacles:\n  - {x: 0.0, y: 0.0, radius: 0.3}\n");
  const fs::path unknown = writeFile(dir / "unknown.yaml", "start: [0, 0, 0]\ngoal: [2, 0, 0]\nobstacels: []\n");
  const fs::path config = writeFile(dir / "config.yaml", "guidance:\n  k: -1\n");
  const fs::path script = writeFile(dir / "script.txt", "0.5 key_down UP\n1.0 jump\n");
  struct Case {
    std::vector<std::string> args;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {view({"--scenario", inside.string()}), "inside.yaml"},
      {view({"--scenario", unknown.string()}), "obstacels"},
      {view({"--scenario", (dir / "missing.yaml").string()}), "missing.yaml"},
      {{CONAV_VIEW_EXE, "--config", config.string(), "--scenario", kGap}, "guidance.k"},
      {view({"--scenario", kGap, "--input-script", script.string()}), "script.txt:2: unknown event 'jump'"},
      {view({}), "give a scenario"},
      {view({"--scenario", kGap, "--input", "joystick"}), "joystick"},
      {view({"--scenario", kGap, "--overlays", "path,nonsense"}), "nonsense"},
      {view({"--scenario", kGap, "--set", "guidance.kk=4"}), "did you mean 'guidance.k'"},
      {view({"--scenario", kGap, "--set", "guidance.k=1"}), "Proposition 3"},
  };
  for (const auto& c : cases) {
    ProcessOptions o;
    o.unset_display = true;  // bad input is reported before any window opens
    const auto r = runProcess(c.args, o);
    EXPECT_EQ(r.exit_code, 2) << c.expect << ": " << describe(r);
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("Segmentation"), std::string::npos);
  }
}

TEST(Bench, RealtimePriorityIsUsedOrDeclinedWithAMessage) {
  const auto r = runProcess(view({"--seed", "3", "--input", "pilot", "--bench", "--exit-after", "1", "--rt-priority", "10"}),
                            {60.0});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_TRUE(r.output.find("SCHED_FIFO 10)") != std::string::npos ||
              r.output.find("cannot run the force loop as SCHED_FIFO 10") != std::string::npos)
      << r.output;
}

// ---- frame pacing ------------------------------------------------------------------------------

TEST(Bench, TheForceLoopKeepsOneKilohertzOfSimTimeInRealTime) {
  const auto r = runProcess(view({"--scenario", kGap, "--input", "pilot", "--bench", "--exit-after", "5"}), {60.0});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex(R"(sim rate\s+([0-9.]+))"))) << r.output;
  const double sim_rate = std::stod(m[1]);
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex(R"(force loop\s+([0-9.]+) Hz)"))) << r.output;
  const double loop_hz = std::stod(m[1]);
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex(R"(frame rate\s+([0-9.]+) fps)"))) << r.output;
  const double fps = std::stod(m[1]);
  std::printf("%s", r.output.c_str());
  EXPECT_GT(sim_rate, 0.97);
  EXPECT_LT(sim_rate, 1.01);
  EXPECT_GT(loop_hz, 970.0);
  EXPECT_GT(fps, 2.0);
}
