// The real-time runner on the kinematic plant and the virtual pilot, with fake
// streams standing in for the ROS topics: the wall-clock schedule, the
// watchdog's zero command, its resumption and the clean stop, without a master.
#include "conav/rt/realtime_runner.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <thread>

#include "conav/config/params_yaml.hpp"
#include "conav/core/kinematic_plant.hpp"
#include "conav/core/nh_rrt_star.hpp"
#include "conav/core/pilot.hpp"

using namespace conav;
using namespace conav::rt;

namespace {

// A stream that is fresh on every poll until told to freeze or to go bad.
class FakeStream final : public LiveInput {
 public:
  explicit FakeStream(const char* name) : name_(name) {}
  const char* streamName() const override { return name_; }
  const StreamHealth& poll() override {
    if (silent_.load()) return h_;
    h_.received = true;
    h_.last_receipt = Clock::now();
    ++h_.messages;
    h_.valid = !invalid_.load();
    if (!h_.valid) std::snprintf(h_.detail, sizeof h_.detail, "non-finite value: position [nan, 0, 0]");
    return h_;
  }
  std::atomic<bool> silent_{false}, invalid_{false};

 private:
  const char* name_;
  StreamHealth h_;
};

// The kinematic plant, recording the wall time of every command it gets.
class RecordingPlant final : public core::Plant {
 public:
  RecordingPlant(double radius, std::vector<core::Circle> obstacles) : inner_(radius, std::move(obstacles)) {
    log_.reserve(1 << 16);
  }
  void reset(const core::Pose2& start) override { inner_.reset(start); }
  void step(const core::Twist& c, double dt) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      log_.push_back({Clock::now(), c});
    }
    inner_.step(c, dt);
  }
  const core::PlantState& state() const override { return inner_.state(); }
  const char* name() const override { return "recording-kinematic"; }
  struct Entry {
    Clock::time_point t;
    core::Twist c;
  };
  std::vector<Entry> log() {
    std::lock_guard<std::mutex> lock(mutex_);
    return log_;
  }

 private:
  core::KinematicPlant inner_;
  std::mutex mutex_;
  std::vector<Entry> log_;
};

class CountingObserver final : public sim::EpisodeObserver {
 public:
  void onStep(const sim::StepRecord& r, const core::GuidanceController&) override {
    ++steps;
    last_t = r.t;
  }
  void onEnd(const sim::EpisodeSummary&) override { ended = true; }
  long steps = 0;
  double last_t = 0;
  bool ended = false;
};

// Flags the first logged tick: fault timers count from the episode's start.
class StartFlag final : public sim::EpisodeObserver {
 public:
  void onStep(const sim::StepRecord&, const core::GuidanceController&) override { started.store(true); }
  void waitAndSleep(int ms) const {
    while (!started.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
  }
  std::atomic<bool> started{false};
};

io::Scenario shortScenario() {
  io::Scenario s;
  s.start = {0.0, 0.0, 0.0};
  s.goal = {1.6, 0.0, 0.0};
  core::Circle c;
  c.center = core::Vec2(0.8, 0.05);
  c.radius = 0.25;
  s.obstacles = {c};
  s.source = "short";
  return s;
}

bool isZero(const core::Twist& c) { return c.v == 0.0 && c.w == 0.0; }

struct Rig {
  core::Params params = config::loadParams(CONAV_SOURCE_DIR "/configs/paper.yaml");
  io::Scenario scenario = shortScenario();
  RecordingPlant plant{params.robot.radius, scenario.obstacles};
  core::ReasonableHumanOperator pilot{params.pilot};
  core::NhRrtStarPlanner planner{params};
  ObstacleBoard board{scenario.obstacles};
  FakeStream pose{"pose 'fake'"}, stylus{"stylus 'fake'"};
  RealtimeRunnerOptions options;
  Rig() {
    options.verbose = false;
    options.planner_budget_s = 0.005;
    // The CI machine is shared: SCHED_FIFO (where permitted) keeps the wall-clock bounds honest.
    options.rt_priority = 80;
  }
  RealtimeRunner runner() { return RealtimeRunner(params, plant, pilot, planner, scenario, board, {&pose, &stylus}, options); }
};

}  // namespace

TEST(RealtimeRunner, GuidesThePilotPastAnObstacleToTheGoalAtOneKilohertz) {
  Rig rig;
  CountingObserver counter;
  std::atomic<bool> stop{false};
  RealtimeRunner runner = rig.runner();
  runner.addObserver(&counter);
  const sim::EpisodeSummary s = runner.run(stop);
  EXPECT_EQ(s.outcome, sim::Outcome::ReachedGoal);
  EXPECT_FALSE(s.collided);
  EXPECT_GT(s.min_clearance, 0.0);
  EXPECT_GT(s.plans, 3);
  EXPECT_TRUE(counter.ended);
  EXPECT_EQ(counter.steps, s.steps);  // every tick logged, none dropped
  const LoopStats& st = runner.stats();
  EXPECT_TRUE(st.started);
  EXPECT_EQ(st.watchdog_trips, 0u);
  const bool fifo = st.scheduler.rfind("SCHED_FIFO", 0) == 0;
  EXPECT_NEAR(st.rate_hz, 1000.0, fifo ? 20.0 : 500.0) << st.scheduler;
  EXPECT_NEAR(st.period.percentile(50), 1e-3, 2e-4);
  EXPECT_EQ(st.log_dropped, 0u);
  EXPECT_TRUE(isZero(rig.plant.log().back().c));  // clean stop
}

