// Regression suites: the suite file's rules, the comparison's rules on hand-made metrics, and
// `conav suite run | compare | accept` end to end on a three-case suite.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <unistd.h>

#include "conav/render/video.hpp"
#include "conav/suite/suite.hpp"
#include "support/conav_cli.hpp"
#include "support/errors.hpp"
#include "support/files.hpp"

namespace fs = std::filesystem;
using namespace conav;
using conav::test::slurp;
using json = nlohmann::json;

namespace {

fs::path tmp(const std::string& name) {
  static const fs::path root = fs::temp_directory_path() / ("conav_suite_" + std::to_string(getpid()));
  fs::create_directories(root);
  return root / name;
}

conav::test::CliResult run(const std::string& args) { return conav::test::runConav(CONAV_EXE, args); }

/// A suite file in the temporary folder, its scenario paths absolute.
fs::path writeSuite(const std::string& name, const std::string& body) {
  const fs::path p = tmp(name);
  std::ofstream(p) << "config: " CONAV_SOURCE_DIR "/configs/paper.yaml\n" << body;
  return p;
}

const std::string kThreeCases =
    "cases:\n"
    "  - {name: gap, scenario: " CONAV_SOURCE_DIR "/configs/scenarios/showcase_gap.yaml}\n"
    "  - {name: slalom, scenario: " CONAV_SOURCE_DIR "/configs/scenarios/showcase_slalom.yaml, plant: mujoco}\n"
    "  - {name: seed-7, random: 7}\n";

suite::CaseMetrics reached(const std::string& name, double time, double closest) {
  suite::CaseMetrics m;
  m.name = name;
  m.outcome = "reached_goal";
  m.reached_goal = true;
  m.duration_s = m.time_to_goal_s = time;
  m.closest_approach_m = closest;
  m.final_goal_distance_m = 0.25;
  m.max_force = 3.0;
  m.plans = 50;
  return m;
}

/// The message a suite file with `body` is refused with ("" when it loads).
std::string problem(const std::string& body) {
  return test::errorOf<suite::SuiteError>([&] { suite::loadSuite(writeSuite("bad.yaml", body), "", {}); });
}

}  // namespace

TEST(SuiteFile, CasesExpandPerPlantAndTakeTheirOwnOverrides) {
  const suite::Suite s = suite::loadSuite(
      writeSuite("expand.yaml", "set: {guidance.k: 4}\ntolerances: {closest_approach_m: 0.01}\ncases:\n"
                                "  - {name: gap, scenario: " CONAV_SOURCE_DIR "/configs/scenarios/showcase_gap.yaml, "
                                "plants: [kinematic, mujoco], seed: 5}\n"
                                "  - {name: wide, random: 864, protocol: wide, set: {guidance.c_min: 0.2}}\n"),
      "", {"sim.timeout=30"});
  ASSERT_EQ(s.cases.size(), 3u);
  EXPECT_EQ(s.cases[0].name, "gap-kinematic");
  EXPECT_EQ(s.cases[1].name, "gap-mujoco");
  EXPECT_EQ(s.cases[1].spec.plant, "mujoco");
  EXPECT_EQ(s.cases[0].spec.seed, 5u);
  EXPECT_EQ(s.cases[0].spec.params.guidance.k, 4.0);       // the suite's set
  EXPECT_EQ(s.cases[0].spec.params.sim.timeout, 30.0);     // --set, after the suite's
  EXPECT_EQ(s.cases[2].spec.seed, 864u);                   // a random scene seeds its planner as conav run does
  EXPECT_EQ(s.cases[2].scene, "random seed 864");
  EXPECT_EQ(s.cases[2].spec.params.guidance.c_min, 0.2);   // the case's own
  EXPECT_EQ(s.cases[0].spec.params.guidance.c_min, s.params.guidance.c_min);
  EXPECT_EQ(s.tolerances.closest_approach_m, 0.01);
  EXPECT_EQ(s.tolerances.time_to_goal_s, suite::Tolerances{}.time_to_goal_s);
  // The wide protocol's scene of seed 864 is not the paper protocol's.
  EXPECT_NE(s.cases[2].spec.scenario.obstacles.front().radius,
            sim::randomScenario(864, s.params).obstacles.front().radius);
}

