// Regression suites (docs/suites.md): a YAML file of named cases (a scenario file or a random scene ×
// plant × operator × condition × planner seed, with per-case parameter overrides), run on the batch
// engine into a folder of run folders, compared with an accepted baseline case by case against the
// suite's tolerances, and shown side by side as videos for the cases that changed.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "conav/core/params.hpp"
#include "conav/experiment/progress.hpp"
#include "conav/io/episode_spec.hpp"

namespace conav::suite {

/// A bad suite file, suite folder or baseline; the message names the file, the value and the rule.
class SuiteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The format of suite.json (`format_version`), checked by every reader.
inline constexpr int kSuiteFormatVersion = 1;

/// How far a metric may move before a case counts as changed (the suite file's `tolerances:`).
struct Tolerances {
  double time_to_goal_s = 0.05;         ///< s
  double closest_approach_m = 0.005;    ///< m
  double final_goal_distance_m = 0.01;  ///< m
  double max_force = 0.05;              ///< |f|, command space
  int plan_failures = 0;                ///< plans
};

/// Which cases `conav suite run` renders a video of (`video:` in the suite file). `changed`: none at run
/// time; `conav suite compare` renders the changed ones from their logs.
enum class VideoPolicy { Changed, All, None };
const char* toString(VideoPolicy policy);

struct Case {
  std::string name;
  io::EpisodeSpec spec;         ///< the suite's parameters with the case's `set:` applied, its scene and seeds
  std::string scene;             ///< the scenario file, or "random seed N"
  std::vector<std::string> sets; ///< the case's own KEY=VALUE overrides
};

struct Suite {
  std::filesystem::path file;
  std::string config_path;        ///< the suite's `config:` (relative to its file) or --config
  std::vector<std::string> sets;  ///< the suite's `set:`, then --set
  core::Params params;            ///< config_path with `sets` applied
  std::string config_text;        ///< config::dumpParams(params)
  Tolerances tolerances;
  VideoPolicy video = VideoPolicy::Changed;
  std::vector<Case> cases;
  /// Canonical text of every case (its name, scene, names, seeds and parameters): equal for the same suite.
  std::string identity() const;
};

/// Reads a suite file. `config` (--config, may be empty) replaces the suite's `config:`; `sets` (--set) apply
/// after the suite's. Every case is loaded and validated before anything runs. Throws SuiteError.
Suite loadSuite(const std::filesystem::path& file, const std::string& config, const std::vector<std::string>& sets);

/// What suite.json keeps of a case.
struct CaseMetrics {
  std::string name, scene, plant, op, planner, condition, outcome, error;
  std::uint64_t seed = 0;
  std::vector<std::string> sets;
  bool reached_goal = false, collided = false;
  double duration_s = 0.0;               ///< simulated
  double time_to_goal_s = -1.0;          ///< duration when the goal was reached; < 0 otherwise
  double closest_approach_m = 0.0;       ///< min λ_o (+inf without obstacles)
  double final_goal_distance_m = 0.0;
  double max_force = 0.0;
  int plans = 0, plan_failures = 0;
  std::string dir;                       ///< the case's run folder, relative to the suite folder ("" in a baseline)
};

struct SuiteResult {
  std::string suite;  ///< the suite file as given
  Tolerances tolerances;
  VideoPolicy video = VideoPolicy::Changed;
  bool complete = true;
  std::vector<CaseMetrics> cases;
  std::filesystem::path root;  ///< where `dir` of each case is relative to (empty: a metrics-only baseline)
};

/// Runs every case on `jobs` threads (0: all cores) into `dir`: dir/cases/NAME/ holds each case's run
/// folder (log.csv, plans.csv, paths.csv, config.yaml, scenario.yaml, summary.json, and with video `all`
/// episode.mp4 and summary.png), dir/batch/ the batch engine's checkpoint (docs/batch.md), dir/suite.json
/// and dir/suite.csv the metrics. `resume`: keep the finished cases of the same suite. `stop` > 0: no new
/// cases start (Ctrl-C). Throws SuiteError or experiment::BatchError / io::OutputError.
SuiteResult runSuite(const Suite& suite, const std::filesystem::path& dir, int jobs, bool resume,
                     const experiment::ProgressFn& progress = {}, const std::atomic<int>* stop = nullptr);

std::string suiteJson(const SuiteResult& result);
std::string suiteCsv(const SuiteResult& result);

/// Reads a suite folder (its suite.json) or a suite.json file (a baseline of metrics only, as
/// `conav suite accept` writes). Throws SuiteError.
SuiteResult readSuiteResult(const std::filesystem::path& path);

/// How a case compares with its baseline.
enum class Change { Unchanged, Regression, Improvement, Added, Missing };
const char* toString(Change change);

struct MetricChange {
  std::string metric;      ///< outcome, time_to_goal_s, closest_approach_m, final_goal_distance_m, max_force, plan_failures
  std::string baseline, now;
  bool worse = false;      ///< beyond the tolerance in the bad direction
  bool better = false;
};

struct CaseComparison {
  std::string name;
  Change change = Change::Unchanged;
  std::vector<MetricChange> metrics;  ///< every metric, changed or not
  const CaseMetrics* baseline = nullptr;
  const CaseMetrics* now = nullptr;
};

struct Comparison {
  std::vector<CaseComparison> cases;  ///< regressions and missing cases first, then improvements, added, unchanged
  int regressions = 0, improvements = 0, unchanged = 0, added = 0, missing = 0;
  /// 0: nothing got worse; 1: a regression or a missing case (what `conav suite compare` exits with).
  int exitCode() const { return regressions + missing > 0 ? 1 : 0; }
};

/// Case by case (by name), with `tolerances` (the new run's). Outcomes rank reached_goal > operator_stopped
/// > timeout > collided > error; a smaller closest approach and a larger time to goal, final distance,
/// max |f| or plan-failure count beyond its tolerance is worse. A case whose outcome changed is a regression or
/// an improvement by its outcome alone; otherwise any worse metric makes it a regression.
Comparison compare(const SuiteResult& baseline, const SuiteResult& now, const Tolerances& tolerances);

/// What `conav suite compare` draws (docs/suites.md).
struct CompareOptions {
  int width = 480, height = 360;  ///< each side of a side-by-side video
  double fps = 20.0;
  bool videos = true;             ///< false: the tables only
};

/// Writes DIR/compare.md, DIR/compare.html (self-contained: the videos and stills by relative path) and
/// DIR/compare.json, and for every changed case (regression or improvement) DIR/videos/NAME.mp4,
/// DIR/videos/NAME.png and DIR/figures/NAME.png/.pdf: baseline left (above) and new right (below) when both
/// runs have their run folders, the new run alone when the baseline holds metrics only. A case whose media
/// cannot be made (an error run, an unreadable log) says why in the tables instead. `log` gets a line per
/// video. Throws io::OutputError (an unwritable DIR) or render::RenderError (bad options).
void writeComparison(const std::filesystem::path& dir, const Comparison& comparison, const SuiteResult& baseline,
                     const SuiteResult& now, const CompareOptions& options,
                     const std::function<void(const std::string&)>& log = {});

}  // namespace conav::suite
