// Batch experiments: shards, the thread pool, merge, replays and the CLI's
// bad-input handling. Sweeps here are a few trials of the paper's protocol
// with a shorter timeout, so the suite stays fast.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include "conav/config/params_yaml.hpp"
#include "conav/experiment/batch.hpp"
#include "conav/io/log_reader.hpp"
#include "conav/io/scenario.hpp"
#include "support/conav_cli.hpp"
#include "support/files.hpp"

using namespace conav;
namespace fs = std::filesystem;
using conav::test::deterministicTrials;
using conav::test::slurp;
using nlohmann::json;

namespace {

using Result = conav::test::CliResult;

Result run(const std::string& args) { return conav::test::runConav(CONAV_EXE, args); }


/// Per process, so that `ctest -j` can run these tests side by side.
fs::path tmp(const std::string& name) { return conav::test::scratch("conav_batch", name); }

/// configs/paper.yaml with a 10 s timeout (episodes of the protocol take ~5 s).
const fs::path& testConfig() {
  static const fs::path p = [] {
    std::string text = slurp(CONAV_SOURCE_DIR "/configs/paper.yaml");
    const std::string from = "timeout: 60.0", to = "timeout: 10.0";
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos);
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const fs::path path = tmp("config.yaml");
    std::ofstream(path) << text;
    return path;
  }();
  return p;
}

constexpr int kTrials = 4;

std::string batchArgs(const std::string& extra, const fs::path& out) {
  return "batch --config " + testConfig().string() + " --trials " + std::to_string(kTrials) + " --seed 3 -q " + extra +
         " --out " + out.string();
}


/// histograms.csv without the plan-time rows (wall clock).
std::string deterministicHistograms(const fs::path& dir) {
  std::istringstream in(slurp(dir / "histograms.csv"));
  std::string line, out;
  while (std::getline(in, line))
    if (line.find(",plan_time_s,") == std::string::npos) out += line + "\n";
  return out;
}

/// summary.json without what depends on the wall clock or on how the sweep was split.
json deterministicSummary(const fs::path& dir) {
  json j = json::parse(slurp(dir / "summary.json"));
  j.erase("timing");
  j.erase("replan_time_s");
  j["run"].erase("jobs");
  j["run"].erase("merged_from");
  return j;
}

/// The sweeps the CLI tests compare: one run with 1 and with 2 threads, the three shards of it, and a
/// shard of a different sweep (condition none).
void runSweeps() {
  for (const auto* d : {"j1", "j2", "s0", "s1", "s2", "none"}) fs::remove_all(tmp(d));
  std::vector<Result> results;
  results.push_back(run(batchArgs("--jobs 1", tmp("j1"))));
  results.push_back(run(batchArgs("--jobs 2", tmp("j2"))));
  for (int i = 0; i < 3; ++i)
    results.push_back(run(batchArgs("--jobs 2 --shard " + std::to_string(i) + "/3", tmp("s" + std::to_string(i)))));
  results.push_back(run(batchArgs("--jobs 2 --shard 1/3 --condition none", tmp("none"))));
  for (const auto& r : results) ASSERT_EQ(r.code, 0) << r.output;
}

}  // namespace

// ---- library ------------------------------------------------------------------

TEST(BatchShard, ParsesIOverK) {
  const experiment::Shard s = experiment::parseShard("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  EXPECT_EQ(s.str(), "2/5");
  for (const char* bad : {"3/2", "2/2", "-1/2", "1/0", "a/b", "2", "1/2/3", ""}) {
    try {
      experiment::parseShard(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const experiment::BatchError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("--shard ") + bad), std::string::npos) << e.what();
    }
  }
  try {
    experiment::parseShard("3/2");
  } catch (const experiment::BatchError& e) {
    EXPECT_NE(std::string(e.what()).find("0..1"), std::string::npos) << e.what();
  }
}

TEST(BatchShard, ShardsPartitionTheTrials) {
  for (int n = 1; n <= 40; ++n)
    for (int k = 1; k <= n; ++k) {
      int next = 0;
      for (int i = 0; i < k; ++i) {
        const experiment::TrialRange r = experiment::shardTrials(n, {i, k});
        ASSERT_EQ(r.begin, next) << n << " " << i << "/" << k;
        ASSERT_GE(r.size(), n / k);
        ASSERT_LE(r.size(), n / k + 1);
        next = r.end;
      }
      ASSERT_EQ(next, n);
    }
  EXPECT_EQ(experiment::trialSeed(100, 7), 107u);
}

