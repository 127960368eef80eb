#include "conav/render/episode_render.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>

namespace fs = std::filesystem;

namespace conav::render {

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

}  // namespace

void checkRenderOptions(const RenderOptions& o) { checkVideoOptions(o.video); }

OverlayToggles summaryToggles() {
  OverlayToggles t = parseOverlayToggles("none");
  t.trajectory = true;
  t.markers = true;
  t.force_marks = true;
  t.hud = true;
  t.force_plot = true;
  return t;
}

std::string summaryCaption(const std::string& scenario, const std::string& outcome, double duration_s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, " after %.2f s", duration_s);
  return scenario + ": " + outcome + buf;
}

EpisodeRenderer::EpisodeRenderer(const sim::Scenario& scenario, const core::Params& params, RenderOptions options,
                                 fs::path video, fs::path summary_png)
    : options_((checkRenderOptions(options), options)),
      summary_path_(std::move(summary_png)),
      trace_(scenario, params, options.trace),
      clock_(options.video.fps),
      renderer_(scenario, params, options.video.width, options.video.height) {
  if (!summary_path_.empty()) {
    const fs::path dir = summary_path_.has_parent_path() ? summary_path_.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
      throw RenderError("cannot write '" + summary_path_.string() + "': folder '" + dir.string() + "' does not exist");
  }
  if (!video.empty()) {
    writer_ = std::make_unique<VideoWriter>(std::move(video), options_.video);
    stats_.encoder = writer_->encoderName();
  }
}

EpisodeRenderer::~EpisodeRenderer() = default;  // an unfinished writer removes its .partial file

void EpisodeRenderer::plan(const sim::PlanEvent& e) { trace_.plan(e); }
void EpisodeRenderer::path(const sim::PathEvent& e) { trace_.path(e); }

void EpisodeRenderer::step(const sim::LogRow& row) {
  if (!started_) {
    started_ = true;
    t0_ = now();
  }
  trace_.step(row);
  const int due = clock_.due(row.t);
  if (due == 0) return;
  const double a = now();
  renderer_.render(trace_.state(), options_.camera, options_.overlays);
  const double s = now() - a;
  stats_.frame_render_s.push_back(s);
  stats_.render_s += s;
  for (int i = 0; i < due; ++i) {
    if (writer_) writer_->addFrameBottomUp(renderer_.pixelsBottomUp());
    if (hook_) hook_(stats_.frames, renderer_);
    ++stats_.frames;
  }
}

void EpisodeRenderer::finish(const std::string& caption) {
  if (!started_) t0_ = now();
  if (writer_) {
    writer_->finish();
    stats_.encode_s = writer_->encodeSeconds();
    stats_.frame_encode_s = writer_->frameEncodeSeconds();
  }
  OverlayState& s = trace_.mutableState();
  const std::string saved = s.caption;
  s.caption = caption;
  renderer_.render(s, Camera::Top, summaryToggles());
  s.caption = saved;
  summary_ = renderer_.image();
  if (!summary_path_.empty()) writePng(summary_path_, summary_);
  stats_.wall_s = now() - t0_;
}

VideoRecorder::VideoRecorder(const sim::Scenario& scenario, const core::Params& params, RenderOptions options,
                             fs::path video, fs::path summary_png)
    : renderer_(scenario, params, std::move(options), std::move(video), std::move(summary_png)) {}

void VideoRecorder::onPlan(const core::PlanResult& result, double t) {
  // Through the text of plans.csv and paths.csv: the live frames equal `conav render --log`.
  renderer_.plan(sim::parsePlanRow(sim::formatPlanRow(next_step_, t, result)));
  planned_ = true;
}

void VideoRecorder::onStep(const sim::StepRecord& record, const core::GuidanceController& guidance) {
  if (tracker_.changed(guidance.path(), planned_))
    renderer_.path(sim::parsePathRows(sim::formatPathRows(record.step, record.t, guidance.path())));
  planned_ = false;
  next_step_ = record.step + 1;
  renderer_.step(sim::quantizeRecord(record));
}

void VideoRecorder::onEnd(const sim::EpisodeSummary& summary) {
  renderer_.finish(summaryCaption(summary.scenario, sim::toString(summary.outcome), summary.duration_s));
}

EpisodeFiles readEpisodeFiles(const fs::path& dir, const std::optional<core::Params>& params) {
  EpisodeFiles f;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw RenderError("--log " + dir.string() +
                      ": no such episode folder (give the --out folder of a `conav run`, which holds log.csv)");
  f.log = dir / "log.csv";
  if (!fs::exists(f.log))
    throw RenderError("--log " + dir.string() + ": no log.csv in it (an unfinished run leaves log.csv.partial; "
                      "run `conav run ... --out " + dir.string() + "` again)");
  try {
    sim::checkRunFormat(dir);
    if (fs::exists(dir / "plans.csv") && fs::exists(dir / "paths.csv")) {
      f.paths = sim::readPathLog(dir);
      f.has_paths = true;
    }
  } catch (const sim::LogError& e) {
    throw RenderError(e.what());
  }
  if (params) {
    f.params = *params;
  } else if (f.has_paths && f.paths.has_params) {
    f.params = f.paths.params;
  } else {
    throw RenderError("--log " + dir.string() + ": no config.yaml with the parameters of the run; give them with "
                      "--config FILE (e.g. --config configs/paper.yaml), or re-run the episode with this conav");
  }
  const fs::path scenario = dir / "scenario.yaml";
  if (!fs::exists(scenario))
    throw RenderError("--log " + dir.string() + ": no scenario.yaml in it (`conav run` writes one)");
  try {
    f.scenario = sim::loadScenario(scenario.string(), f.params);
  } catch (const std::exception& e) {
    throw RenderError(e.what());
  }
  f.caption = f.scenario.source;
  const fs::path summary = dir / "summary.json";
  if (fs::exists(summary)) {
    try {
      std::ifstream in(summary);
      const nlohmann::json j = nlohmann::json::parse(in);
      f.caption = summaryCaption(j.at("scenario").get<std::string>(), j.at("outcome").get<std::string>(),
                                 j.at("duration_s").get<double>());
    } catch (const std::exception& e) {
      throw RenderError(summary.string() + ": not a conav summary: " + e.what());
    }
  }
  return f;
}

RenderStats renderEpisodeFiles(const EpisodeFiles& files, const RenderOptions& options, const fs::path& video,
                               const fs::path& summary_png) {
  EpisodeRenderer r(files.scenario, files.params, options, video, summary_png);
  try {
    sim::LogReader log(files.log);
    std::size_t plan = 0, path = 0;
    const auto& plans = files.paths.plans;
    const auto& paths = files.paths.paths;
    sim::LogRow row;
    while (log.next(row)) {
      // Episode order for step s: its plan, its path change, its row.
      while (plan < plans.size() && plans[plan].step <= row.step) r.plan(plans[plan++]);
      while (path < paths.size() && paths[path].step <= row.step) r.path(paths[path++]);
      r.step(row);
    }
  } catch (const sim::LogError& e) {
    throw RenderError(e.what());
  }
  r.finish(files.caption);
  return r.stats();
}

}  // namespace conav::render
