// The live episode behind the window: the force loop on its own thread, paced
// to the wall clock, the planner in its real-time schedule, the window only
// watching. Per tick (one sim.dt, 1 kHz) the episode loop's one step
// (sim::EpisodeStep: termination → the newest plan of the planner thread →
// Algorithm 2 → operator.act with f → plant.step), then the record to the
// recorder and a copy of what the window draws to FrameState (a lock held for
// microseconds). The step tells the session (an EpisodeObserver) of its plans
// and rows, which it hands to the recorder. The force loop is paced by
// rt::Pacer on the configured clock: ticks are due every sim.dt / speed of
// wall time; a tick that wakes late is followed by back-to-back catch-up
// ticks, so sim time keeps up with the wall clock (it re-anchors, counting a
// slip, only when more than 0.5 s behind). GL-free: tests run it without a
// display, on a manual clock.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "conav/core/guidance.hpp"
#include "conav/core/local_planner.hpp"
#include "conav/core/pilot.hpp"
#include "conav/core/plant.hpp"
#include "conav/core/realtime_planner.hpp"
#include "conav/rt/pacer.hpp"
#include "conav/sim/episode.hpp"
#include "conav/sim/episode_step.hpp"
#include "conav/io/episode_spec.hpp"
#include "conav/io/scenario.hpp"
#include "conav/viewer/live_input.hpp"
#include "conav/viewer/recorder.hpp"

namespace conav::sim {
class MujocoPlant;
}

namespace conav::viewer {

/// When Algorithm 1 runs: `realtime` = core::RealtimePlanner's own thread with a
/// wall-clock budget (planner.time_budget), at most every sim.replan_period of
/// sim time; `deterministic` = `conav run`'s schedule inside the force loop
/// (sim::DeterministicPlanSchedule: planner.iterations every sim.replan_period,
/// seeded, a tick skipped when Algorithm 2 would discard its path): the pilot's
/// recording then equals `conav run`'s log byte for byte, at the price of a
/// force-loop stall of one plan on each tick that plans.
enum class Schedule { Realtime, Deterministic };
const char* toString(Schedule schedule);
Schedule parseSchedule(const std::string& name);

struct SessionConfig {
  core::Params params;
  io::PlantKind plant = io::PlantKind::Kinematic;   ///< sim::makePlant
  io::PlannerKind planner = io::PlannerKind::NhRrt;  ///< sim::makePlanner
  core::GuidanceMode condition = core::GuidanceMode::Proposed;  ///< at start (G cycles)
  InputKind input = InputKind::Mouse;
  Schedule schedule = Schedule::Realtime;
  double speed = 1.0;                ///< sim seconds per wall second; ≤ 0: as fast as possible (tests)
  double timeout = 0.0;              ///< episode time limit (sim s); 0: none
  bool paused = false;
  /// SCHED_FIFO priority of the force-loop thread (0: leave the scheduler alone). Needs
  /// CAP_SYS_NICE or an rtprio limit; without them the loop says so and runs as before.
  int rt_priority = 0;
  core::Clock* clock = nullptr;      ///< the force loop's and the planner's clock (nullptr: the steady clock)
};

/// Force-loop pacing figures, measured on the force-loop thread.
struct LoopStats {
  std::uint64_t ticks = 0;          ///< force-loop ticks since start (all episodes)
  double sim_s = 0.0;               ///< sim time advanced since start (all episodes)
  double running_wall_s = 0.0;      ///< wall time spent running (not paused, not ended)
  double loop_hz = 0.0;             ///< ticks per wall second, last ~0.5 s window
  double sim_rate = 0.0;            ///< sim seconds per wall second, same window
  double lag_p99_s = 0.0;           ///< tick start − its due time, 99th percentile
  double lag_max_s = 0.0;
  std::uint64_t slips = 0;          ///< times the loop fell > 0.5 s behind and re-anchored
  std::uint64_t plans = 0;
  std::string scheduler;            ///< the force-loop thread's: "SCHED_OTHER" or "SCHED_FIFO 50"
};

/// What the window draws, copied out of the force loop.
struct FrameState {
  std::uint64_t generation = 0;     ///< changes when the scenario (so the MuJoCo model) changes
  io::Scenario scenario;           ///< copied only when `generation` changed
  double t = 0.0;                   ///< episode time
  std::int64_t step = 0;
  core::PlantState plant;
  core::Twist user, command;
  core::GuidanceOutput guidance;    ///< the last tick's Algorithm 2 output (forces as fed back)
  std::vector<core::Pose2> path;    ///< P
  std::uint64_t path_version = 0;
  std::vector<core::Circle> active; ///< active obstacles
  std::vector<double> qpos;         ///< MuJoCo plant's qpos (empty for the kinematic plant)
  bool paused = false, ended = false;
  sim::Outcome outcome = sim::Outcome::Timeout;
  core::GuidanceMode mode = core::GuidanceMode::Proposed;
  InputKind input = InputKind::Mouse;
  double speed = 1.0;
  bool recording = false;
  std::string message;              ///< last notice (recording saved, errors), for the HUD
  std::uint64_t message_id = 0;     ///< counts notices
  std::uint64_t episode = 0;        ///< changes at every reset
  /// This episode so far (append-only until the next reset): robot positions
  /// kTrajectorySpacing apart, |f| every kPlotPeriod of sim time.
  std::vector<core::Vec2> trajectory;
  std::vector<float> plot_t, plot_f;
  bool has_plan = false;
  core::PlanStatus plan_status = core::PlanStatus::NoPath;
  int plans = 0, plan_failures = 0;
  LoopStats stats;
};

inline constexpr double kTrajectorySpacing = 0.02;  ///< m, as render::TraceOptions
inline constexpr double kPlotPeriod = 0.02;         ///< s, as render::TraceOptions
inline constexpr std::size_t kMaxHistory = 200000;  ///< points kept per episode (over an hour of plot)

class Session : private sim::EpisodeObserver {
 public:
  explicit Session(SessionConfig config);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Builds plant, operators and planner for `scenario` (planner seed `seed`)
  /// and starts the force loop; stops a running one first. Throws what
  /// sim::makePlant / makePlanner throw (the old episode is gone then).
  void load(const io::Scenario& scenario, std::uint64_t seed);
  /// Stops the force loop and the planner thread (bounded: one tick plus one plan budget);
  /// finishes a recording as stopped by the operator.
  void stop();