TEST(SuiteFile, BadInputNamesTheCaseAndTheRule) {
  const std::string gap = CONAV_SOURCE_DIR "/configs/scenarios/showcase_gap.yaml";
  const struct {
    std::string body, named;  // a suite file, and what its message must name
  } bad[] = {
      {"cases: []\n", "non-empty list"},
      {"cases:\n  - {name: a, random: 1, scenario: " + gap + "}\n", "one of `scenario: FILE`"},
      {"cases:\n  - {name: a, random: 1}\n  - {name: a, random: 2}\n", "a second case named 'a'"},
      {"cases:\n  - {name: a, random: 1, plant: wheelchair}\n", "plant: 'wheelchair'"},
      {"cases:\n  - {name: 'a b', random: 1}\n", "it names a folder"},
      {"cases:\n  - {name: a, random: -3}\n", "not a whole number"},
      {"cases:\n  - {name: a, random: 1, set: {guidance.kk: 3}}\n", "case a: "},
      {"cases:\n  - {name: a, scenario: " + gap + ", protocol: wide}\n", "needs `random: SEED`"},
      {"video: sometimes\ncases:\n  - {name: a, random: 1}\n", "expected changed, all or none"},
      {"tolerances: {closest: 1}\ncases:\n  - {name: a, random: 1}\n", "unknown key 'closest'"},
      {"cases:\n  - {name: a, scenario: nowhere.yaml}\n", "nowhere.yaml"},
  };
  for (const auto& b : bad) {
    const std::string what = problem(b.body);
    EXPECT_NE(what.find(b.named), std::string::npos) << b.body << " gave: " << what;
  }
}

TEST(SuiteCompare, ToleranceOutcomeAndDirection) {
  suite::SuiteResult base, now;
  base.cases = {reached("same", 5.0, 0.20), reached("closer", 5.0, 0.20), reached("faster", 6.0, 0.20),
                reached("arrives", 5.0, 0.20), reached("gone", 5.0, 0.2)};
  base.cases[3].outcome = "timeout";
  base.cases[3].reached_goal = false;
  base.cases[3].time_to_goal_s = -1.0;
  now.cases = {reached("same", 5.04, 0.204), reached("closer", 5.0, 0.19), reached("faster", 5.0, 0.20),
               reached("arrives", 9.0, 0.05), reached("new", 5.0, 0.2)};
  const suite::Tolerances tol;  // 0.05 s, 0.005 m
  const suite::Comparison c = suite::compare(base, now, tol);
  auto find = [&](const std::string& n) -> const suite::CaseComparison& {
    for (const auto& k : c.cases)
      if (k.name == n) return k;
    throw std::runtime_error("no case " + n);
  };
  EXPECT_EQ(find("same").change, suite::Change::Unchanged);       // within the tolerances
  EXPECT_EQ(find("closer").change, suite::Change::Regression);    // 1 cm closer to an obstacle
  EXPECT_EQ(find("faster").change, suite::Change::Improvement);   // 1 s sooner
  EXPECT_EQ(find("arrives").change, suite::Change::Improvement);  // a new outcome decides alone
  EXPECT_EQ(find("gone").change, suite::Change::Missing);
  EXPECT_EQ(find("new").change, suite::Change::Added);
  EXPECT_EQ(c.cases.front().name, "closer");  // regressions first
  EXPECT_EQ(c.regressions, 1);
  EXPECT_EQ(c.missing, 1);
  EXPECT_EQ(c.exitCode(), 1);
  for (const auto& m : find("closer").metrics)
    if (m.metric == "closest_approach_m") {
      EXPECT_TRUE(m.worse);
      EXPECT_EQ(m.baseline, "0.2000");
      EXPECT_EQ(m.now, "0.1900");
    }
  // Without the regression and the missing case nothing fails.
  now.cases[1].closest_approach_m = 0.2;
  now.cases.push_back(reached("gone", 5.0, 0.2));
  EXPECT_EQ(suite::compare(base, now, tol).exitCode(), 0);
  // A collision after an arrival is a regression whatever else improved.
  now.cases[0].outcome = "collided";
  now.cases[0].reached_goal = false;
  now.cases[0].closest_approach_m = 0.5;
  EXPECT_EQ(suite::compare(base, now, tol).regressions, 1);
}

TEST(SuiteCompare, NonFiniteMetricsSurviveSuiteJsonAndADivergedRunRegresses) {
  suite::SuiteResult base;
  base.cases = {reached("open", 5.0, std::numeric_limits<double>::infinity()), reached("diverges", 5.0, 0.2)};
  const fs::path file = tmp("nonfinite.json");
  std::ofstream(file) << suite::suiteJson(base);
  const suite::SuiteResult back = suite::readSuiteResult(file);
  ASSERT_EQ(back.cases.size(), 2u);
  EXPECT_TRUE(std::isinf(back.cases[0].closest_approach_m));  // no obstacle: "inf", not null
  suite::SuiteResult now = back;
  now.cases[1].max_force = std::nan("");
  std::ofstream(file) << suite::suiteJson(now);
  now = suite::readSuiteResult(file);
  EXPECT_TRUE(std::isnan(now.cases[1].max_force));
  const suite::Comparison c = suite::compare(back, now, suite::Tolerances{});
  EXPECT_EQ(c.regressions, 1);
  EXPECT_EQ(c.cases.front().name, "diverges");
  EXPECT_EQ(c.unchanged, 1);  // inf against inf is no change
  // Names from a file name folders: one that would leave the comparison's folder is refused.
  std::string text = suite::suiteJson(base);
  text.replace(text.find("\"open\""), 6, "\"../x\"");
  std::ofstream(file) << text;
  EXPECT_THROW(suite::readSuiteResult(file), suite::SuiteError);
}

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
