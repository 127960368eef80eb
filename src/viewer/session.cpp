#include "conav/viewer/session.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "conav/core/log.hpp"
#include "conav/core/obstacles.hpp"
#include "conav/sim/episode_setup.hpp"
#include "conav/sim/latency.hpp"
#include "conav/sim/mujoco_plant.hpp"

namespace conav::viewer {

namespace {

constexpr double kStatsWindow = 0.5;         // wall seconds per rate window
constexpr auto kIdleWait = std::chrono::milliseconds(2);  // paused or ended: how often the loop looks for requests

rt::PacerOptions pacerOptions(const SessionConfig& c) {
  rt::PacerOptions o;
  o.period_s = c.speed > 0.0 ? c.params.sim.dt / c.speed : 0.0;
  o.catch_up = true;
  o.max_behind_s = 0.5;  // wall seconds behind schedule before the loop re-anchors
  o.rt_priority = c.rt_priority;
  o.histogram_resolution_s = 1e-5;
  o.histogram_range_s = 1.0;
  return o;
}

/// Copies the named members of `from` into `to`: the frame's plain fields, which a snapshot takes whole.
template <class T, class... Member>
void copyMembers(T& to, const T& from, Member T::*... member) {
  ((to.*member = from.*member), ...);
}

}  // namespace

const char* toString(Schedule s) { return s == Schedule::Realtime ? "realtime" : "deterministic"; }

Schedule parseSchedule(const std::string& name) {
  if (name == "realtime") return Schedule::Realtime;
  if (name == "deterministic") return Schedule::Deterministic;
  throw std::invalid_argument("unknown schedule '" + name + "' (expected one of: realtime, deterministic)");
}


Session::Session(SessionConfig config)
    : config_(std::move(config)),
      clock_(config_.clock != nullptr ? *config_.clock : core::steadyClock()),
      pilot_(config_.params.pilot),
      paused_(config_.paused),
      speed_(config_.speed),
      mode_(config_.condition),
      input_(config_.input),
      pacer_(std::make_unique<rt::Pacer>(clock_, pacerOptions(config_))) {
  ui_paused_.store(paused_);
}

Session::~Session() { stop(); }

void Session::load(const io::Scenario& scenario, std::uint64_t seed) {
  stop();
  scenario_ = scenario;
  seed_ = seed;
  sim::EpisodeSpec spec;
  spec.params = config_.params;
  spec.scenario = scenario_;
  spec.plant = config_.plant;
  spec.planner = config_.planner;
  spec.seed = seed;
  rt_.reset();
  mujoco_ = nullptr;
  plant_.reset();
  planner_.reset();
  plant_ = sim::makePlant(spec);
  planner_ = sim::makePlanner(spec);
  mujoco_ = dynamic_cast<sim::MujocoPlant*>(plant_.get());
  live_.setName(toString(input_));
  op_ = input_ == InputKind::Pilot ? static_cast<core::Operator*>(&pilot_) : &live_;
  sim::StepLimits limits;
  if (config_.timeout > 0.0)
    limits.max_steps = static_cast<std::int64_t>(std::ceil(config_.timeout / config_.params.sim.dt));
  plans_.reset();
  step_ = std::make_unique<sim::EpisodeStep>(config_.params, *plant_, *op_, scenario_, mode_, limits);
  step_->addObserver(this);
  ended_ = false;
  clock_.enter();  // the force loop's thread, before the planner thread can fall asleep on a manual clock
  resetEpisode();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shared_.scenario = scenario_;
    shared_.generation = generation_.fetch_add(1) + 1;
    last_summary_.reset();
  }
  publish(true);
  quit_.store(false);
  thread_ = std::thread([this] {
    loop();
    clock_.leave();
  });
}

void Session::stop() {
  quit_.store(true);
  clock_.cancel();
  if (thread_.joinable()) thread_.join();
  if (rt_) rt_->stop();
  if (recorder_) finishRecording();
}

// ---- UI side -----------------------------------------------------------------------

void Session::setPaused(bool paused) {
  ui_paused_.store(paused);
  std::lock_guard<std::mutex> lock(mutex_);
  requests_.paused = paused;
}
bool Session::paused() const { return ui_paused_.load(); }
void Session::stepOnce(int ticks) {
  std::lock_guard<std::mutex> lock(mutex_);
  requests_.steps += std::max(0, ticks);
}
void Session::reset() {
  std::lock_guard<std::mutex> lock(mutex_);
  requests_.reset = true;
}
void Session::setSpeed(double speed) {
  std::lock_guard<std::mutex> lock(mutex_);
  requests_.speed = speed;
}
void Session::setMode(core::GuidanceMode mode) {
  std::lock_guard<std::mutex> lock(mutex_);
  requests_.mode = mode;
}
void Session::setInput(InputKind input) {
  std::lock_guard<std::mutex> lock(mutex_);
  requests_.input = input;
}
void Session::startRecording(const std::filesystem::path& dir) {
  std::lock_guard<std::mutex> lock(mutex_);
  requests_.record = dir;
  requests_.stop_record = false;
}
void Session::stopRecording() {
  std::lock_guard<std::mutex> lock(mutex_);
  requests_.stop_record = true;
  requests_.record.reset();
}

