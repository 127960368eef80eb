#include "conav/rt/realtime_runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <thread>

#include "conav/core/obstacles.hpp"
#include "conav/core/realtime_planner.hpp"
#include "conav/rt/spsc_queue.hpp"
#include "conav/sim/episode_step.hpp"
#include "conav/io/logs.hpp"

namespace conav::rt {

namespace {

constexpr std::size_t kMaxEvents = 256;

// Drains the loop's records into the observers on its own thread, so that
// file I/O never runs on the force loop.
class LogWriterThread {
 public:
  LogWriterThread(const core::Params& params, std::size_t capacity, std::vector<sim::EpisodeObserver*> observers)
      : idle_guidance_(params), queue_(capacity), observers_(std::move(observers)) {
    thread_ = std::thread([this] { loop(); });
  }
  ~LogWriterThread() { finish(); }
  LogWriterThread(const LogWriterThread&) = delete;
  LogWriterThread& operator=(const LogWriterThread&) = delete;

  void push(const sim::StepRecord& r) { queue_.push(r); }
  /// Writes what is queued, stops the thread; rethrows an observer's exception.
  void finish() {
    done_.store(true, std::memory_order_release);
    if (thread_.joinable()) thread_.join();
  }
  std::size_t dropped() const { return queue_.dropped(); }
  const std::string& error() const { return error_; }

 private:
  void loop() {
    sim::StepRecord r;
    for (;;) {
      const bool done = done_.load(std::memory_order_acquire);
      bool any = false;
      while (queue_.pop(r)) {
        any = true;
        if (!error_.empty()) continue;
        try {
          for (auto* o : observers_) o->onStep(r, idle_guidance_);
        } catch (const std::exception& e) {
          error_ = e.what();
        }
      }
      if (done && !any) return;
      if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }

  const core::GuidanceController idle_guidance_;  // observers get this, not the loop's controller
  SpscQueue<sim::StepRecord> queue_;
  std::vector<sim::EpisodeObserver*> observers_;
  std::atomic<bool> done_{false};
  std::string error_;
  std::thread thread_;
};

}  // namespace

RealtimeRunner::RealtimeRunner(const core::Params& params, core::Plant& plant, core::Operator& op,
                               core::LocalPlanner& planner, io::Scenario scenario, ObstacleBoard& obstacles,
                               std::vector<LiveInput*> inputs, RealtimeRunnerOptions options)
    : params_(params),
      plant_(plant),
      operator_(op),
      planner_(planner),
      scenario_(std::move(scenario)),
      obstacles_(obstacles),
      inputs_(std::move(inputs)),
      options_(std::move(options)) {
  if (!(options_.rate_hz > 0.0) || !(options_.max_age_s > 0.0))
    throw std::invalid_argument("RealtimeRunner: rate and watchdog limit must be > 0");
  view_.forEachSlot([](GuidanceView& v) {  // the view's storage, once: the loop copies into it without allocating
    v.path.reserve(4096);
    v.active.reserve(256);
    v.all.reserve(256);
  });
}

const GuidanceView* RealtimeRunner::newestView() { return view_.update() ? &view_.front() : nullptr; }

void RealtimeRunner::event(double t, bool tripped, const WatchdogVerdict& v) {
  WatchdogEvent e;
  e.t = t;
  e.tripped = tripped;
  e.stream = v.stream;
  e.fault = v.fault;
  e.age_s = v.age_s;
  const char* name = v.stream >= 0 ? inputs_[static_cast<std::size_t>(v.stream)]->streamName() : "";
  if (!tripped) {
    std::snprintf(e.text, sizeof e.text,
                  "conav-ros: t=%.3f s: watchdog: every stream fresh and valid again: guidance resumes", t);
  } else if (v.fault == StreamFault::Invalid) {
    std::snprintf(e.text, sizeof e.text,
                  "conav-ros: t=%.3f s: WATCHDOG: %s sent an invalid message (%s): commanding zero velocity and "
                  "zero force until a valid message arrives",
                  t, name, v.stream >= 0 ? health_[static_cast<std::size_t>(v.stream)]->detail : "");
  } else {
    std::snprintf(e.text, sizeof e.text,
                  "conav-ros: t=%.3f s: WATCHDOG: %s is %s (newest message %.1f ms old, limit %.0f ms): commanding "
                  "zero velocity and zero force until fresh data returns",
                  t, name, toString(v.fault), v.age_s * 1e3, options_.max_age_s * 1e3);
  }
  if (options_.verbose) std::fprintf(stderr, "%s\n", e.text);
  if (stats_.events.size() < kMaxEvents) stats_.events.push_back(e);
}

sim::EpisodeSummary RealtimeRunner::run(const std::atomic<bool>& stop) {
  const auto wall0 = Clock::now();
  const double dt = 1.0 / options_.rate_hz;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt));
  const bool plan = options_.mode == core::GuidanceMode::Proposed;

