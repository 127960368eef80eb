// `conav sweep`: batches over a grid of parameters × plants × conditions, one
// sub-folder per cell, and sweep.csv / sweep.md over all of them. A re-run
// skips the cells that are complete, so an interrupted sweep loses at most
// the cell it was running.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "conav/experiment/batch.hpp"
#include "conav/io/logs.hpp"
#include "conav/experiment/sweep.hpp"
#include "progress.hpp"
#include "cluster_backend.hpp"

namespace fs = std::filesystem;

namespace conav::app {

namespace {

struct SweepArgs {
  std::string config, out, op = "pilot", planner = "nh-rrt", protocol;
  std::string plants = "kinematic", conditions = "proposed";
  std::vector<std::string> grids, variants, sets;
  int trials = 100;
  std::int64_t seed = 0;
  int jobs = 0;
  double trajectory_period = 0.05;
  bool quiet = false, dry_run = false;
  experiment::ClusterOptions cluster;  ///< --backend, --slurm-*, --resume
};

std::string commandLine(const SweepArgs& a);

/// `conav sweep --backend slurm`: every cell a cell of a plan (its shards under OUT/shards/CELL), sweep.json
/// written now for `conav status` and `conav report`; the merge job writes the tables.
int submitSweep(const SweepArgs& a, const std::vector<experiment::SweepAxis>& axes,
                const std::vector<experiment::SweepCell>& cells, const std::vector<experiment::BatchSpec>& specs) {
  experiment::ClusterPlan plan;
  plan.kind = "sweep";
  plan.out = a.out;
  plan.jobs = a.jobs > 0 ? a.jobs : 1;
  plan.tables_command = commandLine(a);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    experiment::ClusterCell cell;
    cell.dir = (fs::path(a.out) / cells[i].dir).string();
    cell.name = cells[i].dir.substr(cells[i].dir.find('/') + 1);
    cell.spec = specs[i];
    cell.protocol = a.protocol;
    cell.sets = a.sets;
    cell.sets.insert(cell.sets.end(), cells[i].sets.begin(), cells[i].sets.end());
    plan.cells.push_back(std::move(cell));
  }
  experiment::ClusterOptions options = a.cluster;
  options.dry_run = a.dry_run;
  const std::string manifest = experiment::sweepManifestJson({plan.tables_command, axes, cells});
  return runOnCluster(plan, options, "conav sweep", [&a, &manifest] {
    io::prepareOutputDir(a.out);
    io::writeFileAtomic(fs::path(a.out) / "sweep.json", manifest);
  });
}

std::vector<std::string> names(const std::string& list, const char* option) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t c = list.find(',', start);
    const std::string n = list.substr(start, c == std::string::npos ? std::string::npos : c - start);
    if (n.empty()) throw experiment::BatchError(std::string(option) + " '" + list + "': an empty name");
    out.push_back(n);
    if (c == std::string::npos) return out;
    start = c + 1;
  }
}

std::string commandLine(const SweepArgs& a) {
  std::string s = "conav sweep --config " + a.config;
  for (const auto& kv : a.sets) s += " --set " + kv;
  if (!a.protocol.empty()) s += " --protocol " + a.protocol;
  for (const auto& g : a.grids) s += " --grid " + g;
  for (const auto& v : a.variants) s += " --variants " + v;
  s += " --plants " + a.plants + " --conditions " + a.conditions;
  if (a.op != "pilot") s += " --operator " + a.op;
  if (a.planner != "nh-rrt") s += " --planner " + a.planner;
  s += " --trials " + std::to_string(a.trials);
  if (a.seed != 0) s += " --seed " + std::to_string(a.seed);
  if (a.trajectory_period != 0.05) {
    char period[32];
    std::snprintf(period, sizeof period, "%g", a.trajectory_period);
    s += std::string(" --trajectory-period ") + period;
  }
  return s + " --out " + a.out;
}

void record(experiment::SweepRow& row, const experiment::BatchResult& batch) {
  row.agg = experiment::aggregate(batch);
  row.elapsed_s = batch.elapsed_s;
  const int closest = row.agg.min_obstacle_distance_trial;
  row.closest_seed = closest >= 0 && closest < static_cast<int>(batch.trials.size())
                         ? static_cast<std::int64_t>(batch.trials[static_cast<std::size_t>(closest)].summary.seed)
                         : -1;
  row.done = true;
}

/// The lines `conav sweep` prints when every cell is done: the cells' outcomes and where the tables are.
void printSweepSummary(const SweepArgs& a, std::size_t cells, int skipped, const std::vector<experiment::SweepRow>& rows);