  // ---- UI thread: requests, applied by the force loop at its next tick ---------
  void setPaused(bool paused);
  bool paused() const;
  void stepOnce(int ticks = 1);
  void reset();
  void setSpeed(double speed);
  void setMode(core::GuidanceMode mode);
  void setInput(InputKind input);
  /// Restarts the episode and records it into `dir` (ends with the episode or stopRecording).
  void startRecording(const std::filesystem::path& dir);
  void stopRecording();
  /// Stops the recording if one runs, else starts one into `dir` (decided by the force loop,
  /// so two toggles in a row always mean start, then stop).
  void toggleRecording(const std::filesystem::path& dir);
  /// The device-side intent for the live operator (mouse, keyboard, gamepad).
  void setIntent(const core::Twist& intent) { live_.setIntent(intent); }

  /// Copies what the window draws (vectors are only copied when they changed).
  void snapshot(FrameState& out) const;
  /// Total sim time advanced since start, all episodes (the input script's clock).
  double sessionTime() const { return session_time_.load(std::memory_order_relaxed); }
  std::uint64_t generation() const { return generation_.load(std::memory_order_relaxed); }
  bool ended() const { return ended_flag_.load(std::memory_order_relaxed); }
  /// The latest finished episode's summary (for --exit-on-end), and the last recording's folder.
  std::optional<sim::EpisodeSummary> lastSummary() const;
  LoopStats stats() const;
  const SessionConfig& config() const { return config_; }

