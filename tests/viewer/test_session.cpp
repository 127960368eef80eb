// The live episode behind the window, without a window: pacing to the wall
// clock, pause / single step / reset, guidance and input switching, and
// recordings in `conav run`'s format (byte for byte on the deterministic schedule).
// The session runs on a manual clock (rt::ManualClock) that the test moves, so
// rates are exact counts and no test waits on the machine.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "conav/config/params_yaml.hpp"
#include "conav/sim/episode_setup.hpp"
#include "conav/io/log_reader.hpp"
#include "conav/io/logs.hpp"
#include "conav/viewer/session.hpp"

using namespace conav;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

core::Params paper() { return config::loadParams(std::string(CONAV_SOURCE_DIR) + "/configs/paper.yaml"); }
io::Scenario gap(const core::Params& p) {
  return io::loadScenario(std::string(CONAV_SOURCE_DIR) + "/configs/scenarios/showcase_gap.yaml", p);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::path(CONAV_BINARY_DIR) / "test-viewer" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

viewer::FrameState snap(const viewer::Session& s) {
  viewer::FrameState f;
  s.snapshot(f);
  return f;
}

// A session on its own manual clock.
struct Clocked {
  rt::ManualClock clock;
  /// Runs the clock in steps of 1 ms until `pred` holds or `seconds` of clock time passed.
  template <class Pred>
  bool runUntil(Pred pred, double seconds) {
    return clock.runUntilTrue(pred, 1ms, rt::toDuration(seconds));
  }
  void runFor(std::chrono::milliseconds d) { clock.runFor(d); }
  viewer::SessionConfig config(viewer::InputKind input, double speed) {
    viewer::SessionConfig c;
    c.params = paper();
    c.input = input;
    c.speed = speed;
    c.clock = &clock;
    return c;
  }
};

}  // namespace

TEST(Session, DeterministicPilotRecordingEqualsConavRunByteForByte) {
  const core::Params p = paper();
  const io::Scenario sc = gap(p);
  const fs::path a = tempDir("run"), b = tempDir("session");
  sim::EpisodeSummary expected;
  {
    io::CsvLogWriter log(a / "log.csv");
    io::PathLogWriter paths(a);
    sim::EpisodeSpec spec;
    spec.params = p;
    spec.scenario = sc;
    spec.seed = 5;
    expected = sim::runEpisode(spec, {&log, &paths});
  }
  Clocked k;
  viewer::SessionConfig c = k.config(viewer::InputKind::Pilot, 0.0);  // unpaced
  c.schedule = viewer::Schedule::Deterministic;
  c.timeout = p.sim.timeout;
  c.paused = true;
  viewer::Session s(c);
  s.load(sc, 5);
  s.startRecording(b);
  s.setPaused(false);
  ASSERT_TRUE(k.runUntil([&] { return s.ended(); }, 1.0));  // unpaced: the whole episode in one go
  s.stop();
  ASSERT_TRUE(s.lastSummary().has_value());
  const sim::EpisodeSummary got = *s.lastSummary();
  EXPECT_EQ(sim::toString(got.outcome), std::string(sim::toString(expected.outcome)));
  EXPECT_EQ(got.steps, expected.steps);
  EXPECT_EQ(got.plans, expected.plans);
  EXPECT_DOUBLE_EQ(got.min_obstacle_distance, expected.min_obstacle_distance);
  EXPECT_DOUBLE_EQ(got.final_goal_distance, expected.final_goal_distance);
  EXPECT_EQ(got.operator_name, "pilot");
  ASSERT_TRUE(fs::exists(b / "log.csv"));
  EXPECT_TRUE(slurp(a / "log.csv") == slurp(b / "log.csv")) << "log.csv differs from conav run's";
  for (const char* f : {"plans.csv", "paths.csv", "config.yaml"})
    EXPECT_TRUE(slurp(a / f) == slurp(b / f)) << f << " differs from conav run's";
  EXPECT_EQ(slurp(b / "scenario.yaml"), io::dumpScenario(sc));
  const auto j = nlohmann::json::parse(slurp(b / "summary.json"));
  EXPECT_EQ(j["outcome"], sim::toString(expected.outcome));
  EXPECT_EQ(j["steps"], expected.steps);
  EXPECT_EQ(j["plant"], "kinematic");
  EXPECT_EQ(j["condition"], "proposed");
  // Replays: the log reads back with the renderer's reader.
  EXPECT_EQ(static_cast<std::int64_t>(io::readLog(b / "log.csv").size()), expected.steps);
}

