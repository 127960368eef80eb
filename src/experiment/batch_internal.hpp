#pragma once
// What the batch engine's files share among themselves (not installed): the trial runner's error rows,
// a batch's empty result, the rows appended to a checkpoint folder and read back from one, and the
// number format of every batch file.

#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "conav/core/number_format.hpp"
#include "conav/experiment/batch.hpp"

namespace conav::experiment {

using io::EpisodeObserver;
using io::EpisodeSpec;
using io::EpisodeSummary;
using io::Outcome;
using io::Scenario;
using io::StepRecord;

namespace detail {

/// Shortest text that reads back to the same double, so that a merge recomputes exactly the figures of a
/// single run.
inline std::string num(double v) { return core::formatNumber(v, core::NumberFormat::Shortest); }

/// Runs trial `trial` (spec.run_trial or runTrial); a trial that throws becomes a row with outcome `error`.
TrialResult runTrialOrError(const BatchSpec& spec, int trial);

/// A batch's result before any trial: the spec's identity with the threads it runs on (at most one per
/// trial), the config hash and protocol filled in, and the scenes of its scenario files.
BatchResult emptyResult(const BatchSpec& spec, int trials_in_shard);

/// One trial's rows of trials.csv, histograms.csv and trajectories.csv, each line ending in a newline.
std::string trialRow(const TrialResult& trial);
std::string histogramRows(const TrialResult& trial);
std::string trajectoryRows(const TrialResult& trial);

/// summary.json's record of what was run (its "run" section), its timing and completeness, into `batch`.
void readSummaryMeta(const std::filesystem::path& summary_path, BatchResult& batch);

/// The finished trials of an interrupted batch in `dir`: the rows of trials.csv (a write cut short leaves a
/// partial last line, which is dropped), with their histogram and trajectory rows.
std::map<int, TrialResult> finishedTrials(const std::filesystem::path& dir, const BatchMeta& meta);

/// The names and size that make a batch one cell's shard: plant, operator, planner, condition, trials and shard,
/// as summary.json's "run" and shard.json record them.
nlohmann::json cellJson(const BatchMeta& meta);
/// The same names read back into `meta`; throws nlohmann::json's errors for a missing key or a wrong type,
/// BatchError for a bad shard.
void readCellJson(const nlohmann::json& j, BatchMeta& meta);

/// Why `found` is not the sweep `want` (empty: it is), by the merge rules.
std::string differentSweep(const BatchMeta& found, const BatchMeta& want);

}  // namespace detail
}  // namespace conav::experiment