void Session::toggleRecording(const std::filesystem::path& dir) {
  std::lock_guard<std::mutex> lock(mutex_);
  requests_.toggles.push_back(dir);
}

void Session::snapshot(FrameState& out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const FrameState& s = shared_;
  if (out.generation != s.generation) out.scenario = s.scenario;
  if (out.path_version != s.path_version) out.path = s.path;
  // Everything but the scenario, the path and the histories, which are copied only when they changed.
  using F = FrameState;
  copyMembers(out, s, &F::generation, &F::t, &F::step, &F::plant, &F::user, &F::command, &F::guidance, &F::path_version,
              &F::active, &F::qpos, &F::paused, &F::ended, &F::outcome, &F::mode, &F::input, &F::speed,
              &F::recording, &F::message, &F::stats, &F::plan_failures, &F::has_plan, &F::plan_status, &F::plans,
              &F::message_id);
  // Histories are append-only within an episode: copy only what is new.
  if (out.episode != s.episode || out.trajectory.size() > s.trajectory.size() || out.plot_t.size() > s.plot_t.size() ||
      out.plot_f.size() > s.plot_f.size()) {
    out.trajectory.clear();
    out.plot_t.clear();
    out.plot_f.clear();
  }
  out.episode = s.episode;
  out.trajectory.insert(out.trajectory.end(), s.trajectory.begin() + static_cast<std::ptrdiff_t>(out.trajectory.size()),
                        s.trajectory.end());
  out.plot_t.insert(out.plot_t.end(), s.plot_t.begin() + static_cast<std::ptrdiff_t>(out.plot_t.size()), s.plot_t.end());
  out.plot_f.insert(out.plot_f.end(), s.plot_f.begin() + static_cast<std::ptrdiff_t>(out.plot_f.size()), s.plot_f.end());
}

std::optional<sim::EpisodeSummary> Session::lastSummary() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_summary_;
}

LoopStats Session::stats() const {
  LoopStats s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s = shared_.stats;
  }
  const rt::Histogram& lag = pacer_->stats().lag;
  if (!thread_.joinable() && lag.count() > 0) s.lag_p99_s = lag.percentile(99);  // stopped: the histogram is ours
  return s;
}

// ---- force-loop thread -------------------------------------------------------------

void Session::notice(const std::string& text) {
  log::info("conav-view", text);
  std::lock_guard<std::mutex> lock(mutex_);
  shared_.message = text;
  ++shared_.message_id;
}

void Session::makeRealtimePlanner() {
  if (rt_) rt_->stop();
  rt_.reset();
  if (config_.schedule != Schedule::Realtime) return;
  core::RealtimePlannerOptions o;
  o.budget_s = config_.params.planner.time_budget;
  // Replan at most every sim.replan_period of sim time: plans per sim second stay the same at any speed.
  o.min_period_s = speed_ > 0.0 ? config_.params.sim.replan_period / speed_ : 0.0;
  o.seed = seed_;
  o.clock = &clock_;
  rt_ = std::make_unique<core::RealtimePlanner>(*planner_, config_.params, scenario_.obstacles, o);
  rt_->start();
}

void Session::makePlanSource() {
  if (config_.schedule == Schedule::Deterministic)
    plans_ = sim::deterministicPlans(config_.params, *planner_, seed_);  // conav run's, per episode
  else
    plans_ = std::make_unique<sim::RealtimePlans>(*rt_);
}

void Session::resetEpisode() {
  if (recorder_) finishRecording();
  pilot_.reset(scenario_.start, scenario_.goal);
  live_.reset(scenario_.start, scenario_.goal);
  makeRealtimePlanner();
  makePlanSource();
  sim::EpisodeSummary identity;
  identity.seed = seed_;
  identity.plant = plant_->name();
  identity.operator_name = op_->name();
  identity.planner = planner_->name();
  identity.condition = io::name(mode_);
  identity.scenario = scenario_.source;
  identity.protocol = scenario_.protocol;
  identity.plan_times_s.reserve(8192);
  step_->setOperator(*op_);
  step_->reset(identity);
  ended_ = false;
  ended_flag_.store(false);
  mixed_mode_ = mixed_input_ = false;
  last_path_size_ = static_cast<std::size_t>(-1);
  last_plot_step_ = -1;
  last_plan_status_ = core::PlanStatus::NoPath;
  ++episode_;
  episode_wall0_ = clock_.now();
}

