// `conav batch` (N trials of the paper's protocol on all cores, or one shard
// of them) and `conav merge` (shard outputs → the files one run gives).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "progress.hpp"
#include "conav/config/params_yaml.hpp"
#include "conav/experiment/batch.hpp"
#include "conav/io/logs.hpp"
#include "conav/version.hpp"
#include "cluster_backend.hpp"

namespace fs = std::filesystem;

namespace conav::app {

namespace {

struct BatchArgs {
  std::string config, out, plant = "kinematic", op = "pilot", planner = "nh-rrt", condition = "proposed";
  std::string shard = "0/1";
  std::string protocol;
  std::vector<std::string> sets, scenarios;
  int trials = 100, repeats = 1;
  bool trials_given = false;
  std::int64_t seed = 0;
  int jobs = 0;
  double trajectory_period = 0.05;
  bool quiet = false, resume = false;
  bool identity = false;              ///< --identity: record and check OUT/shard.json (a cluster task)
  experiment::ClusterOptions cluster; ///< --backend, --slurm-*, --dry-run
};

/// `conav batch --backend slurm`: the batch as one cell of a plan, its shards under OUT/shards.
int submitBatch(const BatchArgs& args, const experiment::BatchSpec& spec) {
  if (spec.meta.shard.count != 1 || args.identity) {
    std::fprintf(stderr, "conav batch: --backend slurm with --shard %s%s: the plan makes the shards itself "
                 "(--slurm-shards)\n", args.shard.c_str(), args.identity ? " or --identity" : "");
    return kExitBadInput;
  }
  experiment::ClusterPlan plan;
  plan.kind = "batch";
  plan.out = args.out;
  plan.jobs = args.jobs > 0 ? args.jobs : 1;
  experiment::ClusterCell cell;
  cell.dir = args.out;
  cell.spec = spec;
  cell.protocol = args.protocol;
  cell.sets = args.sets;
  plan.cells.push_back(std::move(cell));
  experiment::ClusterOptions options = args.cluster;
  options.resume = args.resume;
  return runOnCluster(plan, options, "conav batch");
}

void printOutcome(const char* who, const experiment::BatchResult& b, const std::string& out) {
  const experiment::BatchAggregate a = experiment::aggregate(b);
  const experiment::TrialRange r = experiment::shardTrials(b.meta.trials, b.meta.shard);
  const std::string scenes = b.meta.scenarios.empty()
                                 ? b.meta.protocol + " protocol"
                                 : std::to_string(b.meta.scenarios.size()) + " scenario files x " +
                                       std::to_string(b.meta.repeats) + " planner seeds";
  std::printf("%s: %s, %s, %s, %s, %s plant, %s operator: %d trials (seeds %llu..%llu%s)\n", who,
              b.meta.config_path.c_str(), scenes.c_str(), b.meta.condition.c_str(), b.meta.planner.c_str(),
              b.meta.plant.c_str(), b.meta.op.c_str(), a.trials,
              static_cast<unsigned long long>(experiment::trialSeed(b.meta.seed, r.begin)),
              static_cast<unsigned long long>(experiment::trialSeed(b.meta.seed, r.end - 1)),
              b.meta.shard.count > 1 ? (", shard " + b.meta.shard.str()).c_str() : "");
  std::printf("  reached the goal %d/%d, collided %d, timed out %d\n", a.reached_goal, a.trials, a.collisions,
              a.timeouts);
  std::printf("  min obstacle distance %.3f m (Proposition 3 bound %.3f m), max final goal distance %.3f m, mean time "
              "to goal %.2f s\n",
              a.min_obstacle_distance, a.proposition3_bound, a.max_final_goal_distance, a.mean_time_to_goal);
  std::printf("  longest standstill %.1f s (%d trials stood within 5 cm of one spot for more than 10 s)\n",
              a.longest_standstill_s, a.standstills_over_10s);
  if (b.params.supervisor.mode != core::SupervisorMode::Off)
    std::printf("  supervisory speed limit acted in %.3f %% of the steps, in %d trials\n", 100.0 * a.supervised_fraction,
                a.supervised_trials);
  std::printf("  %lld plans, %lld failed; replanning time p50 %.2f ms, p99 %.2f ms; |f| p99 %.3f, max %.3f\n",
              static_cast<long long>(a.plans), static_cast<long long>(a.plan_failures), a.plan_time_p50 * 1e3,
              a.plan_time_p99 * 1e3, a.force_p99, a.force_max);
  std::string checks;
  for (const auto& c : a.checks)
    if (!c.passed) checks += (checks.empty() ? "" : "; ") + c.detail;
  std::printf("  acceptance: %s%s\n", a.passed ? "passed" : "FAILED: ", checks.c_str());
  constexpr std::size_t kShown = 10;
  for (std::size_t i = 0; i < a.failures.size() && i < kShown; ++i) {
    const experiment::TrialResult& t = b.trials[static_cast<std::size_t>(a.failures[i])];
    std::printf("  %s seed %llu (min obstacle distance %.3f m): %s\n", io::toString(t.summary.outcome),
                static_cast<unsigned long long>(t.summary.seed), t.summary.min_obstacle_distance,
                experiment::replayCommand(b.meta, t).c_str());
  }
  if (a.failures.size() > kShown)
    std::printf("  ... %zu more failures in %s/summary.json\n", a.failures.size() - kShown, out.c_str());
  if (b.elapsed_s >= 0)
    std::printf("  %s wall on %d threads (%.2f trials/s)\n", seconds(b.elapsed_s).c_str(), b.meta.jobs,
                b.elapsed_s > 0 ? a.trials / b.elapsed_s : 0.0);
  std::printf("  wrote %s/{trials.csv,histograms.csv,trajectories.csv,scenarios.json,config.yaml,summary.json}\n",
              out.c_str());
}

int runBatchCmd(const BatchArgs& args) {
  experiment::BatchSpec spec;
  const int checked = exitCodeOf<std::exception>("conav batch", [&] {
    if (args.seed < 0) throw experiment::BatchError("--seed " + std::to_string(args.seed) + ": must be >= 0");
    experiment::checkClusterOptions(args.cluster);
    spec.meta.config_path = args.config;
    spec.meta.plant = args.plant;
    spec.meta.op = args.op;
    spec.meta.planner = args.planner;
    spec.meta.condition = args.condition;
    spec.meta.seed = static_cast<std::uint64_t>(args.seed);
    spec.meta.trials = args.trials;
    spec.meta.shard = experiment::parseShard(args.shard);
    spec.meta.trajectory_period = args.trajectory_period;
    spec.jobs = args.jobs;
    experiment::checkBatchSpec(spec);
    // config.yaml records the parameters as run: the file's, with --protocol and --set applied.
    spec.params = loadEffectiveParams(args.config, args.protocol, args.sets);
    checkOperatorPreset(spec.params, spec.meta.op);
    spec.meta.overrides = overridesText(args.protocol, args.sets);
    spec.config_text = effectiveConfigText(args.config, args.protocol, args.sets, spec.params);
    if (!args.scenarios.empty()) {
      if (args.trials_given)
        throw experiment::BatchError("--trials with --scenarios: the trials are the scenario files x --repeats");
      if (!args.protocol.empty())
        throw experiment::BatchError("--protocol with --scenarios: the scenes come from the files, not a protocol");
      experiment::loadBatchScenarios(spec, args.scenarios, args.repeats);
      experiment::checkBatchSpec(spec);
    } else if (args.repeats != 1) {
      throw experiment::BatchError("--repeats " + std::to_string(args.repeats) + " needs --scenarios");
    }
    io::prepareOutputDir(args.out);  // fail before a long run, not after it
    return 0;
  });
  if (checked != 0) return checked;
  if (args.cluster.backend != "local" || args.cluster.dry_run) {
    if (args.cluster.backend == "local") {
      std::fprintf(stderr, "conav batch: --dry-run needs --backend slurm (it prints the scripts it would submit)\n");
      return kExitBadInput;
    }
    return submitBatch(args, spec);
  }
  if (args.identity) {
    const int claimed = exitCodeOf<experiment::BatchError, io::OutputError>("conav batch", [&] {
      experiment::claimShardFolder(args.out, spec, CONAV_VERSION);
      return 0;
    });
    if (claimed != 0) return claimed;
  }
  ProgressBar bar(args.quiet);
  TestSignalAfter test_signal;
  installStopHandlers();
  experiment::BatchResult result;
  const int rc = exitCodeOf<experiment::BatchError, io::OutputError>("conav batch", [&] {
    result = experiment::runBatchToDir(args.out, spec, args.resume ? experiment::Resume::Same : experiment::Resume::Fresh,
                                       [&bar, &test_signal](const experiment::BatchProgress& p) {
                                         bar(p);
                                         test_signal(p.done - p.resumed);
                                       },
                                       &stopRequests());
    return 0;
  });
  if (rc != 0) return rc;
  if (!result.complete) {
    const experiment::TrialRange r = experiment::shardTrials(spec.meta.trials, spec.meta.shard);
    std::fprintf(stderr,
                 "conav batch: stopped: %zu of %d trials are in %s (summary.json says \"complete\": false); the same "
                 "command with --resume runs the other %zu\n",
                 result.trials.size(), r.size(), args.out.c_str(), static_cast<std::size_t>(r.size()) - result.trials.size());
    return stoppedExitCode();
  }
  if (result.resumed > 0 && !args.quiet)
    std::fprintf(stderr, "conav batch: resumed: %d trials were finished already, %zu run now\n", result.resumed,
                 result.trials.size() - static_cast<std::size_t>(result.resumed));
  printOutcome("conav batch", result, args.out);
  const experiment::BatchAggregate a = experiment::aggregate(result);
  if (a.errors > 0) {
    std::fprintf(stderr, "conav batch: %d trials failed with an error (outcome `error` in trials.csv, listed in "
                 "summary.json's \"errors\"):\n", a.errors);
    int shown = 0;
    for (const auto& t : result.trials)
      if (t.summary.outcome == io::Outcome::Error && shown++ < 10)
        std::fprintf(stderr, "  trial %d (seed %llu): %s\n", t.trial, static_cast<unsigned long long>(t.summary.seed),
                     t.error.c_str());
    return 1;
  }
  return 0;
}

int runMergeCmd(const std::vector<std::string>& dirs, const std::string& out) {
  experiment::BatchResult merged;
  const int rc = exitCodeOf<experiment::BatchError, io::OutputError>("conav merge", [&] {
    std::error_code ec;
    const fs::path out_abs = fs::weakly_canonical(out, ec);
    std::vector<experiment::BatchResult> parts;
    for (const auto& d : dirs) {
      if (!ec && fs::weakly_canonical(d, ec) == out_abs)
        throw experiment::BatchError("--out " + out + " is one of the inputs: merge into a new directory");
      parts.push_back(experiment::readBatch(d));
    }
    merged = experiment::mergeBatches(parts, dirs);
    experiment::writeBatch(out, merged);
    return 0;
  });
  if (rc != 0) return rc;
  printOutcome("conav merge", merged, out);
  return 0;
}

}  // namespace

void addBatchCommands(CLI::App& app, Registry& registry) {
  auto a = std::make_shared<BatchArgs>();
  auto* sub = app.add_subcommand(
      "batch",
      "Run N random trials of the paper's protocol (Section VI-A) on all cores and aggregate them.\n"
      "Trial i uses seed S + i: `conav run --config F --seed S+i` (same plant, operator, planner, condition) "
      "replays it.\nExample: conav batch --config configs/paper.yaml --trials 100 --out out/paper-kinematic");
  sub->add_option("--config", a->config, "parameter file (YAML), e.g. configs/paper.yaml")->required();
  auto* trials = sub->add_option("--trials", a->trials, "N: trials in the whole sweep (all shards); paper: 100")
                     ->capture_default_str();
  sub->add_option("--scenarios", a->scenarios,
                  "scenario files or folders of them (*.yaml, sorted by path) instead of random scenes: trial i runs "
                  "file i / K with planner seed S + i (K: --repeats)")
      ->type_name("PATH...")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_option("--repeats", a->repeats, "K: planner seeds per scenario file (with --scenarios)")
      ->capture_default_str();
  sub->final_callback([a, trials]() { a->trials_given = trials->count() > 0; });
  sub->add_option("--plant", a->plant, "kinematic (eq. 8, the paper's model) | mujoco (Jetbot physics)")
      ->capture_default_str();
  sub->add_option("--operator", a->op, "pilot (eq. 9 virtual pilot) | stylus (the pilot's hand on the MuJoCo stylus) | script (the built-in "
                  "calibration drive)")
      ->capture_default_str();
  sub->add_option("--condition", a->condition,
                  "proposed (f_c + f_o, the paper) | collision-only (f_c alone) | none (the pilot alone)")
      ->capture_default_str();
  sub->add_option("--planner", a->planner, "nh-rrt | rs-rrt (wall-clock budget: not reproducible) | direct")
      ->capture_default_str();
  sub->add_option("--out", a->out,
                  "output directory (created if missing; its batch files are replaced, unless --resume); rows are "
                  "appended as trials finish, so Ctrl-C or a kill keeps them")
      ->required();
  sub->add_option("--seed", a->seed, "S: trial i draws randomScenario(S + i) and seeds its planner with S + i")
      ->capture_default_str();
  sub->add_option("--protocol", a->protocol, protocolHelp());
  addSetOption(sub, a->sets);
  addOperatorPresetOption(sub, a->sets);
  sub->add_option("--jobs,-j", a->jobs,
                  "threads (0: all cores, " + std::to_string(std::thread::hardware_concurrency()) +
                      " here); results do not depend on it")
      ->capture_default_str();
  sub->add_option("--shard", a->shard,
                  "I/K: run only the I-th (from 0) of K disjoint slices, trials [I*N/K, (I+1)*N/K); combine the K "
                  "outputs with `conav merge`")
      ->capture_default_str();
  sub->add_option("--trajectory-period", a->trajectory_period,
                  "seconds between the poses kept in trajectories.csv (0: none)")
      ->capture_default_str();
  sub->add_flag("--quiet,-q", a->quiet, "no progress on stderr");
  sub->add_flag("--resume", a->resume,
                "continue an interrupted batch in --out: keep its finished trials (same sweep: config, protocol, "
                "plant, operator, planner, condition, seed, trials, shard) and run the rest; a complete one is left "
                "as it is");
  sub->add_flag("--identity", a->identity,
                "record the shard's identity (config hash, scenarios hash, names, seed range, conav version) in "
                "--out/shard.json and refuse a folder that records another (what each cluster task runs)");
  addClusterOptions(sub, a->cluster, false, true);
  registry.add(sub, [a]() { return runBatchCmd(*a); });

  auto dirs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto* merge = app.add_subcommand(
      "merge",
      "Combine the outputs of `conav batch --shard I/K` (all K of them) into the files one run gives.\n"
      "Example: conav merge out/shard-* --out out/paper-kinematic");
  merge->add_option("dirs", *dirs, "shard output directories")->required();
  merge->add_option("--out", *out, "output directory (created if missing)")->required();
  registry.add(merge, [dirs, out]() { return runMergeCmd(*dirs, *out); });
}

}  // namespace conav::app
