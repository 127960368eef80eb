// `conav suite run | compare | accept` end to end on a three-case suite: run folders, suite.json, the
// comparison's exit codes and side-by-side videos, and resuming.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "conav/render/video.hpp"
#include "conav/suite/suite.hpp"
#include "support/conav_cli.hpp"
#include "support/files.hpp"
#include "suite/suite_fixtures.hpp"

namespace fs = std::filesystem;
using namespace conav;
using conav::test::kThreeCases;
using conav::test::slurp;
using conav::test::tmp;
using conav::test::writeSuite;
using json = nlohmann::json;

namespace {

conav::test::CliResult run(const std::string& args) { return conav::test::runConav(CONAV_EXE, args); }

}  // namespace

// The acceptance check: a three-case suite against itself (exit 0, no videos) and against a run with one
// parameter changed (exit 1, the changed cases named, side-by-side H.264 videos, compare.md and .html).
TEST(SuiteCli, RunCompareAcceptEndToEnd) {
  const fs::path file = writeSuite("three.yaml", kThreeCases);
  const fs::path a = tmp("a"), b = tmp("b"), same = tmp("same"), diff = tmp("diff");
  for (const auto& d : {a, b, same, diff}) fs::remove_all(d);
  auto r = run("suite run " + file.string() + " -q --out " + a.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"suite.json", "suite.csv", "cases/gap/log.csv", "cases/gap/plans.csv", "cases/gap/paths.csv",
                        "cases/gap/config.yaml", "cases/gap/summary.json", "cases/slalom/log.csv", "batch/trials.csv"})
    EXPECT_TRUE(fs::exists(a / f)) << f;
  EXPECT_FALSE(fs::exists(a / "cases/gap/episode.mp4"));  // video: changed (the default) renders at compare time
  const suite::SuiteResult ra = suite::readSuiteResult(a);
  ASSERT_EQ(ra.cases.size(), 3u);
  EXPECT_EQ(ra.cases[1].plant, "mujoco");
  const json summary = json::parse(slurp(a / "cases/slalom/summary.json"));
  EXPECT_EQ(summary["outcome"], ra.cases[1].outcome);
  EXPECT_DOUBLE_EQ(summary["duration_s"].get<double>(), ra.cases[1].duration_s);

  r = run("suite compare " + a.string() + " " + a.string() + " -q --out " + same.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("0 regressions, 0 improvements, 3 unchanged"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(same / "videos"));

  r = run("suite run " + file.string() + " --set guidance.k=4 -q --out " + b.string());
  ASSERT_EQ(r.code, 0) << r.output;
  r = run("suite compare " + a.string() + " " + b.string() + " -q --width 160 --height 120 --fps 10 --out " +
          diff.string());
  EXPECT_EQ(r.code, 1) << r.output;
  const json cmp = json::parse(slurp(diff / "compare.json"));
  int changed = 0;
  for (const auto& c : cmp["cases"]) {
    if (c["change"] != "regression" && c["change"] != "improvement") continue;
    ++changed;
    const std::string name = c["name"];
    const fs::path video = diff / c["video"].get<std::string>();
    ASSERT_TRUE(fs::exists(video)) << name;
    const render::VideoInfo info = render::probeVideo(video);
    EXPECT_EQ(info.codec, "h264");
    EXPECT_EQ(info.width, 320);  // two sides of 160
    EXPECT_EQ(info.height, 120);
    EXPECT_GT(info.frames, 10);
    EXPECT_TRUE(fs::exists(diff / c["still"].get<std::string>()));
    const std::string figure = c["figure"];  // both runs' Fig. 5, PNG and PDF
    EXPECT_TRUE(fs::exists(diff / figure));
    EXPECT_EQ(slurp(diff / (figure.substr(0, figure.size() - 4) + ".pdf")).substr(0, 5), "%PDF-");
    EXPECT_NE(slurp(diff / "compare.md").find("`" + name + "`"), std::string::npos);
    EXPECT_NE(slurp(diff / "compare.html").find("src=\"videos/" + name + ".mp4\""), std::string::npos);
  }
  EXPECT_GE(changed, 1);
  EXPECT_EQ(cmp["exit_code"], 1);

  // Accept b as the baseline (metrics only): b against it is unchanged; a against it has the new run's
  // video alone.
  const fs::path baseline = tmp("baseline.json");
  r = run("suite accept " + b.string() + " --to " + baseline.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(json::parse(slurp(baseline))["cases"][0]["dir"], "");
  r = run("suite compare " + baseline.string() + " " + b.string() + " -q --out " + tmp("vs-accepted").string());
  EXPECT_EQ(r.code, 0) << r.output;
  r = run("suite compare " + baseline.string() + " " + a.string() + " -q --width 160 --height 120 --fps 10 --out " +
          tmp("alone").string());
  EXPECT_NE(r.code, 2) << r.output;
  const json alone = json::parse(slurp(tmp("alone") / "compare.json"));
  for (const auto& c : alone["cases"])
    if (c["change"] == "regression" || c["change"] == "improvement")
      EXPECT_EQ(render::probeVideo(tmp("alone") / c["video"].get<std::string>()).width, 160);

  // Bad input exits 2.
  EXPECT_EQ(run("suite compare " + tmp("nowhere").string() + " " + a.string() + " --out " + tmp("x").string()).code, 2);
  EXPECT_EQ(run("suite run " + writeSuite("bad.yaml", "cases: []\n").string() + " --out " + tmp("y").string()).code, 2);
}

TEST(SuiteCli, ResumeKeepsFinishedCasesAndRefusesAnotherSuite) {
  const fs::path file = writeSuite("resume.yaml", kThreeCases);
  const fs::path dir = tmp("resume");
  fs::remove_all(dir);
  auto r = run("suite run " + file.string() + " -q --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto written = fs::last_write_time(dir / "cases/gap/log.csv");
  r = run("suite run " + file.string() + " -q --resume --out " + dir.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(fs::last_write_time(dir / "cases/gap/log.csv"), written);  // complete: nothing ran again
  r = run("suite run " + file.string() + " --set guidance.k=4 -q --resume --out " + dir.string());
  EXPECT_EQ(r.code, 2) << r.output;  // another suite's cases
  EXPECT_NE(r.output.find("scenario contents"), std::string::npos) << r.output;
}
