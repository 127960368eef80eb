// The conav command line: exit codes and messages, as a user sees them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/conav_cli.hpp"

namespace fs = std::filesystem;

namespace {

using Result = conav::test::CliResult;

Result run(const std::string& args) { return conav::test::runConav(CONAV_EXE, args); }

fs::path writeTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::path(testing::TempDir()) / name;
  std::ofstream(p) << text;
  return p;
}

const std::string kPaper = CONAV_SOURCE_DIR "/configs/paper.yaml";

}  // namespace

TEST(Cli, ValidateAcceptsPaperConfig) {
  const Result r = run("validate --config " + kPaper);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("valid"), std::string::npos);
}

TEST(Cli, ValidateRejectsBadConfigWithExit2) {
  const fs::path bad = writeTemp("bad.yaml", "guidance:\n  k: 1.0\n  c_act: 0.1\n");
  const Result r = run("validate --config " + bad.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("guidance.k = 1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("guidance.c_act = 0.1"), std::string::npos) << r.output;
}

TEST(Cli, RunWritesTheThreeFiles) {
  const fs::path out = fs::path(testing::TempDir()) / "conav_cli_run";
  fs::remove_all(out);
  const Result r = run("run --config " + kPaper + " --seed 4 --plant kinematic --operator pilot --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "log.csv"));
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "scenario.yaml"));
  // The scenario as run, with the run's seed, replays to the same log.
  const fs::path again = fs::path(testing::TempDir()) / "conav_cli_rerun";
  fs::remove_all(again);
  const Result r2 = run("run --config " + kPaper + " --seed 4 --scenario " + (out / "scenario.yaml").string() +
                        " --out " + again.string());
  EXPECT_EQ(r2.code, 0) << r2.output;
  std::ifstream a(out / "log.csv"), b(again / "log.csv");
  const std::string la((std::istreambuf_iterator<char>(a)), {}), lb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(la, lb);
}

TEST(Cli, RunRejectsBadScenario) {
  const fs::path bad = writeTemp("bad_scenario.yaml", "start: [0, 0, 0]\ngoal: [1, 1, 0]\nobstacles: [{x: 0, y: 0, radius: 0.5}]\n");
  const Result r = run("run --config " + kPaper + " --scenario " + bad.string() + " --out " +
                       (fs::path(testing::TempDir()) / "conav_cli_bad").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("start is"), std::string::npos) << r.output;
}

TEST(Cli, RunRejectsUnwritableOutput) {
  const Result r = run("run --config " + kPaper + " --seed 1 --out /proc/conav-no");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("/proc/conav-no"), std::string::npos) << r.output;
}

TEST(Cli, RunNeedsAScenario) {
  const Result r = run("run --config " + kPaper + " --out /tmp/x");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--scenario"), std::string::npos);
}

TEST(Cli, RunsTheMujocoPlantWithTheStylus) {
  const fs::path cfg = writeTemp("short.yaml", "sim:\n  timeout: 0.5\n");
  const fs::path out = fs::path(testing::TempDir()) / "conav_cli_mujoco";
  fs::remove_all(out);
  const Result r = run("run --config " + cfg.string() + " --scenario " CONAV_SOURCE_DIR
                       "/configs/scenarios/showcase_gap.yaml --plant mujoco --operator stylus --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.output;
  std::ifstream in(out / "summary.json");
  const std::string summary((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(summary.find("\"plant\": \"mujoco\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"operator\": \"stylus\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"outcome\": \"timeout\""), std::string::npos) << summary;
}

TEST(Cli, UnknownOptionValuesAreBadInput) {
  const Result r = run("run --config " + kPaper + " --seed 1 --plant bogus --out /tmp/x");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bogus"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("mujoco"), std::string::npos) << "the message should list the accepted values: " << r.output;
}

TEST(Cli, BenchSimSplitsThePlannersTimeFromThePlantAndForceLoop) {
  const Result r = run("bench sim --config " + kPaper + " --scenario " CONAV_SOURCE_DIR
                       "/configs/scenarios/showcase_gap.yaml --repetitions 1 --json");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  ASSERT_EQ(j.at("results").size(), 3u) << r.output;
  for (const auto& res : j.at("results")) {
    SCOPED_TRACE(res.dump());
    EXPECT_EQ(res.at("outcome"), "reached_goal");
    const double rtf = res.at("rtf_median"), without = res.at("rtf_without_planner_median");
    const double per_s = res.at("planner_ms_per_sim_s_median");
    EXPECT_GT(rtf, 0.0);
    EXPECT_GT(per_s, 0.0);
    // One episode: wall / sim = (wall − planner) / sim + planner / sim.
    EXPECT_NEAR(1.0 / rtf, 1.0 / without + 1e-3 * per_s, 1e-9 + 1e-6 / rtf);
  }
}

TEST(Cli, BenchPlannerReportsBothPlannersAtTheChosenLookAhead) {
  // A tiny problem set: the point is the command's contract, not its timings.
  const Result r = run("bench planner --config " + kPaper +
                       " --problems 3 --t-ahead 1 --budget-ms 2 --baseline-budget-s 0.01 --json");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("\"t_ahead_s\": 1.0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"problems\": 3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("nh_rrt_star_where_baseline_found"), std::string::npos) << r.output;

  const Result bad = run("bench planner --config " + kPaper + " --t-ahead -1");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("--t-ahead -1"), std::string::npos) << bad.output;
}
