// `conav render --log DIR`: re-renders a finished episode from its files
// (log.csv, plans.csv, paths.csv, config.yaml, scenario.yaml) without re-simulating; the same frames
// as `conav run ... --video` rendered live. `conav render --update-goldens`
// rewrites the golden keyframes in renders/ on purpose.
// Also the video options `conav run --video` shares (addVideoOptions).
#include "commands.hpp"
#include "exit_codes.hpp"

#ifdef CONAV_WITH_RENDER
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "conav/config/params_yaml.hpp"
#include "conav/render/episode_render.hpp"
#include "conav/render/golden.hpp"

namespace fs = std::filesystem;

namespace conav::app {

void addVideoOptions(CLI::App* sub, VideoArgs& a) {
  sub->add_option("--fps", a.fps, "video frame rate, independent of the physics step (default 30)");
  sub->add_option("--width", a.width, "video width in pixels, even, 16..3840 (default 640)");
  sub->add_option("--height", a.height, "video height in pixels, even, 16..2160 (default 480)");
  sub->add_option("--camera", a.camera,
                  "top (the arena from above, like the paper's Fig. 5a), chase (follows the robot), stylus (the "
                  "haptic stylus and the force it renders)")
      ->check(CLI::IsMember(render::cameraNames()))
      ->capture_default_str();
  std::string names;
  for (const auto& n : render::overlayNames()) names += (names.empty() ? "" : ", ") + n;
  sub->add_option("--overlays", a.overlays,
                  "overlays to draw: all, none, or a comma list of NAME / -NAME applied to the defaults "
                  "(everything but force_marks), e.g. -hud,-force_plot. Names: " + names)
      ->capture_default_str();
}

render::RenderOptions toRenderOptions(const VideoArgs& a) {
  render::RenderOptions o;
  o.video.fps = a.fps;
  o.video.width = a.width;
  o.video.height = a.height;
  try {
    o.camera = render::parseCamera(a.camera);
    o.overlays = render::parseOverlayToggles(a.overlays);
  } catch (const std::invalid_argument& e) {
    throw render::RenderError(e.what());
  }
  render::checkRenderOptions(o);
  return o;
}

namespace {

struct RenderArgs {
  VideoArgs video;
  std::string log, config, out, summary;
  bool no_summary = false;
  bool update_goldens = false;
  std::string goldens_dir = "renders";
  std::string source_dir = ".";
};

int updateGoldens(const RenderArgs& a) {
  const fs::path dir = a.goldens_dir;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) {
    std::fprintf(stderr, "conav render: --goldens-dir %s: cannot create it\n", dir.c_str());
    return kExitBadInput;
  }
  if (!fs::exists(fs::path(a.source_dir) / "configs/paper.yaml")) {
    std::fprintf(stderr, "conav render: --source-dir %s has no configs/paper.yaml (run from the repository root)\n",
                 a.source_dir.c_str());
    return kExitBadInput;
  }
  for (const auto& c : render::goldenCases()) {
    for (const auto& f : render::renderGoldenCase(c, a.source_dir)) {
      render::writePng(dir / f.file, f.image);
      std::printf("wrote %s (%dx%d)\n", (dir / f.file).c_str(), f.image.width, f.image.height);
    }
  }
  return 0;
}

int renderLog(const RenderArgs& a) {
  if (a.log.empty()) {
    std::fprintf(stderr, "conav render: give --log DIR (the --out folder of a `conav run`), or --update-goldens\n");
    return kExitBadInput;
  }
  const fs::path dir = a.log;
  const fs::path video = a.out.empty() ? dir / "episode.mp4" : fs::path(a.out);
  const fs::path summary = a.no_summary ? fs::path() : a.summary.empty() ? dir / "summary.png" : fs::path(a.summary);
  render::RenderOptions options;
  render::EpisodeFiles files;
  const int loaded = exitCodeOf<std::exception>("conav render", [&] {
    options = toRenderOptions(a.video);
    std::optional<core::Params> params;
    if (!a.config.empty()) params = config::loadParams(a.config);
    files = render::readEpisodeFiles(dir, params);
    return 0;
  });
  if (loaded != 0) return loaded;
  if (!files.has_paths)
    std::fprintf(stderr, "conav render: note: %s has no plans.csv and paths.csv; rendering without the planned paths\n",
                 dir.c_str());
  return exitCodeOf<render::RenderError>("conav render", [&] {
    const render::RenderStats s = render::renderEpisodeFiles(files, options, video, summary);
    std::printf("%s: %lld frames at %g fps, %dx%d, %s camera, %s; render %.2f s, encode %.2f s, wall %.2f s; wrote %s%s%s\n",
                dir.c_str(), static_cast<long long>(s.frames), options.video.fps, options.video.width,
                options.video.height, render::toString(options.camera), s.encoder.c_str(), s.render_s, s.encode_s,
                s.wall_s, video.c_str(), summary.empty() ? "" : " and ", summary.c_str());
    return 0;
  });
}

}  // namespace

void addRenderCommand(CLI::App& app, Registry& registry) {
  auto a = std::make_shared<RenderArgs>();
  auto* sub = app.add_subcommand(
      "render", "Re-render a finished episode (DIR/log.csv, plans.csv, paths.csv, config.yaml, scenario.yaml) to DIR/episode.mp4 and "
                "DIR/summary.png without re-simulating, or rewrite the golden keyframes (--update-goldens)");
  auto* log = sub->add_option("--log", a->log, "episode folder written by `conav run --out DIR`");
  sub->add_option("--config", a->config,
                  "parameters to render with (default: the ones recorded in DIR/config.yaml)");
  sub->add_option("--out", a->out, "video file (default DIR/episode.mp4)");
  sub->add_option("--summary", a->summary, "summary still (default DIR/summary.png)");
  sub->add_flag("--no-summary", a->no_summary, "do not write the summary still");
  addVideoOptions(sub, a->video);
  auto* update = sub->add_flag("--update-goldens", a->update_goldens,
                               "re-run the showcase episodes and rewrite the golden keyframes (run from the "
                               "repository root; review the PNGs before committing them)");
  sub->add_option("--goldens-dir", a->goldens_dir, "where --update-goldens writes (default renders)");
  sub->add_option("--source-dir", a->source_dir, "repository root for --update-goldens (default .)");
  log->excludes(update);
  registry.add(sub, [a]() {
    return exitCodeOf<render::RenderError>("conav render", [&] {
      return a->update_goldens ? updateGoldens(*a) : renderLog(*a);
    });
  });
}

}  // namespace conav::app

#else  // built without MuJoCo (CONAV_WITH_MUJOCO=OFF): no renderer, no command

namespace conav::app {
void addRenderCommand(CLI::App& /*app*/, Registry& /*registry*/) {}
void addVideoOptions(CLI::App* /*sub*/, VideoArgs& /*args*/) {}
}  // namespace conav::app

#endif
