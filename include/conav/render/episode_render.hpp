// Episodes to videos and stills: live (an EpisodeObserver: it watches, it
// never drives) or from a finished episode's files (`conav render --log DIR`).
// Both go through the same text as log.csv / plans.csv / paths.csv, so they give the same
// frames.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "conav/render/episode_trace.hpp"
#include "conav/render/image_io.hpp"
#include "conav/render/offscreen.hpp"
#include "conav/render/video.hpp"
#include "conav/sim/episode.hpp"
#include "conav/io/log_reader.hpp"

namespace conav::render {

struct RenderOptions {
  VideoOptions video;                ///< size, frame rate, encoder settings
  Camera camera = Camera::Top;
  OverlayToggles overlays;
  TraceOptions trace;
};

/// Throws RenderError naming the bad option.
void checkRenderOptions(const RenderOptions& options);

struct RenderStats {
  std::int64_t frames = 0;
  std::vector<double> frame_render_s;  ///< per frame: pose, scene, overlays, mjr_render, read back
  double render_s = 0.0;               ///< sum of the above
  double encode_s = 0.0;               ///< colour conversion + H.264 + muxing (encoder thread)
  std::vector<double> frame_encode_s;  ///< per frame, the same
  double wall_s = 0.0;                 ///< from the first event to the finished files
  std::string encoder;
};

/// The toggles of the summary still: trajectory, start/goal, f arrows at intervals, HUD, plot.
OverlayToggles summaryToggles();

/// Feeds an episode's events (in episode order) into video frames and, at
/// the end, a summary still. Either output may be empty (not written).
class EpisodeRenderer {
 public:
  using FrameHook = std::function<void(std::int64_t frame, const OffscreenRenderer& renderer)>;

  /// Opens the renderer and (if `video` is not empty) the video writer: bad
  /// options and unwritable outputs throw RenderError here, before any frame.
  EpisodeRenderer(const io::Scenario& scenario, const core::Params& params, RenderOptions options,
                  std::filesystem::path video, std::filesystem::path summary_png);
  ~EpisodeRenderer();

  void plan(const io::PlanEvent& event);
  void path(const io::PathEvent& event);
  void step(const io::LogRow& row);
  /// Completes the video (renamed into place) and writes the summary still
  /// with `caption` (top right). Throws RenderError.
  void finish(const std::string& caption);

  /// Called after each rendered video frame (golden tests, benchmarks, side-by-side videos).
  void setFrameHook(FrameHook hook) { hook_ = std::move(hook); }
  /// A line drawn top right on every video frame (empty: none); finish() draws its own on the still.
  void setCaption(const std::string& caption);
  const RenderStats& stats() const { return stats_; }
  const EpisodeTrace& trace() const { return trace_; }
  OffscreenRenderer& renderer() { return renderer_; }
  /// The summary still as rendered by finish() (empty before).
  const Image& summaryImage() const { return summary_; }

 private:
  RenderOptions options_;
  std::filesystem::path summary_path_;
  EpisodeTrace trace_;
  FrameClock clock_;
  OffscreenRenderer renderer_;
  std::unique_ptr<VideoWriter> writer_;
  RenderStats stats_;
  FrameHook hook_;
  Image summary_;
  bool started_ = false;
  double t0_ = 0.0;
};

/// `caption` of the summary still: "SCENARIO: OUTCOME after T s".
std::string summaryCaption(const std::string& scenario, const std::string& outcome, double duration_s);

/// Renders a live episode as it runs; add it to the episode's observers.
class VideoRecorder final : public io::EpisodeObserver {
 public:
  /// Throws RenderError (options, outputs) before the episode starts.
  VideoRecorder(const io::Scenario& scenario, const core::Params& params, RenderOptions options,
                std::filesystem::path video, std::filesystem::path summary_png);
  void onPlan(const core::PlanResult& result, double t) override;
  void onStep(const io::StepRecord& record, const core::GuidanceController& guidance) override;
  void onEnd(const io::EpisodeSummary& summary) override;
  EpisodeRenderer& renderer() { return renderer_; }

 private:
  EpisodeRenderer renderer_;
  io::PathChangeTracker tracker_;
  bool planned_ = false;
  std::int64_t next_step_ = 0;
};

/// A finished episode's files: DIR/scenario.yaml, DIR/log.csv, DIR/plans.csv + paths.csv + config.yaml
/// (paths and the parameters as run), DIR/summary.json (caption).
struct EpisodeFiles {
  io::Scenario scenario;
  core::Params params;
  io::PathLog paths;     ///< empty without plans.csv and paths.csv
  bool has_paths = false;
  std::string caption;
  std::filesystem::path log;
};

/// Reads them; `params` (from --config) replaces the recorded parameters.
/// Throws RenderError naming the missing or malformed file and what to do.
EpisodeFiles readEpisodeFiles(const std::filesystem::path& dir, const std::optional<core::Params>& params);

/// Re-renders a finished episode without re-simulating.
RenderStats renderEpisodeFiles(const EpisodeFiles& files, const RenderOptions& options,
                               const std::filesystem::path& video, const std::filesystem::path& summary_png);

/// Feeds a finished episode's files into an EpisodeRenderer one log row at a time (its plans and path
/// changes first, in episode order).
class EpisodeReplay {
 public:
  /// Throws RenderError (options, outputs, an unreadable log).
  EpisodeReplay(const EpisodeFiles& files, const RenderOptions& options, const std::filesystem::path& video,
                const std::filesystem::path& summary_png);
  /// Feeds the next row; false (nothing fed) at the end of the log. Throws RenderError on a malformed row.
  bool advance();
  EpisodeRenderer& renderer() { return renderer_; }

 private:
  const EpisodeFiles& files_;
  EpisodeRenderer renderer_;
  io::LogReader log_;
  std::size_t plan_ = 0, path_ = 0;
};

/// Two finished episodes on one clock: `left` in the left half and `right` in the right, each
/// `half.video.width` × `half.video.height` with its caption top right, into one H.264 video twice as wide
/// (the shorter episode holds its last frame) and a side-by-side still of the two summary stills.
/// Either output may be empty. Throws RenderError.
RenderStats renderSideBySide(const EpisodeFiles& left, const std::string& left_caption, const EpisodeFiles& right,
                             const std::string& right_caption, const RenderOptions& half,
                             const std::filesystem::path& video, const std::filesystem::path& still);

}  // namespace conav::render
