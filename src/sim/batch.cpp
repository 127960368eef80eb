#include "conav/sim/batch.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "conav/config/params_yaml.hpp"
#include "conav/sim/episode_setup.hpp"
#include "conav/sim/logs.hpp"
#include "conav/sim/scenario.hpp"

namespace conav::sim {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- sweep identity ---------------------------------------------------------

std::string Shard::str() const { return std::to_string(index) + "/" + std::to_string(count); }

namespace {

bool parseInt(const std::string& s, long long& out) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

}  // namespace

Shard parseShard(const std::string& text) {
  const auto slash = text.find('/');
  long long i = 0, k = 0;
  if (slash == std::string::npos || !parseInt(text.substr(0, slash), i) || !parseInt(text.substr(slash + 1), k))
    throw BatchError("--shard " + text + ": expected I/K, two integers, e.g. --shard 0/4 for the first of 4 shards");
  if (k < 1 || k > 1000000) throw BatchError("--shard " + text + ": K must be between 1 and 1000000");
  if (i < 0 || i >= k)
    throw BatchError("--shard " + text + ": I must be in 0.." + std::to_string(k - 1) +
                     " (shards are numbered from 0: 0/" + std::to_string(k) + " … " + std::to_string(k - 1) + "/" +
                     std::to_string(k) + ")");
  return {static_cast<int>(i), static_cast<int>(k)};
}

TrialRange shardTrials(int trials, Shard shard) {
  const auto n = static_cast<long long>(trials);
  return {static_cast<int>(n * shard.index / shard.count), static_cast<int>(n * (shard.index + 1) / shard.count)};
}

std::uint64_t trialSeed(std::uint64_t base, int trial) { return base + static_cast<std::uint64_t>(trial); }

std::string textHash(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string configHash(const core::Params& params) { return textHash(config::dumpParams(params)); }

// ---- LogHistogram -----------------------------------------------------------

LogHistogram::LogHistogram(double lo, int decades, int per_decade)
    : lo_(lo), decades_(decades), per_decade_(per_decade),
      bins_(static_cast<std::size_t>(decades * per_decade + 2), 0) {}

LogHistogram LogHistogram::forces() { return {1e-4, 6, 40}; }
LogHistogram LogHistogram::planTimes() { return {1e-6, 7, 40}; }

void LogHistogram::add(double x) {
  std::size_t b = 0;
  if (x >= lo_) {  // NaN and values below lo land in bin 0
    const double pos = std::floor(std::log10(x / lo_) * per_decade_);
    const auto last = bins_.size() - 1;
    b = pos >= static_cast<double>(last - 1) ? last : 1 + static_cast<std::size_t>(pos);
  }
  ++bins_[b];
}

void LogHistogram::merge(const LogHistogram& o) {
  if (o.lo_ != lo_ || o.decades_ != decades_ || o.per_decade_ != per_decade_)
    throw BatchError("cannot merge histograms with different bins");
  for (std::size_t i = 0; i < bins_.size(); ++i) bins_[i] += o.bins_[i];
}

std::int64_t LogHistogram::count() const {
  std::int64_t n = 0;
  for (const auto c : bins_) n += c;
  return n;
}

double LogHistogram::percentile(double p) const {
  const std::int64_t n = count();
  if (n == 0) return 0.0;
  const auto rank = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(p / 100.0 * static_cast<double>(n))));
  std::int64_t cum = 0;
  std::size_t b = 0;
  for (; b < bins_.size(); ++b) {
    cum += bins_[b];
    if (cum >= rank) break;
  }
  if (b == 0) return 0.0;
  if (b >= bins_.size() - 1) return lo_ * std::pow(10.0, decades_);
  return lo_ * std::pow(10.0, (static_cast<double>(b) - 0.5) / per_decade_);
}

double LogHistogram::binLo(std::size_t b) const {
  return b == 0 ? 0.0 : lo_ * std::pow(10.0, static_cast<double>(b - 1) / per_decade_);
}

double LogHistogram::binHi(std::size_t b) const {
  return b + 1 >= bins_.size() ? std::numeric_limits<double>::infinity()
                               : lo_ * std::pow(10.0, static_cast<double>(b) / per_decade_);
}

void LogHistogram::addToBin(long long b, long long count) {
  if (b < 0 || static_cast<std::size_t>(b) >= bins_.size() || count < 0 ||
      count > std::numeric_limits<std::int64_t>::max() / 2048 - bins_[static_cast<std::size_t>(b)])
    throw BatchError("histogram bin " + std::to_string(b) + " with count " + std::to_string(count) +
                     " (bins are 0.." + std::to_string(bins_.size() - 1) + ", counts 0 or more, at most 2^52 in a bin)");
  bins_[static_cast<std::size_t>(b)] += count;
}

// ---- running ----------------------------------------------------------------

namespace {

/// Collects |f| of every step and a subsampled trajectory.
class TrialRecorder final : public EpisodeObserver {
 public:
  TrialRecorder(TrialResult& out, std::int64_t every) : out_(out), every_(every) {}
  void onStep(const StepRecord& r, const core::GuidanceController& /*guidance*/) override {
    out_.force.add(r.f.norm());
    if (every_ <= 0) return;
    last_ = {r.t, r.pose.x, r.pose.y, r.pose.theta};
    last_kept_ = r.step % every_ == 0;
    if (last_kept_) out_.trajectory.push_back(last_);
  }
  void onEnd(const EpisodeSummary& /*summary*/) override {
    if (every_ > 0 && !last_kept_ && !std::isnan(last_.t)) out_.trajectory.push_back(last_);
  }

