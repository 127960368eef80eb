#include "conav/render/episode_trace.hpp"

#include <algorithm>
#include <cmath>

namespace conav::render {

OverlayState startOverlay(const io::Scenario& scenario, const core::Params& params) {
  OverlayState s;
  s.start = scenario.start;
  s.goal = scenario.goal;
  s.pose = scenario.start;
  s.stop_distance = params.pilot.stop_distance;
  s.detection_radius = params.guidance.detection_radius;
  s.robot_radius = params.robot.radius;
  s.angular_gain = params.guidance.angular_gain;
  return s;
}

EpisodeTrace::EpisodeTrace(const io::Scenario& scenario, const core::Params& params, TraceOptions options)
    : params_(params), options_(options), state_(startOverlay(scenario, params)) {
  if (scenario.arena) {
    state_.has_arena = true;
    state_.arena_xmin = scenario.arena->xmin;
    state_.arena_xmax = scenario.arena->xmax;
    state_.arena_ymin = scenario.arena->ymin;
    state_.arena_ymax = scenario.arena->ymax;
  }
  // Sample on step counts, not on accumulated times: exact in both replay and live runs.
  const double dt = params.sim.dt;
  plot_every_ = std::max<std::int64_t>(1, std::llround(options_.plot_period / dt));
  mark_every_ = std::max<std::int64_t>(1, std::llround(options_.mark_period / dt));
}

void EpisodeTrace::plan(const io::PlanEvent& e) {
  state_.has_plan = true;
  state_.plan_status = e.status;
  state_.plan_t = e.t;
  state_.predicted_goal = e.predicted;
  state_.extended_goal = e.goal;
  state_.extensions = e.extensions;
  ++state_.plans;
  if (e.status != core::PlanStatus::Found) ++state_.plan_failures;
}

void EpisodeTrace::path(const io::PathEvent& e) { state_.path = e.poses; }

void EpisodeTrace::step(const io::LogRow& r) {
  OverlayState& s = state_;
  s.t = r.t;
  s.step = r.step;
  s.pose = r.pose;
  s.command = r.command;
  s.fc_world = core::commandToWorld(r.fc, r.pose.theta, s.angular_gain);
  s.fo_world = core::commandToWorld(r.fo, r.pose.theta, s.angular_gain);
  s.f_world = core::commandToWorld(r.f, r.pose.theta, s.angular_gain);
  s.f = r.f;
  s.f_norm = std::hypot(r.f.v, r.f.w);
  s.lambda_o = r.lambda_o;
  s.lambda_p = r.lambda_p;
  s.guidance_goal = r.goal;
  s.has_path = r.has_path;
  s.path_length = r.path_length;
  if (!r.has_path) s.path.clear();

  const core::Vec2 p = r.pose.position();
  if (p.allFinite() &&
      (s.trajectory.empty() || (p - s.trajectory.back()).norm() >= options_.trajectory_spacing))
    s.trajectory.push_back(p);
  if (r.step % plot_every_ == 0) {
    s.plot_t.push_back(static_cast<float>(r.t));
    s.plot_f.push_back(static_cast<float>(std::isfinite(s.f_norm) ? s.f_norm : 0.0));
  }
  if (r.step % mark_every_ == 0 && s.f_norm >= options_.mark_min_force && p.allFinite())
    s.force_marks.push_back({p, s.f_world});
  ++rows_;
}

int FrameClock::due(double t) {
  // Frame k is due once a row reaches k / fps (1 µs slack: log times have 6 decimals).
  const std::int64_t last = frameCount(t, fps_) - 1;
  int n = 0;
  for (; next_ <= last; ++next_) ++n;
  return n;
}

std::int64_t FrameClock::frameCount(double t_last, double fps) {
  if (!(t_last >= 0.0)) return 0;
  return static_cast<std::int64_t>(std::floor((t_last + 1e-6) * fps)) + 1;
}

}  // namespace conav::render
