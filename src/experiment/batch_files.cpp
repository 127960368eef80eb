#include "conav/experiment/batch.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "conav/config/params_yaml.hpp"
#include "conav/io/csv.hpp"
#include "conav/io/logs.hpp"
#include "batch_internal.hpp"

namespace conav::experiment {

namespace fs = std::filesystem;
using json = nlohmann::json;
using detail::num;

namespace {

// trials.csv's columns: the summary's, the metrics' (io::trialMetricFields), `error` when written (the
// message of a trial that threw; readers take folders without it) and the four wall-clock ones, which stay last.
std::string trialsHeader(bool written) {
  std::string h = "trial,seed,scenario,outcome,";
  for (const io::SummaryField& f : io::summaryFields()) h += std::string(f.name) + ',';
  for (const io::MetricField& m : io::trialMetricFields()) h += std::string(m.name) + ',';
  return h + (written ? "error," : "") + "wall_s,plan_time_median_s,plan_time_p99_s,plan_time_max_s";
}
const char* const kHistogramsHeader = "trial,quantity,bin,lo,hi,count";
const char* const kTrajectoriesHeader = "trial,t,x,y,theta";
const char* const kForceQuantity = "force";
const char* const kPlanTimeQuantity = "plan_time_s";

Outcome parseOutcome(const std::string& s) {
  for (const Outcome o :
       {Outcome::ReachedGoal, Outcome::Collided, Outcome::Timeout, Outcome::OperatorStopped, Outcome::Error})
    if (s == toString(o)) return o;
  throw BatchError("unknown outcome '" + s + "'");
}

[[noreturn]] void batchFail(const std::string& message) { throw BatchError(message); }

/// A batch file read by column name; errors are BatchErrors naming the file and the line.
io::CsvTable batchCsv(const fs::path& path, const std::string& header, bool drop_partial_tail = false) {
  return io::CsvTable(path, header, batchFail, drop_partial_tail, "error");
}

std::string readText(const fs::path& path) {
  std::string text;
  if (!io::readTextFile(path, text)) throw BatchError("cannot read '" + path.string() + "' (not a batch output directory?)");
  return text;
}

/// One row of trials.csv, its seed checked against the sweep's.
/// `meta`: the seed rule (a suite's cases have seeds of their own).
TrialResult parseTrialRow(const io::CsvTable& t, std::size_t i, const BatchMeta& meta) {
  const std::uint64_t sweep_seed = meta.seed;
  TrialResult r;
  EpisodeSummary& s = r.summary;
  r.trial = static_cast<int>(t.integer(i, "trial"));
  s.seed = static_cast<std::uint64_t>(t.integer(i, "seed"));
  if (meta.suite.empty() && s.seed != trialSeed(sweep_seed, r.trial))
    t.fail(i, "seed " + std::to_string(s.seed) + " is not run.seed + trial = " +
                  std::to_string(trialSeed(sweep_seed, r.trial)));
  s.scenario = t.str(i, "scenario");
  try {
    s.outcome = parseOutcome(t.str(i, "outcome"));
  } catch (const BatchError& e) {
    t.fail(i, e.what());
  }
  for (const io::SummaryField& f : io::summaryFields()) {
    if (f.real) s.*f.real = t.real(i, f.name);
    else if (f.integer) s.*f.integer = t.integer(i, f.name);
    else if (f.count) s.*f.count = static_cast<int>(t.integer(i, f.name));
    else if (f.flag) s.*f.flag = t.flag(i, f.name);
    else s.*f.text = t.str(i, f.name);
  }
  for (const io::MetricField& m : io::trialMetricFields()) s.metrics.*m.member = t.real(i, m.name);
  s.wall_s = t.real(i, "wall_s");
  r.plan_time_median_s = t.real(i, "plan_time_median_s");
  r.plan_time_p99_s = t.real(i, "plan_time_p99_s");
  r.plan_time_max_s = t.real(i, "plan_time_max_s");
  if (t.has("error")) r.error = t.str(i, "error");
  return r;
}

json finiteOrNull(double v) { return std::isfinite(v) ? json(v) : json(); }

}  // namespace

namespace detail {

std::string metricsRow(const io::TrialMetrics& m) {
  std::string s;
  for (const io::MetricField& f : io::trialMetricFields()) s += num(m.*f.member) + ',';
  return s;
}

std::string trialRow(const TrialResult& t) {
  const EpisodeSummary& e = t.summary;
  std::string row = std::to_string(t.trial) + ',' + std::to_string(e.seed) + ',' + io::csvField(e.scenario) + ',' +
                    toString(e.outcome) + ',';
  for (const io::SummaryField& f : io::summaryFields()) {
    if (f.real) row += num(e.*f.real);
    else if (f.integer) row += std::to_string(e.*f.integer);
    else if (f.count) row += std::to_string(e.*f.count);
    else if (f.flag) row += e.*f.flag ? '1' : '0';
    else row += io::csvField(e.*f.text);
    row += ',';
  }
  return row + metricsRow(e.metrics) + io::csvField(t.error) + ',' + num(e.wall_s) + ',' + num(t.plan_time_median_s) +
         ',' + num(t.plan_time_p99_s) + ',' + num(t.plan_time_max_s) + '\n';
}

/// Long form: one row per non-empty bin of |f| (`force`) and of the plans' wall time (`plan_time_s`).
std::string histogramRows(const TrialResult& t) {
  std::string s;
  for (const auto& [name, h] : {std::pair<const char*, const LogHistogram*>{kForceQuantity, &t.force},
                                {kPlanTimeQuantity, &t.plan_time}}) {
    const std::vector<std::int64_t>& bins = h->bins();
    for (std::size_t b = 0; b < bins.size(); ++b) {
      if (bins[b] == 0) continue;
      char edges[64];
      std::snprintf(edges, sizeof edges, "%.6g,%.6g", h->binLo(b), h->binHi(b));
      s += std::to_string(t.trial) + ',' + name + ',' + std::to_string(b) + ',' + edges + ',' +
           std::to_string(bins[b]) + '\n';
    }
  }
  return s;
}

/// Adds histograms.csv's row i to its trial (found by `trial_of`, nullptr: not a trial of interest).
template <class Find>
void addHistogramRow(const io::CsvTable& h, std::size_t i, Find&& trial_of) {
  TrialResult* t = trial_of(h.integer(i, "trial"));
  if (t == nullptr) return;
  const std::string& q = h.str(i, "quantity");
  LogHistogram* hist = q == kForceQuantity ? &t->force : q == kPlanTimeQuantity ? &t->plan_time : nullptr;
  if (hist == nullptr)
    h.fail(i, "quantity '" + q + "' (expected " + kForceQuantity + " or " + kPlanTimeQuantity + ")");
  try {
    hist->addToBin(h.integer(i, "bin"), h.integer(i, "count"));
  } catch (const BatchError& e) {
    h.fail(i, e.what());
  }
}

std::string trajectoryRows(const TrialResult& t) {
  std::string s;
  for (const TrajectorySample& p : t.trajectory)
    s += std::to_string(t.trial) + ',' + num(p.t) + ',' + num(p.x) + ',' + num(p.y) + ',' + num(p.theta) + '\n';
  return s;
}

}  // namespace detail

std::string trialsCsv(const std::vector<TrialResult>& trials) {
  std::string s = trialsHeader(true) + "\n";
  for (const TrialResult& t : trials) s += detail::trialRow(t);
  return s;
}

std::string histogramsCsv(const std::vector<TrialResult>& trials) {
  std::string s = std::string(kHistogramsHeader) + "\n";
  for (const TrialResult& t : trials) s += detail::histogramRows(t);
  return s;
}

std::string trajectoriesCsv(const std::vector<TrialResult>& trials) {
  std::string s = std::string(kTrajectoriesHeader) + "\n";
  for (const TrialResult& t : trials) s += detail::trajectoryRows(t);
  return s;
}

namespace {

/// summary.json's counts of outcomes and its figures of distances, forces and plans, into `j`.
void outcomeFiguresJson(const BatchResult& b, const BatchAggregate& a, json& j) {
  j["trials"] = a.trials;
  j["reached_goal"] = a.reached_goal;
  j["collisions"] = a.collisions;
  j["timeouts"] = a.timeouts;
  j["operator_stopped"] = a.operator_stopped;
  j["trial_errors"] = a.errors;
  j["min_obstacle_distance"] = finiteOrNull(a.min_obstacle_distance);
  j["min_obstacle_distance_seed"] =
      a.min_obstacle_distance_trial >= 0 ? json(b.trials[static_cast<std::size_t>(a.min_obstacle_distance_trial)].summary.seed)
                                         : json();
  j["min_obstacle_distance_reached_goal"] = finiteOrNull(a.min_obstacle_distance_reached);
  j["min_clearance"] = finiteOrNull(a.min_clearance);
  j["max_final_goal_distance"] = a.max_final_goal_distance;
  j["longest_standstill_s"] = a.longest_standstill_s;
  j["standstills_over_10s"] = a.standstills_over_10s;
  j["supervised_fraction"] = a.supervised_fraction;
  j["supervised_trials"] = a.supervised_trials;
  j["mean_time_to_goal"] = a.mean_time_to_goal >= 0 ? json(a.mean_time_to_goal) : json();
  j["max_time_to_goal"] = a.max_time_to_goal >= 0 ? json(a.max_time_to_goal) : json();
  j["steps"] = a.steps;
  j["plans"] = a.plans;
  j["plan_failures"] = a.plan_failures;
  j["replan_time_s"] = {{"p50", a.plan_time_p50}, {"p90", a.plan_time_p90}, {"p99", a.plan_time_p99},
                        {"max", a.plan_time_max}};
  j["force"] = {{"p50", a.force_p50},
                {"p90", a.force_p90},
                {"p99", a.force_p99},
                {"max", a.force_max},
                {"active_fraction", a.force_active_fraction},
                {"lemma1_bound", a.lemma1_bound},
                {"within_lemma1_bound", a.force_max <= a.lemma1_bound}};
  j["proposition3_bound"] = a.proposition3_bound;
}

/// summary.json's per-metric means and maxima, Wilson intervals and acceptance checks, into `j`.
void rateFiguresJson(const BatchAggregate& a, json& j) {
  json metrics;
  const auto& fields = io::trialMetricFields();
  for (std::size_t k = 0; k < fields.size() && k < a.metrics.size(); ++k)
    metrics[fields[k].name] = {{"mean", finiteOrNull(a.metrics[k].mean)},
                               {"max", a.metrics[k].trials > 0 ? finiteOrNull(a.metrics[k].max) : json()},
                               {"trials", a.metrics[k].trials}};
  j["metrics"] = metrics;
  auto rate = [](const io::RateInterval& r) { return json{{"rate", r.rate}, {"wilson95", {r.lo, r.hi}}}; };
  j["rates"] = {{"reached_goal", rate(a.reached_rate)},
                {"collided", rate(a.collision_rate)},
                {"timed_out", rate(a.timeout_rate)},
                {"overridden_trials", rate(a.overridden_rate)}};
  json acc, detail;
  for (const auto& c : a.checks) {
    acc[c.name] = c.passed;
    detail[c.name] = c.detail;
  }
  acc["passed"] = a.passed;
  j["acceptance"] = acc;
  j["acceptance_detail"] = detail;
}

/// The failed trials, each with the command that replays it, and the trials that threw, into `j`.
void failuresJson(const BatchResult& b, const BatchAggregate& a, json& j) {
  const BatchMeta& m = b.meta;
  json failures = json::array();
  for (const int i : a.failures) {
    const TrialResult& t = b.trials[static_cast<std::size_t>(i)];
    failures.push_back({{"trial", t.trial},
                        {"seed", t.summary.seed},
                        {"outcome", toString(t.summary.outcome)},
                        {"min_obstacle_distance", finiteOrNull(t.summary.min_obstacle_distance)},
                        {"final_goal_distance", t.summary.final_goal_distance},
                        {"replay", replayCommand(m, t)}});
  }
  j["failures"] = failures;
  json errors = json::array();
  for (const TrialResult& t : b.trials)
    if (t.summary.outcome == Outcome::Error)
      errors.push_back({{"trial", t.trial}, {"seed", t.summary.seed}, {"error", t.error}});
  j["errors"] = errors;
}

/// summary.json's "run": what was run, enough to run it again or to merge it.
json runJson(const BatchMeta& m) {
  const TrialRange range = shardTrials(m.trials, m.shard);
  json run = {{"config", m.config_path},
              {"config_copy", "config.yaml"},
              {"config_hash", m.config_hash},
              {"protocol", m.protocol},
              {"overrides", m.overrides},
              {"seed", m.seed},
              {"first_trial", range.begin},
              {"end_trial", range.end},
              {"trial_seed", "seed + trial"},
              {"trajectory_period_s", m.trajectory_period},
              {"jobs", m.jobs},
              {"merged_from", m.merged_from},
              {"scenarios", m.scenarios},
              {"scenarios_hash", m.scenarios_hash},
              {"suite", m.suite},
              {"repeats", m.repeats}};
  run.update(detail::cellJson(m));  // json's keys are sorted: the order of insertion is not written
  return run;
}

}  // namespace

namespace detail {

json cellJson(const BatchMeta& m) {
  return {{"plant", m.plant},         {"operator", m.op},   {"planner", m.planner},
          {"condition", m.condition}, {"trials", m.trials}, {"shard", m.shard.str()}};
}

void readCellJson(const json& j, BatchMeta& m) {
  m.plant = j.at("plant").get<std::string>();
  m.op = j.at("operator").get<std::string>();
  m.planner = j.at("planner").get<std::string>();
  m.condition = j.at("condition").get<std::string>();
  m.trials = j.at("trials").get<int>();
  m.shard = parseShard(j.at("shard").get<std::string>());
}

}  // namespace detail

std::string batchSummaryJson(const BatchResult& b) {
  const BatchAggregate a = aggregate(b);
  json j;
  j["format_version"] = kBatchFormatVersion;
  outcomeFiguresJson(b, a, j);
  rateFiguresJson(a, j);
  failuresJson(b, a, j);
  j["complete"] = b.complete;
  j["resumed_trials"] = b.resumed;
  j["run"] = runJson(b.meta);
  j["timing"] = {{"elapsed_s", b.elapsed_s >= 0 ? json(b.elapsed_s) : json()},
                 {"trial_wall_s_total", a.trial_wall_s},
                 {"trials_per_s", b.elapsed_s > 0 ? json(a.trials / b.elapsed_s) : json()}};
  auto layout = [](const LogHistogram& h) {
    return json{{"lo", h.lo()}, {"decades", h.decades()}, {"per_decade", h.perDecade()}};
  };
  j["histogram_bins"] = {{"force", layout(LogHistogram::forces())}, {"plan_time", layout(LogHistogram::planTimes())}};
  j["paper"] = {{"section", "VI-A"},
                {"trials", 100},
                {"reached_goal", 100},
                {"min_obstacle_distance", 0.19},
                {"max_final_goal_distance", 0.25}};
  // Bad UTF-8 in a path or an error text is replaced, never a throw that would stop the batch.
  return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}
Scenario trialScenario(const BatchResult& b, const TrialResult& t) {
  const auto it = b.scenes.find(t.summary.scenario);
  if (it != b.scenes.end()) return it->second;
  return io::randomScenario(t.summary.seed, b.params);  // a folder without scenarios.json: random scenes only
}

namespace {

json sceneJson(const Scenario& s) {
  auto pose = [](const core::Pose2& p) { return json::array({p.x, p.y, p.theta}); };
  json obstacles = json::array();
  for (const auto& c : s.obstacles) obstacles.push_back({{"x", c.center.x()}, {"y", c.center.y()}, {"radius", c.radius}});
  json j = {{"source", s.source}, {"start", pose(s.start)}, {"goal", pose(s.goal)}, {"obstacles", obstacles}};
  j["arena"] = s.arena ? json{{"xmin", s.arena->xmin}, {"xmax", s.arena->xmax}, {"ymin", s.arena->ymin},
                              {"ymax", s.arena->ymax}}
                       : json();
  j["protocol"] = s.protocol;
  if (!s.switches.empty()) {  // the goal switches, only where there are some (scenario.hpp's goals:)
    json goals = json::array();
    for (const io::GoalSwitch& g : s.switches)
      goals.push_back({{"pose", pose(g.goal)}, {g.timed() ? "at" : "within", g.timed() ? g.at : g.within}});
    j["goals"] = goals;
  }
  if (io::hasMovers(s)) {  // one per obstacle: [vx, vy] and [[t, x, y], ...]
    json motions = json::array();
    for (const auto& m : s.motions) {
      json w = json::array();
      for (const auto& p : m.waypoints) w.push_back(json::array({p.t, p.position.x(), p.position.y()}));
      motions.push_back({{"velocity", json::array({m.velocity.x(), m.velocity.y()})}, {"waypoints", w}});
    }
    j["motions"] = motions;
  }
  return j;
}

Scenario parseSceneJson(const json& j) {
  Scenario s;
  auto pose = [](const json& a) { return core::Pose2{a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>()}; };
  s.source = j.at("source").get<std::string>();
  s.start = pose(j.at("start"));
  s.goal = pose(j.at("goal"));
  for (const auto& o : j.at("obstacles"))
    s.obstacles.push_back({core::Vec2(o.at("x").get<double>(), o.at("y").get<double>()), o.at("radius").get<double>()});
  const json& a = j.at("arena");
  if (!a.is_null()) s.arena = io::Arena{a.at("xmin").get<double>(), a.at("xmax").get<double>(), a.at("ymin").get<double>(),
                                   a.at("ymax").get<double>()};
  s.protocol = j.value("protocol", std::string());
  for (const auto& g : j.value("goals", json::array())) {
    io::GoalSwitch sw;
    sw.goal = pose(g.at("pose"));
    if (g.contains("at")) sw.at = g.at("at").get<double>();
    else sw.within = g.at("within").get<double>();
    s.switches.push_back(sw);
  }
  if (j.contains("motions"))
    for (const auto& m : j.at("motions")) {
      core::ObstacleMotion motion;
      motion.velocity = core::Vec2(m.at("velocity").at(0).get<double>(), m.at("velocity").at(1).get<double>());
      for (const auto& w : m.at("waypoints"))
        motion.waypoints.push_back({w.at(0).get<double>(), core::Vec2(w.at(1).get<double>(), w.at(2).get<double>())});
      s.motions.push_back(motion);
    }
  return s;
}

/// scenarios.json: every distinct scene of the trials, in trial order, with the trials that ran it.
std::string scenariosJson(const BatchResult& b) {
  json scenes = json::array();
  std::map<std::string, std::size_t> at;
  for (const TrialResult& t : b.trials) {
    const auto it = at.find(t.summary.scenario);
    if (it != at.end()) {
      scenes[it->second]["trials"].push_back(t.trial);
      continue;
    }
    json j = sceneJson(trialScenario(b, t));
    j["source"] = t.summary.scenario;
    j["trials"] = json::array({t.trial});
    at[t.summary.scenario] = scenes.size();
    scenes.push_back(std::move(j));
  }
  return json{{"scenarios", scenes}}.dump(1, ' ', false, json::error_handler_t::replace) + "\n";
}

}  // namespace

void writeBatch(const fs::path& dir, const BatchResult& b) {
  io::prepareOutputDir(dir);
  io::writeFileAtomic(dir / "config.yaml", b.config_text);
  io::writeFileAtomic(dir / "scenarios.json", scenariosJson(b));
  io::writeFileAtomic(dir / "trials.csv", trialsCsv(b.trials));
  io::writeFileAtomic(dir / "histograms.csv", histogramsCsv(b.trials));
  io::writeFileAtomic(dir / "trajectories.csv", trajectoriesCsv(b.trials));
  io::writeFileAtomic(dir / "summary.json", batchSummaryJson(b));  // last: marks the directory complete
}

// ---- reading and merging ----------------------------------------------------

namespace detail {

void readSummaryMeta(const fs::path& summary_path, BatchResult& b) {
  json j;
  try {
    j = json::parse(readText(summary_path));
    const auto version = j.find("format_version");
    if (version == j.end() || !version->is_number_integer() || version->get<long long>() != kBatchFormatVersion)
      throw BatchError("format_version " + (version == j.end() ? std::string("missing") : version->dump()) +
                       "; this conav reads batch folders of format " + std::to_string(kBatchFormatVersion) +
                       " (docs/outputs.md): run the batch again with this conav, into a new folder");
    const json& r = j.at("run");
    BatchMeta& m = b.meta;
    m.config_path = r.at("config").get<std::string>();
    m.config_hash = r.at("config_hash").get<std::string>();
    m.protocol = r.at("protocol").get<std::string>();
    m.overrides = r.at("overrides").get<std::string>();
    readCellJson(r, m);
    m.seed = r.at("seed").get<std::uint64_t>();
    m.trajectory_period = r.at("trajectory_period_s").get<double>();
    m.jobs = r.at("jobs").get<int>();
    m.merged_from = r.at("merged_from").get<std::vector<std::string>>();
    m.scenarios = r.value("scenarios", std::vector<std::string>{});
    m.scenarios_hash = r.value("scenarios_hash", std::string());
    m.suite = r.value("suite", std::string());
    m.repeats = r.value("repeats", 1);
    const json& e = j.at("timing").at("elapsed_s");
    b.elapsed_s = e.is_number() ? e.get<double>() : -1.0;
    b.complete = j.value("complete", true);  // folders from before checkpointing were written whole
    b.resumed = j.value("resumed_trials", 0);
  } catch (const json::exception& e) {
    throw BatchError("'" + summary_path.string() + "': " + e.what());
  } catch (const BatchError& e) {
    throw BatchError("'" + summary_path.string() + "': " + e.what());
  }
}

}  // namespace detail

BatchResult readBatch(const fs::path& dir) {
  BatchResult b;
  const fs::path summary_path = dir / "summary.json";
  detail::readSummaryMeta(summary_path, b);
  if (!b.complete)
    throw BatchError("'" + dir.string() + "' is an unfinished batch (interrupted, or still running): finish it with "
                     "the same `conav batch` command and --resume");
  if (b.meta.trials < 1 || b.meta.shard.count > b.meta.trials)
    throw BatchError("'" + summary_path.string() + "': run.trials and run.shard are inconsistent");

  b.config_text = readText(dir / "config.yaml");
  try {
    b.params = config::parseParams(b.config_text, (dir / "config.yaml").string());
  } catch (const std::exception& e) {
    throw BatchError(e.what());
  }
  if (configHash(b.params) != b.meta.config_hash)
    throw BatchError("'" + (dir / "config.yaml").string() + "' does not match config_hash " + b.meta.config_hash +
                     " in summary.json (edited after the run, or written by another version of conav?)");

  const TrialRange range = shardTrials(b.meta.trials, b.meta.shard);
  const io::CsvTable t = batchCsv(dir / "trials.csv", trialsHeader(false));
  if (static_cast<int>(t.rows()) != range.size())
    throw BatchError("'" + (dir / "trials.csv").string() + "' has " + std::to_string(t.rows()) + " rows; shard " +
                     b.meta.shard.str() + " of " + std::to_string(b.meta.trials) + " trials has " +
                     std::to_string(range.size()) + " (trials " + std::to_string(range.begin) + ".." +
                     std::to_string(range.end - 1) + ")");
  b.trials.resize(t.rows());
  for (std::size_t i = 0; i < t.rows(); ++i) {
    TrialResult& r = b.trials[i];
    r = parseTrialRow(t, i, b.meta);
    if (r.trial != range.begin + static_cast<int>(i))
      t.fail(i, "trial " + std::to_string(r.trial) + ", expected " + std::to_string(range.begin + static_cast<int>(i)) +
                    " (rows of shard " + b.meta.shard.str() + " in order)");
  }

  const io::CsvTable h = batchCsv(dir / "histograms.csv", kHistogramsHeader);
  for (std::size_t i = 0; i < h.rows(); ++i)
    detail::addHistogramRow(h, i, [&](long long trial) {
      if (trial < range.begin || trial >= range.end) h.fail(i, "trial " + std::to_string(trial) + " is not in this shard");
      return &b.trials[static_cast<std::size_t>(trial - range.begin)];
    });

  const io::CsvTable p = batchCsv(dir / "trajectories.csv", kTrajectoriesHeader);
  for (std::size_t i = 0; i < p.rows(); ++i) {
    const long long trial = p.integer(i, "trial");
    if (trial < range.begin || trial >= range.end) p.fail(i, "trial " + std::to_string(trial) + " is not in this shard");
    b.trials[static_cast<std::size_t>(trial - range.begin)].trajectory.push_back(
        {p.real(i, "t"), p.real(i, "x"), p.real(i, "y"), p.real(i, "theta")});
  }
  if (fs::exists(dir / "scenarios.json")) {
    try {
      const json all = json::parse(readText(dir / "scenarios.json"));
      for (const auto& j : all.at("scenarios")) {
        Scenario sc = parseSceneJson(j);
        b.scenes[sc.source] = std::move(sc);
      }
    } catch (const json::exception& e) {
      throw BatchError("'" + (dir / "scenarios.json").string() + "': " + e.what());
    }
  }
  return b;
}

namespace detail {

std::map<int, TrialResult> finishedTrials(const fs::path& dir, const BatchMeta& meta) {
  std::map<int, TrialResult> done;
  const TrialRange range = shardTrials(meta.trials, meta.shard);
  if (!fs::exists(dir / "trials.csv") || !fs::exists(dir / "histograms.csv") || !fs::exists(dir / "trajectories.csv"))
    return done;  // stopped before the first rows were written
  const io::CsvTable t = batchCsv(dir / "trials.csv", trialsHeader(false), true);
  for (std::size_t i = 0; i < t.rows(); ++i) {
    TrialResult r = parseTrialRow(t, i, meta);
    if (r.trial < range.begin || r.trial >= range.end) t.fail(i, "trial " + std::to_string(r.trial) + " is not in this shard");
    // The rows name the condition as the sweep does (plants and planners name themselves in their own words).
    if (meta.suite.empty() && r.summary.condition != meta.condition)
      t.fail(i, "a row of another sweep (condition " + r.summary.condition + ", the sweep's is " + meta.condition + ")");
    done[r.trial] = std::move(r);
  }
  // A trial's histogram and trajectory rows are appended before its trials.csv row, so a trial with a row
  // there has all of them; rows of a trial without one (cut short) are left out.
  const io::CsvTable h = batchCsv(dir / "histograms.csv", kHistogramsHeader, true);
  for (std::size_t i = 0; i < h.rows(); ++i)
    detail::addHistogramRow(h, i, [&](long long trial) -> TrialResult* {
      const auto it = done.find(static_cast<int>(trial));
      return it == done.end() ? nullptr : &it->second;
    });
  const io::CsvTable p = batchCsv(dir / "trajectories.csv", kTrajectoriesHeader, true);
  for (std::size_t i = 0; i < p.rows(); ++i) {
    const auto it = done.find(static_cast<int>(p.integer(i, "trial")));
    if (it != done.end()) it->second.trajectory.push_back({p.real(i, "t"), p.real(i, "x"), p.real(i, "y"), p.real(i, "theta")});
  }
  return done;
}

}  // namespace detail

}  // namespace conav::experiment
