// `conav run --video` and `conav render`, as a user sees them: the files, the
// same frames live and from the log, and bad input (exit 2, a message naming
// the value, no half-written video left posing as a finished one).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "conav/render/episode_trace.hpp"
#include "conav/render/video.hpp"
#include "conav/io/log_reader.hpp"
#include "support/conav_cli.hpp"
#include "support/files.hpp"

namespace fs = std::filesystem;
using namespace conav;
using conav::test::slurp;

namespace {

using Result = conav::test::CliResult;

Result run(const std::string& args) { return conav::test::runConav(CONAV_EXE, args); }

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) / ("conav_render_cli_" + name);
  fs::remove_all(d);
  return d;
}

bool anyVideoFile(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.find(".mp4") != std::string::npos) return true;
  }
  return false;
}

const std::string kRun = "run --config " CONAV_SOURCE_DIR "/configs/paper.yaml --scenario " CONAV_SOURCE_DIR
                         "/configs/scenarios/showcase_gap.yaml";
const std::string kSmall = " --fps 10 --width 160 --height 120";

}  // namespace

TEST(RenderCli, RunWithVideoWritesAPlayableVideoAndTheSummaryStill) {
  const fs::path out = tempDir("run");
  const Result r = run(kRun + " --video" + kSmall + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"log.csv", "plans.csv", "paths.csv", "config.yaml", "summary.json", "scenario.yaml", "episode.mp4", "summary.png", "figure.png", "figure.pdf"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
  const render::VideoInfo info = render::probeVideo(out / "episode.mp4");
  EXPECT_EQ(info.codec, "h264");
  EXPECT_EQ(info.pix_fmt, "yuv420p");
  EXPECT_EQ(info.width, 160);
  EXPECT_EQ(info.height, 120);
  EXPECT_TRUE(info.faststart);
  const double t_last = io::readLog(out / "log.csv").back().t;
  EXPECT_EQ(info.frames, render::FrameClock::frameCount(t_last, 10));
  EXPECT_NE(r.output.find("episode.mp4"), std::string::npos) << r.output;

  // Re-rendered from the files, without simulating: the same video, byte for byte.
  const Result rr = run("render --log " + out.string() + kSmall + " --out " + (out / "re.mp4").string() +
                        " --summary " + (out / "re.png").string());
  ASSERT_EQ(rr.code, 0) << rr.output;
  EXPECT_TRUE(slurp(out / "re.mp4") == slurp(out / "episode.mp4"));
  EXPECT_TRUE(slurp(out / "re.png") == slurp(out / "summary.png"));
  // Another camera from the same log.
  const Result chase = run("render --log " + out.string() + kSmall + " --camera chase --no-summary --out " +
                           (out / "chase.mp4").string());
  ASSERT_EQ(chase.code, 0) << chase.output;
  EXPECT_EQ(render::probeVideo(out / "chase.mp4").frames, info.frames);
  EXPECT_FALSE(slurp(out / "chase.mp4") == slurp(out / "episode.mp4"));
}

TEST(RenderCli, BadResolutionsAndFrameRatesExit2BeforeAnythingIsWritten) {
  const fs::path out = tempDir("bad_size");
  for (const std::string& bad : {std::string("--width 0"), std::string("--height 0"), std::string("--width 100000"),
                                 std::string("--width 641"), std::string("--fps 0"), std::string("--fps 100000")}) {
    const Result r = run(kRun + " --video " + bad + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find(bad), std::string::npos) << bad << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << bad << ": nothing is written for bad options";
  }
  const Result cam = run(kRun + " --video --camera fisheye --out " + out.string());
  test::expectRefused(cam, "fisheye");
  const Result ov = run(kRun + " --video --overlays path,sparkles --out " + out.string());
  test::expectRefused(ov, "'sparkles'", out);
}

TEST(RenderCli, UnwritableOutputsExit2AndLeaveNoVideo) {
  const fs::path base = tempDir("unwritable");
  fs::create_directories(base);
  std::ofstream(base / "a_file") << "x";
  // --out names a file, not a folder.
  const Result r = run(kRun + " --video" + kSmall + " --out " + (base / "a_file").string());
  test::expectRefused(r, "a_file");
  EXPECT_FALSE(anyVideoFile(base));

  // A finished episode, re-rendered into a folder that does not exist.
  const fs::path ep = base / "episode";
  ASSERT_EQ(run(kRun + " --out " + ep.string()).code, 0);
  const fs::path nowhere = base / "missing" / "dir" / "x.mp4";
  const Result r2 = run("render --log " + ep.string() + kSmall + " --out " + nowhere.string());
  test::expectRefused(r2, nowhere.string(), base / "missing");
  EXPECT_FALSE(anyVideoFile(ep));
}

TEST(RenderCli, MissingLogsExit2WithWhatToDo) {
  const fs::path base = tempDir("missing");
  const Result none = run("render --log " + (base / "nope").string());
  test::expectRefused(none, "no such episode folder");
  fs::create_directories(base / "empty");
  const Result empty = run("render --log " + (base / "empty").string());
  test::expectRefused(empty, "no log.csv");
  EXPECT_FALSE(anyVideoFile(base / "empty"));
  // A log cut short (a crashed run leaves only log.csv.partial).
  fs::create_directories(base / "partial");
  std::ofstream(base / "partial" / "log.csv.partial") << "t,x\n";
  const Result partial = run("render --log " + (base / "partial").string());
  test::expectRefused(partial, "log.csv.partial");
  // A corrupt log: named with its line, and no video left behind.
  const fs::path ep = base / "corrupt";
  ASSERT_EQ(run(kRun + " --out " + ep.string()).code, 0);
  {
    std::ofstream(ep / "log.csv", std::ios::app) << "0.5,oops\n";
  }
  const Result corrupt = run("render --log " + ep.string() + kSmall);
  test::expectRefused(corrupt, "log.csv:");
  EXPECT_FALSE(anyVideoFile(ep)) << "a half-rendered video was left behind";
  EXPECT_FALSE(fs::exists(ep / "summary.png"));
  const Result neither = run("render");
  EXPECT_EQ(neither.code, 2) << neither.output;
}
