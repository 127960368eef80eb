// `conav status DIR`: which cells and shards of a batch or sweep folder are complete, running, failed or missing.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "conav/experiment/cluster.hpp"

namespace conav::app {

namespace {

struct StatusArgs {
  std::string dir;
  bool json = false, quiet = false, no_slurm = false, tasks = false;
};

std::string counted(const experiment::FolderState& f) {
  return f.trials > 0 ? std::to_string(f.done) + "/" + std::to_string(f.trials) + " trials" : "";
}

void printStatus(const experiment::FolderStatus& st, const std::string& dir) {
  int complete = 0;
  for (const auto& c : st.cells) complete += c.cell.state == "complete" ? 1 : 0;
  std::printf("conav status %s: %s, %d of %zu %s complete%s%s\n", dir.c_str(), st.kind.c_str(), complete,
              st.cells.size(), st.kind == "sweep" ? "cells" : "batches",
              st.array_job.empty() ? "" : (", Slurm array job " + st.array_job).c_str(),
              st.merge_job.empty() ? "" : (", merge job " + st.merge_job).c_str());
  for (const auto& c : st.cells) {
    std::printf("  %-9s %-18s %s%s%s\n", c.cell.state.c_str(), counted(c.cell).c_str(), c.cell.dir.c_str(),
                c.cell.detail.empty() ? "" : ": ", c.cell.detail.c_str());
    for (const auto& s : c.shards) {
      if (c.cell.state == "complete" && s.state == "complete") continue;  // a merged cell's shards: only the odd ones
      std::printf("    %-9s %-16s %s (task %d)%s%s\n", s.state.c_str(), counted(s).c_str(), s.dir.c_str(), s.task,
                  s.detail.empty() ? "" : ": ", s.detail.c_str());
    }
  }
}

int runStatus(const StatusArgs& a) {
  experiment::FolderStatus st;
  try {
    st = experiment::folderStatus(a.dir);
    if (st.plan && !a.no_slurm && !st.array_job.empty())
      st = experiment::folderStatus(a.dir, experiment::slurmTaskStates(st.array_job));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav status: %s\n", e.what());
    return kExitBadInput;
  }
  if (a.json) std::fputs(experiment::folderStatusJson(st, a.dir).c_str(), stdout);
  else if (!a.quiet) printStatus(st, a.dir);
  if (a.tasks) return st.tasksComplete() ? 0 : 1;
  return st.complete() ? 0 : 1;
}

}  // namespace

void addStatusCommand(CLI::App& app, Registry& registry) {
  auto a = std::make_shared<StatusArgs>();
  auto* sub = app.add_subcommand(
      "status",
      "Say which cells and shards of a batch or sweep folder are complete, running (rows without a finished "
      "summary), failed (a task's failure record, a Slurm state that ended it), foreign (another shard's identity) "
      "or missing. Exit 0 when every cell is complete, 1 otherwise, 2 when DIR is not such a folder.\n"
      "Example: conav status out/sweep-k --json");
  sub->add_option("dir", a->dir, "the --out of `conav batch` or `conav sweep` (local or --backend slurm)")->required();
  sub->add_flag("--json", a->json, "the same as JSON on stdout (cells, each with its shards: dir, state, done, trials, detail)");
  sub->add_flag("--quiet,-q", a->quiet, "print nothing: only the exit status");
  sub->add_flag("--no-slurm", a->no_slurm, "do not ask sacct/squeue for the tasks' Slurm states");
  sub->add_flag("--tasks", a->tasks,
                "exit 0 when every task's shard of a cluster plan is complete and its own (the merge job's check), "
                "whether merged or not");
  registry.add(sub, [a]() { return runStatus(*a); });
}

}  // namespace conav::app
