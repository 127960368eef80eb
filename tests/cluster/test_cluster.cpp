// The cluster plan without a scheduler: Slurm's option formats, the task numbering, the task scripts' commands,
// shard identities, and the exit status of bad --slurm-* input (the real Slurm run is run_slurm_test.sh).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "conav/config/params_yaml.hpp"
#include "conav/experiment/cluster.hpp"
#include "support/conav_cli.hpp"
#include "support/files.hpp"

namespace fs = std::filesystem;
using namespace conav::experiment;

namespace {

const std::string kConfig = CONAV_SOURCE_DIR "/configs/paper.yaml";

ClusterPlan twoCellsThreeShards() {
  ClusterPlan plan;
  plan.kind = "sweep";
  plan.out = "out/s";
  plan.shards = 3;
  plan.jobs = 2;
  plan.conav = "/opt/conav/bin/conav";
  plan.workdir = "/work dir";
  for (const char* name : {"000-a", "001-b"}) {
    ClusterCell c;
    c.name = name;
    c.dir = std::string("out/s/cells/") + name;
    c.spec.params = conav::config::loadParams(kConfig);
    c.spec.meta.config_path = "configs/paper.yaml";
    c.spec.meta.trials = 10;
    c.spec.meta.seed = 5;
    c.sets = {"guidance.k=4"};
    plan.cells.push_back(c);
  }
  return plan;
}

template <class F>
std::string thrown(F&& f) {
  try {
    f();
  } catch (const BatchError& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

}  // namespace

TEST(ClusterOptions, SlurmTimeFormats) {
  for (const char* ok : {"30", "30:00", "2:00:00", "1-12", "1-12:30", "1-12:30:15", "UNLIMITED", "INFINITE"})
    EXPECT_TRUE(isSlurmTime(ok)) << ok;
  for (const char* bad : {"", "1:xx", "2h", "1-", "-5", "1:2:3:4", "1-2:3:4:5", " 30"})
    EXPECT_FALSE(isSlurmTime(bad)) << bad;
}

TEST(ClusterOptions, BadValuesNameTheValueAndTheRule) {
  ClusterOptions o;
  o.backend = "slurm";
  o.throttle_given = true;
  o.throttle = 0;
  EXPECT_NE(thrown([&] { checkClusterOptions(o); }).find("--slurm-throttle 0: must be >= 1"), std::string::npos);
  o.throttle = 3;
  o.time = "2h";
  EXPECT_NE(thrown([&] { checkClusterOptions(o); }).find("--slurm-time 2h: not one of Slurm's time formats"),
            std::string::npos);
  o.time = "2:00:00";
  o.mem = "4 GB";
  EXPECT_NE(thrown([&] { checkClusterOptions(o); }).find("--slurm-mem 4 GB"), std::string::npos);
  o.mem = "4G";
  o.partition = "a;rm -rf";
  EXPECT_NE(thrown([&] { checkClusterOptions(o); }).find("--slurm-partition"), std::string::npos);
  o.partition = "gpu,cpu";
  EXPECT_EQ(thrown([&] { checkClusterOptions(o); }), "(nothing thrown)");
  o.backend = "pbs";
  EXPECT_NE(thrown([&] { checkClusterOptions(o); }).find("--backend pbs"), std::string::npos);
}

TEST(ClusterPlan, TaskNumbersMapToCellAndShard) {
  const ClusterPlan plan = twoCellsThreeShards();
  EXPECT_EQ(plan.tasks(), 6);
  // Task T runs shard T % 3 of cell T / 3.
  EXPECT_EQ(taskCell(plan, 4), 1);
  EXPECT_EQ(taskShard(plan, 4), 1);
  EXPECT_EQ(taskCell(plan, 2), 0);
  EXPECT_EQ(taskShard(plan, 2), 2);
  EXPECT_EQ(shardDir(plan, 1, 2), "out/s/shards/001-b/shard-2");
  const std::vector<std::string> a = taskArguments(plan, 4);
  const std::vector<std::string> want = {"batch", "--config", "configs/paper.yaml", "--set", "guidance.k=4",
                                         "--trials", "10", "--plant", "kinematic", "--operator", "pilot",
                                         "--planner", "nh-rrt", "--condition", "proposed", "--seed", "5",
                                         "--trajectory-period", "0.05", "--shard", "1/3", "--jobs", "2",
                                         "--resume", "--identity", "-q", "--out", "out/s/shards/001-b/shard-1"};
  EXPECT_EQ(a, want);
}

TEST(ClusterPlan, ScriptsQuoteAndNumberTheTasks) {
  EXPECT_EQ(taskRanges({0, 1, 2, 3, 5, 7, 8, 9}), "0-3,5,7-9");
  EXPECT_EQ(taskRanges({4}), "4");
  EXPECT_EQ(shellQuote("out/x-1"), "out/x-1");
  EXPECT_EQ(shellQuote("a b'c"), "'a b'\\''c'");
  const ClusterPlan plan = twoCellsThreeShards();
  const std::string tasks = tasksScript(plan);
  EXPECT_NE(tasks.find("cd \"${CONAV_WORKDIR:-'/work dir'}\""), std::string::npos);
  EXPECT_NE(tasks.find("  5) out=out/s/shards/001-b/shard-2;"), std::string::npos);
  EXPECT_EQ(tasks.find("  6) "), std::string::npos);
  ClusterOptions o;
  o.throttle = 2;
  o.time = "1:00:00";
  const std::string array = arraySbatch(plan, o, {1, 2, 4});
  EXPECT_NE(array.find("#SBATCH --array=1-2,4%2\n"), std::string::npos);
  EXPECT_NE(array.find("#SBATCH --time=1:00:00\n"), std::string::npos);
  EXPECT_NE(array.find("#SBATCH --cpus-per-task=2\n"), std::string::npos);
  const std::string merge = mergeScript(plan);
  EXPECT_NE(merge.find("merge out/s/shards/000-a/shard-0 out/s/shards/000-a/shard-1 out/s/shards/000-a/shard-2 "
                       "--out out/s/cells/000-a"),
            std::string::npos);
}

TEST(ClusterPlan, AShardFolderKeepsItsIdentity) {
  const fs::path dir = conav::test::freshDir("cluster_identity");
  BatchSpec spec = twoCellsThreeShards().cells[0].spec;
  spec.meta.shard = {1, 3};
  claimShardFolder(dir, spec, "1.2.0");
  EXPECT_TRUE(fs::exists(dir / "shard.json"));
  EXPECT_NE(conav::test::slurp(dir / "shard.json").find("\"first_seed\": 8"), std::string::npos);  // 5 + ⌊1·10/3⌋
  EXPECT_EQ(thrown([&] { claimShardFolder(dir, spec, "1.2.0"); }), "(nothing thrown)");  // resubmitted: the same
  EXPECT_NE(thrown([&] { claimShardFolder(dir, spec, "1.3.0"); }).find("conav_version \"1.2.0\" in the folder"),
            std::string::npos);
  spec.meta.seed = 6;
  EXPECT_NE(thrown([&] { claimShardFolder(dir, spec, "1.2.0"); }).find("first_seed 8 in the folder, 9 now"),
            std::string::npos);
}

TEST(ClusterCli, BadSlurmOptionsExit2AndWriteNothing) {
  const fs::path out = conav::test::freshDir("cluster_cli") / "sweep";
  const std::string base = std::string(CONAV_EXE) + " sweep --config " + kConfig +
                           " --grid guidance.k=3,4 --trials 4 --backend slurm --out " + out.string();
  auto r = conav::test::runConav(base, "--slurm-throttle 0");
  conav::test::expectRefused(r, "--slurm-throttle 0: must be >= 1");
  r = conav::test::runConav(base, "--slurm-time 90min");
  conav::test::expectRefused(r, "--slurm-time 90min");
  r = conav::test::runConav(base, "--slurm-shards 5");  // more shards than the 4 trials
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(out)) << "bad input wrote " << out;
  // No sbatch on PATH: a clear error, nothing submitted.
  r = conav::test::runConav("PATH=/nonexistent " + base, "");
  conav::test::expectRefused(r, "sbatch not found on PATH");
}
