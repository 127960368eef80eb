// The overlay state of an episode as it unfolds, built from what log.csv,
// plans.csv and paths.csv hold. A live episode feeds it through the same text (see
// io::quantizeRecord), so a live render and `conav render --log DIR` show the
// same frames. Also the frame clock: which log rows become video frames.
#pragma once

#include <cstdint>

#include "conav/core/params.hpp"
#include "conav/render/overlays.hpp"
#include "conav/io/log_reader.hpp"
#include "conav/io/scenario.hpp"

namespace conav::render {

/// How densely the history is kept. All in simulated time or metres, so the
/// result does not depend on the frame rate.
struct TraceOptions {
  double trajectory_spacing = 0.02;  ///< m between stored trajectory points
  double plot_period = 0.02;         ///< s between |f| samples of the plot
  double mark_period = 0.25;         ///< s between f arrows of the summary still
  double mark_min_force = 0.05;      ///< no arrow where |f| is below this
};

/// The overlay of an episode before its first step: the robot at the start, the goal, and the radii and gain
/// the overlays draw with (the pilot's stop distance, the detection radius, the robot's radius, the angular gain).
OverlayState startOverlay(const io::Scenario& scenario, const core::Params& params);

class EpisodeTrace {
 public:
  EpisodeTrace(const io::Scenario& scenario, const core::Params& params, TraceOptions options = {});

  /// Apply events in episode order: for step s, its plan (if any) first, then its path change, then its row.
  void plan(const io::PlanEvent& event);
  void path(const io::PathEvent& event);
  void step(const io::LogRow& row);

  const OverlayState& state() const { return state_; }
  OverlayState& mutableState() { return state_; }
  std::int64_t rows() const { return rows_; }

 private:
  core::Params params_;
  TraceOptions options_;
  OverlayState state_;
  std::int64_t rows_ = 0;
  std::int64_t plot_every_ = 1, mark_every_ = 1;
};

/// Frame k of a video shows the first log row with t ≥ k / fps, for every k
/// with k / fps ≤ the last row's t: independent of the physics step.
class FrameClock {
 public:
  explicit FrameClock(double fps) : fps_(fps) {}
  /// How many frames become due at a row with time `t` (0, 1, or more when
  /// the frame rate is above the log's row rate); advances the clock.
  int due(double t);
  std::int64_t frames() const { return next_; }
  double fps() const { return fps_; }
  /// Frames a log whose last row is at `t_last` gives.
  static std::int64_t frameCount(double t_last, double fps);

 private:
  double fps_;
  std::int64_t next_ = 0;
};

}  // namespace conav::render
