#include "conav/viewer/session.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "conav/core/obstacles.hpp"
#include "conav/sim/episode_setup.hpp"
#include "conav/sim/mujoco_plant.hpp"

namespace conav::viewer {

namespace {

constexpr double kMaxBehind = 0.5;           // wall seconds behind schedule before the loop re-anchors
constexpr double kStatsWindow = 0.5;         // wall seconds per rate window

}  // namespace

const char* toString(Schedule s) { return s == Schedule::Realtime ? "realtime" : "deterministic"; }

Schedule parseSchedule(const std::string& name) {
  if (name == "realtime") return Schedule::Realtime;
  if (name == "deterministic") return Schedule::Deterministic;
  throw std::invalid_argument("unknown schedule '" + name + "' (expected one of: realtime, deterministic)");
}

const char* conditionName(core::GuidanceMode mode) {
  switch (mode) {
    case core::GuidanceMode::Proposed: return "proposed";
    case core::GuidanceMode::CollisionOnly: return "collision-only";
    case core::GuidanceMode::None: return "none";
  }
  return "unknown";
}

Session::Session(SessionConfig config)
    : config_(std::move(config)),
      pilot_(config_.params.pilot),
      paused_(config_.paused),
      speed_(config_.speed),
      mode_(config_.mode),
      input_(config_.input) {
  ui_paused_.store(paused_);
  lag_samples_.reserve(1u << 20);
}

Session::~Session() { stop(); }

void Session::load(const sim::Scenario& scenario, std::uint64_t seed) {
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
  makeGuidance();
  live_.setName(toString(input_));
  op_ = input_ == InputKind::Pilot ? static_cast<core::Operator*>(&pilot_) : &live_;
  ended_ = false;
  resetEpisode();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shared_.scenario = scenario_;
    shared_.generation = generation_.fetch_add(1) + 1;
    last_summary_.reset();
  }
  publish(true);
  quit_.store(false);
  thread_ = std::thread([this] { loop(); });
}

void Session::stop() {
  quit_.store(true);
  if (thread_.joinable()) thread_.join();
  if (rt_) rt_->stop();
  if (recorder_) finishRecording(sim::Outcome::OperatorStopped);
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
  out.generation = s.generation;
  out.t = s.t;
  out.step = s.step;
  out.plant = s.plant;
  out.user = s.user;
  out.command = s.command;
  out.guidance = s.guidance;
  if (out.path_version != s.path_version) out.path = s.path;
  out.path_version = s.path_version;
  out.active = s.active;
  out.qpos = s.qpos;
  out.paused = s.paused;
  out.ended = s.ended;
  out.outcome = s.outcome;
  out.mode = s.mode;
  out.input = s.input;
  out.speed = s.speed;
  out.recording = s.recording;
  out.message = s.message;
  out.stats = s.stats;
  out.plan_failures = s.plan_failures;
  out.has_plan = s.has_plan;
  out.plan_status = s.plan_status;
  out.plans = s.plans;
  out.message_id = s.message_id;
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
  if (!thread_.joinable() && !lag_samples_.empty()) {  // stopped: the samples are ours to read
    std::vector<float> v = lag_samples_;
    const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(v.size())));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
    s.lag_p99_s = v[i];
  }
  return s;
}

// ---- force-loop thread -------------------------------------------------------------

void Session::notice(const std::string& text) {
  std::fprintf(stderr, "conav-view: %s\n", text.c_str());
  std::lock_guard<std::mutex> lock(mutex_);
  shared_.message = text;
  ++shared_.message_id;
}

void Session::makeGuidance() {
  guidance_ = std::make_unique<core::GuidanceController>(config_.params, mode_);
  guidance_->setBrakingDeceleration(plant_->brakingDeceleration());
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
  rt_ = std::make_unique<core::RealtimePlanner>(*planner_, config_.params, scenario_.obstacles, o);
  rt_->start();
}