TEST(BatchHistogram, PercentilesWithinABinAndMergeable) {
  std::mt19937_64 rng(11);
  std::lognormal_distribution<double> dist(0.0, 1.0);
  std::vector<double> values;
  experiment::LogHistogram a = experiment::LogHistogram::forces(), b = experiment::LogHistogram::forces(),
                    all = experiment::LogHistogram::forces();
  for (int i = 0; i < 20000; ++i) {
    const double v = i % 5 == 0 ? 0.0 : dist(rng);
    values.push_back(v);
    (i % 2 == 0 ? a : b).add(v);
    all.add(v);
  }
  a.merge(b);
  EXPECT_EQ(a.bins(), all.bins());
  EXPECT_EQ(a.count(), 20000);
  EXPECT_EQ(a.countBelowLo(), 4000);
  for (const double p : {10.0, 50.0, 90.0, 99.0}) {
    const double exact = io::percentile(values, p);
    if (exact == 0.0) EXPECT_EQ(a.percentile(p), 0.0);
    else EXPECT_NEAR(a.percentile(p) / exact, 1.0, 0.06) << p;
  }
  experiment::LogHistogram back = experiment::LogHistogram::forces();
  for (std::size_t bin = 0; bin < a.bins().size(); ++bin) back.addToBin(static_cast<long long>(bin), a.bins()[bin]);
  EXPECT_EQ(back.bins(), a.bins());
  EXPECT_THROW(back.addToBin(-1, 1), experiment::BatchError);
  EXPECT_THROW(back.addToBin(100000, 1), experiment::BatchError);
  EXPECT_THROW(back.addToBin(3, -1), experiment::BatchError);
  // Bin edges: bin 0 is [0, lo), bin b is [lo·10^{(b−1)/m}, lo·10^{b/m}), the last is [lo·10^decades, inf).
  EXPECT_EQ(back.binLo(0), 0.0);
  EXPECT_DOUBLE_EQ(back.binHi(0), 1e-4);
  EXPECT_DOUBLE_EQ(back.binLo(41), 1e-3);
  EXPECT_DOUBLE_EQ(back.binHi(40), 1e-3);
  EXPECT_DOUBLE_EQ(back.binLo(back.bins().size() - 1), 1e2);
  EXPECT_TRUE(std::isinf(back.binHi(back.bins().size() - 1)));
  EXPECT_THROW(back.merge(experiment::LogHistogram::planTimes()), experiment::BatchError);
  back.add(1e9);  // overflow bin
  EXPECT_EQ(back.percentile(100), 100.0);
}

TEST(BatchLibrary, WriteReadRoundTripsExactly) {
  experiment::BatchSpec spec;
  spec.params = config::loadParams(testConfig().string());
  spec.config_text = slurp(testConfig());
  spec.meta.config_path = testConfig().string();
  spec.meta.trials = 2;
  spec.meta.seed = 20;
  spec.meta.planner = "direct";  // fast: one rollout per plan
  spec.jobs = 2;
  int calls = 0;
  const experiment::BatchResult b = experiment::runBatch(spec, [&calls](const experiment::BatchProgress& p) {
    ++calls;
    EXPECT_EQ(p.total, 2);
    EXPECT_EQ(p.done, calls);
  });
  EXPECT_EQ(calls, 2);
  ASSERT_EQ(b.trials.size(), 2u);
  EXPECT_EQ(b.trials[1].trial, 1);
  EXPECT_EQ(b.trials[1].summary.seed, 21u);
  EXPECT_EQ(b.trials[1].summary.scenario, "random seed 21");
  EXPECT_FALSE(b.trials[0].trajectory.empty());
  EXPECT_GT(b.trials[0].force.count(), 0);
  EXPECT_EQ(b.trials[0].force.count(), b.trials[0].summary.steps);

  const fs::path dir = tmp("roundtrip");
  fs::remove_all(dir);
  experiment::writeBatch(dir, b);
  const experiment::BatchResult r = experiment::readBatch(dir);
  EXPECT_EQ(experiment::trialsCsv(r.trials), slurp(dir / "trials.csv"));
  EXPECT_EQ(experiment::histogramsCsv(r.trials), slurp(dir / "histograms.csv"));
  EXPECT_EQ(experiment::trajectoriesCsv(r.trials), slurp(dir / "trajectories.csv"));
  EXPECT_EQ(experiment::batchSummaryJson(r), slurp(dir / "summary.json"));
  EXPECT_EQ(r.meta.config_hash, experiment::configHash(spec.params));

  // An edited config copy no longer matches the hash the results were made with.
  std::ofstream(dir / "config.yaml", std::ios::app) << "\nguidance:\n  k: 4.0\n";
  EXPECT_THROW(experiment::readBatch(dir), experiment::BatchError);
}

