// `conav batch` interrupted as a long sweep on a shared machine is: SIGINT (Ctrl-C), SIGTERM (a scheduler's
// pre-emption), SIGKILL (an OOM kill); each time `--resume` completes it to what one uninterrupted run gives,
// recomputing nothing but the trials that were running. The signal comes after a fixed number of finished
// trials (CONAV_TEST_SIGNAL_AFTER), not after a delay, so every count below holds on any machine.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/files.hpp"

using nlohmann::json;
namespace fs = std::filesystem;
using conav::test::deterministicTrials;
using conav::test::slurp;

namespace {


fs::path tmp(const std::string& name) { return conav::test::scratch("conav_checkpoint", name); }

/// Exit status of `command` (through the shell), -1 if it did not exit.
int shell(const std::string& command) {
  const int s = std::system(command.c_str());
  return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
}

constexpr int kTrials = 400;
constexpr int kJobs = 2;
constexpr int kSignalAfter = 50;  ///< finished trials before the signal
const std::string kBatch = std::string(CONAV_EXE) + " batch --config " CONAV_SOURCE_DIR
                           "/configs/paper.yaml --trials " + std::to_string(kTrials) + " --jobs " +
                           std::to_string(kJobs) + " -q";


/// summary.json without what depends on the wall clock or on the run's history.
json deterministicSummary(const fs::path& dir) {
  json j = json::parse(slurp(dir / "summary.json"));
  for (const char* k : {"timing", "replan_time_s", "resumed_trials"}) j.erase(k);
  j["run"].erase("jobs");
  return j;
}

int rows(const fs::path& file) {
  std::istringstream in(slurp(file));
  std::string line;
  int n = -1;  // the header
  while (std::getline(in, line)) ++n;
  return n;
}

const fs::path& uninterrupted() {
  static const fs::path dir = [] {
    const fs::path d = tmp("whole");
    EXPECT_EQ(shell(kBatch + " --out " + d.string()), 0);
    return d;
  }();
  return dir;
}

void expectInterruptedThenResumed(const std::string& signal, int expected_exit) {
  const fs::path dir = tmp("cut-" + signal);
  const int code = shell("CONAV_TEST_SIGNAL_AFTER='" + signal + " " + std::to_string(kSignalAfter) + "' " + kBatch +
                         " --out " + dir.string() + " 2>" + (dir.string() + ".err"));
  ASSERT_EQ(code, expected_exit) << slurp(dir.string() + ".err");
  const json partial = json::parse(slurp(dir / "summary.json"));
  const int kept = rows(dir / "trials.csv");
  if (signal != "KILL") {
    EXPECT_FALSE(partial["complete"].get<bool>());
    EXPECT_EQ(partial["trials"].get<int>(), kept);  // summary.json over exactly the finished trials
    EXPECT_NE(slurp(dir.string() + ".err").find("--resume"), std::string::npos);
    // A stop lets the trials in flight finish: at most one more per other thread.
    EXPECT_GE(kept, kSignalAfter);
    EXPECT_LE(kept, kSignalAfter + kJobs - 1);
  } else {
    EXPECT_EQ(kept, kSignalAfter);  // killed right after the row of the trial that raised it
  }
  ASSERT_EQ(shell(kBatch + " --resume --out " + dir.string()), 0);
  const json done = json::parse(slurp(dir / "summary.json"));
  EXPECT_TRUE(done["complete"].get<bool>());
  // Nothing but the trials in flight was recomputed: every whole row was kept.
  EXPECT_EQ(done["resumed_trials"].get<int>(), kept);
  std::printf("SIG%s after %d trials: %d of %d trials kept, %d run on --resume\n", signal.c_str(), kSignalAfter, kept,
              kTrials, kTrials - kept);
  EXPECT_EQ(deterministicTrials(dir), deterministicTrials(uninterrupted()));
  EXPECT_EQ(slurp(dir / "trajectories.csv"), slurp(uninterrupted() / "trajectories.csv"));
  EXPECT_EQ(deterministicSummary(dir), deterministicSummary(uninterrupted()));
}

}  // namespace

TEST(BatchCheckpoint, SigintStopsKeepsTheFinishedTrialsAndResumes) { expectInterruptedThenResumed("INT", 130); }
TEST(BatchCheckpoint, SigtermStopsKeepsTheFinishedTrialsAndResumes) { expectInterruptedThenResumed("TERM", 143); }
TEST(BatchCheckpoint, SigkillLosesOnlyTheTrialsInFlight) { expectInterruptedThenResumed("KILL", 128 + 9); }

TEST(BatchCheckpoint, ResumeRefusesAnotherSweepsFolder) {
  const fs::path dir = tmp("other");
  ASSERT_EQ(shell(std::string(CONAV_EXE) + " batch --config " CONAV_SOURCE_DIR "/configs/paper.yaml --trials 4 -q --out " +
                  dir.string()),
            0);
  const std::string err = dir.string() + ".err";
  EXPECT_EQ(shell(std::string(CONAV_EXE) + " batch --config " CONAV_SOURCE_DIR
                  "/configs/paper.yaml --trials 4 --seed 9 -q --resume --out " + dir.string() + " 2>" + err),
            2);
  EXPECT_NE(slurp(err).find("another sweep"), std::string::npos) << slurp(err);
  EXPECT_NE(slurp(err).find("seed 0 in the folder, 9 now"), std::string::npos) << slurp(err);
}