  stats_ = LoopStats{};
  stats_.events.reserve(kMaxEvents);
  Watchdog watchdog(options_.max_age_s);
  health_.assign(inputs_.size(), nullptr);

  sim::StepLimits limits;
  limits.timeout_s = options_.timeout_s;  // the wall clock's episode time
  sim::EpisodeStep step(params_, plant_, operator_, scenario_, options_.mode, limits);
  obstacles_.refresh();
  core::RealtimePlannerOptions popt;
  popt.budget_s = options_.planner_budget_s;
  popt.min_period_s = options_.planner_period_s;
  popt.seed = options_.seed;
  core::RealtimePlanner rt(planner_, params_, obstacles_.current(), popt);
  obstacles_.attach(&rt);
  struct Detach {  // the board must never forward to a planner that is gone, even on an exception
    ObstacleBoard& board;
    ~Detach() { board.attach(nullptr); }
  } detach{obstacles_};

  sim::EpisodeSummary identity;
  identity.seed = options_.seed;
  identity.plant = plant_.name();
  identity.operator_name = operator_.name();
  identity.planner = planner_.name();
  identity.condition = options_.condition;
  identity.scenario = scenario_.source;
  identity.protocol = scenario_.protocol;
  const double replan_floor = std::max({options_.planner_period_s, 0.5 * options_.planner_budget_s, 1e-3});
  identity.plan_times_s.reserve(static_cast<std::size_t>(std::min(options_.timeout_s, 3600.0) / replan_floor) + 64);
  step.reset(identity);  // the plant at the start (hardware: its clock restarts), the operator too
  sim::RealtimePlans plans(rt);
  std::uint64_t views = 0;
  const std::int64_t view_every =
      options_.view_rate_hz > 0.0 ? std::max<std::int64_t>(1, std::llround(options_.rate_hz / options_.view_rate_hz)) : 0;
  for (auto* o : observers_) o->onStart(scenario_, params_);

  // Threads that must not inherit the loop's real-time priority start first.
  if (plan) rt.start();
  auto writer = std::make_unique<LogWriterThread>(params_, options_.log_capacity, observers_);
  struct NormalPriorityAtExit {
    bool active = false;
    ~NormalPriorityAtExit() {
      if (active) setNormalPriority();
    }
  } normal_priority_at_exit;
  if (options_.rt_priority > 0) {
    const std::string why = setRealtimePriority(options_.rt_priority);
    normal_priority_at_exit.active = why.empty();
    stats_.scheduler = why.empty() ? "SCHED_FIFO " + std::to_string(options_.rt_priority)
                                   : "SCHED_OTHER (SCHED_FIFO refused: " + why + ")";
    if (!why.empty() && options_.verbose)
      std::fprintf(stderr, "conav-ros: cannot use SCHED_FIFO %d for the force loop (%s); running without it\n",
                   options_.rt_priority, why.c_str());
  } else {
    stats_.scheduler = "SCHED_OTHER";
  }

  const core::ForceCommand zero_force{};
  const core::Twist zero_command{};
  bool started = false;
  Clock::time_point t_start{};
  bool wait_noted = false;
  Clock::time_point last_wait_note{};
  Clock::time_point first_wake{};
  Clock::time_point prev_wake{};
  Clock::time_point tripped_at{};
  double t = 0.0;
  auto deadline = Clock::now() + period;  // after the set-up, so that it counts as no overrun