 private:
  using Clock = rt::Clock;
  struct Requests {
    std::optional<bool> paused;
    bool reset = false;
    int steps = 0;
    std::optional<double> speed;
    std::optional<core::GuidanceMode> mode;
    std::optional<InputKind> input;
    std::optional<std::filesystem::path> record;
    bool stop_record = false;
    std::vector<std::filesystem::path> toggles;  // toggleRecording requests, in order
    bool any() const {
      return paused || reset || steps != 0 || speed || mode || input || record || stop_record || !toggles.empty();
    }
  };

  void loop();
  void runningTick();   // a tick on the pacer's schedule
  void stoppedTick();   // paused or ended: a single step if one is asked for, else a short wait
  void reanchor();      // the pacer's next tick one period from now, the rate window restarted
  void applyRequests(Requests& r);
  void resetEpisode();
  void tick();
  void onPlan(const core::PlanResult& plan, double t) override;
  void onStep(const sim::StepRecord& record, const core::GuidanceController& guidance) override;
  void endEpisode();
  /// The step's summary with the session's names; a running episode counts as stopped by the operator.
  sim::EpisodeSummary currentSummary() const;
  void finishRecording();
  void startRecorder(const std::filesystem::path& dir);
  void publish(bool path_changed);
  void makeRealtimePlanner();
  void makePlanSource();  // plans_ for config_.schedule (after rt_ changed or a new episode)
  void notice(const std::string& text);

  SessionConfig config_;
  core::Clock& clock_;
  io::Scenario scenario_;
  std::uint64_t seed_ = 1;

  // ---- force-loop thread's own ----------------------------------------------------
  std::unique_ptr<core::Plant> plant_;
  sim::MujocoPlant* mujoco_ = nullptr;  // plant_ when it is the MuJoCo plant (its qpos is published)
  std::unique_ptr<core::LocalPlanner> planner_;
  std::unique_ptr<core::RealtimePlanner> rt_;
  core::ReasonableHumanOperator pilot_;
  LiveOperator live_;
  core::Operator* op_ = nullptr;
  std::unique_ptr<sim::EpisodeStep> step_;         // the episode loop's tick, Algorithm 2 with it
  std::unique_ptr<sim::PlanSource> plans_;         // the schedule: conav run's (per episode) or rt_'s
  std::unique_ptr<Recorder> recorder_;
  Requests pending_;               // taken from requests_ at the last publish
  int pending_steps_ = 0;
  bool reanchor_ = false;
  bool was_running_ = false;
  std::size_t last_path_size_ = static_cast<std::size_t>(-1);
  std::int64_t last_plot_step_ = -1;
  core::PlanStatus last_plan_status_ = core::PlanStatus::NoPath;
  std::uint64_t episode_ = 0;
  bool ended_ = false;
  bool paused_ = false;
  double speed_ = 1.0;
  core::GuidanceMode mode_;
  InputKind input_;
  bool mixed_mode_ = false, mixed_input_ = false;
  Clock::time_point episode_wall0_;
  double sim_time_ = 0.0;           // session sim time
  std::uint64_t ticks_ = 0;
  std::unique_ptr<rt::Pacer> pacer_;  // its lag histogram: 10 µs bins up to 1 s (allocated once)
  double running_wall_ = 0.0;
  Clock::time_point last_wake_;
  Clock::time_point window_start_;
  std::uint64_t window_ticks_ = 0;
  double window_sim_ = 0.0;
  double loop_hz_ = 0.0, sim_rate_ = 0.0;
  std::uint64_t plans_total_ = 0;
  std::uint64_t path_version_ = 0;

  // ---- shared with the UI thread (mutex_) ------------------------------------------
  mutable std::mutex mutex_;
  Requests requests_;
  FrameState shared_;
  std::optional<sim::EpisodeSummary> last_summary_;
  std::atomic<double> session_time_{0.0};  // written by the force loop only
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<bool> ended_flag_{false};
  std::atomic<bool> quit_{false};
  std::atomic<bool> ui_paused_{false};
  std::thread thread_;
};

}  // namespace conav::viewer