TEST(Session, RealtimeScheduleKeepsSimTimeWithTheWallClock) {
  Clocked k;
  viewer::Session s(k.config(viewer::InputKind::Pilot, 1.0));
  const core::Params p = paper();
  s.load(gap(p), 1);
  k.runFor(1500ms);
  s.stop();
  const viewer::LoopStats st = s.stats();
  EXPECT_EQ(st.ticks, 1500u);  // one tick per sim.dt of the clock
  EXPECT_NEAR(st.running_wall_s, 1.5, 1e-9);
  EXPECT_NEAR(st.sim_s / st.running_wall_s, 1.0, 1e-9) << st.slips << " slips";
  EXPECT_NEAR(static_cast<double>(st.ticks) * p.sim.dt, st.sim_s, 1e-6);
  EXPECT_EQ(st.slips, 0u);
  EXPECT_NEAR(st.loop_hz, 1000.0, 1e-6);
  EXPECT_NEAR(st.sim_rate, 1.0, 1e-9);
  EXPECT_GT(st.plans, 3u);  // the planner thread delivered paths (one per sim.replan_period at most)
  EXPECT_LE(st.plans, 16u);
  EXPECT_EQ(st.lag_p99_s, 0.0);  // every tick woke on time
  EXPECT_EQ(st.scheduler, "SCHED_OTHER");
}

TEST(Session, SpeedScalesSimTime) {
  Clocked k;
  viewer::Session s(k.config(viewer::InputKind::Pilot, 4.0));
  s.load(gap(paper()), 1);
  k.runFor(700ms);
  s.stop();
  const viewer::LoopStats st = s.stats();
  EXPECT_EQ(st.ticks, 2800u);
  EXPECT_NEAR(st.sim_s / st.running_wall_s, 4.0, 1e-9);
}

TEST(Session, PauseFreezesTimeSingleStepAdvancesOneTickResetRestarts) {
  Clocked k;
  viewer::SessionConfig c = k.config(viewer::InputKind::Pilot, 1.0);
  c.paused = true;
  viewer::Session s(c);
  s.load(gap(paper()), 1);
  k.runFor(100ms);
  EXPECT_EQ(snap(s).step, 0);
  EXPECT_TRUE(snap(s).paused);
  s.stepOnce(3);
  ASSERT_TRUE(k.runUntil([&] { return snap(s).step == 3; }, 0.1));
  k.runFor(50ms);
  EXPECT_EQ(snap(s).step, 3);
  EXPECT_NEAR(snap(s).t, 0.003, 1e-9);
  s.setPaused(false);
  ASSERT_TRUE(k.runUntil([&] { return snap(s).t > 0.3; }, 0.5));
  EXPECT_GT(snap(s).plant.pose.x, -2.0 + 0.1);  // the pilot drove off
  const std::uint64_t episode = snap(s).episode;
  s.reset();
  ASSERT_TRUE(k.runUntil([&] { return snap(s).episode != episode; }, 0.1));
  EXPECT_LT(snap(s).t, 0.2);
  EXPECT_FALSE(snap(s).trajectory.empty());
  EXPECT_NEAR(snap(s).trajectory.front().x(), -2.0, 1e-9);  // the history restarted too
}

TEST(Session, LiveIntentDrivesTheRobotAndGuidanceCanBeSwitchedOff) {
  Clocked k;
  viewer::SessionConfig c = k.config(viewer::InputKind::Keyboard, 1.0);
  c.condition = core::GuidanceMode::None;
  viewer::Session s(c);
  s.load(gap(paper()), 1);
  s.setIntent({1.0, 0.0});
  ASSERT_TRUE(k.runUntil([&] { return snap(s).t > 0.5; }, 1.0));
  viewer::FrameState f = snap(s);
  EXPECT_DOUBLE_EQ(f.user.v, 1.0);
  EXPECT_DOUBLE_EQ(f.command.v, 1.0);  // no guidance: command = intent
  EXPECT_GT(f.plant.pose.x, -2.0 + 0.3);
  EXPECT_NEAR(f.plant.pose.theta, 0.0, 1e-9);
  s.setIntent({0.0, 2.0});
  const double t0 = f.t;
  ASSERT_TRUE(k.runUntil([&] { return snap(s).t > t0 + 0.3; }, 1.0));
  EXPECT_GT(snap(s).plant.pose.theta, 0.3);
  EXPECT_EQ(snap(s).mode, core::GuidanceMode::None);
  EXPECT_DOUBLE_EQ(snap(s).guidance.f.norm(), 0.0);
  s.setMode(core::GuidanceMode::CollisionOnly);
  ASSERT_TRUE(k.runUntil([&] { return snap(s).mode == core::GuidanceMode::CollisionOnly; }, 0.1));
  s.setInput(viewer::InputKind::Pilot);
  ASSERT_TRUE(k.runUntil([&] { return snap(s).input == viewer::InputKind::Pilot; }, 0.1));
  EXPECT_TRUE(k.runUntil([&] { return snap(s).user.v == paper().pilot.speed; }, 5.0));
}