namespace {

experiment::BatchSpec smallSpec(int trials, std::uint64_t seed) {
  experiment::BatchSpec spec;
  spec.params = config::loadParams(testConfig().string());
  spec.config_text = slurp(testConfig());
  spec.meta.config_path = testConfig().string();
  spec.meta.trials = trials;
  spec.meta.seed = seed;
  spec.meta.planner = "direct";
  spec.jobs = 2;
  return spec;
}

}  // namespace

// A trial that throws is a row with outcome `error` and its message; every other trial completes.
TEST(BatchLibrary, ATrialThatThrowsIsAnErrorRowAndTheRestComplete) {
  experiment::BatchSpec spec = smallSpec(6, 30);
  spec.run_trial = [](const experiment::BatchSpec& s, int trial) {
    if (trial == 2) throw std::runtime_error("the plant blew up,\nbadly");
    return experiment::runTrial(s, trial);
  };
  const fs::path dir = tmp("errors");
  const experiment::BatchResult b = experiment::runBatchToDir(dir, spec, experiment::Resume::Fresh);
  ASSERT_TRUE(b.complete);
  ASSERT_EQ(b.trials.size(), 6u);
  EXPECT_EQ(b.trials[2].summary.outcome, io::Outcome::Error);
  EXPECT_EQ(b.trials[2].error, "the plant blew up, badly");
  EXPECT_EQ(b.trials[2].summary.seed, 32u);
  for (const int i : {0, 1, 3, 4, 5}) EXPECT_NE(b.trials[static_cast<std::size_t>(i)].summary.outcome, io::Outcome::Error);
  const experiment::BatchAggregate a = experiment::aggregate(b);
  EXPECT_EQ(a.errors, 1);
  EXPECT_FALSE(a.passed);
  const experiment::BatchResult r = experiment::readBatch(dir);
  EXPECT_EQ(r.trials[2].summary.outcome, io::Outcome::Error);
  EXPECT_EQ(r.trials[2].error, "the plant blew up, badly");
  const json j = json::parse(slurp(dir / "summary.json"));
  EXPECT_TRUE(j["complete"].get<bool>());
  ASSERT_EQ(j["errors"].size(), 1u);
  EXPECT_EQ(j["errors"][0]["trial"], 2);
  EXPECT_EQ(j["trial_errors"], 1);
}

// Stopped after a few trials and cut mid-row (a kill during a write), a resumed batch keeps every whole row,
// runs only the missing trials, and ends as the uninterrupted run does.
TEST(BatchLibrary, StoppedThenResumedEqualsOneRun) {
  const experiment::BatchSpec spec = smallSpec(12, 40);
  const fs::path whole = tmp("whole"), cut = tmp("cut");
  const experiment::BatchResult one = experiment::runBatchToDir(whole, spec, experiment::Resume::Fresh);
  ASSERT_TRUE(one.complete);

  std::atomic<int> stop{0};
  experiment::BatchSpec slow = spec;
  slow.jobs = 1;
  const experiment::BatchResult part = experiment::runBatchToDir(
      cut, slow, experiment::Resume::Fresh, [&stop](const experiment::BatchProgress& p) { if (p.done >= 5) stop = 1; }, &stop);
  EXPECT_FALSE(part.complete);
  ASSERT_EQ(part.trials.size(), 5u);
  EXPECT_THROW(experiment::readBatch(cut), experiment::BatchError);  // unfinished: not for merge or report
  EXPECT_FALSE(json::parse(slurp(cut / "summary.json"))["complete"].get<bool>());
  std::ofstream(cut / "trials.csv", std::ios::app) << "5,45,random seed 45,reached_go";  // a row cut short
  std::ofstream(cut / "trajectories.csv", std::ios::app) << "5,0,1.5,0.2,0.1\n5,0.05,1.5";

  experiment::BatchSpec other = spec;
  other.meta.seed = 41;
  EXPECT_THROW(experiment::runBatchToDir(cut, other, experiment::Resume::Same), experiment::BatchError);  // another sweep's folder

  int ran = 0;
  const experiment::BatchResult resumed =
      experiment::runBatchToDir(cut, spec, experiment::Resume::Same, [&ran](const experiment::BatchProgress&) { ++ran; });
  ASSERT_TRUE(resumed.complete);
  EXPECT_EQ(resumed.resumed, 5);
  EXPECT_EQ(ran, 7);
  EXPECT_EQ(deterministicTrials(cut), deterministicTrials(whole));
  EXPECT_EQ(slurp(cut / "trajectories.csv"), slurp(whole / "trajectories.csv"));
  const experiment::BatchResult back = experiment::readBatch(cut);
  EXPECT_EQ(back.resumed, 5);
  for (std::size_t i = 0; i < back.trials.size(); ++i) EXPECT_EQ(back.trials[i].force.bins(), one.trials[i].force.bins());

  // A complete folder is left as it is.
  const std::string before = slurp(cut / "summary.json");
  const experiment::BatchResult again = experiment::runBatchToDir(cut, spec, experiment::Resume::Same, [&ran](const experiment::BatchProgress&) { ++ran; });
  EXPECT_TRUE(again.complete);
  EXPECT_EQ(ran, 7);
  EXPECT_EQ(slurp(cut / "summary.json"), before);
}