void Session::resetEpisode() {
  if (recorder_) finishRecording(sim::Outcome::OperatorStopped);
  plant_->reset(scenario_.start);
  pilot_.reset(scenario_.start, scenario_.goal);
  live_.reset(scenario_.start, scenario_.goal);
  guidance_->reset();
  schedule_ = std::make_unique<sim::DeterministicPlanSchedule>(config_.params, seed_);
  makeRealtimePlanner();
  summary_ = sim::EpisodeSummary{};
  standstill_.reset();
  summary_.min_obstacle_distance = std::numeric_limits<double>::infinity();
  summary_.min_clearance = std::numeric_limits<double>::infinity();
  summary_.plan_times_s.reserve(8192);
  rec_ = sim::StepRecord{};
  out_ = core::GuidanceOutput{};
  out_.lambda_o = out_.lambda_c = out_.lambda_p = std::numeric_limits<double>::infinity();  // nothing measured yet
  step_ = 0;
  ended_ = false;
  ended_flag_.store(false);
  mixed_mode_ = mixed_input_ = false;
  last_path_size_ = static_cast<std::size_t>(-1);
  last_plot_step_ = -1;
  last_plan_status_ = core::PlanStatus::NoPath;
  ++episode_;
  episode_wall0_ = Clock::now();
}