/// Cell `c`'s batch: the sweep's options with the cell's names, trials and --set values; throws BatchError naming
/// the cell when its parameters break a rule.
experiment::BatchSpec cellSpec(const SweepArgs& a, const experiment::SweepCell& c) {
  experiment::BatchSpec spec;
  spec.meta.config_path = a.config;
  spec.meta.plant = c.plant;
  spec.meta.op = c.op.empty() ? a.op : c.op;
  spec.meta.planner = a.planner;
  spec.meta.condition = c.condition;
  spec.meta.seed = static_cast<std::uint64_t>(a.seed);
  spec.meta.trials = c.trials > 0 ? c.trials : a.trials;
  spec.meta.trajectory_period = a.trajectory_period;
  spec.jobs = a.jobs;
  std::vector<std::string> sets = a.sets;
  sets.insert(sets.end(), c.sets.begin(), c.sets.end());
  try {
    experiment::checkBatchSpec(spec);
    spec.params = loadEffectiveParams(a.config, a.protocol, sets);
    checkOperatorPreset(spec.params, spec.meta.op);
  } catch (const std::exception& e) {
    throw experiment::BatchError("cell " + c.dir + ": " + e.what());
  }
  spec.meta.overrides = overridesText(a.protocol, sets);
  spec.config_text = effectiveConfigText(a.config, a.protocol, sets, spec.params);
  return spec;
}

/// --dry-run's lines: each cell's operator, trials and overrides, and the total.
void printDryRun(const std::vector<experiment::SweepCell>& cells, const std::vector<experiment::BatchSpec>& specs) {
  for (std::size_t i = 0; i < cells.size(); ++i)
    std::printf("%s: %s %d trials: %s\n", cells[i].dir.c_str(), specs[i].meta.op.c_str(), specs[i].meta.trials,
                specs[i].meta.overrides.c_str());
  int total = 0;
  for (const auto& spec : specs) total += spec.meta.trials;
  std::printf("conav sweep: %zu cells, %d trials in all (dry run: nothing run)\n", cells.size(), total);
}

int runSweepCmd(const SweepArgs& a) {
  std::vector<experiment::SweepAxis> axes;
  std::vector<experiment::SweepCell> cells;
  std::vector<experiment::BatchSpec> specs;
  const std::string command = commandLine(a);
  try {
    if (a.seed < 0) throw experiment::BatchError("--seed " + std::to_string(a.seed) + ": must be >= 0");
    for (const auto& g : a.grids) axes.push_back(experiment::parseGrid(g));
    for (const auto& v : a.variants)
      for (auto& axis : experiment::readVariants(v)) axes.push_back(std::move(axis));
    cells = experiment::sweepCells(axes, names(a.plants, "--plants"), names(a.conditions, "--conditions"));
    // Every cell's parameters are checked before the first one runs: a typo fails now, not an hour in.
    for (const experiment::SweepCell& c : cells) specs.push_back(cellSpec(a, c));
    experiment::checkClusterOptions(a.cluster);
    if (a.cluster.backend != "local") return submitSweep(a, axes, cells, specs);
    if (a.dry_run) {
      printDryRun(cells, specs);
      return 0;
    }
    io::prepareOutputDir(a.out);
    io::writeFileAtomic(fs::path(a.out) / "sweep.json", experiment::sweepManifestJson({command, axes, cells}));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav sweep: %s\n", e.what());
    return kExitBadInput;
  }

  std::vector<experiment::SweepRow> rows(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) rows[i].cell = cells[i];
  auto writeTables = [&]() {
    io::writeFileAtomic(fs::path(a.out) / "sweep.csv", experiment::sweepCsv(axes, rows));
    io::writeFileAtomic(fs::path(a.out) / "sweep.md", experiment::sweepMarkdown(axes, rows, command));
  };
  int skipped = 0;
  installStopHandlers();
  return exitCodeOf<io::OutputError, experiment::BatchError>("conav sweep", [&] {
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (stopRequests().load() > 0) {  // stopped between two cells: the next one is not started
        writeTables();
        std::fprintf(stderr, "conav sweep: stopped before %s; the same command goes on from there\n",
                     cells[i].dir.c_str());
        return stoppedExitCode();
      }
      const fs::path dir = fs::path(a.out) / cells[i].dir;
      const std::string who = "conav sweep [" + std::to_string(i + 1) + "/" + std::to_string(cells.size()) + "] " +
                              cells[i].dir.substr(cells[i].dir.find('/') + 1);
      if (experiment::cellComplete(dir, specs[i])) {
        record(rows[i], experiment::readBatch(dir));
        ++skipped;
        if (!a.quiet) std::fprintf(stderr, "%s: complete, skipped\n", who.c_str());
        continue;
      }
      ProgressBar bar(a.quiet, who);
      // A cell left unfinished by an earlier run of this sweep goes on from its finished trials.
      const experiment::BatchResult result = experiment::runBatchToDir(
          dir, specs[i], experiment::Resume::IfSame, [&bar](const experiment::BatchProgress& p) { bar(p); }, &stopRequests());
      if (!result.complete) {
        writeTables();
        std::fprintf(stderr,
                     "conav sweep: stopped in %s (%zu trials of it kept); the same command goes on from there\n",
                     cells[i].dir.c_str(), result.trials.size());
        return stoppedExitCode();
      }
      record(rows[i], result);
      writeTables();  // after every cell: the table so far is on disk
    }
    writeTables();
    printSweepSummary(a, cells.size(), skipped, rows);
    return 0;
  });
}

