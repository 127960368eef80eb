// Live renders (VideoRecorder, an observer) against renders of the finished
// episode's files (renderEpisodeFiles): the same frames, the same bytes; the
// frame count set by the frame rate, not the physics step; the summary still.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "conav/config/params_yaml.hpp"
#include "conav/render/episode_render.hpp"
#include "conav/sim/episode_setup.hpp"
#include "conav/io/logs.hpp"

#include "support/files.hpp"

namespace fs = std::filesystem;
using namespace conav;
using conav::test::slurp;

namespace {

fs::path tempDir(const std::string& name) { return conav::test::freshDir("conav_episode_render_" + name); }

io::EpisodeSpec showcase(const std::string& name) {
  io::EpisodeSpec spec;
  spec.params = config::loadParams(CONAV_SOURCE_DIR "/configs/paper.yaml");
  spec.scenario = io::loadScenario(CONAV_SOURCE_DIR "/configs/scenarios/" + name + ".yaml", spec.params);
  return spec;
}

render::RenderOptions tiny(double fps) {
  render::RenderOptions o;
  o.video.width = 160;
  o.video.height = 120;
  o.video.fps = fps;
  return o;
}

// Runs the episode as `conav run --video` does and keeps every frame.
struct LiveRun {
  io::EpisodeSummary summary;
  std::vector<render::Image> frames;
  render::RenderStats stats;
};

LiveRun runLive(const io::EpisodeSpec& spec, const fs::path& dir, const render::RenderOptions& o) {
  LiveRun run;
  io::CsvLogWriter log(dir / "log.csv");
  io::PathLogWriter paths(dir);
  render::VideoRecorder video(spec.scenario, spec.params, o, dir / "episode.mp4", dir / "summary.png");
  video.renderer().setFrameHook(
      [&](std::int64_t, const render::OffscreenRenderer& r) { run.frames.push_back(r.image()); });
  io::writeFileAtomic(dir / "scenario.yaml", io::dumpScenario(spec.scenario));
  run.summary = sim::runEpisode(spec, {&log, &paths, &video});
  io::writeFileAtomic(dir / "summary.json", io::summaryJson(run.summary));
  run.stats = video.renderer().stats();
  return run;
}

}  // namespace

TEST(EpisodeRender, ReplayGivesTheLiveFramesAndBytes) {
  const fs::path dir = tempDir("replay");
  const io::EpisodeSpec spec = showcase("showcase_gap");
  const LiveRun live = runLive(spec, dir, tiny(10));
  ASSERT_GT(live.summary.steps, 1000);
  ASSERT_TRUE(fs::exists(dir / "episode.mp4"));
  ASSERT_TRUE(fs::exists(dir / "summary.png"));

  const std::vector<io::LogRow> rows = io::readLog(dir / "log.csv");
  ASSERT_FALSE(rows.empty());
  const std::int64_t expected = render::FrameClock::frameCount(rows.back().t, 10);
  EXPECT_EQ(live.stats.frames, expected);
  EXPECT_EQ(static_cast<std::int64_t>(live.frames.size()), expected);
  EXPECT_EQ(render::probeVideo(dir / "episode.mp4").frames, expected);

  const render::EpisodeFiles files = render::readEpisodeFiles(dir, std::nullopt);
  EXPECT_TRUE(files.has_paths);
  EXPECT_NE(files.caption.find(io::toString(live.summary.outcome)), std::string::npos) << files.caption;
  std::vector<render::Image> replayed;
  {
    render::EpisodeRenderer r(files.scenario, files.params, tiny(10), dir / "replay.mp4", dir / "replay.png");
    r.setFrameHook([&](std::int64_t, const render::OffscreenRenderer& rr) { replayed.push_back(rr.image()); });
    io::LogReader log(files.log);
    std::size_t plan = 0, path = 0;
    io::LogRow row;
    while (log.next(row)) {
      while (plan < files.paths.plans.size() && files.paths.plans[plan].step <= row.step)
        r.plan(files.paths.plans[plan++]);
      while (path < files.paths.paths.size() && files.paths.paths[path].step <= row.step)
        r.path(files.paths.paths[path++]);
      r.step(row);
    }
    r.finish(files.caption);
  }
  ASSERT_EQ(replayed.size(), live.frames.size());
  for (std::size_t i = 0; i < replayed.size(); ++i) ASSERT_EQ(replayed[i].rgb, live.frames[i].rgb) << "frame " << i;
  EXPECT_TRUE(slurp(dir / "replay.mp4") == slurp(dir / "episode.mp4"));
  EXPECT_TRUE(slurp(dir / "replay.png") == slurp(dir / "summary.png"));

  // The library's one-call replay gives the same video.
  render::renderEpisodeFiles(files, tiny(10), dir / "again.mp4", {});
  EXPECT_TRUE(slurp(dir / "again.mp4") == slurp(dir / "episode.mp4"));
}