  for (;;) {
    sleepUntil(deadline);
    const auto wake = Clock::now();
    stats_.wake_latency.add(seconds(wake - deadline));
    if (stats_.ticks > 0) {
      const double p = seconds(wake - prev_wake);
      stats_.period.add(p);
      stats_.jitter.add(std::abs(p - dt));
    } else {
      first_wake = wake;
    }
    prev_wake = wake;
    ++stats_.ticks;

    // 1. newest measurements and the watchdog's verdict on them
    obstacles_.refresh();
    for (std::size_t i = 0; i < inputs_.size(); ++i) health_[i] = &inputs_[i]->poll();
    const WatchdogVerdict& verdict = watchdog.check(wake, health_.data(), health_.size());

    if (stop.load(std::memory_order_relaxed)) {
      step.end(sim::Outcome::OperatorStopped);
      if (options_.verbose) std::fprintf(stderr, "conav-ros: stop requested: commanding zero and ending the run\n");
      break;
    }

    // 2. before the start: hold the robot and the stylus still, wait for every stream
    if (!started) {
      if (verdict.ok) {
        started = true;
        stats_.started = true;
        t_start = wake;
        stats_.start_steady_s = seconds(wake.time_since_epoch());
        const core::Pose2 p = plant_.state().pose;
        if (options_.verbose) {
          std::fprintf(stderr,
                       "conav-ros: every stream healthy: episode started, robot at [%.3f, %.3f, %.3f], goal "
                       "[%.3f, %.3f, %.3f]\n",
                       p.x, p.y, p.theta, scenario_.goal.x, scenario_.goal.y, scenario_.goal.theta);
          const double off = (p.position() - scenario_.start.position()).norm();
          if (off > 0.3)
            std::fprintf(stderr, "conav-ros: note: the robot is %.2f m from the scenario's start [%.3f, %.3f]\n",
                         off, scenario_.start.x, scenario_.start.y);
        }
      } else {
        const double waited = seconds(wake - wall0);
        if (options_.wait_timeout_s > 0.0 && waited > options_.wait_timeout_s) {
          if (options_.verbose)
            std::fprintf(stderr, "conav-ros: gave up after %.1f s: %s: %s\n", waited,
                         verdict.stream >= 0 ? inputs_[static_cast<std::size_t>(verdict.stream)]->streamName() : "",
                         toString(verdict.fault));
          break;
        }
        if (options_.verbose && (!wait_noted || seconds(wake - last_wait_note) >= 2.0)) {
          wait_noted = true;
          last_wait_note = wake;
          std::fprintf(stderr, "conav-ros: waiting for %s (%s)\n",
                       verdict.stream >= 0 ? inputs_[static_cast<std::size_t>(verdict.stream)]->streamName() : "?",
                       toString(verdict.fault));
        }
        operator_.act({0.0, dt, plant_.state().pose, plant_.state().velocity, zero_force});
        plant_.step(zero_command, dt);
      }
    }

    if (started) {
      t = seconds(wake - t_start);
      if (verdict.changed && wake != t_start) {  // the start itself is no transition to report
        if (!verdict.ok) tripped_at = wake;
        event(t, !verdict.ok, verdict);
        if (verdict.ok && options_.verbose)
          std::fprintf(stderr, "conav-ros:   (stopped for %.1f ms)\n", seconds(wake - tripped_at) * 1e3);
      }
      // 3. the episode step on the wall clock: Algorithm 1's newest plan from its thread (wait-free hand-over),
      //    Algorithm 2 here; with the watchdog tripped, zero force to the hand and zero velocity to the robot.
      sim::StepInput in;
      in.t = t;
      in.dt = dt;
      in.obstacles = core::Span<core::Circle>(obstacles_.current());
      in.hold = !verdict.ok;
      if (!step.tick(in, plan ? &plans : nullptr)) break;
      writer->push(step.record());
      if (view_every > 0 && step.steps() % view_every == 0) {
        GuidanceView& v = view_.back();
        const core::GuidanceOutput& g = step.guidanceOutput();
        v.t = t;
        v.pose = step.record().pose;
        v.predicted_goal = g.goal.predicted;
        v.goal = g.goal.goal;
        v.fc = g.fc_world;
        v.fo = g.fo_world;
        v.f = g.f_world;
        const auto& path = step.guidance().path().poses();
        v.path.assign(path.begin(), path.end());
        v.active.assign(step.guidance().activeObstacles().begin(), step.guidance().activeObstacles().end());
        v.all.assign(in.obstacles.begin(), in.obstacles.end());
        v.sequence = ++views;  // counted here: each of the buffer's three slots holds every third view
        view_.publish();
      }
    }
    const auto done = Clock::now();
    stats_.compute.add(seconds(done - wake));
    deadline += period;
    if (options_.catch_up) {
      // A simulated plant runs the missed ticks back to back (no sleep while the deadline is past), so its
      // sim time keeps up with the wall clock; more than half a second behind, it gives up on the backlog.
      if (deadline + period <= done) ++stats_.overruns;
      if (seconds(done - deadline) > 0.5) deadline = done + period;
    } else {
      while (deadline + period <= done) {  // late by more than a period: skip the missed ticks, keep the phase
        deadline += period;
        ++stats_.overruns;
      }
    }
  }

  // Clean stop through the seams: zero command, zero force.
  operator_.act({t, dt, plant_.state().pose, plant_.state().velocity, zero_force});
  plant_.step(zero_command, dt);
  if (normal_priority_at_exit.active) setNormalPriority();
  normal_priority_at_exit.active = false;
  rt.stop();
  obstacles_.attach(nullptr);
  writer->finish();

  stats_.elapsed_s = stats_.ticks > 1 ? seconds(prev_wake - first_wake) : 0.0;
  stats_.rate_hz = stats_.elapsed_s > 0.0 ? static_cast<double>(stats_.period.count()) / stats_.elapsed_s : 0.0;
  stats_.watchdog_trips = watchdog.trips();
  stats_.log_dropped = writer->dropped();
  stats_.plans = rt.plansCompleted();

  sim::EpisodeSummary sum = step.finish(started ? t : 0.0, seconds(Clock::now() - wall0));
  if (!started) {
    sum.min_obstacle_distance = sum.min_clearance = std::numeric_limits<double>::infinity();
    sum.final_goal_distance = std::numeric_limits<double>::quiet_NaN();
  }
  const std::string log_error = writer->error();
  writer.reset();
  if (!log_error.empty()) throw io::OutputError(log_error);
  for (auto* o : observers_) o->onEnd(sum);
  return sum;
}

}  // namespace conav::rt