void Session::applyRequests(Requests& r) {
  if (r.paused) paused_ = *r.paused;
  pending_steps_ += r.steps;
  if (r.speed && *r.speed != speed_) {
    speed_ = *r.speed;
    reanchor_ = true;
    if (rt_) {
      makeRealtimePlanner();
      makePlanSource();
    }
  }
  if (r.mode && *r.mode != mode_) {
    mode_ = *r.mode;
    step_->setMode(mode_);
    last_path_size_ = static_cast<std::size_t>(-1);
    if (recorder_) mixed_mode_ = true;
  }
  if (r.input && *r.input != input_) {
    input_ = *r.input;
    live_.setName(toString(input_));
    if (input_ == InputKind::Pilot) pilot_.reset(plant_->state().pose, scenario_.goal);
    op_ = input_ == InputKind::Pilot ? static_cast<core::Operator*>(&pilot_) : &live_;
    step_->setOperator(*op_);
    if (recorder_) mixed_input_ = true;
  }
  if (r.stop_record && recorder_) finishRecording();
  if (r.reset || r.record) {
    resetEpisode();
    reanchor_ = true;
  }
  if (r.record) startRecorder(*r.record);
  for (const auto& dir : r.toggles) {
    if (recorder_) {
      finishRecording();
    } else {
      resetEpisode();
      reanchor_ = true;
      startRecorder(dir);
    }
  }
  r = Requests{};
}

void Session::startRecorder(const std::filesystem::path& dir) {
  try {
    recorder_ = std::make_unique<Recorder>(dir, scenario_, config_.params);
    notice("recording to " + dir.string());
  } catch (const std::exception& e) {
    recorder_.reset();
    notice(std::string("cannot record: ") + e.what());
  }
}

sim::EpisodeSummary Session::currentSummary() const {
  sim::EpisodeSummary s = step_->finish(plant_->state().t, rt::seconds(clock_.now() - episode_wall0_),
                                        sim::Outcome::OperatorStopped);
  s.operator_name = mixed_input_ ? "mixed" : op_->name();
  s.condition = mixed_mode_ ? "mixed" : io::name(mode_);
  return s;
}

void Session::finishRecording() {
  std::unique_ptr<Recorder> r = std::move(recorder_);
  try {
    const sim::EpisodeSummary summary = currentSummary();
    r->finish(summary);
    notice("saved " + r->dir().string() + " (" + sim::toString(summary.outcome) + ")");
  } catch (const std::exception& e) {
    notice(std::string("recording failed: ") + e.what());
  }
}

void Session::endEpisode() {
  ended_ = true;
  const sim::EpisodeSummary s = currentSummary();  // the step's own outcome: it ended the episode
  if (recorder_) finishRecording();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_summary_ = s;
  }
  publish(false);  // the window's snapshot says "ended" by the time ended() does
  ended_flag_.store(true);
  char text[200];
  std::snprintf(text, sizeof text, "%s after %.2f s, min obstacle distance %.3f m", sim::toString(s.outcome),
                s.duration_s, s.min_obstacle_distance);
  notice(text);
}

void Session::tick() {
  const double dt = config_.params.sim.dt;
  sim::StepInput in;
  in.t = plant_->state().t;
  in.dt = dt;
  in.obstacles = core::Span<core::Circle>(scenario_.obstacles);
  if (!step_->tick(in, plans_.get())) return endEpisode();
  ++ticks_;
  sim_time_ += dt;
  session_time_.store(sim_time_, std::memory_order_relaxed);
}

void Session::onPlan(const core::PlanResult& plan, double t) {
  ++plans_total_;
  last_plan_status_ = plan.status;
  if (recorder_) recorder_->onPlan(plan, t);
}

void Session::onStep(const sim::StepRecord& record, const core::GuidanceController& guidance) {
  if (recorder_) recorder_->onStep(record, guidance);
}

