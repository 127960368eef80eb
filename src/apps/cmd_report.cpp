// `conav report DIR... [--out DIR]`: report.md and its figures from batch outputs: the outcome table per
// plant and condition (the paper's row for comparison) and outcome bars, histograms of the closest approach
// with the Proposition 3 bound marked, trajectory montages, and the conditions side by side on the same
// scenarios. Every figure is drawn with cairo (conav::plot) and written as PNG and PDF.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "conav/plot/plot.hpp"
#include "conav/experiment/batch.hpp"
#include "conav/io/logs.hpp"
#include "conav/io/scenario.hpp"
#include "conav/experiment/sweep.hpp"

namespace fs = std::filesystem;

namespace conav::app {

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// PNG (1.5 px per point) and PDF of one figure; a plotting failure is an output error.
void figure(const fs::path& stem, double w, double h, const std::function<void(plot::Painter&)>& draw) {
  try {
    plot::writeFigure(stem, w, h, draw, {plot::Format::Png, plot::Format::Pdf}, 1.5);
  } catch (const plot::PlotError& e) {
    throw io::OutputError(e.what());
  }
}

// ---- the batches -----------------------------------------------------------

struct Loaded {
  std::string dir, label;
  std::string cell;  ///< a sweep cell's axis labels ("eq5 lab"); empty for a plain batch
  experiment::BatchResult batch;
  experiment::BatchAggregate agg;
};

int conditionRank(const std::string& c) {
  return c == "proposed" ? 0 : c == "collision-only" ? 1 : c == "none" ? 2 : 3;
}

// ---- figures -----------------------------------------------------------------

plot::OutcomeRow outcomeRow(const Loaded& l) {
  plot::OutcomeRow r;
  r.label = l.label;
  for (const auto& t : l.batch.trials) {
    switch (t.summary.outcome) {
      case io::Outcome::ReachedGoal: ++r.reached; break;
      case io::Outcome::Collided: ++r.collided; break;
      case io::Outcome::Timeout: ++r.timeout; break;
      case io::Outcome::OperatorStopped: ++r.stopped; break;
      case io::Outcome::Error: ++r.error; break;
    }
  }
  return r;
}

void drawHistogram(const Loaded& l, double x_max, const fs::path& stem) {
  plot::DistanceHistogram h;
  h.title = "Closest approach: " + l.label;
  int beyond = 0;
  for (const auto& t : l.batch.trials) {
    h.distance.push_back(t.summary.min_obstacle_distance);
    h.reached.push_back(t.summary.reached_goal);
    beyond += t.summary.min_obstacle_distance >= x_max ? 1 : 0;
  }
  h.subtitle = std::to_string(l.agg.trials) + " trials, " + std::to_string(l.agg.reached_goal) +
               " reached the goal; closest " + fmt("%.3f m", l.agg.min_obstacle_distance) +
               (beyond > 0 ? "; " + std::to_string(beyond) + " beyond " + fmt("%.2f m", x_max) + " in the last bin" : "");
  h.x_max = x_max;
  h.bound = l.agg.proposition3_bound;
  h.robot_radius = l.batch.params.robot.radius;
  figure(stem, 480, 300, [&](plot::Painter& p) { plot::drawDistanceHistogram(p, {8, 6, 466, 288}, h); });
}

std::string outcomeWord(const io::EpisodeSummary& s) {
  switch (s.outcome) {
    case io::Outcome::ReachedGoal: return "reached after " + fmt("%.1f s", s.duration_s);
    case io::Outcome::Collided: return "collided";
    case io::Outcome::Timeout: return "timed out";
    case io::Outcome::OperatorStopped: return "stopped";
    case io::Outcome::Error: return "error";
  }
  return "?";
}

plot::TrajectoryTile tile(const Loaded& l, const experiment::TrialResult& t, const std::string& heading) {
  plot::TrajectoryTile tl;
  tl.title = heading;
  tl.subtitle = outcomeWord(t.summary) + ", closest " + fmt("%.3f m", t.summary.min_obstacle_distance);
  tl.scenario = experiment::trialScenario(l.batch, t);  // the batch's own record of the scene
  tl.end_t = t.summary.duration_s;
  for (const auto& s : t.trajectory) {
    tl.x.push_back(s.x);
    tl.y.push_back(s.y);
  }
  tl.failed = !t.summary.reached_goal;
  tl.lambda_a = l.batch.params.guidance.lambda_a;
  tl.stop_distance = l.batch.params.pilot.stop_distance;
  tl.robot_radius = l.batch.params.robot.radius;
  return tl;
}

/// Up to `count` distinct trials: failures first (at most count − 3), then the
/// closest passes (up to count − 1 in all), then the first trials.
std::vector<std::size_t> pickTrials(const Loaded& l, std::size_t count) {
  std::vector<std::size_t> order, by_distance(l.batch.trials.size());
  std::set<std::size_t> seen;
  auto add = [&](std::size_t i, std::size_t limit) {
    if (order.size() < limit && seen.insert(i).second) order.push_back(i);
  };
  for (const int f : l.agg.failures) add(static_cast<std::size_t>(f), count > 3 ? count - 3 : count);
  for (std::size_t i = 0; i < by_distance.size(); ++i) by_distance[i] = i;
  std::stable_sort(by_distance.begin(), by_distance.end(), [&](std::size_t a, std::size_t b) {
    return l.batch.trials[a].summary.min_obstacle_distance < l.batch.trials[b].summary.min_obstacle_distance;
  });
  for (const std::size_t i : by_distance)
    if (l.batch.trials[i].summary.reached_goal) add(i, count > 1 ? count - 1 : count);
  for (std::size_t i = 0; i < l.batch.trials.size(); ++i) add(i, count);
  return order;
}

constexpr double kTile = 200;

/// Tiles in a grid of `cols` columns under a title.
void drawTiles(const fs::path& stem, const std::string& title, const std::vector<plot::TrajectoryTile>& tiles,
               std::size_t cols) {
  const std::size_t rows = std::max<std::size_t>(1, (tiles.size() + cols - 1) / cols);
  figure(stem, static_cast<double>(cols) * kTile, static_cast<double>(rows) * kTile + 24, [&](plot::Painter& p) {
    p.text(6, 16, title, 11, plot::colors::kText, plot::Align::Left, true);
    for (std::size_t k = 0; k < tiles.size(); ++k)
      plot::drawTrajectoryTile(
          p, {static_cast<double>(k % cols) * kTile + 4, 24 + static_cast<double>(k / cols) * kTile + 2, kTile - 8, kTile - 6},
          tiles[k]);
  });
}

std::vector<std::size_t> drawMontage(const Loaded& l, const fs::path& stem) {
  const auto picked = pickTrials(l, 9);
  std::vector<plot::TrajectoryTile> tiles;
  for (const std::size_t i : picked) {
    const auto& t = l.batch.trials[i];
    tiles.push_back(tile(l, t, "seed " + std::to_string(t.summary.seed)));
  }
  drawTiles(stem, "Trajectories: " + l.label, tiles, 3);
  return picked;
}

/// Same scenarios under each condition: rows = seeds, columns = conditions.
std::vector<std::uint64_t> drawComparison(const std::vector<const Loaded*>& cols, const fs::path& stem) {
  std::vector<std::map<std::uint64_t, const experiment::TrialResult*>> by_seed(cols.size());
  for (std::size_t c = 0; c < cols.size(); ++c)
    for (const auto& t : cols[c]->batch.trials) by_seed[c][t.summary.seed] = &t;
  std::vector<std::uint64_t> common;
  for (const auto& [seed, t] : by_seed[0]) {
    bool everywhere = true;
    for (std::size_t c = 1; c < cols.size(); ++c) everywhere = everywhere && by_seed[c].count(seed) > 0;
    if (everywhere) common.push_back(seed);
  }
  if (common.empty()) return {};
  // Most telling first: seeds where the first column reached the goal and another did not.
  auto score = [&](std::uint64_t seed) {
    int s = 0;
    for (std::size_t c = 1; c < cols.size(); ++c) s += by_seed[c][seed]->summary.reached_goal ? 0 : 1;
    return (by_seed[0][seed]->summary.reached_goal ? 10 : 0) + s;
  };
  std::stable_sort(common.begin(), common.end(), [&](std::uint64_t a, std::uint64_t b) { return score(a) > score(b); });
  common.resize(std::min<std::size_t>(common.size(), 4));
  std::vector<plot::TrajectoryTile> tiles;
  for (const auto seed : common)
    for (std::size_t c = 0; c < cols.size(); ++c)
      tiles.push_back(tile(*cols[c], *by_seed[c][seed], cols[c]->batch.meta.condition + ", seed " + std::to_string(seed)));
  drawTiles(stem, "The same scenarios, " + cols[0]->batch.meta.plant + " plant", tiles, cols.size());
  return common;
}

// ---- report.md ------------------------------------------------------------------

std::string md(double v, const char* f = "%.3f") { return std::isfinite(v) && v >= 0 ? fmt(f, v) : "–"; }

std::string slug(const std::string& s) {
  std::string o;
  for (const char ch : s)
    if (std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '-') o += ch;
    else if (o.empty() || o.back() != '_') o += '_';
  return o;
}

/// Orders the batches by plant, operator and condition, and numbers labels that would repeat.
void sortAndLabel(std::vector<Loaded>& loaded) {
  std::stable_sort(loaded.begin(), loaded.end(), [](const Loaded& a, const Loaded& b) {
    const auto& ma = a.batch.meta;
    const auto& mb = b.batch.meta;
    if (ma.plant != mb.plant) return ma.plant < mb.plant;
    if (ma.op != mb.op) return ma.op < mb.op;
    return conditionRank(ma.condition) < conditionRank(mb.condition);
  });
  std::map<std::string, int> label_count;
  for (auto& l : loaded)
    if (++label_count[l.label] > 1) l.label += " #" + std::to_string(label_count[l.label]);

}

/// The distance axis every histogram shares (m).
double distanceAxis(const std::vector<Loaded>& loaded) {
  // One distance axis for every plot, so that the conditions compare at a glance; what lies
  // beyond 0.6 m (far from every obstacle) is not the interesting part.
  double x_max = 0.3;
  for (const auto& l : loaded)
    for (const auto& t : l.batch.trials) x_max = std::max(x_max, t.summary.min_obstacle_distance + 0.01);
  x_max = std::min(0.6, std::ceil(x_max / 0.05) * 0.05);
  return x_max;
}

/// The batches grouped by plant (and operator, when not the pilot), in the order of `loaded`.
using PlantGroups = std::map<std::string, std::vector<const Loaded*>>;

PlantGroups byPlant(const std::vector<Loaded>& loaded) {
  PlantGroups by_plant;
  for (const auto& l : loaded)
    by_plant[l.batch.meta.plant + (l.batch.meta.op == "pilot" ? "" : " " + l.batch.meta.op)].push_back(&l);
  return by_plant;
}

/// The outcome rates with their Wilson 95 % intervals and the per-trial metrics' means (io/trial_metrics.hpp).
std::string ratesSection(const std::vector<Loaded>& loaded) {
  auto rate = [](const io::RateInterval& i) {
    return fmt("%.4f", i.rate) + " [" + fmt("%.4f", i.lo) + ", " + fmt("%.4f", i.hi) + "]";
  };
  std::string r = "## Rates (Wilson 95 % intervals) and the literature's metrics\n\n";
  r += "| plant | operator | condition | trials | reached | collided | timed out | overridden trials |";
  const auto& fields = io::trialMetricFields();
  for (const auto& f : fields) r += std::string(" ") + f.name + " |";
  r += "\n|---|---|---|--:|--:|--:|--:|--:|";
  for (std::size_t k = 0; k < fields.size(); ++k) r += "--:|";
  r += "\n";
  for (const auto& l : loaded) {
    const auto& a = l.agg;
    const auto& m = l.batch.meta;
    r += "| " + (l.cell.empty() ? m.plant : l.cell + " " + m.plant) + " | " + m.op + " | " + m.condition + " | " +
         std::to_string(a.trials) + " | " + rate(a.reached_rate) + " | " + rate(a.collision_rate) + " | " +
         rate(a.timeout_rate) + " | " + rate(a.overridden_rate) + " |";
    for (std::size_t k = 0; k < fields.size(); ++k)
      r += " " + (k < a.metrics.size() && std::isfinite(a.metrics[k].mean) ? fmt("%.4g", a.metrics[k].mean) : "–") + " |";
    r += "\n";
  }
  r += "\nThe metrics are means over the trials where they are defined (docs/outputs.md defines each).\n\n";
  return r;
}

/// The title, the outcome table, the failed acceptance checks and the outcome bars (out/outcomes.*).
std::string outcomesSection(const std::vector<Loaded>& loaded, const std::vector<std::string>& dirs,
                            const std::string& out, const std::string& sweeps) {
  std::string r = "# conav batch report\n\n";
  r += "Written by `conav report";
  for (const auto& d : dirs) r += " " + d;
  r += "`. Protocol: the paper's Section VI-A (5 random non-overlapping circles, start and goal at least "
       "lambda_a from every obstacle); trial i of a sweep with seed S is `conav run --seed S+i`.\n\n";
  r += sweeps;
  r += "## Outcomes\n\n";
  r += "| plant | operator | condition | trials | reached goal | collisions | timeouts | min obstacle distance (m): all "
       "(reached the goal) | Prop. 3 bound (m) | max final goal distance (m) | mean time to goal (s) | plan failures / plans | "
       "replanning p50 / p99 (ms) | \\|f\\| p99 / max | acceptance |\n";
  r += "|---|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|---|\n";
  r += "| paper (Sec. VI-A) | virtual pilot | proposed | 100 | 100 | – | – | 0.19 (0.19) | – | 0.25 | – | – | – | – | – |\n";
  for (const auto& l : loaded) {
    const auto& a = l.agg;
    const auto& m = l.batch.meta;
    r += "| " + (l.cell.empty() ? m.plant : l.cell + " " + m.plant) + " | " + m.op + " | " + m.condition + " | " +
         std::to_string(a.trials) + " | " +
         std::to_string(a.reached_goal) + " | " + std::to_string(a.collisions) + " | " + std::to_string(a.timeouts) +
         " | " + md(a.min_obstacle_distance) + " (" + md(a.min_obstacle_distance_reached) + ") | " +
         md(a.proposition3_bound) + " | " +
         md(a.max_final_goal_distance) + " | " + md(a.mean_time_to_goal, "%.2f") + " | " +
         (a.plans > 0 ? std::to_string(a.plan_failures) + " / " + std::to_string(a.plans) : "–") + " | " +
         (a.plans > 0 ? md(a.plan_time_p50 * 1e3, "%.1f") + " / " + md(a.plan_time_p99 * 1e3, "%.1f") : "–") + " | " +
         md(a.force_p99, "%.2f") + " / " + md(a.force_max, "%.2f") + " | " + (a.passed ? "passed" : "**failed**") +
         " |\n";
  }
  r += "\nThe paper's figures are over its 100 trials, all of which reached the goal.\n\n";
  r += "Acceptance (the paper's Section VI-A checks, meant for `proposed`): every trial reaches the goal, no collision, "
       "minimum obstacle distance (robot centre to the nearest obstacle edge) at least the Proposition 3 bound "
       "lambda_a - ln((v_u + k)/k), maximum final goal distance at most pilot.stop_distance. \\|f\\| is the force "
       "in command space over every force-loop step (percentiles within ±3 %, log-binned).\n\n";
  for (const auto& l : loaded) {
    std::string failed;
    for (const auto& c : l.agg.checks)
      if (!c.passed) failed += (failed.empty() ? "" : "; ") + c.detail;
    if (!failed.empty()) r += "- " + l.label + ": " + failed + "\n";
  }

  std::vector<plot::OutcomeRow> bars;
  for (const auto& l : loaded) bars.push_back(outcomeRow(l));
  figure(fs::path(out) / "outcomes", 480, 70 + 28.0 * static_cast<double>(bars.size()),
         [&](plot::Painter& p) { plot::drawOutcomeBars(p, {8, 6, 466, 58 + 28.0 * static_cast<double>(bars.size())}, "Outcomes", bars); });
  r += "\n![Outcomes](outcomes.png)\n";

  return r;
}

/// A table of closest-approach histograms per plant (out/hist-*.*).
std::string histogramsSection(const PlantGroups& by_plant, double x_max, const std::string& out) {
  std::string r = "\n## Minimum obstacle distance\n\nOne count per trial (bins of 1 cm, the same distance axis in "
                  "every plot, larger distances in the last bin). Red line: the Proposition 3 bound; grey dashed: "
                  "the robot radius R (contact); green dashed: the paper's minimum, 0.19 m. Red bars: trials that "
                  "did not reach the goal.\n\n";
  for (const auto& [plant, group] : by_plant) {
    r += "### " + plant + "\n\n|";
    for (const auto* l : group) r += " " + l->batch.meta.condition + " |";
    r += "\n|";
    for (std::size_t i = 0; i < group.size(); ++i) r += "---|";
    r += "\n|";
    for (const auto* l : group) {
      const std::string png = "hist-" + slug(l->label) + ".png";
      drawHistogram(*l, x_max, fs::path(out) / ("hist-" + slug(l->label)));
      r += " ![" + l->label + "](" + png + ") |";
    }
    r += "\n\n";
  }
  return r;
}

/// Per plant: the side-by-side comparison of conditions and each batch's montage (out/compare-*.*, montage-*.*).
std::string trajectoriesSection(const PlantGroups& by_plant, const std::string& out) {
  std::string r = "## Trajectories\n\nTop-down, y up. Grey discs: obstacles; light grey: the f_c activation band "
                  "lambda_a around them; green: start and heading; red cross and circle: goal and the pilot's stop "
                  "distance; blue: the robot's path; a red ring marks where a failed trial ended; axes in metres "
                  "with a scale bar. Tiles: failures first, then the closest passes. Every figure is also a PDF next "
                  "to its PNG.\n\n";
  for (const auto& [plant, group] : by_plant) {
    if (group.size() > 1) {
      const std::string png = "compare-" + slug(plant) + ".png";
      const auto seeds = drawComparison(group, fs::path(out) / ("compare-" + slug(plant)));
      if (!seeds.empty()) {
        r += "### " + plant + ": the same scenarios under each condition\n\nColumns:";
        for (const auto* l : group) r += " " + l->batch.meta.condition;
        r += "; seeds";
        for (const auto s : seeds) r += " " + std::to_string(s);
        r += ".\n\n![" + plant + "](" + png + ")\n\n";
      }
    }
    for (const auto* l : group) {
      const std::string png = "montage-" + slug(l->label) + ".png";
      const auto picked = drawMontage(*l, fs::path(out) / ("montage-" + slug(l->label)));
      r += "### " + l->label + "\n\nSeeds";
      for (const auto i : picked) r += " " + std::to_string(l->batch.trials[i].summary.seed);
      r += ".\n\n![" + l->label + "](" + png + ")\n\n";
    }
  }

  return r;
}

/// The first failed trials of each batch with their replay commands.
std::string failuresSection(const std::vector<Loaded>& loaded) {
  std::string r;
  r += "## Failures\n\n";
  bool any = false;
  for (const auto& l : loaded) {
    if (l.agg.failures.empty()) continue;
    any = true;
    r += "### " + l.label + " (" + std::to_string(l.agg.failures.size()) + ")\n\n| seed | outcome | min obstacle "
         "distance (m) | final goal distance (m) | replay |\n|--:|---|--:|--:|---|\n";
    constexpr std::size_t kListed = 25;
    for (std::size_t k = 0; k < l.agg.failures.size() && k < kListed; ++k) {
      const auto& t = l.batch.trials[static_cast<std::size_t>(l.agg.failures[k])];
      r += "| " + std::to_string(t.summary.seed) + " | " + io::toString(t.summary.outcome) + " | " +
           md(t.summary.min_obstacle_distance) + " | " + md(t.summary.final_goal_distance) + " | `" +
           experiment::replayCommand(l.batch.meta, t) + "` |\n";
    }
    if (l.agg.failures.size() > kListed)
      r += "\n… and " + std::to_string(l.agg.failures.size() - kListed) + " more in `" + l.dir + "/summary.json`.\n";
    r += "\n";
  }
  if (!any) r += "None: every trial reached the goal.\n\n";

  return r;
}

/// Where each batch came from: directory, config, choices, seeds, shard, wall time, threads.
std::string runsSection(const std::vector<Loaded>& loaded) {
  std::string r;
  r += "## Runs\n\n| directory | config (hash) | plant | operator | planner | condition | seeds | shard | wall | "
       "threads |\n|---|---|---|---|---|---|---|---|--:|--:|\n";
  for (const auto& l : loaded) {
    const auto& m = l.batch.meta;
    const experiment::TrialRange tr = experiment::shardTrials(m.trials, m.shard);
    r += "| " + l.dir + " | " + m.config_path + " (" + m.config_hash + ") | " + m.plant + " | " + m.op + " | " +
         m.planner + " | " + m.condition + " | " + std::to_string(experiment::trialSeed(m.seed, tr.begin)) + ".." +
         std::to_string(experiment::trialSeed(m.seed, tr.end - 1)) + " | " +
         (m.merged_from.empty() ? m.shard.str() : "merged from " + std::to_string(m.merged_from.size())) + " | " +
         (l.batch.elapsed_s >= 0 ? fmt("%.1f s", l.batch.elapsed_s) : "–") + " | " +
         (m.jobs > 0 ? std::to_string(m.jobs) : "–") + " |\n";
  }
  return r;
}

/// report.md and the plots; throws OutputError.
void writeReport(std::vector<Loaded>& loaded, const std::vector<std::string>& dirs, const std::string& out,
                 const std::string& sweeps) {
  sortAndLabel(loaded);
  const double x_max = distanceAxis(loaded);
  const PlantGroups by_plant = byPlant(loaded);
  std::string r = outcomesSection(loaded, dirs, out, sweeps);
  r += ratesSection(loaded);
  r += histogramsSection(by_plant, x_max, out);
  r += trajectoriesSection(by_plant, out);
  r += failuresSection(loaded);
  r += runsSection(loaded);
  io::writeFileAtomic(fs::path(out) / "report.md", r);
}

int runReport(const std::vector<std::string>& dirs, std::string out) {
  std::vector<Loaded> loaded;
  std::string sweeps;
  const int rc = exitCodeOf<experiment::BatchError, io::OutputError>("conav report", [&] {
    if (out.empty()) {
      if (dirs.size() > 1) throw experiment::BatchError("several batch directories: say where the report goes with --out DIR");
      out = dirs.front();
    }
    // A sweep folder stands for its cells' batches, each labelled with its axes' values.
    std::vector<std::pair<std::string, std::string>> batches;  // directory, cell label
    for (const auto& d : dirs) {
      if (!experiment::isSweepDir(d)) {
        batches.emplace_back(d, "");
        continue;
      }
      const experiment::SweepManifest m = experiment::readSweepManifest(d);
      sweeps += "## Sweep " + d + "\n\n```\n" + m.command + "\n```\n\nCells: the rows below whose plant column starts "
                "with the values of ";
      for (std::size_t i = 0; i < m.axes.size(); ++i) sweeps += (i > 0 ? ", " : "") + m.axes[i].name;
      sweeps += " (sweep.csv and sweep.md in " + d + " tabulate them).\n\n";
      for (const auto& c : m.cells) {
        std::string label;
        for (const auto& v : c.labels) label += (label.empty() ? "" : " ") + v;
        batches.emplace_back((fs::path(d) / c.dir).string(), label);
      }
    }
    for (const auto& [d, cell] : batches) {
      Loaded l;
      l.dir = d;
      l.cell = cell;
      l.batch = experiment::readBatch(d);
      l.agg = experiment::aggregate(l.batch);
      const auto& m = l.batch.meta;
      l.label = (cell.empty() ? "" : cell + " ") + m.plant + " " + m.condition;
      if (m.op != "pilot") l.label += " " + m.op;
      if (m.planner != "nh-rrt") l.label += " " + m.planner;
      loaded.push_back(std::move(l));
    }
    io::prepareOutputDir(out);
    writeReport(loaded, dirs, out, sweeps);
    return 0;
  });
  if (rc != 0) return rc;
  std::printf("conav report: wrote %s/report.md and its figures (PNG and PDF) from %zu batch director%s\n", out.c_str(),
              loaded.size(), loaded.size() == 1 ? "y" : "ies");
  return 0;
}

}  // namespace

void addReportCommand(CLI::App& app, Registry& registry) {
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto* sub = app.add_subcommand(
      "report",
      "Write report.md and its figures as PNG and PDF (outcome table and bars, closest-approach histograms, "
      "trajectory montages) from "
      "`conav batch` outputs or `conav sweep` folders (every cell); give several to put conditions and plants side by "
      "side.\n"
      "Example: conav report out/kin-proposed out/kin-collision-only out/kin-none --out out/report");
  sub->add_option("dirs", *dirs, "batch output directories, or sweep folders")->required();
  sub->add_option("--out", *out, "report directory (default: the batch directory, when there is one)");
  registry.add(sub, [dirs, out]() { return runReport(*dirs, *out); });
}

}  // namespace conav::app