TEST(RealtimeRunner, StaleStreamGivesZeroCommandWithinTwoPeriodsAfterTheLimitAndGuidanceResumes) {
  Rig rig;
  rig.options.timeout_s = 0.7;
  std::atomic<bool> stop{false};
  RealtimeRunner runner = rig.runner();
  StartFlag start;
  runner.addObserver(&start);
  Clock::time_point frozen_at, resumed_at;
  std::thread faults([&] {
    start.waitAndSleep(200);
    frozen_at = Clock::now();
    rig.pose.silent_.store(true);
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    resumed_at = Clock::now();
    rig.pose.silent_.store(false);
  });
  const sim::EpisodeSummary s = runner.run(stop);
  faults.join();
  EXPECT_EQ(s.outcome, sim::Outcome::Timeout);
  const auto log = rig.plant.log();
  // last command before the freeze moved the robot; the first zero one after it
  Clock::time_point first_zero{};
  bool moving_before = false;
  for (const auto& e : log) {
    if (e.t < frozen_at) moving_before = !isZero(e.c);
    if (e.t > frozen_at && isZero(e.c)) {
      first_zero = e.t;
      break;
    }
  }
  ASSERT_TRUE(moving_before);
  ASSERT_NE(first_zero, Clock::time_point{});
  const double after_limit = seconds(first_zero - frozen_at) - rig.options.max_age_s;
  EXPECT_GE(after_limit, -1.1e-3);  // not (much) before the limit: the last fresh poll is ≤ 1 tick before the freeze
  EXPECT_LE(after_limit, 2e-3) << "zero command " << after_limit * 1e3 << " ms after the limit";
  // held at zero until the stream returns, moving again right after
  bool moved_while_stale = false, moved_after = false;
  for (const auto& e : log) {
    if (e.t >= first_zero && e.t < resumed_at && !isZero(e.c)) moved_while_stale = true;
    if (e.t > resumed_at + std::chrono::milliseconds(3) && !isZero(e.c)) moved_after = true;
  }
  EXPECT_FALSE(moved_while_stale);
  EXPECT_TRUE(moved_after);
  const LoopStats& st = runner.stats();
  EXPECT_EQ(st.watchdog_trips, 1u);
  ASSERT_EQ(st.events.size(), 2u);
  EXPECT_TRUE(st.events[0].tripped);
  EXPECT_EQ(st.events[0].fault, StreamFault::Stale);
  EXPECT_NE(std::strstr(st.events[0].text, "pose 'fake' is stale"), nullptr) << st.events[0].text;
  EXPECT_FALSE(st.events[1].tripped);
}

TEST(RealtimeRunner, InvalidValueStopsAtOnceWithAClearLineAndResumesOnAValidOne) {
  Rig rig;
  rig.options.timeout_s = 0.5;
  std::atomic<bool> stop{false};
  RealtimeRunner runner = rig.runner();
  StartFlag start;
  runner.addObserver(&start);
  Clock::time_point bad_at, good_at;
  std::thread faults([&] {
    start.waitAndSleep(150);
    bad_at = Clock::now();
    rig.stylus.invalid_.store(true);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    good_at = Clock::now();
    rig.stylus.invalid_.store(false);
  });
  runner.run(stop);
  faults.join();
  Clock::time_point first_zero{};
  bool moved_after = false;
  for (const auto& e : rig.plant.log()) {
    if (first_zero == Clock::time_point{} && e.t > bad_at && isZero(e.c)) first_zero = e.t;
    if (e.t > good_at + std::chrono::milliseconds(3) && !isZero(e.c)) moved_after = true;
  }
  ASSERT_NE(first_zero, Clock::time_point{});
  EXPECT_LE(seconds(first_zero - bad_at), 2e-3);
  EXPECT_TRUE(moved_after);
  const LoopStats& st = runner.stats();
  ASSERT_GE(st.events.size(), 1u);
  EXPECT_EQ(st.events[0].fault, StreamFault::Invalid);
  EXPECT_NE(std::strstr(st.events[0].text, "stylus 'fake' sent an invalid message (non-finite value"), nullptr)
      << st.events[0].text;
}

TEST(RealtimeRunner, StopRequestEndsWithAZeroCommand) {
  Rig rig;
  std::atomic<bool> stop{false};
  RealtimeRunner runner = rig.runner();
  StartFlag start;
  runner.addObserver(&start);
  std::thread stopper([&] {
    start.waitAndSleep(150);
    stop.store(true);
  });
  const sim::EpisodeSummary s = runner.run(stop);
  stopper.join();
  EXPECT_EQ(s.outcome, sim::Outcome::OperatorStopped);
  EXPECT_GT(s.steps, 100);
  EXPECT_TRUE(isZero(rig.plant.log().back().c));
}