TEST(BatchLibrary, ProtocolIsRecordedAndMergeRefusesToMixIt) {
  auto shard = [](const std::string& protocol, int index) {
    experiment::BatchSpec spec;
    spec.params = config::loadParams(testConfig().string());
    spec.params.protocol = core::protocolPreset(protocol);
    spec.config_text = config::dumpParams(spec.params);
    spec.meta.config_path = testConfig().string();
    spec.meta.overrides = "--protocol " + protocol;
    spec.meta.trials = 2;
    spec.meta.shard = {index, 2};
    spec.meta.planner = "direct";
    return experiment::runBatch(spec);
  };
  const experiment::BatchResult paper = shard("paper", 0), wide = shard("wide", 1);
  EXPECT_EQ(paper.meta.protocol, "paper");
  EXPECT_EQ(wide.meta.protocol, "wide");
  EXPECT_NE(experiment::replayCommand(wide.meta, wide.trials[0]).find("--protocol wide --seed 1"), std::string::npos);
  const fs::path dir = tmp("wide");
  fs::remove_all(dir);
  experiment::writeBatch(dir, wide);
  EXPECT_EQ(experiment::readBatch(dir).meta.protocol, "wide");
  try {
    experiment::mergeBatches({paper, wide}, {"paper-0", "wide-1"});
    FAIL() << "merged two protocols";
  } catch (const experiment::BatchError& e) {
    EXPECT_NE(std::string(e.what()).find("protocol wide"), std::string::npos) << e.what();
  }
}

#ifdef CONAV_WITH_MUJOCO
TEST(BatchLibrary, MujocoTrialsDoNotDependOnJobs) {
  // One MuJoCo model and data per plant: trials on two threads give the single-thread results.
  experiment::BatchSpec spec;
  spec.params = config::loadParams(testConfig().string());
  spec.meta.plant = "mujoco";
  spec.meta.planner = "direct";
  spec.meta.trials = 3;
  spec.meta.seed = 7;
  spec.jobs = 1;
  const experiment::BatchResult one = experiment::runBatch(spec);
  spec.jobs = 3;
  const experiment::BatchResult three = experiment::runBatch(spec);
  auto strip = [](std::vector<experiment::TrialResult> trials) {
    for (auto& t : trials) {
      t.summary.wall_s = t.plan_time_median_s = t.plan_time_p99_s = t.plan_time_max_s = 0.0;
      t.plan_time = experiment::LogHistogram::planTimes();
    }
    return experiment::trialsCsv(trials) + experiment::histogramsCsv(trials) + experiment::trajectoriesCsv(trials);
  };
  EXPECT_EQ(strip(one.trials), strip(three.trials));
  EXPECT_EQ(one.trials[0].summary.plant, "mujoco");
}
#endif

TEST(BatchLibrary, SpecChecksNameTheOption) {
  experiment::BatchSpec spec;
  spec.meta.trials = 0;
  try {
    experiment::checkBatchSpec(spec);
    ADD_FAILURE();
  } catch (const experiment::BatchError& e) {
    EXPECT_NE(std::string(e.what()).find("--trials 0"), std::string::npos) << e.what();
  }
  spec.meta.trials = 2;
  spec.meta.shard = {1, 3};
  EXPECT_THROW(experiment::checkBatchSpec(spec), experiment::BatchError);  // more shards than trials
  spec.meta.shard = {0, 1};
  spec.meta.condition = "half";
  EXPECT_THROW(experiment::checkBatchSpec(spec), experiment::BatchError);
}

// ---- the command line -------------------------------------------------------------