TEST(Session, StoppedRecordingIsCompleteAndMarksOperatorStopped) {
  const fs::path dir = tempDir("stopped");
  Clocked k;
  viewer::Session s(k.config(viewer::InputKind::Mouse, 2.0));
  s.load(gap(paper()), 3);
  k.runFor(100ms);
  s.startRecording(dir / "rec");
  ASSERT_TRUE(k.runUntil([&] { return snap(s).recording && snap(s).t > 0.5; }, 1.0));
  s.setMode(core::GuidanceMode::None);  // a change during the recording
  k.runFor(100ms);
  s.stopRecording();
  ASSERT_TRUE(k.runUntil([&] { return !snap(s).recording; }, 0.1));
  s.stop();
  ASSERT_TRUE(fs::exists(dir / "rec" / "summary.json"));
  const auto j = nlohmann::json::parse(slurp(dir / "rec" / "summary.json"));
  EXPECT_EQ(j["outcome"], "operator_stopped");
  EXPECT_EQ(j["operator"], "mouse");
  EXPECT_EQ(j["condition"], "mixed");
  const auto rows = io::readLog(dir / "rec" / "log.csv");
  EXPECT_EQ(static_cast<std::int64_t>(rows.size()), j["steps"].get<std::int64_t>());
  ASSERT_FALSE(rows.empty());
  EXPECT_DOUBLE_EQ(rows.front().t, 0.0);  // a recording starts its own episode
  for (const char* f : {"plans.csv", "paths.csv", "config.yaml"}) EXPECT_TRUE(fs::exists(dir / "rec" / f)) << f;
  EXPECT_TRUE(fs::exists(dir / "rec" / "scenario.yaml"));
}

TEST(Session, AnUnwritableRecordingFolderIsANoticeNotACrash) {
  Clocked k;
  viewer::Session s(k.config(viewer::InputKind::Pilot, 1.0));
  s.load(gap(paper()), 1);
  s.startRecording("/proc/conav-cannot-write-here");
  ASSERT_TRUE(k.runUntil([&] { return snap(s).message.find("cannot record") != std::string::npos; }, 0.1))
      << snap(s).message;
  EXPECT_FALSE(snap(s).recording);
  EXPECT_TRUE(k.runUntil([&] { return snap(s).t > 0.1; }, 0.5));  // still running
}

TEST(Session, MujocoPlantPublishesItsJointState) {
  Clocked k;
  viewer::SessionConfig c = k.config(viewer::InputKind::Pilot, 1.0);
  c.plant = io::PlantKind::Mujoco;
  viewer::Session s(c);
  s.load(gap(paper()), 1);
  ASSERT_TRUE(k.runUntil([&] { return snap(s).t > 0.3; }, 1.0));
  const viewer::FrameState f = snap(s);
  ASSERT_GE(f.qpos.size(), 7u);
  EXPECT_NEAR(f.qpos[0], f.plant.pose.x, 0.05);  // the free joint leads qpos: x, y
}

TEST(Session, ReachedGoalEndsTheEpisodeAndKeepsTheSummary) {
  // The deterministic schedule: the real-time planner's paths depend on how
  // busy the machine is (the viewer.app.Pilot test drives that schedule).
  Clocked k;
  viewer::SessionConfig c = k.config(viewer::InputKind::Pilot, 8.0);
  c.schedule = viewer::Schedule::Deterministic;
  viewer::Session s(c);
  s.load(gap(paper()), 1);
  ASSERT_TRUE(k.runUntil([&] { return s.ended(); }, 30.0));
  const auto sum = s.lastSummary();
  ASSERT_TRUE(sum.has_value());
  EXPECT_TRUE(sum->reached_goal) << sim::toString(sum->outcome);
  EXPECT_FALSE(sum->collided);
  EXPECT_TRUE(snap(s).ended);
}

TEST(Session, TwoRecordingTogglesInARowStartThenStop) {
  const fs::path dir = tempDir("toggles");
  Clocked k;
  viewer::SessionConfig c = k.config(viewer::InputKind::Pilot, 1.0);
  c.paused = true;  // both toggles reach the force loop in one batch
  viewer::Session s(c);
  s.load(gap(paper()), 1);
  s.toggleRecording(dir / "a");
  s.toggleRecording(dir / "b");
  s.setPaused(false);
  ASSERT_TRUE(k.runUntil([&] { return snap(s).t > 0.2; }, 0.5));
  EXPECT_FALSE(snap(s).recording);
  EXPECT_TRUE(fs::exists(dir / "a" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir / "b"));
  s.toggleRecording(dir / "c");
  ASSERT_TRUE(k.runUntil([&] { return snap(s).recording; }, 0.1));
  s.stop();  // stopping the session finishes the recording
  EXPECT_TRUE(fs::exists(dir / "c" / "summary.json"));
}
