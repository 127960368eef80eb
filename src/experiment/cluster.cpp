#include "conav/experiment/cluster.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <regex>
#include <sstream>

#include "conav/io/csv.hpp"
#include "conav/io/logs.hpp"
#include "batch_internal.hpp"
#include "cluster_internal.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace conav::experiment {

namespace {

/// A --slurm-* name or size: it goes into a script, so letters, digits and . , _ - only.
bool plainWord(const std::string& s) { return std::regex_match(s, std::regex("[A-Za-z0-9_.,-]+")); }

std::string readFile(const fs::path& path) {
  std::string text;
  if (!io::readTextFile(path, text)) throw BatchError("cannot read '" + path.string() + "'");
  return text;
}

}  // namespace

std::string captureCommand(const std::string& command, int& status) {
  std::string out;
  std::FILE* p = ::popen(command.c_str(), "r");
  if (p == nullptr) {
    status = -1;
    return out;
  }
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int rc = ::pclose(p);
  status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return out;
}

namespace {

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

bool isSlurmTime(const std::string& t) {
  if (t == "UNLIMITED" || t == "INFINITE" || t == "unlimited" || t == "infinite") return true;
  // minutes | minutes:seconds | hours:minutes:seconds | days-hours | days-hours:minutes | days-hours:minutes:seconds
  static const std::regex formats("([0-9]+)(:[0-9]+){0,2}|[0-9]+-[0-9]+(:[0-9]+){0,2}");
  return std::regex_match(t, formats);
}

void checkClusterOptions(const ClusterOptions& o) {
  if (o.backend != "local" && o.backend != "slurm")
    throw BatchError("--backend " + o.backend + ": expected local (this machine) or slurm (a job array submitted with sbatch)");
  if (o.throttle_given && o.throttle < 1)
    throw BatchError("--slurm-throttle " + std::to_string(o.throttle) +
                     ": must be >= 1 (at most N array tasks at once: the array's %N)");
  if (o.shards < 1)
    throw BatchError("--slurm-shards " + std::to_string(o.shards) + ": must be >= 1 (shards per cell, one task each)");
  if (!o.time.empty() && !isSlurmTime(o.time))
    throw BatchError("--slurm-time " + o.time + ": not one of Slurm's time formats (minutes, minutes:seconds, "
                     "hours:minutes:seconds, days-hours, days-hours:minutes, days-hours:minutes:seconds, UNLIMITED)");
  if (!o.mem.empty() && !std::regex_match(o.mem, std::regex("[0-9]+[KMGT]?")))
    throw BatchError("--slurm-mem " + o.mem + ": expected a size in megabytes or with a unit K, M, G or T (e.g. 4G)");
  if (!o.partition.empty() && !plainWord(o.partition))
    throw BatchError("--slurm-partition " + o.partition + ": letters, digits and . , _ - only");
  if (!o.account.empty() && !plainWord(o.account))
    throw BatchError("--slurm-account " + o.account + ": letters, digits and . , _ - only");
}

int taskCell(const ClusterPlan& plan, int task) { return task / plan.shards; }
int taskShard(const ClusterPlan& plan, int task) { return task % plan.shards; }

std::string shardDir(const ClusterPlan& plan, int cell, int shard) {
  const ClusterCell& c = plan.cells[static_cast<std::size_t>(cell)];
  return (fs::path(plan.out) / "shards" / c.name / ("shard-" + std::to_string(shard))).lexically_normal().string();
}

std::vector<std::string> taskArguments(const ClusterPlan& plan, int task) {
  const int cell = taskCell(plan, task), shard = taskShard(plan, task);
  const ClusterCell& c = plan.cells[static_cast<std::size_t>(cell)];
  const BatchMeta& m = c.spec.meta;
  std::vector<std::string> a = {"batch", "--config", m.config_path};
  if (!c.protocol.empty()) a.insert(a.end(), {"--protocol", c.protocol});
  for (const auto& kv : c.sets) a.insert(a.end(), {"--set", kv});
  if (!m.scenarios.empty()) {
    a.emplace_back("--scenarios");
    a.insert(a.end(), m.scenarios.begin(), m.scenarios.end());
    a.insert(a.end(), {"--repeats", std::to_string(m.repeats)});
  } else {
    a.insert(a.end(), {"--trials", std::to_string(m.trials)});
  }
  a.insert(a.end(), {"--plant", m.plant, "--operator", m.op, "--planner", m.planner, "--condition", m.condition,
                     "--seed", std::to_string(m.seed), "--trajectory-period", detail::num(m.trajectory_period),
                     "--shard", std::to_string(shard) + "/" + std::to_string(plan.shards), "--jobs",
                     std::to_string(plan.jobs), "--resume", "--identity", "-q", "--out", shardDir(plan, cell, shard)});
  return a;
}

std::string shellQuote(const std::string& s) {
  if (!s.empty() && std::regex_match(s, std::regex("[A-Za-z0-9_./=:,+@%-]+"))) return s;
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string taskRanges(const std::vector<int>& tasks) {
  std::string s;
  for (std::size_t i = 0; i < tasks.size();) {
    std::size_t j = i;
    while (j + 1 < tasks.size() && tasks[j + 1] == tasks[j] + 1) ++j;
    s += (s.empty() ? "" : ",") + std::to_string(tasks[i]) + (j > i ? "-" + std::to_string(tasks[j]) : "");
    i = j + 1;
  }
  return s;
}

namespace {

/// The program and the working directory of the plan's scripts, each replaceable from the environment.
std::string scriptPlaces(const ClusterPlan& plan) {
  return "CONAV=${CONAV:-" + shellQuote(plan.conav) + "}\ncd \"${CONAV_WORKDIR:-" + shellQuote(plan.workdir) +
         "}\" || exit 2\n";
}

}  // namespace

std::string tasksScript(const ClusterPlan& plan) {
  const std::string cluster = (fs::path(plan.out) / "cluster").lexically_normal().string();
  std::ostringstream s;
  s << "#!/usr/bin/env bash\n"
    << "# Task T of this plan (" << plan.cells.size() << " cells x " << plan.shards << " shards = " << plan.tasks()
    << " tasks): shard T % " << plan.shards << " of cell T / " << plan.shards
    << ", a `conav batch --shard K/" << plan.shards << " --resume --identity` into its own folder.\n"
    << "# Usage: tasks.sh T, or T from SLURM_ARRAY_TASK_ID (a Slurm array) or JOB_COMPLETION_INDEX (a Kubernetes\n"
    << "# Indexed Job). Run again, a task keeps its finished trials; a folder of another shard is refused (exit 2).\n"
    << "# CONAV and CONAV_WORKDIR replace the program and the working directory (a container's paths).\n"
    << "set -uo pipefail\n"
    << "task=${1:-${SLURM_ARRAY_TASK_ID:-${JOB_COMPLETION_INDEX:-}}}\n"
    << scriptPlaces(plan)
    << "# A test stops one task partway (docs/testing.md): CONAV_TEST_SIGNAL_TASK=\"T SIG K\" gives task T alone\n"
    << "# CONAV_TEST_SIGNAL_AFTER=\"SIG K\"; no other task inherits it.\n"
    << "unset CONAV_TEST_SIGNAL_AFTER\n"
    << "if [ -n \"${CONAV_TEST_SIGNAL_TASK:-}\" ] && [ \"${CONAV_TEST_SIGNAL_TASK%% *}\" = \"$task\" ]; then\n"
    << "  export CONAV_TEST_SIGNAL_AFTER=\"${CONAV_TEST_SIGNAL_TASK#* }\"\n"
    << "fi\n"
    << "case \"$task\" in\n";
  for (int t = 0; t < plan.tasks(); ++t) {
    const std::vector<std::string> args = taskArguments(plan, t);
    s << "  " << t << ") out=" << shellQuote(args.back()) << "; args=(";
    for (std::size_t i = 0; i < args.size(); ++i) s << (i ? " " : "") << shellQuote(args[i]);
    s << ") ;;\n";
  }
  s << "  *) echo \"tasks.sh: task '$task' is not one of 0.." << plan.tasks() - 1 << "\" >&2; exit 2 ;;\n"
    << "esac\n"
    << "failed=" << shellQuote(cluster) << "/failed/task-$task\n"
    << "mkdir -p \"${failed%/*}\"\n"
    << "\"$CONAV\" \"${args[@]}\"\n"
    << "rc=$?\n"
    << "# Exit 1 with a complete folder: trials that threw are rows with outcome error, as in a local run.\n"
    << "if [ \"$rc\" -eq 0 ] || { [ \"$rc\" -eq 1 ] && grep -q '\"complete\": true' \"$out/summary.json\" 2>/dev/null; }; then\n"
    << "  rm -f \"$failed\"\n"
    << "  exit 0\n"
    << "fi\n"
    << "echo \"exit $rc at $(date -u +%Y-%m-%dT%H:%M:%SZ)${SLURM_JOB_ID:+ in Slurm job $SLURM_JOB_ID}\" >\"$failed\"\n"
    << "exit \"$rc\"\n";
  return s.str();
}

std::string mergeScript(const ClusterPlan& plan) {
  std::ostringstream s;
  s << "#!/usr/bin/env bash\n"
    << "# Merges each cell's " << plan.shards << " shards into its folder once every task has finished; `conav merge`\n"
    << "# refuses a missing, unfinished or foreign shard (another sweep's config, seed or trials) and this script\n"
    << "# stops at the first refusal (exit 2).\n"
    << "set -euo pipefail\n"
    << scriptPlaces(plan)
    << "# Every shard complete and the plan's own (not copied from another cell or sweep), or stop here naming it.\n"
    << "\"$CONAV\" status " << shellQuote(plan.out) << " --tasks --no-slurm -q || {\n"
    << "  \"$CONAV\" status " << shellQuote(plan.out) << " --no-slurm >&2\n"
    << "  echo \"merge.sh: not every shard is complete and this plan's own (above): nothing merged\" >&2\n"
    << "  exit 2\n"
    << "}\n";
  for (std::size_t c = 0; c < plan.cells.size(); ++c) {
    s << "\"$CONAV\" merge";
    for (int k = 0; k < plan.shards; ++k) s << " " << shellQuote(shardDir(plan, static_cast<int>(c), k));
    s << " --out " << shellQuote(plan.cells[c].dir) << " >/dev/null\n";
  }
  if (!plan.tables_command.empty()) {
    s << "# Every cell is complete now (conav status exits 0), so the sweep runs nothing: it writes sweep.csv and sweep.md.\n"
      << "\"$CONAV\" status " << shellQuote(plan.out) << " -q\n"
      << "\"$CONAV\"" << plan.tables_command.substr(plan.tables_command.find(' ')) << " -q\n";
  }
  s << "\"$CONAV\" status " << shellQuote(plan.out) << "\n";
  return s.str();
}

namespace {

std::string sbatchHeader(const ClusterPlan& plan, const ClusterOptions& o, const std::string& name,
                         const std::string& log) {
  const std::string logs = (fs::path(plan.workdir) / plan.out / "cluster" / "logs").lexically_normal().string();
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "#SBATCH --job-name=" << name << "\n"
    << "#SBATCH --chdir=" << plan.workdir << "\n"
    << "#SBATCH --output=" << logs << "/" << log << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.account.empty()) s << "#SBATCH --account=" << o.account << "\n";
  if (!o.time.empty()) s << "#SBATCH --time=" << o.time << "\n";
  if (!o.mem.empty()) s << "#SBATCH --mem=" << o.mem << "\n";
  return s.str();
}

}  // namespace

std::string arraySbatch(const ClusterPlan& plan, const ClusterOptions& o, const std::vector<int>& tasks) {
  std::string s = sbatchHeader(plan, o, "conav-tasks", "task-%a.out");
  s += "#SBATCH --array=" + taskRanges(tasks) + (o.throttle > 0 ? "%" + std::to_string(o.throttle) : "") + "\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(plan.jobs) + "\n";
  s += "# Array task T is task T of tasks.sh: shard T % " + std::to_string(plan.shards) + " of cell T / " +
       std::to_string(plan.shards) + ".\n";
  s += "exec bash " + shellQuote((fs::path(plan.workdir) / plan.out / "cluster" / "tasks.sh").lexically_normal().string()) +
       " \"$SLURM_ARRAY_TASK_ID\"\n";
  return s;
}

std::string mergeSbatch(const ClusterPlan& plan, const ClusterOptions& o) {
  std::string s = sbatchHeader(plan, o, "conav-merge", "merge-%j.out");
  s += "# Submitted with --dependency=afterok:<the array's job id>: it starts once every task succeeded.\n";
  s += "exec bash " + shellQuote((fs::path(plan.workdir) / plan.out / "cluster" / "merge.sh").lexically_normal().string()) +
       "\n";
  return s;
}

std::string planJson(const ClusterPlan& plan) {
  json j;
  j["format_version"] = 1;
  j["kind"] = plan.kind;
  j["out"] = plan.out;
  j["workdir"] = plan.workdir;
  j["conav"] = plan.conav;
  j["conav_version"] = plan.version;
  j["tables_command"] = plan.tables_command;
  j["shards_per_cell"] = plan.shards;
  j["jobs_per_task"] = plan.jobs;
  j["task_rule"] = "task T runs shard T % shards_per_cell of cell T / shards_per_cell";
  j["cells"] = json::array();
  for (std::size_t c = 0; c < plan.cells.size(); ++c) {
    const ClusterCell& cell = plan.cells[c];
    json shards = json::array();
    for (int k = 0; k < plan.shards; ++k) {
      const int t = static_cast<int>(c) * plan.shards + k;
      const TrialRange r = shardTrials(cell.spec.meta.trials, {k, plan.shards});
      shards.push_back({{"task", t}, {"shard", std::to_string(k) + "/" + std::to_string(plan.shards)},
                        {"dir", shardDir(plan, static_cast<int>(c), k)}, {"trials", r.size()},
                        {"arguments", taskArguments(plan, t)}});
    }
    j["cells"].push_back({{"dir", cell.dir}, {"name", cell.name}, {"trials", cell.spec.meta.trials},
                          {"config_hash", configHash(cell.spec.params)},
                          {"identity", json::parse(shardIdentityJson(cell.spec, plan.version))}, {"shards", shards}});
  }
  return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

ClusterPlan readPlan(const fs::path& out) {
  const fs::path file = out / "cluster" / "plan.json";
  ClusterPlan plan;
  try {
    const json j = json::parse(readFile(file));
    plan.kind = j.at("kind").get<std::string>();
    plan.out = j.at("out").get<std::string>();
    plan.workdir = j.at("workdir").get<std::string>();
    plan.conav = j.at("conav").get<std::string>();
    plan.version = j.at("conav_version").get<std::string>();
    plan.tables_command = j.at("tables_command").get<std::string>();
    plan.shards = j.at("shards_per_cell").get<int>();
    plan.jobs = j.at("jobs_per_task").get<int>();
    for (const json& c : j.at("cells")) {
      ClusterCell cell;
      cell.dir = c.at("dir").get<std::string>();
      cell.name = c.at("name").get<std::string>();
      cell.spec.meta.trials = c.at("trials").get<int>();
      cell.spec.meta.config_hash = c.at("config_hash").get<std::string>();
      plan.cells.push_back(std::move(cell));
    }
  } catch (const json::exception& e) {
    throw BatchError("'" + file.string() + "': " + e.what());
  }
  return plan;
}

std::string findOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  std::stringstream dirs(path);
  std::string d;
  while (std::getline(dirs, d, ':')) {
    if (d.empty()) continue;
    const fs::path p = fs::path(d) / program;
    if (::access(p.c_str(), X_OK) == 0 && !fs::is_directory(p)) return p.string();
  }
  return {};
}

void writeClusterScripts(const ClusterPlan& plan, const ClusterOptions& options, const std::vector<int>& tasks) {
  const fs::path dir = fs::path(plan.out) / "cluster";
  io::prepareOutputDir(dir / "logs");
  io::writeFileAtomic(dir / "plan.json", planJson(plan));
  io::writeFileAtomic(dir / "tasks.sh", tasksScript(plan));
  io::writeFileAtomic(dir / "merge.sh", mergeScript(plan));
  io::writeFileAtomic(dir / "array.sbatch", arraySbatch(plan, options, tasks.empty() ? std::vector<int>{0} : tasks));
  io::writeFileAtomic(dir / "merge.sbatch", mergeSbatch(plan, options));
  std::error_code ec;
  for (const char* f : {"tasks.sh", "merge.sh"})
    fs::permissions(dir / f, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add, ec);
}

namespace {

/// sbatch --parsable [extra] SCRIPT: the job id, or a BatchError with sbatch's message.
std::string sbatch(const std::string& program, const std::string& extra, const fs::path& script) {
  int status = 0;
  const std::string out = trim(captureCommand(shellQuote(program) + " --parsable " + extra + " " + shellQuote(script.string()) +
                                           " 2>&1",
                                       status));
  if (status != 0 || out.empty() || out.find_first_not_of("0123456789;") != std::string::npos)
    throw BatchError("sbatch " + extra + " " + script.string() + " failed (exit " + std::to_string(status) + "): " + out);
  return out.substr(0, out.find(';'));
}

}  // namespace

Submission submitSlurm(const ClusterPlan& plan, const std::vector<int>& tasks) {
  const std::string program = findOnPath("sbatch");
  if (program.empty())
    throw BatchError("sbatch not found on PATH: --backend slurm submits with Slurm's sbatch (Debian: slurm-client); "
                     "--dry-run writes the scripts without it");
  const fs::path dir = fs::path(plan.out) / "cluster";
  const fs::path jobs_file = dir / "jobs.json";
  json jobs = json::array();
  if (fs::exists(jobs_file)) {
    try {
      jobs = json::parse(readFile(jobs_file));
    } catch (const json::exception&) {
      jobs = json::array();
    }
  }
  // A merge job of an earlier submission whose array failed waits for ever (DependencyNeverSatisfied): cancel it.
  const std::string scancel = findOnPath("scancel");
  if (!scancel.empty())
    for (const json& j : jobs)
      if (j.contains("merge_job")) {
        int status = 0;
        captureCommand(shellQuote(scancel) + " --state=PENDING " + shellQuote(j["merge_job"].get<std::string>()) + " 2>&1",
                status);
      }
  Submission s;
  s.tasks = tasks;
  if (!tasks.empty()) s.array_job = sbatch(program, "", dir / "array.sbatch");
  s.merge_job = sbatch(program, s.array_job.empty() ? "" : "--dependency=afterok:" + s.array_job, dir / "merge.sbatch");
  const std::time_t now = std::time(nullptr);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  jobs.push_back({{"array_job", s.array_job}, {"merge_job", s.merge_job}, {"tasks", tasks}, {"submitted", when}});
  io::writeFileAtomic(jobs_file, jobs.dump(2) + "\n");
  return s;
}

std::vector<int> unfinishedTasks(const ClusterPlan& plan) {
  std::vector<int> todo;
  for (int t = 0; t < plan.tasks(); ++t) {
    const fs::path summary = fs::path(plan.workdir) / shardDir(plan, taskCell(plan, t), taskShard(plan, t)) / "summary.json";
    BatchResult b;
    bool complete = false;
    try {
      if (fs::exists(summary)) {
        detail::readSummaryMeta(summary, b);
        complete = b.complete;
      }
    } catch (const BatchError&) {
      complete = false;  // unreadable: the task runs and says what is wrong
    }
    if (!complete) todo.push_back(t);
  }
  return todo;
}

std::string shardIdentityJson(const BatchSpec& spec, const std::string& version) {
  const BatchMeta& m = spec.meta;
  const TrialRange r = shardTrials(m.trials, m.shard);
  json j = {{"conav_version", version},
            {"config_hash", configHash(spec.params)},
            {"scenarios_hash", m.scenarios_hash},
            {"first_trial", r.begin},
            {"last_trial", r.end - 1},
            {"first_seed", trialSeed(m.seed, r.begin)},
            {"last_seed", trialSeed(m.seed, r.end - 1)}};
  j.update(detail::cellJson(m));  // json's keys are sorted: the order of insertion is not written
  return j.dump(2) + "\n";
}

void claimShardFolder(const fs::path& dir, const BatchSpec& spec, const std::string& version) {
  const std::string want = shardIdentityJson(spec, version);
  const fs::path file = dir / "shard.json";
  if (fs::exists(file)) {
    json found, expected = json::parse(want);
    try {
      found = json::parse(readFile(file));
    } catch (const json::exception& e) {
      throw BatchError("'" + file.string() + "' is not a shard identity (" + e.what() + "): move the folder away");
    }
    std::string why;
    for (const auto& [key, value] : expected.items())
      if (!found.contains(key) || found[key] != value)
        why += (why.empty() ? "" : "; ") + key + " " + (found.contains(key) ? found[key].dump() : "missing") +
               " in the folder, " + value.dump() + " now";
    if (!why.empty())
      throw BatchError("'" + dir.string() + "' holds another shard (" + why +
                       "): a task resumes only its own shard; move the folder away or choose another --out");
  } else if (fs::exists(dir / "summary.json")) {
    BatchResult found;
    detail::readSummaryMeta(dir / "summary.json", found);
    const std::string why = detail::differentSweep(found.meta, detail::emptyResult(spec, 0).meta);
    if (!why.empty()) throw BatchError("'" + dir.string() + "' holds another sweep (" + why + ")");
  }
  io::prepareOutputDir(dir);
  io::writeFileAtomic(file, want);
}

}  // namespace conav::experiment