void printSweepSummary(const SweepArgs& a, std::size_t cells, int skipped, const std::vector<experiment::SweepRow>& rows) {
  double wall = 0.0;
  for (const auto& r : rows) wall += r.elapsed_s > 0 ? r.elapsed_s : 0.0;
  std::printf("conav sweep: %zu cells x %d trials (%d complete already, skipped), %s of batches\n", cells,
              a.trials, skipped, seconds(wall).c_str());
  for (const auto& r : rows)
    std::printf("  %-60s reached %d/%d, collided %d, timed out %d, closest %.3f m\n", r.cell.dir.c_str(),
                r.agg.reached_goal, r.agg.trials, r.agg.collisions, r.agg.timeouts, r.agg.min_obstacle_distance);
  std::printf("  wrote %s/{sweep.csv,sweep.md,sweep.json} and a batch folder per cell\n", a.out.c_str());
}

}  // namespace

void addSweepCommand(CLI::App& app, Registry& registry) {
  auto a = std::make_shared<SweepArgs>();
  auto* sub = app.add_subcommand(
      "sweep",
      "Run a batch for every combination of parameter values x plants x conditions, one sub-folder per cell, and "
      "tabulate them in sweep.csv and sweep.md. A re-run with the same options skips complete cells.\n"
      "Example: conav sweep --config configs/paper.yaml --grid guidance.k=2,3 --grid guidance.angular_gain=1,12 "
      "--plants kinematic,mujoco --trials 100 --out out/sweep");
  sub->add_option("--config", a->config, "parameter file (YAML), e.g. configs/paper.yaml")->required();
  sub->add_option("--grid", a->grids,
                  "KEY=V1,V2,...: one axis, the key at each value (repeatable; the cells are every combination)")
      ->type_name("KEY=V1,V2")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_option("--variants", a->variants,
                  "YAML file of named variants, each top-level key one axis (docs/batch.md; e.g. docs/ablation.yaml)")
      ->check(CLI::ExistingFile)
      ->type_name("FILE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_option("--plants", a->plants, "comma-separated: kinematic, mujoco")->capture_default_str();
  sub->add_option("--conditions", a->conditions,
                  "comma-separated: proposed, collision-only, none, cbf, cbf-filter, risk-field, blend (docs/baselines.md)")
      ->capture_default_str();
  sub->add_option("--operator", a->op,
                  "pilot | stylus (MuJoCo builds); an operator axis: --grid operator=pilot,stylus, or variants that "
                  "set `operator:` (with plant, condition and trials, they name the cell; docs/batch.md)")
      ->capture_default_str();
  sub->add_option("--planner", a->planner, "nh-rrt | rs-rrt | direct")->capture_default_str();
  sub->add_option("--trials", a->trials, "N: trials per cell")->capture_default_str();
  sub->add_option("--seed", a->seed, "S: trial i of every cell uses seed S + i (the same scenes in every cell)")
      ->capture_default_str();
  sub->add_option("--protocol", a->protocol, protocolHelp());
  addSetOption(sub, a->sets);
  addOperatorPresetOption(sub, a->sets);
  sub->add_option("--jobs,-j", a->jobs, "threads per batch (0: all cores)")->capture_default_str();
  sub->add_option("--trajectory-period", a->trajectory_period, "seconds between kept poses (0: none)")
      ->capture_default_str();
  sub->add_option("--out", a->out, "output folder (created if missing)")->required();
  sub->add_flag("--dry-run", a->dry_run, "list the cells and their overrides, run nothing");
  sub->add_flag("--quiet,-q", a->quiet, "no progress on stderr");
  addClusterOptions(sub, a->cluster, true, false);
  registry.add(sub, [a]() { return runSweepCmd(*a); });
}

}  // namespace conav::app
