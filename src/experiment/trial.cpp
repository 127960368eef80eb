#include "conav/experiment/batch.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <thread>

#include "conav/sim/episode_setup.hpp"
#include "batch_internal.hpp"

namespace conav::experiment {

namespace fs = std::filesystem;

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

// The batch's names as an episode's choices (checkBatchSpec has checked them).
EpisodeSpec namedSpec(const BatchMeta& m) {
  EpisodeSpec es;
  es.plant = io::parsePlant(m.plant);
  es.op = io::parseOperator(m.op);
  es.planner = io::parsePlanner(m.planner);
  es.condition = io::parseCondition(m.condition);
  return es;
}

}  // namespace

void checkBatchSpec(const BatchSpec& spec) {
  const BatchMeta& m = spec.meta;
  auto member = [](const char* what, const std::string& v, const std::vector<std::string>& names) {
    if (!contains(names, v))
      throw BatchError(std::string("--") + what + " " + v + ": unknown (expected one of: " + io::joinNames(names) + ")");
  };
  member("plant", m.plant, io::plantNames());
  member("operator", m.op, io::operatorNames());
  member("planner", m.planner, io::plannerNames());
  member("condition", m.condition, io::conditionNames());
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
      throw BatchError("the scenario files are not loaded (experiment::loadBatchScenarios)");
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
  for (const auto& f : files) spec.scenario_list.push_back(io::loadScenario(f, spec.params));
  spec.meta.scenarios = files;
  std::string scenes;
  for (const Scenario& s : spec.scenario_list) scenes += io::dumpScenario(s) + "---\n";
  spec.meta.scenarios_hash = textHash(scenes);  // an edited file is another sweep, though its path is the same
  spec.meta.repeats = repeats;
  spec.meta.trials = static_cast<int>(files.size()) * repeats;
}

TrialResult runTrial(const BatchSpec& spec, int trial) {
  EpisodeSpec es = namedSpec(spec.meta);
  es.params = spec.params;
  es.seed = trialSeed(spec.meta.seed, trial);
  es.scenario = spec.meta.scenarios.empty()
                    ? io::randomScenario(es.seed, spec.params)
                    : spec.scenario_list.at(static_cast<std::size_t>(trial / spec.meta.repeats));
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
  r.summary = sim::runEpisode(es, all);
  const auto& times = r.summary.plan_times_s;
  r.plan_time_median_s = io::percentile(times, 50);
  r.plan_time_p99_s = io::percentile(times, 99);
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
  r.summary.plant = io::name(names.plant);
  r.summary.operator_name = io::name(names.op);
  r.summary.planner = io::name(names.planner);
  r.summary.condition = io::name(names.condition);
  r.error = what;
  for (char& c : r.error)
    if (c == '\n' || c == '\r') c = ' ';  // one line: trials.csv holds it
  return r;
}

namespace detail {

// A trial that throws becomes a row with outcome `error`; the batch goes on.
TrialResult runTrialOrError(const BatchSpec& spec, int trial) {
  try {
    return spec.run_trial ? spec.run_trial(spec, trial) : runTrial(spec, trial);
  } catch (const std::exception& e) {
    const std::uint64_t seed = trialSeed(spec.meta.seed, trial);
    return errorTrial(trial, seed,
                      spec.meta.scenarios.empty()
                          ? "random seed " + std::to_string(seed)
                          : spec.meta.scenarios.at(static_cast<std::size_t>(trial / spec.meta.repeats)),
                      namedSpec(spec.meta), e.what());
  }
}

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

}  // namespace detail

}  // namespace conav::experiment