void Session::publish(bool path_changed) {
  std::lock_guard<std::mutex> lock(mutex_);
  FrameState& f = shared_;
  f.plant = plant_->state();
  f.t = f.plant.t;
  const sim::StepRecord& rec = step_->record();
  const sim::EpisodeSummary& summary = step_->summary();
  f.step = step_->steps();
  f.user = rec.user;
  f.command = rec.command;
  f.guidance = step_->guidanceOutput();
  const core::Path& path = step_->guidance().path();
  if (path_changed || path.size() != last_path_size_) {
    f.path = path.poses();
    f.path_version = ++path_version_;
    last_path_size_ = path.size();
  }
  f.active = step_->guidance().activeObstacles();
  if (mujoco_ != nullptr) {
    const mjModel* m = mujoco_->scene().model();
    const mjData* d = mujoco_->scene().data();
    f.qpos.assign(d->qpos, d->qpos + m->nq);
  } else {
    f.qpos.clear();
  }
  f.paused = paused_;
  f.ended = ended_;
  f.outcome = summary.outcome;
  f.mode = mode_;
  f.input = input_;
  f.speed = speed_;
  f.recording = recorder_ != nullptr;
  f.plan_failures = summary.plan_failures;
  f.stats.ticks = ticks_;
  f.stats.sim_s = sim_time_;
  f.stats.running_wall_s = running_wall_;
  f.stats.loop_hz = loop_hz_;
  f.stats.sim_rate = sim_rate_;
  f.stats.lag_max_s = pacer_->stats().lag_max_s;
  f.stats.slips = pacer_->stats().slips;
  f.stats.plans = plans_total_;
  f.has_plan = summary.plans > 0;
  f.plan_status = last_plan_status_;
  f.plans = summary.plans;
  if (f.episode != episode_) {
    f.episode = episode_;
    f.trajectory.assign(1, scenario_.start.position());  // as the log's first row
    f.plot_t.clear();
    f.plot_f.clear();
  }
  // History on step counts (as render::EpisodeTrace), one point per tick at most.
  const core::Vec2 p = f.plant.pose.position();
  if (f.trajectory.size() < kMaxHistory && p.allFinite() &&
      (f.trajectory.empty() || (p - f.trajectory.back()).norm() >= kTrajectorySpacing))
    f.trajectory.push_back(p);
  const auto plot_every = std::max<std::int64_t>(1, std::llround(kPlotPeriod / config_.params.sim.dt));
  if (step_->steps() > 0 && rec.step != last_plot_step_ && rec.step % plot_every == 0 && f.plot_t.size() < kMaxHistory) {
    last_plot_step_ = rec.step;
    const double fn = rec.f.norm();
    f.plot_t.push_back(static_cast<float>(rec.t));
    f.plot_f.push_back(static_cast<float>(std::isfinite(fn) ? fn : 0.0));
  }
  if (requests_.any()) {
    pending_ = std::move(requests_);
    requests_ = Requests{};
  }
}

void Session::loop() {
  pacer_->start();
  if (!pacer_->refusal().empty())
    notice("cannot run the force loop as SCHED_FIFO " + std::to_string(config_.rt_priority) + " (" +
           pacer_->refusal() + "): SCHED_OTHER");
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shared_.stats.scheduler = pacer_->scheduler();
  }
  was_running_ = false;
  try {
    while (!quit_.load(std::memory_order_relaxed)) {
      applyRequests(pending_);
      if (!paused_ && !ended_) runningTick();
      else stoppedTick();
      publish(step_->guidanceOutput().path_swapped);
    }
  } catch (const std::exception& e) {
    ended_ = true;
    ended_flag_.store(true);
    notice(std::string("the force loop stopped: ") + e.what());
  }
  pacer_->stop();
}

void Session::stoppedTick() {
  if (pending_steps_ > 0 && !ended_) {  // single step while paused
    --pending_steps_;
    tick();
  } else {
    clock_.sleepUntil(clock_.now() + kIdleWait, &quit_);
  }
  was_running_ = false;
  loop_hz_ = sim_rate_ = 0.0;
}

void Session::reanchor() {
  pacer_->setPeriod(speed_ > 0.0 ? config_.params.sim.dt / speed_ : 0.0);  // ≤ 0: unpaced
  last_wake_ = window_start_ = clock_.now();
  window_ticks_ = 0;
  window_sim_ = 0.0;
  was_running_ = true;
  reanchor_ = false;
}

void Session::runningTick() {
  pending_steps_ = 0;
  if (!was_running_ || reanchor_) reanchor();
  const Clock::time_point now = pacer_->wait(&quit_);
  if (quit_.load(std::memory_order_relaxed)) return;  // woken by stop()
  const double sim0 = sim_time_;
  tick();
  pacer_->done();
  running_wall_ += rt::seconds(now - last_wake_);
  last_wake_ = now;
  ++window_ticks_;
  window_sim_ += sim_time_ - sim0;
  const double window = rt::seconds(now - window_start_);
  if (window >= kStatsWindow) {
    loop_hz_ = static_cast<double>(window_ticks_) / window;
    sim_rate_ = window_sim_ / window;
    window_start_ = now;
    window_ticks_ = 0;
    window_sim_ = 0.0;
  }
}

}  // namespace conav::viewer