void Session::applyRequests(Requests& r) {
  if (r.paused) paused_ = *r.paused;
  pending_steps_ += r.steps;
  if (r.speed && *r.speed != speed_) {
    speed_ = *r.speed;
    reanchor_ = true;
    if (rt_) makeRealtimePlanner();
  }
  if (r.mode && *r.mode != mode_) {
    mode_ = *r.mode;
    makeGuidance();
    last_path_size_ = static_cast<std::size_t>(-1);
    if (recorder_) mixed_mode_ = true;
  }
  if (r.input && *r.input != input_) {
    input_ = *r.input;
    live_.setName(toString(input_));
    if (input_ == InputKind::Pilot) pilot_.reset(plant_->state().pose, scenario_.goal);
    op_ = input_ == InputKind::Pilot ? static_cast<core::Operator*>(&pilot_) : &live_;
    if (recorder_) mixed_input_ = true;
  }
  if (r.stop_record && recorder_) finishRecording(sim::Outcome::OperatorStopped);
  if (r.reset || r.record) {
    resetEpisode();
    reanchor_ = true;
  }
  if (r.record) startRecorder(*r.record);
  for (const auto& dir : r.toggles) {
    if (recorder_) {
      finishRecording(sim::Outcome::OperatorStopped);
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

sim::EpisodeSummary Session::currentSummary(sim::Outcome outcome) const {
  sim::EpisodeSummary s = summary_;
  s.outcome = outcome;
  s.reached_goal = outcome == sim::Outcome::ReachedGoal;
  s.collided = outcome == sim::Outcome::Collided;
  s.duration_s = plant_->state().t;
  s.steps = step_;
  s.wall_s = std::chrono::duration<double>(Clock::now() - episode_wall0_).count();
  s.seed = seed_;
  s.plant = plant_->name();
  s.operator_name = mixed_input_ ? "mixed" : op_->name();
  s.planner = planner_->name();
  s.condition = mixed_mode_ ? "mixed" : conditionName(mode_);
  s.scenario = scenario_.source;
  return s;
}

void Session::finishRecording(sim::Outcome outcome) {
  std::unique_ptr<Recorder> r = std::move(recorder_);
  try {
    r->finish(currentSummary(outcome));
    notice("saved " + r->dir().string() + " (" + sim::toString(outcome) + ")");
  } catch (const std::exception& e) {
    notice(std::string("recording failed: ") + e.what());
  }
}

void Session::endEpisode(sim::Outcome outcome) {
  ended_ = true;
  const sim::EpisodeSummary s = currentSummary(outcome);
  summary_ = s;
  if (recorder_) finishRecording(outcome);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_summary_ = s;
  }
  publish(false);  // the window's snapshot says "ended" by the time ended() does
  ended_flag_.store(true);
  char text[200];
  std::snprintf(text, sizeof text, "%s after %.2f s, min obstacle distance %.3f m", sim::toString(outcome),
                s.duration_s, s.min_obstacle_distance);
  notice(text);
}

void Session::tick() {
  const core::Params& p = config_.params;
  const double dt = p.sim.dt;
  const core::Span<core::Circle> all(scenario_.obstacles);
  const core::PlantState& s = plant_->state();

  // Termination, in sim::EpisodeRunner's order.
  const double lambda_all = core::nearestObstacle(s.pose.position(), all).distance;
  summary_.min_obstacle_distance = std::min(summary_.min_obstacle_distance, lambda_all);
  summary_.min_clearance = std::min(summary_.min_clearance, s.clearance);
  const double goal_distance = (s.pose.position() - scenario_.goal.position()).norm();
  summary_.final_goal_distance = goal_distance;
  standstill_.add(s.t, s.pose.position());
  summary_.longest_standstill_s = standstill_.longest();
  const auto max_steps = config_.timeout > 0.0 ? static_cast<std::int64_t>(std::ceil(config_.timeout / dt))
                                               : std::numeric_limits<std::int64_t>::max();
  if (s.collided) return endEpisode(sim::Outcome::Collided);
  if (goal_distance <= p.pilot.stop_distance) return endEpisode(sim::Outcome::ReachedGoal);
  if (op_->finished()) return endEpisode(sim::Outcome::OperatorStopped);
  if (step_ >= max_steps || !s.pose.isFinite()) return endEpisode(sim::Outcome::Timeout);

  // Algorithm 1 on its schedule.
  const core::Path* new_path = nullptr;
  const core::PlanResult* plan = nullptr;
  if (mode_ == core::GuidanceMode::Proposed) {
    if (config_.schedule == Schedule::Deterministic) {
      plan = schedule_->plan(step_, s, all, *guidance_, *planner_);
    } else {
      rt_->publishState(s.pose, s.velocity);
      plan = rt_->takeNewest();
    }
    if (plan != nullptr) {
      ++summary_.plans;
      ++plans_total_;
      summary_.plan_times_s.push_back(plan->total_s);
      last_plan_status_ = plan->status;
      if (!plan->found()) ++summary_.plan_failures;
      else new_path = &plan->path;
      if (recorder_) recorder_->onPlan(*plan, s.t);
    }
  }

  // Algorithm 2, the operator (eq. 9), the plant.
  const core::GuidanceOutput& g = guidance_->update({s.pose, s.velocity, all, new_path});
  const core::OperatorOutput u = op_->act({s.t, dt, s.pose, s.velocity, g.f});
  summary_.max_force = std::max(summary_.max_force, g.f.norm());
  out_ = g;
  const core::SupervisedCommand sent = core::SpeedSupervisor(p).filter(u.command, s.pose, guidance_->activeObstacles());
  summary_.supervised_steps += sent.acted ? 1 : 0;
  rec_ = sim::makeStepRecord(step_, s, u, g, lambda_all, sent);
  if (recorder_) recorder_->onStep(rec_, *guidance_);
  plant_->step(sent.command, dt);
  ++step_;
  ++ticks_;
  sim_time_ += dt;
  session_time_.store(sim_time_, std::memory_order_relaxed);
}

void Session::publish(bool path_changed) {
  std::lock_guard<std::mutex> lock(mutex_);
  FrameState& f = shared_;
  f.plant = plant_->state();
  f.t = f.plant.t;
  f.step = step_;
  f.user = rec_.user;
  f.command = rec_.command;
  f.guidance = out_;
  const core::Path& path = guidance_->path();
  if (path_changed || path.size() != last_path_size_) {
    f.path = path.poses();
    f.path_version = ++path_version_;
    last_path_size_ = path.size();
  }
  f.active = guidance_->activeObstacles();
  if (mujoco_ != nullptr) {
    const mjModel* m = mujoco_->scene().model();
    const mjData* d = mujoco_->scene().data();
    f.qpos.assign(d->qpos, d->qpos + m->nq);
  } else {
    f.qpos.clear();
  }
  f.paused = paused_;
  f.ended = ended_;
  f.outcome = summary_.outcome;
  f.mode = mode_;
  f.input = input_;
  f.speed = speed_;
  f.recording = recorder_ != nullptr;
  f.plan_failures = summary_.plan_failures;
  f.stats.ticks = ticks_;
  f.stats.sim_s = sim_time_;
  f.stats.running_wall_s = running_wall_;
  f.stats.loop_hz = loop_hz_;
  f.stats.sim_rate = sim_rate_;
  f.stats.lag_max_s = lag_max_;
  f.stats.slips = slips_;
  f.stats.plans = plans_total_;
  f.has_plan = summary_.plans > 0;
  f.plan_status = last_plan_status_;
  f.plans = summary_.plans;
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
  if (step_ > 0 && rec_.step != last_plot_step_ && rec_.step % plot_every == 0 && f.plot_t.size() < kMaxHistory) {
    last_plot_step_ = rec_.step;
    const double fn = rec_.f.norm();
    f.plot_t.push_back(static_cast<float>(rec_.t));
    f.plot_f.push_back(static_cast<float>(std::isfinite(fn) ? fn : 0.0));
  }
  if (requests_.any()) {
    pending_ = std::move(requests_);
    requests_ = Requests{};
  }
}

void Session::loop() {
  using Seconds = std::chrono::duration<double>;
  std::string scheduler = "SCHED_OTHER";
  if (config_.rt_priority > 0) {
    sched_param sp{};
    sp.sched_priority = config_.rt_priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (rc == 0) scheduler = "SCHED_FIFO " + std::to_string(config_.rt_priority);
    else notice("cannot run the force loop as SCHED_FIFO " + std::to_string(config_.rt_priority) + " (" +
                std::strerror(rc) + "): SCHED_OTHER");
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shared_.stats.scheduler = scheduler;
  }
  auto anchor = Clock::now();
  std::uint64_t n = 0;  // ticks since the anchor
  bool was_running = false;
  auto last = Clock::now();
  window_start_ = last;
  window_ticks_ = 0;
  window_sim_ = 0.0;
  try {
    while (!quit_.load(std::memory_order_relaxed)) {
      applyRequests(pending_);
      const bool running = !paused_ && !ended_;
      if (!running) {
        if (pending_steps_ > 0 && !ended_) {  // single step while paused
          --pending_steps_;
          tick();
        } else {
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        was_running = false;
        loop_hz_ = sim_rate_ = 0.0;
        publish(out_.path_swapped);
        continue;
      }
      pending_steps_ = 0;
      auto now = Clock::now();
      if (!was_running || reanchor_) {
        anchor = now;
        n = 0;
        last = now;
        window_start_ = now;
        window_ticks_ = 0;
        window_sim_ = 0.0;
        was_running = true;
        reanchor_ = false;
      }
      if (speed_ > 0.0) {
        const auto due = anchor + std::chrono::duration_cast<Clock::duration>(
                                      Seconds(static_cast<double>(n + 1) * config_.params.sim.dt / speed_));
        if (now < due) {
          std::this_thread::sleep_until(due);
          now = Clock::now();
        }
        const double lag = Seconds(now - due).count();
        if (lag_samples_.size() < lag_samples_.capacity()) lag_samples_.push_back(static_cast<float>(lag));
        lag_max_ = std::max(lag_max_, lag);
        if (lag > kMaxBehind) {  // far behind (the machine stalled): drop the backlog
          anchor = now;
          n = 0;
          ++slips_;
        }
      }
      const double sim0 = sim_time_;
      tick();
      ++n;
      running_wall_ += Seconds(now - last).count();
      last = now;
      ++window_ticks_;
      window_sim_ += sim_time_ - sim0;
      const double window = Seconds(now - window_start_).count();
      if (window >= kStatsWindow) {
        loop_hz_ = static_cast<double>(window_ticks_) / window;
        sim_rate_ = window_sim_ / window;
        window_start_ = now;
        window_ticks_ = 0;
        window_sim_ = 0.0;
      }
      publish(out_.path_swapped);
    }
  } catch (const std::exception& e) {
    ended_ = true;
    ended_flag_.store(true);
    notice(std::string("the force loop stopped: ") + e.what());
  }
}

}  // namespace conav::viewer