TEST(RealtimeRunner, StreamsThatNeverBecomeHealthyEndTheWaitWithoutAnEpisode) {
  Rig rig;
  rig.options.wait_timeout_s = 0.1;
  rig.stylus.silent_.store(true);
  std::atomic<bool> stop{false};
  RealtimeRunner runner = rig.runner();
  const sim::EpisodeSummary s = runner.run(stop);
  EXPECT_FALSE(runner.stats().started);
  EXPECT_EQ(s.steps, 0);
  for (const auto& e : rig.plant.log()) ASSERT_TRUE(isZero(e.c));  // held still while waiting
}

namespace {

// Reads the runner's GuidanceView on the observers' thread, as the RViz publisher does.
class ViewReader final : public sim::EpisodeObserver {
 public:
  explicit ViewReader(RealtimeRunner& runner) : runner_(runner) {}
  void onStep(const sim::StepRecord&, const core::GuidanceController&) override {
    if (const GuidanceView* v = runner_.newestView()) {
      ++views;
      if (v->sequence <= last_sequence || v->t < last_view_t) ++out_of_order;
      last_sequence = v->sequence;
      last_view_t = v->t;
      if (!v->path.empty()) ++with_path;
      obstacles = v->all.size();
    }
  }
  long views = 0, out_of_order = 0, with_path = 0;
  double last_view_t = 0.0;
  std::uint64_t last_sequence = 0;
  std::size_t obstacles = 0;

 private:
  RealtimeRunner& runner_;
};

// The kinematic plant that now and then takes 20 ms for a step (a slow physics step, a page fault).
class StallingPlant final : public core::Plant {
 public:
  StallingPlant(double radius, std::vector<core::Circle> obstacles) : inner_(radius, std::move(obstacles)) {}
  void reset(const core::Pose2& start) override { inner_.reset(start); }
  void step(const core::Twist& c, double dt) override {
    if (++steps_ % 250 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    inner_.step(c, dt);
  }
  const core::PlantState& state() const override { return inner_.state(); }
  const char* name() const override { return "stalling-kinematic"; }

 private:
  core::KinematicPlant inner_;
  long steps_ = 0;
};

// Ticks per second of wall time over an episode stopped after about 1.2 s, with or without catch-up.
double ticksPerWallSecond(bool catch_up) {
  Rig rig;
  rig.options.catch_up = catch_up;
  rig.scenario.goal = {20.0, 0.0, 0.0};  // far, in the open: the stop ends the run
  rig.scenario.obstacles.clear();
  StallingPlant plant(rig.params.robot.radius, {});
  ObstacleBoard board({});
  std::atomic<bool> stop{false};
  RealtimeRunner runner(rig.params, plant, rig.pilot, rig.planner, rig.scenario, board, {&rig.pose, &rig.stylus},
                        rig.options);
  StartFlag start;
  runner.addObserver(&start);
  std::thread stopper([&] {
    start.waitAndSleep(1200);
    stop.store(true);
  });
  const sim::EpisodeSummary s = runner.run(stop);
  stopper.join();
  return static_cast<double>(s.steps) / s.duration_s;
}

}  // namespace

TEST(RealtimeRunner, GuidanceViewReachesTheObserversThreadAtItsRateInOrder) {
  Rig rig;
  rig.options.view_rate_hz = 50.0;
  std::atomic<bool> stop{false};
  RealtimeRunner runner = rig.runner();
  ViewReader reader(runner);
  runner.addObserver(&reader);
  const sim::EpisodeSummary s = runner.run(stop);
  ASSERT_EQ(s.outcome, sim::Outcome::ReachedGoal);
  const double expected = s.duration_s * 50.0;  // one view every 20 ticks
  EXPECT_GT(reader.views, 0.8 * expected) << reader.views << " views in " << s.duration_s << " s";
  EXPECT_LE(reader.views, expected + 1.0);
  EXPECT_EQ(reader.out_of_order, 0);  // every view newer than the one before
  EXPECT_LE(reader.last_view_t, s.duration_s);
  EXPECT_GT(reader.with_path, 0);        // the planner's path P reaches the view
  EXPECT_EQ(reader.obstacles, 1u);
}

TEST(RealtimeRunner, NoGuidanceViewUnlessAsked) {
  Rig rig;
  rig.options.timeout_s = 0.2;
  std::atomic<bool> stop{false};
  RealtimeRunner runner = rig.runner();
  ViewReader reader(runner);
  runner.addObserver(&reader);
  runner.run(stop);
  EXPECT_EQ(reader.views, 0);
}

TEST(RealtimeRunner, ASimulatedPlantCatchesUpLateTicksSoItsSimTimeKeepsToTheWallClock) {
  // 20 ms stalls every 250 ticks: skipping the missed ticks (the hardware's rule) loses ~7 % of sim time;
  // catching up runs them back to back.
  const double kept = ticksPerWallSecond(true), skipped = ticksPerWallSecond(false);
  EXPECT_NEAR(kept, 1000.0, 10.0);
  EXPECT_LT(skipped, 960.0);
}