 private:
  TrialResult& out_;
  std::int64_t every_;
  TrajectorySample last_{std::numeric_limits<double>::quiet_NaN(), 0, 0, 0};
  bool last_kept_ = true;
};

bool contains(const std::vector<std::string>& names, const std::string& n) {
  return std::find(names.begin(), names.end(), n) != names.end();
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

void checkBatchSpec(const BatchSpec& spec) {
  const BatchMeta& m = spec.meta;
  auto member = [](const char* what, const std::string& v, const std::vector<std::string>& names) {
    if (!contains(names, v))
      throw BatchError(std::string("--") + what + " " + v + ": unknown (expected one of: " + joined(names) + ")");
  };
  member("plant", m.plant, plantNames());
  member("operator", m.op, operatorNames());
  member("planner", m.planner, plannerNames());
  member("condition", m.condition, conditionNames());
  if (m.trials < 1) throw BatchError("--trials " + std::to_string(m.trials) + ": must be at least 1");
  if (m.shard.count < 1 || m.shard.index < 0 || m.shard.index >= m.shard.count)
    throw BatchError("--shard " + m.shard.str() + ": I must be in 0..K-1");
  if (m.shard.count > m.trials)
    throw BatchError("--shard " + m.shard.str() + ": " + std::to_string(m.shard.count) + " shards for " +
                     std::to_string(m.trials) + " trials would leave some empty (use K <= --trials)");
  if (!(m.trajectory_period >= 0.0) || !std::isfinite(m.trajectory_period))
    throw BatchError("trajectory period must be a finite number >= 0 (0: no trajectories)");
  if (spec.jobs < 0) throw BatchError("--jobs " + std::to_string(spec.jobs) + ": must be >= 0 (0: all cores)");
  if (!m.scenarios.empty()) {
    if (m.repeats < 1) throw BatchError("--repeats " + std::to_string(m.repeats) + ": must be at least 1");
    if (m.trials != static_cast<int>(m.scenarios.size()) * m.repeats)
      throw BatchError("trials " + std::to_string(m.trials) + " is not scenario files x repeats = " +
                       std::to_string(m.scenarios.size()) + " x " + std::to_string(m.repeats));
    if (spec.scenario_list.size() != m.scenarios.size())
      throw BatchError("the scenario files are not loaded (sim::loadBatchScenarios)");
  }
}

void loadBatchScenarios(BatchSpec& spec, const std::vector<std::string>& paths, int repeats) {
  if (repeats < 1) throw BatchError("--repeats " + std::to_string(repeats) + ": must be at least 1");
  std::vector<std::string> files;
  for (const std::string& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::size_t found = 0;
      for (const auto& e : fs::directory_iterator(p))
        if (e.is_regular_file() && (e.path().extension() == ".yaml" || e.path().extension() == ".yml")) {
          files.push_back(e.path().string());
          ++found;
        }
      if (found == 0) throw BatchError("--scenarios " + p + ": a folder without *.yaml scenario files");
    } else if (fs::exists(p, ec)) {
      files.push_back(p);
    } else {
      throw BatchError("--scenarios " + p + ": no such file or folder");
    }
  }
  if (files.empty()) throw BatchError("--scenarios: give at least one scenario file or folder");
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  spec.scenario_list.clear();
  for (const auto& f : files) spec.scenario_list.push_back(loadScenario(f, spec.params));
  spec.meta.scenarios = files;
  std::string scenes;
  for (const Scenario& s : spec.scenario_list) scenes += dumpScenario(s) + "---\n";
  spec.meta.scenarios_hash = textHash(scenes);  // an edited file is another sweep, though its path is the same
  spec.meta.repeats = repeats;
  spec.meta.trials = static_cast<int>(files.size()) * repeats;
}

TrialResult runTrial(const BatchSpec& spec, int trial) {
  EpisodeSpec es;
  es.params = spec.params;
  es.seed = trialSeed(spec.meta.seed, trial);
  es.scenario = spec.meta.scenarios.empty()
                    ? randomScenario(es.seed, spec.params)
                    : spec.scenario_list.at(static_cast<std::size_t>(trial / spec.meta.repeats));
  es.plant = spec.meta.plant;
  es.op = spec.meta.op;
  es.planner = spec.meta.planner;
  es.condition = spec.meta.condition;
  return recordTrial(trial, es, spec.meta.trajectory_period);
}

TrialResult recordTrial(int trial, const EpisodeSpec& es, double trajectory_period,
                        const std::vector<EpisodeObserver*>& observers) {
  TrialResult r;
  r.trial = trial;
  const std::int64_t every =
      trajectory_period > 0.0 ? std::max<std::int64_t>(1, std::llround(trajectory_period / es.params.sim.dt)) : 0;
  TrialRecorder recorder(r, every);
  std::vector<EpisodeObserver*> all{&recorder};
  all.insert(all.end(), observers.begin(), observers.end());
  r.summary = runEpisode(es, all);
  const auto& times = r.summary.plan_times_s;
  r.plan_time_median_s = percentile(times, 50);
  r.plan_time_p99_s = percentile(times, 99);
  r.plan_time_max_s = times.empty() ? 0.0 : *std::max_element(times.begin(), times.end());
  for (const double t : times) r.plan_time.add(t);
  r.summary.plan_times_s = {};
  return r;
}

TrialResult errorTrial(int trial, std::uint64_t seed, const std::string& scenario, const EpisodeSpec& names,
                       const std::string& what) {
  TrialResult r;
  r.trial = trial;
  r.summary.seed = seed;
  r.summary.scenario = scenario;
  r.summary.outcome = Outcome::Error;
  r.summary.min_obstacle_distance = r.summary.min_clearance = std::numeric_limits<double>::infinity();
  r.summary.plant = names.plant;
  r.summary.operator_name = names.op;
  r.summary.planner = names.planner;
  r.summary.condition = names.condition;
  r.error = what;
  for (char& c : r.error)
    if (c == '\n' || c == '\r') c = ' ';  // one line: trials.csv holds it
  return r;
}

namespace {

// A trial that throws becomes a row with outcome `error`; the batch goes on.
TrialResult runTrialOrError(const BatchSpec& spec, int trial) {
  try {
    return spec.run_trial ? spec.run_trial(spec, trial) : runTrial(spec, trial);
  } catch (const std::exception& e) {
    const std::uint64_t seed = trialSeed(spec.meta.seed, trial);
    EpisodeSpec names;
    names.plant = spec.meta.plant;
    names.op = spec.meta.op;
    names.planner = spec.meta.planner;
    names.condition = spec.meta.condition;
    return errorTrial(trial, seed,
                      spec.meta.scenarios.empty()
                          ? "random seed " + std::to_string(seed)
                          : spec.meta.scenarios.at(static_cast<std::size_t>(trial / spec.meta.repeats)),
                      names, e.what());
  }
}

/// A batch's result before any trial: the spec's identity with the threads it runs on (at most one per
/// trial), the config hash and protocol filled in, and the scenes of its scenario files.
BatchResult emptyResult(const BatchSpec& spec, int trials_in_shard) {
  int jobs = spec.jobs > 0 ? spec.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs = std::max(1, std::min(jobs, trials_in_shard));
  BatchResult out;
  out.meta = spec.meta;
  out.meta.jobs = jobs;
  out.meta.merged_from.clear();
  out.params = spec.params;
  out.config_text = spec.config_text;
  if (out.meta.config_hash.empty()) out.meta.config_hash = configHash(spec.params);
  out.meta.protocol = core::protocolName(spec.params.protocol);
  for (std::size_t i = 0; i < spec.scenario_list.size() && i < spec.meta.scenarios.size(); ++i)
    out.scenes[spec.meta.scenarios[i]] = spec.scenario_list[i];
  return out;
}

}  // namespace

BatchResult runBatch(const BatchSpec& spec, const ProgressFn& progress) {
  checkBatchSpec(spec);
  const auto wall0 = std::chrono::steady_clock::now();
  const TrialRange range = shardTrials(spec.meta.trials, spec.meta.shard);
  const int n = range.size();
  BatchResult out = emptyResult(spec, n);
  const int jobs = out.meta.jobs;
  out.trials.resize(static_cast<std::size_t>(n));

  std::atomic<int> next{0};
  std::mutex mutex;
  BatchProgress p;
  p.total = n;
  auto worker = [&]() {
    for (;;) {
      const int k = next.fetch_add(1);
      if (k >= n) return;
      const auto i = static_cast<std::size_t>(k);
      out.trials[i] = runTrialOrError(spec, range.begin + k);
      const std::lock_guard<std::mutex> lock(mutex);
      ++p.done;
      p.reached_goal += out.trials[i].summary.reached_goal ? 1 : 0;
      p.collisions += out.trials[i].summary.collided ? 1 : 0;
      p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      if (progress) progress(p);
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(jobs));
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  out.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

// ---- aggregation ------------------------------------------------------------

BatchAggregate aggregate(const BatchResult& b) {
  BatchAggregate a;
  const core::Params& pr = b.params;
  a.trials = static_cast<int>(b.trials.size());
  a.min_obstacle_distance = std::numeric_limits<double>::infinity();
  a.min_clearance = std::numeric_limits<double>::infinity();
  a.min_obstacle_distance_reached = std::numeric_limits<double>::infinity();
  LogHistogram force = LogHistogram::forces(), plan_time = LogHistogram::planTimes();
  double time_sum = 0.0;
  std::int64_t supervised = 0;
  for (std::size_t i = 0; i < b.trials.size(); ++i) {
    const TrialResult& r = b.trials[i];
    const EpisodeSummary& s = r.summary;
    a.reached_goal += s.reached_goal ? 1 : 0;
    a.collisions += s.outcome == Outcome::Collided ? 1 : 0;
    a.timeouts += s.outcome == Outcome::Timeout ? 1 : 0;
    a.operator_stopped += s.outcome == Outcome::OperatorStopped ? 1 : 0;
    a.errors += s.outcome == Outcome::Error ? 1 : 0;
    if (s.min_obstacle_distance < a.min_obstacle_distance) {
      a.min_obstacle_distance = s.min_obstacle_distance;
      a.min_obstacle_distance_trial = static_cast<int>(i);
    }
    a.min_clearance = std::min(a.min_clearance, s.min_clearance);
    a.max_final_goal_distance = std::max(a.max_final_goal_distance, s.final_goal_distance);
    a.longest_standstill_s = std::max(a.longest_standstill_s, s.longest_standstill_s);
    a.standstills_over_10s += s.longest_standstill_s > 10.0 ? 1 : 0;
    supervised += s.supervised_steps;
    a.supervised_trials += s.supervised_steps > 0 ? 1 : 0;
    if (s.reached_goal) {
      a.min_obstacle_distance_reached = std::min(a.min_obstacle_distance_reached, s.min_obstacle_distance);
      time_sum += s.duration_s;
      a.max_time_to_goal = std::max(a.max_time_to_goal, s.duration_s);
    } else {
      a.failures.push_back(static_cast<int>(i));
    }
    a.steps += s.steps;
    a.plans += s.plans;
    a.plan_failures += s.plan_failures;
    a.plan_time_max = std::max(a.plan_time_max, r.plan_time_max_s);
    a.force_max = std::max(a.force_max, s.max_force);
    a.trial_wall_s += s.wall_s;
    force.merge(r.force);
    plan_time.merge(r.plan_time);
  }
  if (a.reached_goal > 0) a.mean_time_to_goal = time_sum / a.reached_goal;
  a.supervised_fraction = a.steps > 0 ? static_cast<double>(supervised) / static_cast<double>(a.steps) : 0.0;
  a.plan_time_p50 = plan_time.percentile(50);
  a.plan_time_p90 = plan_time.percentile(90);
  a.plan_time_p99 = plan_time.percentile(99);
  a.force_p50 = force.percentile(50);
  a.force_p90 = force.percentile(90);
  a.force_p99 = force.percentile(99);
  const auto steps = force.count();
  a.force_active_fraction =
      steps > 0 ? static_cast<double>(steps - force.countBelowLo()) / static_cast<double>(steps) : 0.0;

  a.proposition3_bound = core::proposition3Bound(pr.guidance.lambda_a, pr.guidance.k, pr.pilot.speed);
  // |f|² = (F·h)² + g²(F·n)² ≤ max(1, g)²|F|², and Lemma 1 bounds |F|.
  a.lemma1_bound = std::max(1.0, pr.guidance.angular_gain) * core::totalForceBound(pr.guidance);
  a.goal_tolerance = pr.pilot.stop_distance;
  auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return std::string(buf);
  };
  const std::string n = std::to_string(a.trials);
  a.checks.push_back({"all_reached_goal", a.trials > 0 && a.reached_goal == a.trials,
                      std::to_string(a.reached_goal) + "/" + n + " reached the goal"});
  a.checks.push_back({"no_collisions", a.collisions == 0, std::to_string(a.collisions) + "/" + n + " collided"});
  a.checks.push_back({"min_obstacle_distance_ge_proposition3", a.min_obstacle_distance >= a.proposition3_bound,
                      "min obstacle distance " + num(a.min_obstacle_distance) + " m vs bound lambda_a - ln((v_u+k)/k) = " +
                          num(a.proposition3_bound) + " m"});
  a.checks.push_back({"max_final_goal_distance_le_stop_distance", a.max_final_goal_distance <= a.goal_tolerance,
                      "max final goal distance " + num(a.max_final_goal_distance) + " m vs " +
                          num(a.goal_tolerance) + " m"});
  a.passed = std::all_of(a.checks.begin(), a.checks.end(), [](const BatchAggregate::Check& c) { return c.passed; });
  return a;
}

std::string replayCommand(const BatchMeta& m, const TrialResult& t) {
  const std::string seed = std::to_string(t.summary.seed);
  const std::string scene = m.scenarios.empty() ? "" : " --scenario " + t.summary.scenario;
  return "conav run --config " + m.config_path + (m.overrides.empty() ? "" : " " + m.overrides) + scene + " --seed " + seed +
         " --plant " + m.plant + " --operator " + m.op + " --planner " + m.planner + " --condition " + m.condition +
         " --out replay-" + seed;
}

// ---- CSV --------------------------------------------------------------------

namespace {

/// Shortest text that reads back to the same double (std::to_chars), so that
/// a merge recomputes exactly the figures of a single run.
std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

const char* const kTrialsHeader =
    "trial,seed,scenario,outcome,reached_goal,collided,min_obstacle_distance,min_clearance,final_goal_distance,"
    "duration_s,steps,plans,plan_failures,max_force,longest_standstill_s,supervised_steps,plant,operator,planner,"
    "condition,"
    "wall_s,plan_time_median_s,plan_time_p99_s,plan_time_max_s";
// What trialsCsv writes: the columns above with `error` (the message of a trial that threw) before the four
// wall-clock ones, which stay last. Readers take folders without it.
const char* const kTrialsHeaderWritten =
    "trial,seed,scenario,outcome,reached_goal,collided,min_obstacle_distance,min_clearance,final_goal_distance,"
    "duration_s,steps,plans,plan_failures,max_force,longest_standstill_s,supervised_steps,plant,operator,planner,"
    "condition,error,"
    "wall_s,plan_time_median_s,plan_time_p99_s,plan_time_max_s";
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

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BatchError("cannot read '" + path.string() + "' (not a batch output directory?)");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A CSV file read by column name, with file:line in every error.
class CsvReader {
 public:
  /// `drop_partial_tail`: a last line without its newline (a write cut short) is not a row.
  CsvReader(const fs::path& path, const std::string& expected_header, bool drop_partial_tail = false) : path_(path) {
    const std::string text = readText(path);
    std::size_t at = 0;
    auto next = [&](std::string& line) {
      if (at >= text.size()) return false;
      const std::size_t nl = text.find('\n', at);
      if (nl == std::string::npos && drop_partial_tail) return false;
      line = text.substr(at, nl == std::string::npos ? std::string::npos : nl - at);
      at = nl == std::string::npos ? text.size() : nl + 1;
      return true;
    };
    std::string line;
    if (!next(line)) throw BatchError("'" + path.string() + "' is empty");
    header_ = splitCsv(line);
    for (const auto& col : splitCsv(expected_header)) {
      const auto it = std::find(header_.begin(), header_.end(), col);
      if (it == header_.end()) throw BatchError("'" + path.string() + "': no column '" + col + "' in the header");
      index_[col] = static_cast<std::size_t>(it - header_.begin());
    }
    const auto err = std::find(header_.begin(), header_.end(), "error");
    if (err != header_.end()) index_["error"] = static_cast<std::size_t>(err - header_.begin());
    while (next(line))
      if (!line.empty() && line != "\r") rows_.push_back(splitCsv(line));
  }
  std::size_t rows() const { return rows_.size(); }
  bool has(const std::string& col) const { return index_.count(col) > 0; }
  [[noreturn]] void fail(std::size_t row, const std::string& what) const {
    throw BatchError("'" + path_.string() + "' line " + std::to_string(row + 2) + ": " + what);
  }
  const std::string& str(std::size_t row, const std::string& col) const {
    const auto& r = rows_[row];
    const std::size_t i = index_.at(col);
    if (i >= r.size() || r.size() != header_.size())
      fail(row, std::to_string(r.size()) + " fields, the header has " + std::to_string(header_.size()));
    return r[i];
  }
  double real(std::size_t row, const std::string& col) const {
    const std::string& s = str(row, col);
    double v = 0.0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size()) fail(row, col + " = '" + s + "' is not a number");
    return v;
  }
  long long integer(std::size_t row, const std::string& col) const {
    long long v = 0;
    if (!parseInt(str(row, col), v)) fail(row, col + " = '" + str(row, col) + "' is not an integer");
    return v;
  }
  bool flag(std::size_t row, const std::string& col) const {
    const std::string& s = str(row, col);
    if (s != "0" && s != "1") fail(row, col + " = '" + s + "' is not 0 or 1");
    return s == "1";
  }

 private:
  fs::path path_;
  std::vector<std::string> header_;
  std::map<std::string, std::size_t> index_;
  std::vector<std::vector<std::string>> rows_;
};

/// One row of trials.csv, its seed checked against the sweep's.
/// `meta`: the seed rule (a suite's cases have seeds of their own).
TrialResult parseTrialRow(const CsvReader& t, std::size_t i, const BatchMeta& meta) {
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
  s.reached_goal = t.flag(i, "reached_goal");
  s.collided = t.flag(i, "collided");
  s.min_obstacle_distance = t.real(i, "min_obstacle_distance");
  s.min_clearance = t.real(i, "min_clearance");
  s.final_goal_distance = t.real(i, "final_goal_distance");
  s.duration_s = t.real(i, "duration_s");
  s.steps = t.integer(i, "steps");
  s.plans = static_cast<int>(t.integer(i, "plans"));
  s.plan_failures = static_cast<int>(t.integer(i, "plan_failures"));
  s.max_force = t.real(i, "max_force");
  s.longest_standstill_s = t.real(i, "longest_standstill_s");
  s.supervised_steps = t.integer(i, "supervised_steps");
  s.plant = t.str(i, "plant");
  s.operator_name = t.str(i, "operator");
  s.planner = t.str(i, "planner");
  s.condition = t.str(i, "condition");
  s.wall_s = t.real(i, "wall_s");
  r.plan_time_median_s = t.real(i, "plan_time_median_s");
  r.plan_time_p99_s = t.real(i, "plan_time_p99_s");
  r.plan_time_max_s = t.real(i, "plan_time_max_s");
  if (t.has("error")) r.error = t.str(i, "error");
  return r;
}

json finiteOrNull(double v) { return std::isfinite(v) ? json(v) : json(); }

}  // namespace

namespace {

std::string trialRow(const TrialResult& t) {
  const EpisodeSummary& e = t.summary;
  return std::to_string(t.trial) + ',' + std::to_string(e.seed) + ',' + field(e.scenario) + ',' + toString(e.outcome) +
         ',' + (e.reached_goal ? '1' : '0') + ',' + (e.collided ? '1' : '0') + ',' + num(e.min_obstacle_distance) +
         ',' + num(e.min_clearance) + ',' + num(e.final_goal_distance) + ',' + num(e.duration_s) + ',' +
         std::to_string(e.steps) + ',' + std::to_string(e.plans) + ',' + std::to_string(e.plan_failures) + ',' +
         num(e.max_force) + ',' + num(e.longest_standstill_s) + ',' + std::to_string(e.supervised_steps) + ',' + field(e.plant) + ',' + field(e.operator_name) + ',' + field(e.planner) + ',' +
         field(e.condition) + ',' + field(t.error) + ',' + num(e.wall_s) + ',' + num(t.plan_time_median_s) + ',' +
         num(t.plan_time_p99_s) + ',' + num(t.plan_time_max_s) + '\n';
}

/// Long form: one row per non-empty bin of |f| (`force`) and of the plans' wall time (`plan_time_s`).
std::string histogramRow(const TrialResult& t) {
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
void addHistogramRow(const CsvReader& h, std::size_t i, Find&& trial_of) {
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

}  // namespace

std::string trialsCsv(const std::vector<TrialResult>& trials) {
  std::string s = std::string(kTrialsHeaderWritten) + "\n";
  for (const TrialResult& t : trials) s += trialRow(t);
  return s;
}

std::string histogramsCsv(const std::vector<TrialResult>& trials) {
  std::string s = std::string(kHistogramsHeader) + "\n";
  for (const TrialResult& t : trials) s += histogramRow(t);
  return s;
}

std::string trajectoriesCsv(const std::vector<TrialResult>& trials) {
  std::string s = std::string(kTrajectoriesHeader) + "\n";
  for (const TrialResult& t : trials) s += trajectoryRows(t);
  return s;
}

std::string batchSummaryJson(const BatchResult& b) {
  const BatchAggregate a = aggregate(b);
  const BatchMeta& m = b.meta;
  const TrialRange range = shardTrials(m.trials, m.shard);
  json j;
  j["format_version"] = kBatchFormatVersion;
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
  json acc, detail;
  for (const auto& c : a.checks) {
    acc[c.name] = c.passed;
    detail[c.name] = c.detail;
  }
  acc["passed"] = a.passed;
  j["acceptance"] = acc;
  j["acceptance_detail"] = detail;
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
  j["complete"] = b.complete;
  j["resumed_trials"] = b.resumed;
  j["run"] = {{"config", m.config_path},
              {"config_copy", "config.yaml"},
              {"config_hash", m.config_hash},
              {"protocol", m.protocol},
              {"overrides", m.overrides},
              {"plant", m.plant},
              {"operator", m.op},
              {"planner", m.planner},
              {"condition", m.condition},
              {"seed", m.seed},
              {"trials", m.trials},
              {"shard", m.shard.str()},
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
  return randomScenario(t.summary.seed, b.params);  // a folder without scenarios.json: random scenes only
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
  if (!a.is_null()) s.arena = Arena{a.at("xmin").get<double>(), a.at("xmax").get<double>(), a.at("ymin").get<double>(),
                                   a.at("ymax").get<double>()};
  s.protocol = j.value("protocol", std::string());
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
  prepareOutputDir(dir);
  writeFileAtomic(dir / "config.yaml", b.config_text);
  writeFileAtomic(dir / "scenarios.json", scenariosJson(b));
  writeFileAtomic(dir / "trials.csv", trialsCsv(b.trials));
  writeFileAtomic(dir / "histograms.csv", histogramsCsv(b.trials));
  writeFileAtomic(dir / "trajectories.csv", trajectoriesCsv(b.trials));
  writeFileAtomic(dir / "summary.json", batchSummaryJson(b));  // last: marks the directory complete
}

// ---- reading and merging ----------------------------------------------------

namespace {

/// summary.json's record of what was run (its "run" section), its timing and completeness.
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
    m.plant = r.at("plant").get<std::string>();
    m.op = r.at("operator").get<std::string>();
    m.planner = r.at("planner").get<std::string>();
    m.condition = r.at("condition").get<std::string>();
    m.seed = r.at("seed").get<std::uint64_t>();
    m.trials = r.at("trials").get<int>();
    m.shard = parseShard(r.at("shard").get<std::string>());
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

}  // namespace

BatchResult readBatch(const fs::path& dir) {
  BatchResult b;
  const fs::path summary_path = dir / "summary.json";
  readSummaryMeta(summary_path, b);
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
  const CsvReader t(dir / "trials.csv", kTrialsHeader);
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

  const CsvReader h(dir / "histograms.csv", kHistogramsHeader);
  for (std::size_t i = 0; i < h.rows(); ++i)
    addHistogramRow(h, i, [&](long long trial) {
      if (trial < range.begin || trial >= range.end) h.fail(i, "trial " + std::to_string(trial) + " is not in this shard");
      return &b.trials[static_cast<std::size_t>(trial - range.begin)];
    });

  const CsvReader p(dir / "trajectories.csv", kTrajectoriesHeader);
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

namespace {

std::string rangeText(int a, int b) {  // inclusive
  return a == b ? "trial " + std::to_string(a) : "trials " + std::to_string(a) + ".." + std::to_string(b);
}

}  // namespace

BatchResult mergeBatches(const std::vector<BatchResult>& parts, const std::vector<std::string>& names) {
  if (parts.empty()) throw BatchError("nothing to merge: give the shard directories");
  auto name = [&](std::size_t i) { return "'" + (i < names.size() ? names[i] : std::to_string(i)) + "'"; };
  const BatchMeta& m0 = parts.front().meta;
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const BatchMeta& m = parts[i].meta;
    auto same = [&](const char* what, const std::string& a, const std::string& b) {
      if (a != b)
        throw BatchError("cannot merge: " + name(i) + " has " + what + " " + b + " but " + name(0) + " has " + a +
                         " (shards of one sweep share protocol, config hash, plant, operator, planner, condition, "
                         "seed, trials and trajectory period)");
    };
    same("protocol", m0.protocol, m.protocol);
    same("config_hash", m0.config_hash, m.config_hash);
    same("plant", m0.plant, m.plant);
    same("operator", m0.op, m.op);
    same("planner", m0.planner, m.planner);
    same("condition", m0.condition, m.condition);
    same("seed", std::to_string(m0.seed), std::to_string(m.seed));
    same("trials", std::to_string(m0.trials), std::to_string(m.trials));
    same("trajectory period", num(m0.trajectory_period), num(m.trajectory_period));
    same("repeats", std::to_string(m0.repeats), std::to_string(m.repeats));
    std::string a, b;
    for (const auto& f : m0.scenarios) a += f + " ";
    for (const auto& f : m.scenarios) b += f + " ";
    same("scenario files", a.empty() ? "(random)" : a, b.empty() ? "(random)" : b);
    same("scenarios_hash", m0.scenarios_hash, m.scenarios_hash);
  }

  const int n = m0.trials;
  std::vector<int> owner(static_cast<std::size_t>(n), -1);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    int overlap_first = -1, overlap_last = -1, other = -1;
    for (const TrialResult& t : parts[i].trials) {
      if (t.trial < 0 || t.trial >= n)
        throw BatchError("cannot merge: " + name(i) + " has trial " + std::to_string(t.trial) + " outside 0.." +
                         std::to_string(n - 1));
      int& o = owner[static_cast<std::size_t>(t.trial)];
      if (o >= 0) {
        if (overlap_first < 0) {
          overlap_first = t.trial;
          other = o;
        }
        overlap_last = t.trial;
      }
      o = static_cast<int>(i);
    }
    if (overlap_first >= 0)
      throw BatchError("cannot merge: " + rangeText(overlap_first, overlap_last) + " are in both " +
                       name(static_cast<std::size_t>(other)) + " (shard " +
                       parts[static_cast<std::size_t>(other)].meta.shard.str() + ") and " + name(i) + " (shard " +
                       parts[i].meta.shard.str() + "): overlapping shards; give each shard once");
  }
  std::string missing;
  int missing_count = 0;
  for (int k = 0; k < n;) {
    if (owner[static_cast<std::size_t>(k)] >= 0) {
      ++k;
      continue;
    }
    int e = k;
    while (e + 1 < n && owner[static_cast<std::size_t>(e + 1)] < 0) ++e;
    missing += (missing.empty() ? "" : ", ") + rangeText(k, e);
    missing_count += e - k + 1;
    k = e + 1;
  }
  if (missing_count > 0)
    throw BatchError("cannot merge: missing " + missing + " (" + std::to_string(missing_count) + " of " +
                     std::to_string(n) + " trials are in none of the inputs); run the missing shards (K = " +
                     std::to_string(m0.shard.count) + ") and merge all of them");

  BatchResult out;
  out.meta = m0;
  out.meta.shard = {0, 1};
  out.meta.jobs = 0;
  out.meta.merged_from.clear();
  for (std::size_t i = 0; i < parts.size(); ++i)
    out.meta.merged_from.push_back(i < names.size() ? names[i] : std::to_string(i));
  out.params = parts.front().params;
  out.config_text = parts.front().config_text;
  out.trials.resize(static_cast<std::size_t>(n));
  for (const BatchResult& p : parts) {
    for (const TrialResult& t : p.trials) out.trials[static_cast<std::size_t>(t.trial)] = t;
    out.scenes.insert(p.scenes.begin(), p.scenes.end());
  }
  out.elapsed_s = -1.0;
  return out;
}


// ---- checkpointed batches ----------------------------------------------------

namespace {

/// The finished trials of an interrupted batch in `dir`: the rows of trials.csv (a write cut short leaves a
/// partial last line, which is dropped), with their histogram and trajectory rows.
std::map<int, TrialResult> finishedTrials(const fs::path& dir, const BatchMeta& meta) {
  std::map<int, TrialResult> done;
  const TrialRange range = shardTrials(meta.trials, meta.shard);
  if (!fs::exists(dir / "trials.csv") || !fs::exists(dir / "histograms.csv") || !fs::exists(dir / "trajectories.csv"))
    return done;  // stopped before the first rows were written
  const CsvReader t(dir / "trials.csv", kTrialsHeader, true);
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
  const CsvReader h(dir / "histograms.csv", kHistogramsHeader, true);
  for (std::size_t i = 0; i < h.rows(); ++i)
    addHistogramRow(h, i, [&](long long trial) -> TrialResult* {
      const auto it = done.find(static_cast<int>(trial));
      return it == done.end() ? nullptr : &it->second;
    });
  const CsvReader p(dir / "trajectories.csv", kTrajectoriesHeader, true);
  for (std::size_t i = 0; i < p.rows(); ++i) {
    const auto it = done.find(static_cast<int>(p.integer(i, "trial")));
    if (it != done.end()) it->second.trajectory.push_back({p.real(i, "t"), p.real(i, "x"), p.real(i, "y"), p.real(i, "theta")});
  }
  return done;
}

/// Why `found` is not the sweep `want` (empty: it is), by the merge rules.
std::string differentSweep(const BatchMeta& found, const BatchMeta& want) {
  auto differs = [](const std::string& what, const std::string& a, const std::string& b) {
    return a == b ? std::string() : what + " " + a + " in the folder, " + b + " now; ";
  };
  std::string why = differs("config hash", found.config_hash, want.config_hash) +
                    differs("protocol", found.protocol, want.protocol) + differs("plant", found.plant, want.plant) +
                    differs("operator", found.op, want.op) + differs("planner", found.planner, want.planner) +
                    differs("condition", found.condition, want.condition) +
                    differs("seed", std::to_string(found.seed), std::to_string(want.seed)) +
                    differs("trials", std::to_string(found.trials), std::to_string(want.trials)) +
                    differs("shard", found.shard.str(), want.shard.str()) +
                    differs("trajectory period", num(found.trajectory_period), num(want.trajectory_period)) +
                    differs("repeats", std::to_string(found.repeats), std::to_string(want.repeats)) +
                    differs("suite", found.suite, want.suite) +
                    (found.scenarios == want.scenarios ? "" : std::string("scenario files; ")) +
                    (found.scenarios_hash == want.scenarios_hash ? "" : std::string("scenario contents (a scenario file or a suite case was edited); "));
  return why.empty() ? why : why.substr(0, why.size() - 2);
}

/// A file kept open for appending whole rows; each append is flushed.
class Appender {
 public:
  explicit Appender(const fs::path& path) : path_(path), f_(std::fopen(path.c_str(), "ab")) {
    if (f_ == nullptr) throw OutputError("cannot append to '" + path.string() + "': " + std::strerror(errno));
  }
  ~Appender() {
    if (f_ != nullptr) std::fclose(f_);
  }
  Appender(const Appender&) = delete;
  Appender& operator=(const Appender&) = delete;
  void append(const std::string& text) {
    if (text.empty()) return;
    if (std::fwrite(text.data(), 1, text.size(), f_) != text.size() || std::fflush(f_) != 0)
      throw OutputError("write to '" + path_.string() + "' failed (disk full?)");
  }

 private:
  fs::path path_;
  std::FILE* f_;
};

}  // namespace

BatchResult runBatchToDir(const fs::path& dir, const BatchSpec& spec, Resume resume, const ProgressFn& progress,
                          const std::atomic<int>* stop) {
  checkBatchSpec(spec);
  const auto wall0 = std::chrono::steady_clock::now();
  const TrialRange range = shardTrials(spec.meta.trials, spec.meta.shard);
  const int n = range.size();
  BatchResult out = emptyResult(spec, n);
  const int jobs = out.meta.jobs;
  out.complete = false;

  // What an earlier run left: the finished trials of the same sweep.
  prepareOutputDir(dir);
  std::map<int, TrialResult> done;
  if (resume != Resume::Fresh && fs::exists(dir / "summary.json")) {
    try {
      BatchResult found;
      readSummaryMeta(dir / "summary.json", found);
      const std::string why = differentSweep(found.meta, out.meta);
      if (!why.empty()) throw BatchError("'" + dir.string() + "' holds another sweep (" + why + ")");
      if (found.complete) {  // nothing left to run: the folder stays as it is
        BatchResult b = readBatch(dir);
        b.resumed = static_cast<int>(b.trials.size());
        return b;
      }
      done = finishedTrials(dir, found.meta);
    } catch (const BatchError&) {
      if (resume == Resume::Same) throw;
      done.clear();
    }
  }
  out.resumed = static_cast<int>(done.size());

  // The folder as the finished trials make it, rewritten whole; then rows are appended to it.
  // `with_trajectories` false: what summary.json needs, without copying every trial's poses each second.
  auto snapshot = [&](bool with_trajectories) {
    BatchResult b = out;
    b.trials.reserve(done.size());
    for (const auto& [trial, r] : done) {
      b.trials.push_back(with_trajectories ? r : TrialResult{r.trial, r.summary, r.plan_time_median_s,
                                                             r.plan_time_p99_s, r.plan_time_max_s, r.force,
                                                             r.plan_time, {}, r.error});
    }
    b.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return b;
  };
  {
    // The rows first, then summary.json: a folder never pairs one sweep's summary with another's rows.
    const BatchResult b = snapshot(true);
    writeFileAtomic(dir / "trajectories.csv", trajectoriesCsv(b.trials));
    writeFileAtomic(dir / "histograms.csv", histogramsCsv(b.trials));
    writeFileAtomic(dir / "trials.csv", trialsCsv(b.trials));
    writeFileAtomic(dir / "config.yaml", b.config_text);
    writeFileAtomic(dir / "summary.json", batchSummaryJson(b));  // "complete": false until the end
  }
  Appender trajectories(dir / "trajectories.csv"), histograms(dir / "histograms.csv"), trials(dir / "trials.csv");

  std::vector<int> todo;
  for (int k = range.begin; k < range.end; ++k)
    if (done.count(k) == 0) todo.push_back(k);
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::condition_variable wake;
  int running = jobs;
  std::exception_ptr write_error;
  BatchProgress p;
  p.total = n;
  p.done = p.resumed = static_cast<int>(done.size());
  for (const auto& [trial, r] : done) {
    p.reached_goal += r.summary.reached_goal ? 1 : 0;
    p.collisions += r.summary.collided ? 1 : 0;
  }
  auto stopped = [&]() { return stop != nullptr && stop->load() > 0; };
  auto worker = [&]() {
    for (;;) {
      if (stopped()) break;
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) break;
      TrialResult r = runTrialOrError(spec, todo[k]);
      const std::lock_guard<std::mutex> lock(mutex);
      if (write_error) break;
      try {  // trials.csv last: its row says the trial is whole
        trajectories.append(trajectoryRows(r));
        histograms.append(histogramRow(r));
        trials.append(trialRow(r));
      } catch (...) {
        write_error = std::current_exception();
        break;
      }
      ++p.done;
      p.reached_goal += r.summary.reached_goal ? 1 : 0;
      p.collisions += r.summary.collided ? 1 : 0;
      p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      done[r.trial] = std::move(r);
      if (progress) progress(p);
    }
    const std::lock_guard<std::mutex> lock(mutex);
    --running;
    wake.notify_all();
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(jobs));
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  {
    // summary.json over the finished trials about once a second, for a reader and for a kill -9.
    std::unique_lock<std::mutex> lock(mutex);
    while (running > 0) {
      if (wake.wait_for(lock, std::chrono::seconds(1), [&] { return running == 0; })) break;
      if (write_error) continue;
      try {
        writeFileAtomic(dir / "summary.json", batchSummaryJson(snapshot(false)));
      } catch (...) {
        write_error = std::current_exception();
      }
    }
  }
  for (auto& t : pool) t.join();
  if (write_error) std::rethrow_exception(write_error);

  BatchResult b = snapshot(true);
  b.complete = static_cast<int>(b.trials.size()) == n;
  if (b.complete) {
    writeBatch(dir, b);  // trial order; summary.json last
  } else {
    writeFileAtomic(dir / "summary.json", batchSummaryJson(b));
  }
  return b;
}

}  // namespace conav::sim