static void checkResultsDoNotDependOnJobs() {
  EXPECT_EQ(deterministicTrials(tmp("j1")), deterministicTrials(tmp("j2")));
  EXPECT_EQ(deterministicHistograms(tmp("j1")), deterministicHistograms(tmp("j2")));
  EXPECT_EQ(slurp(tmp("j1") / "trajectories.csv"), slurp(tmp("j2") / "trajectories.csv"));
  EXPECT_EQ(deterministicSummary(tmp("j1")), deterministicSummary(tmp("j2")));
  const json j = json::parse(slurp(tmp("j2") / "summary.json"));
  EXPECT_EQ(j["trials"], kTrials);
  EXPECT_EQ(j["run"]["jobs"], 2);
  EXPECT_EQ(j["run"]["seed"], 3);
  for (const char* key : {"reached_goal", "collisions", "min_obstacle_distance", "max_final_goal_distance",
                          "mean_time_to_goal", "plan_failures", "replan_time_s", "force", "proposition3_bound",
                          "acceptance"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["replan_time_s"].contains("p99"));
  EXPECT_TRUE(j["force"].contains("p99"));
  EXPECT_NEAR(j["proposition3_bound"].get<double>(), 0.4 - std::log(4.0 / 3.0), 1e-12);
}

static void checkMergedShardsEqualOneRun() {
  const fs::path merged = tmp("merged");
  fs::remove_all(merged);
  // Any order of the shard directories.
  const Result r = run("merge " + tmp("s2").string() + " " + tmp("s0").string() + " " + tmp("s1").string() +
                       " --out " + merged.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(deterministicTrials(merged), deterministicTrials(tmp("j2")));
  EXPECT_EQ(deterministicHistograms(merged), deterministicHistograms(tmp("j2")));
  EXPECT_EQ(slurp(merged / "trajectories.csv"), slurp(tmp("j2") / "trajectories.csv"));
  EXPECT_EQ(deterministicSummary(merged), deterministicSummary(tmp("j2")));
  EXPECT_EQ(slurp(merged / "config.yaml"), slurp(tmp("j2") / "config.yaml"));
  // The shards' rows are the single run's rows.
  const json s1 = json::parse(slurp(tmp("s1") / "summary.json"));
  EXPECT_EQ(s1["run"]["shard"], "1/3");
  EXPECT_EQ(s1["trials"], 1);
}

static void checkMergeRefusesOverlapsGapsAndOtherSweeps() {
  const std::string out = " --out " + tmp("bad_merge").string();
  Result r = run("merge " + tmp("s0").string() + " " + tmp("s1").string() + " " + tmp("s2").string() + " " +
                 tmp("s1").string() + out);
  test::expectRefused(r, "overlapping");

  r = run("merge " + tmp("j2").string() + " " + tmp("s0").string() + out);
  test::expectRefused(r, "overlapping");

  r = run("merge " + tmp("s0").string() + " " + tmp("s2").string() + out);
  test::expectRefused(r, "missing trial 1 ");

  r = run("merge " + tmp("s0").string() + " " + tmp("none").string() + " " + tmp("s2").string() + out);
  test::expectRefused(r, "condition");

  r = run("merge " + tmp("s0").string() + " " + tmp("s1").string() + " " + tmp("s2").string() + " --out " +
          tmp("s1").string());
  test::expectRefused(r, "one of the inputs");

  r = run("merge " + testing::TempDir() + out);
  test::expectRefused(r, "summary.json", tmp("bad_merge") / "summary.json");
}

static void checkARowReplaysWithConavRun() {
  std::istringstream rows(slurp(tmp("j2") / "trials.csv"));
  std::string header, row;
  std::getline(rows, header);
  std::getline(rows, row);
  std::getline(rows, row);  // trial 1
  std::vector<std::string> f;
  std::stringstream ss(row);
  for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
  ASSERT_GE(f.size(), 14u);
  EXPECT_EQ(f[0], "1");
  EXPECT_EQ(f[1], "4");  // --seed 3: trial 1 has seed 4
  const fs::path out = tmp("replay");
  fs::remove_all(out);
  const Result r = run("run --config " + (tmp("j2") / "config.yaml").string() + " --seed " + f[1] + " --out " +
                       out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const json s = json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(s["scenario"], f[2]);
  EXPECT_EQ(s["outcome"], f[3]);
  EXPECT_EQ(s["min_obstacle_distance"].get<double>(), std::stod(f[6]));
  EXPECT_EQ(s["min_clearance"].get<double>(), std::stod(f[7]));
  EXPECT_EQ(s["final_goal_distance"].get<double>(), std::stod(f[8]));
  EXPECT_EQ(s["duration_s"].get<double>(), std::stod(f[9]));
  EXPECT_EQ(s["steps"].get<long long>(), std::stoll(f[10]));
  EXPECT_EQ(s["plans"].get<int>(), std::stoi(f[11]));
  EXPECT_EQ(s["plan_failures"].get<int>(), std::stoi(f[12]));
  EXPECT_EQ(s["max_force"].get<double>(), std::stod(f[13]));
}

static void checkReportWritesMarkdownAndPlots() {
  const fs::path out = tmp("report");
  fs::remove_all(out);
  const Result r = run("report " + tmp("j2").string() + " " + tmp("none").string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string md = slurp(out / "report.md");
  EXPECT_NE(md.find("| kinematic | pilot | proposed | 4 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| kinematic | pilot | none | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("Prop. 3"), std::string::npos);
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().extension() == ".png") {
      ++pngs;
      EXPECT_EQ(slurp(e.path()).substr(1, 3), "PNG") << e.path();
      EXPECT_NE(md.find(e.path().filename().string()), std::string::npos) << e.path();
      fs::path pdf = e.path();
      pdf.replace_extension(".pdf");  // every figure also as a PDF
      EXPECT_EQ(slurp(pdf).substr(0, 5), "%PDF-") << pdf;
    }
  EXPECT_EQ(pngs, 6);  // outcome bars, 2 histograms, 2 montages, 1 side-by-side comparison

  const Result several = run("report " + tmp("j2").string() + " " + tmp("none").string());
  test::expectRefused(several, "--out");
}

// One test, so that the sweeps run once however ctest schedules the tests.
TEST(BatchCli, JobsShardsMergeReplayAndReport) {
  runSweeps();
  if (HasFatalFailure()) return;
  {
    SCOPED_TRACE("ResultsDoNotDependOnJobs");
    checkResultsDoNotDependOnJobs();
  }
  {
    SCOPED_TRACE("MergedShardsEqualOneRun");
    checkMergedShardsEqualOneRun();
  }
  {
    SCOPED_TRACE("MergeRefusesOverlapsGapsAndOtherSweeps");
    checkMergeRefusesOverlapsGapsAndOtherSweeps();
  }
  {
    SCOPED_TRACE("ARowReplaysWithConavRun");
    checkARowReplaysWithConavRun();
  }
  {
    SCOPED_TRACE("ReportWritesMarkdownAndPlots");
    checkReportWritesMarkdownAndPlots();
  }
}

TEST(BatchCli, BadInputExits2WithAClearMessage) {
  const std::string base = "batch --config " + testConfig().string() + " -q ";
  const fs::path out = tmp("bad");
  const struct {
    std::string args, named;  // a command line, and what its message must name
  } bad[] = {
      {base + "--trials 4 --shard 3/2 --out " + out.string(), "--shard 3/2"},
      {base + "--trials 0 --out " + out.string(), "--trials 0"},
      {base + "--trials 2 --shard 2/3 --out " + out.string(), "--shard 2/3"},
      {base + "--trials 2 --out /proc/conav-no", "/proc/conav-no"},
      {base + "--trials 2 --condition half --out " + out.string(), "half"},
      {"batch --config /nonexistent.yaml --trials 2 --out " + out.string(), "/nonexistent.yaml"},
      {"report " + out.string() + "-missing", ""},
      {base + "--trials 2 --protocol narrow --out " + out.string(), "unknown protocol 'narrow'"},
      {base + "--trials 2 --set guidance.k=1 --out " + out.string(), "guidance.k = 1"},
  };
  for (const auto& b : bad) {
    const Result r = run(b.args);
    EXPECT_EQ(r.code, 2) << b.args << "\n" << r.output;
    EXPECT_NE(r.output.find(b.named), std::string::npos) << b.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out / "summary.json")) << b.args;
  }
}

TEST(BatchCli, ProtocolAndSetGoIntoTheRecordAndTheReplays) {
  const fs::path out = tmp("overrides");
  fs::remove_all(out);
  const Result r = run("batch --config " + testConfig().string() +
                       " -q --trials 2 --planner direct --protocol wide --set guidance.k=4 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const json j = json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(j["run"]["protocol"], "wide");
  EXPECT_EQ(j["run"]["overrides"], "--protocol wide --set guidance.k=4");
  // config.yaml is the parameters as run.
  const core::Params p = config::parseParams(slurp(out / "config.yaml"));
  EXPECT_DOUBLE_EQ(p.guidance.k, 4.0);
  EXPECT_DOUBLE_EQ(p.protocol.max_radius, 1.0);
  EXPECT_EQ(j["run"]["config_hash"], experiment::configHash(p));
  // A trial replays with conav run from the line the batch gives.
  const experiment::BatchResult b = experiment::readBatch(out);
  std::string replay = experiment::replayCommand(b.meta, b.trials[1]);
  replay = replay.substr(replay.find(' ') + 1);  // without the program name
  replay = replay.substr(0, replay.find(" --out ")) + " --out " + tmp("overrides-replay").string();
  const Result again = run(replay);
  ASSERT_EQ(again.code, 0) << again.output;
  const json s = json::parse(slurp(tmp("overrides-replay") / "summary.json"));
  EXPECT_EQ(s["protocol"], "wide");
  EXPECT_EQ(s["steps"].get<long long>(), b.trials[1].summary.steps);
  EXPECT_DOUBLE_EQ(s["min_obstacle_distance"].get<double>(), b.trials[1].summary.min_obstacle_distance);
}

// A batch over the user's own scene files: trial i runs file i / K with planner seed S + i, the batch keeps
// the scenes it ran (scenarios.json), and `conav report` draws them from the batch alone.
TEST(BatchCli, ScenarioFilesWithRepeatsAndAReportFromTheBatchAlone) {
  const fs::path scenes = tmp("scenes");
  fs::create_directories(scenes);
  for (const auto& e : fs::directory_iterator(CONAV_SOURCE_DIR "/tests/sim/scenarios"))
    fs::copy_file(e.path(), scenes / e.path().filename(), fs::copy_options::overwrite_existing);
  const fs::path out = tmp("scenes-batch");
  auto r = run("batch --config " CONAV_SOURCE_DIR "/configs/paper.yaml --scenarios " + scenes.string() +
               " --repeats 3 --seed 5 -q --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const experiment::BatchResult b = experiment::readBatch(out);
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(scenes)) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(b.trials.size(), files.size() * 3);
  EXPECT_EQ(b.meta.scenarios, files);
  EXPECT_EQ(b.meta.repeats, 3);
  ASSERT_EQ(b.scenes.size(), files.size());
  for (const auto& t : b.trials) {
    EXPECT_EQ(t.summary.scenario, files[static_cast<std::size_t>(t.trial / 3)]) << t.trial;
    EXPECT_EQ(t.summary.seed, 5u + static_cast<std::uint64_t>(t.trial));
    const io::Scenario own = io::loadScenario(t.summary.scenario, b.params);
    const io::Scenario kept = experiment::trialScenario(b, t);
    ASSERT_EQ(kept.obstacles.size(), own.obstacles.size());
    EXPECT_EQ(kept.start.x, own.start.x);
    EXPECT_EQ(kept.obstacles[0].radius, own.obstacles[0].radius);
  }
  EXPECT_NE(experiment::replayCommand(b.meta, b.trials[4]).find("--scenario " + files[1] + " --seed 9"), std::string::npos);
  // Three planner seeds of one scene: the same scene, not (in general) the same run.
  EXPECT_EQ(b.trials[0].summary.scenario, b.trials[2].summary.scenario);

  // The sweep's identity is the scenes' contents, not only their paths: an edited file is another sweep.
  const std::string resume = "batch --config " CONAV_SOURCE_DIR "/configs/paper.yaml --scenarios " + scenes.string() +
                             " --repeats 3 --seed 5 -q --resume --out " + out.string();
  r = run(resume);
  EXPECT_EQ(r.code, 0) << r.output;  // complete: nothing to do
  {
    std::string text = slurp(files[0]);
    std::ofstream(files[0]) << text << "\n";  // the same scene, written differently
  }
  r = run(resume);
  EXPECT_EQ(r.code, 0) << r.output;
  io::Scenario edited = io::loadScenario(files[0], b.params);
  edited.start.x += 0.01;
  std::ofstream(files[0]) << io::dumpScenario(edited);
  r = run(resume);
  test::expectRefused(r, "scenario contents");

  fs::remove_all(scenes);  // the report needs nothing but the batch
  r = run("report " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "report.md"));
  EXPECT_GT(fs::file_size(out / "montage-kinematic_proposed.png"), 1000u);

  r = run("batch --config " CONAV_SOURCE_DIR "/configs/paper.yaml --scenarios " + scenes.string() + " -q --out " +
          tmp("gone").string());
  test::expectRefused(r, "no such file or folder");
  r = run("batch --config " CONAV_SOURCE_DIR "/configs/paper.yaml --scenarios " CONAV_SOURCE_DIR
          "/tests/sim/scenarios --trials 5 -q --out " + tmp("both").string());
  test::expectRefused(r, "--trials with --scenarios");
}

// docs/outputs.md documents every column of every CSV conav writes, and the folders carry their format
// version in summary.json.
TEST(Outputs, EveryColumnIsInTheOutputsDoc) {
  const std::string doc = slurp(CONAV_SOURCE_DIR "/docs/outputs.md");
  auto header = [](const std::string& csv) { return csv.substr(0, csv.find('\n')); };
  const std::vector<std::pair<std::string, std::string>> files = {
      {"log.csv", std::string(io::logCsvHeader()) + ",force_updated,sensed_x,sensed_y,sensed_theta" +
                      io::logCommandColumns()},
      {"plans.csv", io::plansCsvHeader()},
      {"paths.csv", io::pathsCsvHeader()},
      {"trials.csv", header(experiment::trialsCsv({}))},
      {"histograms.csv", header(experiment::histogramsCsv({}))},
      {"trajectories.csv", header(experiment::trajectoriesCsv({}))}};
  for (const auto& [file, columns] : files) {
    EXPECT_NE(doc.find("`" + file + "`"), std::string::npos) << file;
    std::istringstream in(columns);
    for (std::string c; std::getline(in, c, ',');)
      EXPECT_NE(doc.find("`" + c + "`"), std::string::npos) << file << " column " << c << " is not in docs/outputs.md";
  }
  EXPECT_NE(doc.find("| 2 |"), std::string::npos);
  EXPECT_EQ(io::kRunFormatVersion, 2);  // the table in docs/outputs.md says which version each folder has
  EXPECT_EQ(experiment::kBatchFormatVersion, 2);
}

TEST(Outputs, ReadersRefuseAFolderOfAnotherFormat) {
  experiment::BatchSpec spec;
  spec.params = config::loadParams(testConfig().string());
  spec.config_text = config::dumpParams(spec.params);
  spec.meta.trials = 1;
  spec.jobs = 1;
  const fs::path dir = tmp("format");
  fs::remove_all(dir);
  experiment::writeBatch(dir, experiment::runBatch(spec));
  EXPECT_NO_THROW(experiment::readBatch(dir));
  json j = json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(j["format_version"], experiment::kBatchFormatVersion);
  j["format_version"] = 1;
  std::ofstream(dir / "summary.json") << j.dump(2);
  try {
    experiment::readBatch(dir);
    FAIL() << "a folder of format 1 was read";
  } catch (const experiment::BatchError& e) {
    EXPECT_NE(std::string(e.what()).find("format_version 1"), std::string::npos) << e.what();
  }
  j.erase("format_version");
  std::ofstream(dir / "summary.json") << j.dump(2);
  EXPECT_THROW(experiment::readBatch(dir), experiment::BatchError);
}

// Random goal switches (protocol.goal_switch_*) travel with the batch: scenarios.json keeps each scene's switch,
// trials.csv counts it, and the kept scene is the one the protocol draws for the seed.
TEST(BatchCli, GoalSwitchesAreKeptWithTheScenes) {
  const fs::path out = tmp("switch-batch");
  const auto r = run("batch --config " CONAV_SOURCE_DIR "/configs/paper.yaml --trials 3 --seed 40 -q "
                     "--set protocol.goal_switch_probability=1 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const experiment::BatchResult b = experiment::readBatch(out);
  ASSERT_EQ(b.trials.size(), 3u);
  for (const auto& t : b.trials) {
    const io::Scenario drawn = io::randomScenario(t.summary.seed, b.params);
    const io::Scenario kept = experiment::trialScenario(b, t);
    ASSERT_EQ(drawn.switches.size(), 1u);
    ASSERT_EQ(kept.switches.size(), 1u) << t.trial;
    EXPECT_EQ(kept.switches[0].at, drawn.switches[0].at);
    EXPECT_EQ(kept.switches[0].goal.x, drawn.switches[0].goal.x);
    EXPECT_EQ(t.summary.metrics.goal_switches, 1.0);
  }
}

// A scene with movers: scenarios.json keeps their motion, so the report draws them where they were.
TEST(BatchCli, ScenarioFileMoversAreKeptInTheBatch) {
  const fs::path out = tmp("movers-batch");
  auto r = run("batch --config " CONAV_SOURCE_DIR "/configs/paper.yaml --scenarios " CONAV_SOURCE_DIR
               "/configs/scenarios/person_crossing.yaml -q --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const experiment::BatchResult b = experiment::readBatch(out);
  ASSERT_EQ(b.trials.size(), 1u);
  const io::Scenario kept = experiment::trialScenario(b, b.trials[0]);
  ASSERT_EQ(kept.motions.size(), 4u);
  EXPECT_FALSE(kept.motions[0].moves());
  EXPECT_EQ(kept.motions[2].velocity, core::Vec2(0.0, 0.6));
  ASSERT_EQ(kept.motions[3].waypoints.size(), 2u);
  EXPECT_EQ(kept.motions[3].waypoints[1].t, 4.0);
  EXPECT_EQ(kept.motions[3].waypoints[1].position, core::Vec2(1.2, 0.6));
}
