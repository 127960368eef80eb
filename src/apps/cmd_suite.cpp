// `conav suite run | compare | accept`: regression suites (docs/suites.md). run: every case of a suite file
// into a folder of run folders, on the batch engine (Ctrl-C and --resume as for `conav batch`); compare: case
// by case against a baseline, with side-by-side videos of the cases that changed, exit 0 / 1 (regressions) /
// 2 (bad input); accept: a run's metrics become the checked-in baseline.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "conav/render/episode_render.hpp"
#include "conav/io/logs.hpp"
#include "conav/suite/suite.hpp"
#include "progress.hpp"

namespace fs = std::filesystem;

namespace conav::app {

namespace {

struct SuiteRunArgs {
  std::string suite, config, out;
  std::vector<std::string> sets;
  int jobs = 0;
  bool resume = false, quiet = false;
};

struct SuiteCompareArgs {
  std::string baseline, now, out;
  int width = 480, height = 360;
  double fps = 20.0;
  bool no_videos = false, quiet = false;
};

struct SuiteAcceptArgs {
  std::string now, to;
};

int runSuiteCommand(const SuiteRunArgs& a) {
  suite::Suite s;
  const int loaded = exitCodeOf<std::exception>("conav suite run", [&] {
    s = suite::loadSuite(a.suite, a.config, a.sets);
    return 0;
  });
  if (loaded != 0) return loaded;
  installStopHandlers();
  ProgressBar bar(a.quiet, "conav suite run");
  suite::SuiteResult r;
  // OutputError, BatchError (another suite's folder on --resume) or SuiteError: all bad input
  const int ran = exitCodeOf<std::exception>("conav suite run", [&] {
    r = suite::runSuite(s, a.out, a.jobs, a.resume, [&bar](const experiment::BatchProgress& p) { bar(p); }, &stopRequests());
    return 0;
  });
  if (ran != 0) return ran;
  if (!r.complete) {
    std::fprintf(stderr, "conav suite run: stopped with %zu of %zu cases done; the same command with --resume goes on\n",
                 r.cases.size(), s.cases.size());
    return stoppedExitCode();
  }
  int reached = 0, errors = 0;
  for (const auto& c : r.cases) {
    reached += c.reached_goal;
    errors += c.outcome == "error";
    if (!a.quiet)
      std::printf("  %-28s %-9s %-12s after %6.2f s, closest %.3f m, max |f| %.3f\n", c.name.c_str(), c.plant.c_str(),
                  c.outcome.c_str(), c.duration_s, c.closest_approach_m, c.max_force);
  }
  std::printf("conav suite run: %zu cases, %d reached the goal, %d errors; wrote %s/{suite.json,suite.csv,cases/}\n",
              r.cases.size(), reached, errors, a.out.c_str());
  return errors > 0 ? 1 : 0;
}

int compareCommand(const SuiteCompareArgs& a) {
  suite::SuiteResult base, now;
  const int read = exitCodeOf<std::exception>("conav suite compare", [&] {
    base = suite::readSuiteResult(a.baseline);
    now = suite::readSuiteResult(a.now);
    if (!now.complete)
      throw suite::SuiteError(a.now + ": an unfinished suite run (finish it with `conav suite run ... --resume`)");
    if (!base.complete)
      throw suite::SuiteError(a.baseline + ": an unfinished suite run cannot be a baseline (its missing cases would "
                                           "count as added)");
    if (!a.no_videos) {
      render::RenderOptions o;
      o.video.width = a.width;
      o.video.height = a.height;
      o.video.fps = a.fps;
      render::checkRenderOptions(o);
    }
    return 0;
  });
  if (read != 0) return read;
  const suite::Comparison c = suite::compare(base, now, now.tolerances);
  suite::CompareOptions o;
  o.width = a.width;
  o.height = a.height;
  o.fps = a.fps;
  o.videos = !a.no_videos;
  const int wrote = exitCodeOf<std::exception>("conav suite compare", [&] {
    suite::writeComparison(a.out, c, base, now, o, [&](const std::string& line) {
      if (!a.quiet) std::fprintf(stderr, "conav suite compare: %s\n", line.c_str());
    });
    return 0;
  });
  if (wrote != 0) return wrote;
  for (const auto& k : c.cases) {
    if (k.change == suite::Change::Unchanged) continue;
    std::string what;
    for (const auto& m : k.metrics)
      if (m.worse || m.better) what += (what.empty() ? "" : ", ") + m.metric + " " + m.baseline + " -> " + m.now;
    std::printf("  %-12s %s%s%s\n", suite::toString(k.change), k.name.c_str(), what.empty() ? "" : ": ", what.c_str());
  }
  std::printf("conav suite compare: %d regressions, %d improvements, %d unchanged, %d added, %d missing; wrote "
              "%s/{compare.md,compare.html,compare.json}\n",
              c.regressions, c.improvements, c.unchanged, c.added, c.missing, a.out.c_str());
  return c.exitCode();
}

int acceptCommand(const SuiteAcceptArgs& a) {
  return exitCodeOf<std::exception>("conav suite accept", [&] {
    suite::SuiteResult r = suite::readSuiteResult(a.now);
    if (!r.complete) throw suite::SuiteError(a.now + ": an unfinished suite run cannot be a baseline");
    for (auto& c : r.cases) c.dir.clear();  // metrics only: the run folders stay where they are
    io::writeFileAtomic(a.to, suite::suiteJson(r));
    std::printf("conav suite accept: %zu cases of %s are the baseline in %s\n", r.cases.size(), a.now.c_str(),
                a.to.c_str());
    return 0;
  });
}

}  // namespace

void addSuiteCommand(CLI::App& app, Registry& registry) {
  auto* suite = app.add_subcommand("suite",
                                   "Regression suites: run a suite file's cases, compare with a baseline (side-by-side "
                                   "videos of what changed), accept a run as the baseline (docs/suites.md)");
  suite->require_subcommand(1);

  auto r = std::make_shared<SuiteRunArgs>();
  auto* run = suite->add_subcommand(
      "run", "Run every case of SUITE.yaml into --out: cases/NAME/ (conav run's files), suite.json and suite.csv.\n"
             "Example: conav suite run configs/suites/regression.yaml --out out/suite");
  run->add_option("suite", r->suite, "suite file (YAML), e.g. configs/suites/regression.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--config", r->config, "parameter file replacing the suite's `config:`");
  addSetOption(run, r->sets);
  run->add_option("--jobs,-j", r->jobs, "threads (0: all cores)")->capture_default_str();
  run->add_option("--out", r->out, "output folder (created if missing)")->required();
  run->add_flag("--resume", r->resume, "keep the finished cases of the same suite in --out and run the rest");
  run->add_flag("--quiet,-q", r->quiet, "no progress on stderr and no per-case lines");
  registry.add(run, [r] { return runSuiteCommand(*r); });

  auto c = std::make_shared<SuiteCompareArgs>();
  auto* cmp = suite->add_subcommand(
      "compare",
      "Compare NEW (a suite folder) with BASELINE (a suite folder or an accepted suite.json): compare.md, "
      "compare.html and a side-by-side video of every changed case under --out. Exit 0: no regression; 1: a "
      "regression or a missing case; 2: bad input.\n"
      "Example: conav suite compare configs/suites/regression.baseline.json out/suite --out out/compare");
  cmp->add_option("baseline", c->baseline, "the accepted run: a suite folder or suite.json")->required();
  cmp->add_option("new", c->now, "the run to judge: a `conav suite run --out` folder")->required();
  cmp->add_option("--out", c->out, "output folder (created if missing)")->required();
  cmp->add_option("--width", c->width, "width of each side of a video (pixels)")->capture_default_str();
  cmp->add_option("--height", c->height, "height of the videos (pixels)")->capture_default_str();
  cmp->add_option("--fps", c->fps, "frames per second")->capture_default_str();
  cmp->add_flag("--no-videos", c->no_videos, "tables only");
  cmp->add_flag("--quiet,-q", c->quiet, "no progress on stderr");
  registry.add(cmp, [c] { return compareCommand(*c); });

  auto a = std::make_shared<SuiteAcceptArgs>();
  auto* acc = suite->add_subcommand(
      "accept", "Make a suite run the baseline: write its metrics (no videos, no logs) to --to.\n"
                "Example: conav suite accept out/suite --to configs/suites/regression.baseline.json");
  acc->add_option("new", a->now, "a `conav suite run --out` folder")->required();
  acc->add_option("--to", a->to, "the baseline file to write (suite.json format)")->required();
  registry.add(acc, [a] { return acceptCommand(*a); });
}

}  // namespace conav::app
