// The real-time schedule of a hardware run (the counterpart of
// sim::EpisodeRunner): the force loop at a fixed wall-clock rate (1 kHz) on the
// calling thread, Algorithm 1 in core::RealtimePlanner's own thread, Algorithm 2
// (core::GuidanceController) every tick, and the watchdog in front of both.
// It drives any core::Plant and core::Operator through the seams; the streams
// it watches are the LiveInputs it is given (for ROS: RosPlant and
// RosHapticOperator). ROS-free: a test runs it on the kinematic plant.
//
// Per tick (rt::Pacer on the options' clock): sleep to the deadline → poll the
// streams → watchdog → the episode step (sim::EpisodeStep: (ok) publish q_r,
// q̇_r to the planner, take its newest path, guidance.update, operator.act
// with f, plant.step with the operator's command; (not ok) the step's hold:
// zero force and a zero command) → the step hands its record to the writer
// thread (observers' onStep runs there, never on the loop).
//
// The episode (t = 0) starts at the first tick on which every stream is
// healthy; until then the step idles (zero force, zero command, no row). It ends on collision, goal
// (pilot.stop_distance), operator finished, timeout, a stop request (SIGINT),
// or when the streams never become healthy within wait_timeout_s.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "conav/core/guidance.hpp"
#include "conav/core/local_planner.hpp"
#include "conav/core/operator.hpp"
#include "conav/core/plant.hpp"
#include "conav/core/triple_buffer.hpp"
#include "conav/rt/live_input.hpp"
#include "conav/rt/clock.hpp"
#include "conav/rt/obstacle_board.hpp"
#include "conav/rt/timing.hpp"
#include "conav/rt/watchdog.hpp"
#include "conav/sim/episode.hpp"

namespace conav::rt {

struct RealtimeRunnerOptions {
  double rate_hz = 1000.0;          ///< force-loop rate
  double max_age_s = 0.1;           ///< watchdog: a stream older than this stops the robot
  double timeout_s = 60.0;          ///< episode length limit after the start
  double wait_timeout_s = 0.0;      ///< give up when the streams are not healthy this long after run() (0: wait)
  double planner_budget_s = 0.010;  ///< wall-clock budget of one replan
  double planner_period_s = 0.1;    ///< at least this long between replan starts
  std::uint64_t seed = 1;
  core::GuidanceMode condition = core::GuidanceMode::Proposed;
  int rt_priority = 0;              ///< SCHED_FIFO priority of the force loop (0: leave the scheduler alone)
  std::size_t log_capacity = 1 << 15;  ///< records buffered between the loop and the writer thread
  bool verbose = true;              ///< print start, watchdog and end lines on stderr
  /// A simulated plant (MuJoCo, kinematic) runs the ticks it missed back to back, so that its sim time
  /// keeps up with the wall clock; the hardware's ticks are skipped (the phase is kept).
  bool catch_up = false;
  double view_rate_hz = 0.0;        ///< hand a GuidanceView to the observers' thread this often (0: never)
  core::Clock* clock = nullptr;     ///< the loop's and the planner's clock (nullptr: the steady clock)
};

/// What the guidance does, for a display off the force loop (RViz markers): handed over
/// wait-free (core::TripleBuffer) at view_rate_hz; the vectors keep their capacity.
struct GuidanceView {
  double t = 0.0;                   ///< episode time
  core::Pose2 pose;                 ///< q_r
  core::Pose2 predicted_goal, goal; ///< q_g of eq. 4 and as extended (Algorithm 1)
  core::Vec2 fc = core::Vec2::Zero(), fo = core::Vec2::Zero(), f = core::Vec2::Zero();  ///< world-frame forces
  std::vector<core::Pose2> path;    ///< P
  std::vector<core::Circle> active; ///< the active obstacles
  std::vector<core::Circle> all;    ///< every obstacle known now
  std::uint64_t sequence = 0;
};

/// One watchdog transition, as printed and as written to ros_stats.json.
struct WatchdogEvent {
  double t = 0.0;           ///< episode time (s); negative before the start
  bool tripped = false;     ///< true: guidance stopped; false: resumed
  int stream = -1;
  StreamFault fault = StreamFault::None;
  double age_s = 0.0;       ///< the faulty stream's age at the trip
  char text[320] = {};      ///< the log line
};

struct LoopStats {
  std::uint64_t ticks = 0;
  std::uint64_t overruns = 0;       ///< ticks that started more than a period late
  double elapsed_s = 0.0;           ///< first to last tick
  double rate_hz = 0.0;             ///< (ticks − 1) / elapsed
  Histogram period{1e-6, 0.05};     ///< time between consecutive tick starts
  Histogram jitter{1e-6, 0.05};     ///< |period − nominal|
  Histogram wake_latency{1e-6, 0.05};  ///< tick start − its deadline
  Histogram compute{1e-6, 0.05};    ///< tick start → tick work done
  std::uint64_t watchdog_trips = 0;
  std::vector<WatchdogEvent> events;   ///< first 256 transitions
  std::size_t log_dropped = 0;
  std::uint64_t plans = 0;
  std::string scheduler;            ///< "SCHED_FIFO 80" or "SCHED_OTHER (...)"
  bool started = false;             ///< the streams became healthy and the episode ran
  double start_steady_s = 0.0;      ///< steady-clock time of the episode's t = 0 (s since the clock's epoch)
};

class RealtimeRunner {
 public:
  RealtimeRunner(const core::Params& params, core::Plant& plant, core::Operator& op, core::LocalPlanner& planner,
                 io::Scenario scenario, ObstacleBoard& obstacles, std::vector<LiveInput*> inputs,
                 RealtimeRunnerOptions options = {});
  /// Observers: onStart and onEnd on the calling thread, onStep on the log writer thread.
  void addObserver(sim::EpisodeObserver* observer) { observers_.push_back(observer); }

  /// Runs one episode on the calling thread until it ends or `stop` becomes true.
  /// Before returning it sends a zero command and a zero force through the seams.
  sim::EpisodeSummary run(const std::atomic<bool>& stop);

  const LoopStats& stats() const { return stats_; }
  /// The observers' thread: the newest GuidanceView, or nullptr when none arrived since the last call.
  const GuidanceView* newestView();

 private:
  struct Run;  // the state of one run() (realtime_runner.cpp)
  void event(double t, bool tripped, const WatchdogVerdict& v);

  core::Params params_;
  core::Clock& clock_;
  core::Plant& plant_;
  core::Operator& operator_;
  core::LocalPlanner& planner_;
  io::Scenario scenario_;
  ObstacleBoard& obstacles_;
  std::vector<LiveInput*> inputs_;
  std::vector<const StreamHealth*> health_;
  RealtimeRunnerOptions options_;
  std::vector<sim::EpisodeObserver*> observers_;
  LoopStats stats_;
  core::TripleBuffer<GuidanceView> view_;
};

}  // namespace conav::rt
