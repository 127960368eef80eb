// `conav bench render`: how fast the off-screen renderer and the H.264 encoder
// are, and what a whole episode video costs.
//   1. replay: a showcase episode is simulated once, then re-rendered from its
//      files (no simulation) to a 30 fps video: frames per wall second of
//      render + encode, per-frame render and encode times (median, p99);
//   2. episode: a 20 s episode (the showcase with the pilot slowed down so
//      that it is still under way when sim.timeout = 20 s ends it) run with
//      --video, simulation included: wall time against simulated time.
#include "bench_figures.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"

#ifdef CONAV_WITH_RENDER
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "conav/config/params_yaml.hpp"
#include "conav/render/episode_render.hpp"
#include "conav/sim/episode_setup.hpp"
#include "conav/io/log_reader.hpp"
#include "conav/io/logs.hpp"

namespace fs = std::filesystem;

namespace conav::app {

namespace {

struct BenchRenderArgs {
  std::string config = "configs/paper.yaml";
  std::string scenario = "configs/scenarios/showcase_slalom.yaml";
  VideoArgs video;
  int repetitions = 3;
  double slow_pilot_speed = 0.3;
  double episode_seconds = 20.0;
  std::string work_dir;
  bool json = false;
};

double wallNow() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

std::vector<double> ms(const std::vector<double>& s) {
  std::vector<double> out;
  out.reserve(s.size());
  for (double v : s) out.push_back(1e3 * v);
  return out;
}

/// The replays' per-frame times (ms), frame rates and the last replay's statistics.
struct ReplayTimes {
  std::vector<double> render_ms, encode_ms, fps;
  render::RenderStats last;
};

/// 1. Replay: simulate `spec` once into `work`, then render from the files `repetitions` times.
ReplayTimes timeReplays(const io::EpisodeSpec& spec, const render::RenderOptions& options, const fs::path& work,
                        int repetitions) {
  {
    io::CsvLogWriter log(work / "log.csv");
    io::PathLogWriter paths(work);
    io::writeFileAtomic(work / "scenario.yaml", io::dumpScenario(spec.scenario));
    const io::EpisodeSummary s = sim::runEpisode(spec, {&log, &paths});
    io::writeFileAtomic(work / "summary.json", io::summaryJson(s));
  }
  const render::EpisodeFiles files = render::readEpisodeFiles(work, std::nullopt);
  ReplayTimes t;
  for (int r = 0; r < repetitions; ++r) {
    std::fprintf(stderr, "\rconav bench render: replay %d/%d", r + 1, repetitions);
    t.last = render::renderEpisodeFiles(files, options, work / "replay.mp4", work / "replay.png");
    for (double v : ms(t.last.frame_render_s)) t.render_ms.push_back(v);
    for (double v : ms(t.last.frame_encode_s)) t.encode_ms.push_back(v);
    t.fps.push_back(static_cast<double>(t.last.frames) / t.last.wall_s);
  }
  return t;
}

/// The long episode's summary, its video's statistics and its wall time (simulation included).
struct EpisodeTimes {
  io::EpisodeSummary summary;
  render::RenderStats video;
  double wall_s = 0.0;
};

/// 2. A ~20 s episode (the pilot slowed to --slow-pilot-speed) with the video, simulation included.
EpisodeTimes timeLongEpisode(const io::EpisodeSpec& spec, const BenchRenderArgs& a,
                             const render::RenderOptions& options, const fs::path& work) {
  io::EpisodeSpec slow = spec;
  slow.params.pilot.speed = a.slow_pilot_speed;
  slow.params.sim.timeout = a.episode_seconds;
  if (const auto problems = core::validate(slow.params); !problems.empty())
    throw std::runtime_error("--slow-pilot-speed " + std::to_string(a.slow_pilot_speed) + ": " +
                             problems.front().message());
  std::fprintf(stderr, "\rconav bench render: long episode with --video      ");
  const double t0 = wallNow();
  EpisodeTimes t;
  {
    io::prepareOutputDir(work / "slow");
    io::CsvLogWriter log(work / "slow" / "log.csv");
    io::PathLogWriter paths(work / "slow");
    render::VideoRecorder video(slow.scenario, slow.params, options, work / "slow.mp4", work / "slow.png");
    t.summary = sim::runEpisode(slow, {&log, &paths, &video});
    t.video = video.renderer().stats();
  }
  t.wall_s = wallNow() - t0;
  return t;
}

/// The figures as JSON (--json) or as lines of text, on stdout.
void printBenchRender(const BenchRenderArgs& a, const render::RenderOptions& options, const ReplayTimes& replays,
                      const EpisodeTimes& et, const render::VideoInfo& info) {
  const io::EpisodeSummary& es = et.summary;
  const render::RenderStats& ev = et.video;
  const render::RenderStats& last = replays.last;
  const std::vector<double>& fps = replays.fps;
  const std::vector<double>& render_ms = replays.render_ms;
  const std::vector<double>& encode_ms = replays.encode_ms;
  const double episode_wall = et.wall_s;
  nlohmann::json out;
  out["width"] = options.video.width;
  out["height"] = options.video.height;
  out["fps"] = options.video.fps;
  out["camera"] = render::toString(options.camera);
  out["encoder"] = last.encoder;
  out["replay"] = {{"scenario", a.scenario},
                   {"frames", last.frames},
                   {"repetitions", a.repetitions},
                   {"frames_per_second_median", io::percentile(fps, 50)},
                   {"frames_per_second_min", io::percentile(fps, 0)},
                   {"video", {{"codec", info.codec}, {"profile", info.profile}, {"pix_fmt", info.pix_fmt},
                              {"frames", info.frames}, {"faststart", info.faststart}}}};
  addMedianAndP99(out["replay"], "render_ms", render_ms);
  addMedianAndP99(out["replay"], "encode_ms", encode_ms);
  out["episode"] = {{"pilot_speed", a.slow_pilot_speed},
                    {"simulated_s", es.duration_s},
                    {"outcome", io::toString(es.outcome)},
                    {"frames", ev.frames},
                    {"wall_s", episode_wall},
                    {"simulation_and_planning_s", es.wall_s - ev.render_s},
                    {"render_s", ev.render_s},
                    {"encode_s", ev.encode_s}};
  if (a.json) {
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("render + encode, %dx%d at %g fps, %s camera, %s (%s %s %s, faststart %s):\n",
                options.video.width, options.video.height, options.video.fps, render::toString(options.camera),
                last.encoder.c_str(), info.codec.c_str(), info.profile.c_str(), info.pix_fmt.c_str(),
                info.faststart ? "yes" : "no");
    std::printf("  replay of %s, %lld frames x %d: %.1f frames/s median (slowest run %.1f)\n", a.scenario.c_str(),
                static_cast<long long>(last.frames), a.repetitions, io::percentile(fps, 50),
                io::percentile(fps, 0));
    std::printf("  per frame: render %.2f ms median, %.2f ms p99; encode (own thread) %.2f ms median, %.2f ms p99\n",
                io::percentile(render_ms, 50), io::percentile(render_ms, 99), io::percentile(encode_ms, 50),
                io::percentile(encode_ms, 99));
    std::printf("  %.1f s episode (pilot at %.2f m/s, %s) with --video: %lld frames, %.2f s wall including the "
                "simulation\n",
                es.duration_s, a.slow_pilot_speed, io::toString(es.outcome), static_cast<long long>(ev.frames),
                episode_wall);
  }
}

int benchRender(const BenchRenderArgs& a) {
  io::EpisodeSpec spec;
  render::RenderOptions options;
  const int loaded = exitCodeOf<std::exception>("conav bench render", [&] {
    spec.params = config::loadParams(a.config);
    spec.scenario = io::loadScenario(a.scenario, spec.params);
    options = toRenderOptions(a.video);
    return 0;
  });
  if (loaded != 0) return loaded;
  if (a.repetitions < 1) {
    std::fprintf(stderr, "conav bench render: --repetitions %d: must be at least 1\n", a.repetitions);
    return kExitBadInput;
  }
  const fs::path work = a.work_dir.empty() ? fs::temp_directory_path() / "conav-bench-render" : fs::path(a.work_dir);
  return exitCodeOf<std::exception>("\nconav bench render", [&] {
    io::prepareOutputDir(work);
    const ReplayTimes replays = timeReplays(spec, options, work, a.repetitions);
    const EpisodeTimes episode = timeLongEpisode(spec, a, options, work);
    std::fprintf(stderr, "\r%70s\r", "");
    printBenchRender(a, options, replays, episode, render::probeVideo(work / "replay.mp4"));
    return 0;
  });
}

}  // namespace

void addBenchRenderCommand(CLI::App& bench, Registry& registry) {
  auto a = std::make_shared<BenchRenderArgs>();
  auto* sub = bench.add_subcommand("render", "Off-screen render + H.264 encode speed, and a ~20 s episode video");
  sub->add_option("--config", a->config, "parameter file")->capture_default_str();
  sub->add_option("--scenario", a->scenario, "episode to replay")->capture_default_str();
  addVideoOptions(sub, a->video);
  sub->add_option("--repetitions", a->repetitions, "replays to time")->capture_default_str();
  sub->add_option("--slow-pilot-speed", a->slow_pilot_speed,
                  "pilot speed (m/s) of the long episode, slow enough that it is still under way at --episode-seconds")
      ->capture_default_str();
  sub->add_option("--episode-seconds", a->episode_seconds, "length of the long episode (sim.timeout)")
      ->capture_default_str();
  sub->add_option("--work-dir", a->work_dir, "scratch folder (default: $TMPDIR/conav-bench-render)");
  sub->add_flag("--json", a->json, "print the figures as JSON");
  registry.add(sub, [a]() { return benchRender(*a); });
}

}  // namespace conav::app

#else  // built without MuJoCo (CONAV_WITH_MUJOCO=OFF): no renderer, no command

namespace conav::app {
void addBenchRenderCommand(CLI::App& /*bench*/, Registry& /*registry*/) {}
}  // namespace conav::app

#endif