TEST(EpisodeRender, DecodedFramesShowRobotAndObstaclesWhereTheLogSays) {
  const fs::path dir = tempDir("where");
  const io::EpisodeSpec spec = showcase("showcase_slalom");
  render::RenderOptions o;  // 640x480: the robot is ~10 px across
  o.video.fps = 5;
  o.overlays = render::parseOverlayToggles("none");  // nothing drawn over the robot
  runLive(spec, dir, o);
  const std::vector<io::LogRow> rows = io::readLog(dir / "log.csv");
  render::OffscreenRenderer projector(spec.scenario, spec.params.stylus, sim::physicsStep(spec.params.sim), 640, 480);  // same scene, same top camera
  const std::int64_t frames = render::probeVideo(dir / "episode.mp4").frames;
  ASSERT_GT(frames, 10);
  for (std::int64_t k : {std::int64_t{0}, frames / 2, frames - 1}) {
    SCOPED_TRACE("frame " + std::to_string(k));
    const render::Image img = render::decodeVideoFrame(dir / "episode.mp4", k);
    // The row frame k shows: the first with t >= k / fps.
    std::size_t i = 0;
    while (i + 1 < rows.size() && rows[i].t + 1e-6 < static_cast<double>(k) / o.video.fps) ++i;
    const core::Pose2 pose = rows[i].pose;
    auto pixel = [&](double x, double y, double z) {
      double c = 0, r = 0;
      EXPECT_TRUE(projector.project(render::Camera::Top, x, y, z, c, r));
      return img.at(static_cast<int>(std::lround(c)), static_cast<int>(std::lround(r)));
    };
    const std::uint8_t* robot = pixel(pose.x, pose.y, 0.085);  // the Jetbot's dark deck
    EXPECT_LT(robot[0] + robot[1] + robot[2], 250) << int(robot[0]) << "," << int(robot[1]) << "," << int(robot[2]);
    for (const auto& ob : spec.scenario.obstacles) {
      const std::uint8_t* p = pixel(ob.center.x(), ob.center.y(), 0.3);
      EXPECT_TRUE(p[0] > 170 && p[1] > 50 && p[1] < 150 && p[2] < 100)
          << ob.center.transpose() << ": " << int(p[0]) << "," << int(p[1]) << "," << int(p[2]);
    }
    if (k > 0) {  // the robot has left the start: floor there
      const std::uint8_t* start = pixel(spec.scenario.start.x, spec.scenario.start.y, 0.0);
      EXPECT_GT(start[0] + start[1] + start[2], 500);
    }
  }
}

TEST(EpisodeRender, FrameCountFollowsTheFrameRate) {
  const fs::path dir = tempDir("fps");
  const io::EpisodeSpec spec = showcase("showcase_slalom");
  {
    io::CsvLogWriter log(dir / "log.csv");
    io::PathLogWriter paths(dir);
    io::writeFileAtomic(dir / "scenario.yaml", io::dumpScenario(spec.scenario));
    sim::runEpisode(spec, {&log, &paths});
  }
  const render::EpisodeFiles files = render::readEpisodeFiles(dir, std::nullopt);
  const double t_last = io::readLog(dir / "log.csv").back().t;
  for (double fps : {4.0, 25.0}) {
    const render::RenderStats s = render::renderEpisodeFiles(files, tiny(fps), dir / "v.mp4", {});
    EXPECT_EQ(s.frames, static_cast<std::int64_t>(std::floor(t_last * fps + 1e-6)) + 1) << fps;
    const render::VideoInfo info = render::probeVideo(dir / "v.mp4");
    EXPECT_EQ(info.frames, s.frames);
    EXPECT_NEAR(info.fps, fps, 1e-6);
  }
  EXPECT_FALSE(fs::exists(dir / "summary.png"));  // not asked for
}

TEST(EpisodeRender, SummaryStillShowsTheWholeEpisode) {
  const fs::path dir = tempDir("summary");
  const io::EpisodeSpec spec = showcase("showcase_gap");
  runLive(spec, dir, tiny(5));
  const render::Image still = render::readPng(dir / "summary.png");
  ASSERT_EQ(still.width, 160);
  ASSERT_EQ(still.height, 120);
  // The whole trajectory (blue) is drawn.
  int blue = 0;
  for (std::size_t i = 0; i < still.rgb.size(); i += 3)
    blue += still.rgb[i + 2] > still.rgb[i] + 80 && still.rgb[i + 2] > still.rgb[i + 1] + 40;
  EXPECT_GT(blue, 60);
}

TEST(EpisodeRender, MissingFilesAreNamed) {
  const fs::path dir = tempDir("missing");
  auto message = [&](const fs::path& d, const std::optional<core::Params>& p) -> std::string {
    try {
      render::readEpisodeFiles(d, p);
    } catch (const render::RenderError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message(dir / "nope", std::nullopt).find("no such episode folder"), std::string::npos);
  EXPECT_NE(message(dir, std::nullopt).find("no log.csv"), std::string::npos);
  std::ofstream(dir / "log.csv") << io::logCsvHeader() << "\n";
  EXPECT_NE(message(dir, std::nullopt).find("--config"), std::string::npos);  // no config.yaml: parameters unknown
  EXPECT_NE(message(dir, core::Params{}).find("no scenario.yaml"), std::string::npos);
}
