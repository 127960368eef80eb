// Episode logs read back (DIR/log.csv), and the plan and path logs that `conav run` writes next to it so
// that an episode can be re-rendered without re-simulating (`conav render --log DIR`):
//
//     plans.csv    one row per plan (Algorithm 1): step, t, status, the predicted goal (eq. 4 at the
//                  nominal look-ahead), the goal used (extended out of obstacles), t_ahead, extensions, points
//     paths.csv    one row per pose of the guidance's P each time it changes (long form, see pathsCsvHeader)
//     config.yaml  the parameters as run (config::dumpParams), loadable with --config
//
// `step` is the force-loop step (the row index of log.csv); a plan row is written before the step's log row
// is processed, the path rows during it. Numbers use log.csv's formatting (%.9g, time %.6f). Every column
// is in docs/outputs.md; the folder's format version is summary.json's `format_version`.
//
// Replaying a log and watching a live episode must give the same frames, so
// the live side passes its values through the same text (`quantize...`).
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "conav/core/local_planner.hpp"
#include "conav/core/params.hpp"
#include "conav/core/path.hpp"
#include "conav/io/episode_record.hpp"
#include "conav/io/logs.hpp"

namespace conav::io {

/// A log or path log that cannot be read; the text names the file, the line and the field.
class LogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One row of log.csv (the columns of logCsvHeader()).
struct LogRow {
  std::int64_t step = 0;  ///< row index (0 = first step)
  double t = 0.0;
  core::Pose2 pose;
  core::Twist user, command;
  core::ForceCommand fc, fo, f;
  double lambda_o = 0.0, lambda_p = 0.0;
  core::Pose2 goal;
  double path_length = 0.0;
  double clearance = 0.0;
  double lambda_c = 0.0;
  bool has_path = false;
  bool supervised = false;
};

/// The row log.csv holds for a record: each field printed as CsvLogWriter prints
/// it and parsed back. Bit-identical to reading the written file.
LogRow quantizeRecord(const StepRecord& record);

/// Parses one data line of log.csv; throws LogError naming `source`, `line_no` and the column. `extra`:
/// the lab models' columns after the standard ones (logExtraColumns), checked for count, not read.
LogRow parseLogLine(const std::string& line, std::int64_t step, const std::string& source, std::int64_t line_no,
                    std::size_t extra = 0);

/// Reads a whole log.csv (checks the header). Throws LogError.
std::vector<LogRow> readLog(const std::filesystem::path& path);

/// Streams log.csv row by row (for long logs).
class LogReader {
 public:
  explicit LogReader(const std::filesystem::path& path);  ///< throws LogError (missing file, wrong header)
  ~LogReader();
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;
  /// The next row, false at the end of the file. Throws LogError on a malformed line.
  bool next(LogRow& row);

 private:
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  std::int64_t line_no_ = 1, step_ = 0;
  std::size_t extra_ = 0;
  std::string line_;
};

/// One plan of the deterministic schedule, as the renderer shows it.
struct PlanEvent {
  std::int64_t step = 0;
  double t = 0.0;
  core::PlanStatus status = core::PlanStatus::NoPath;
  core::Pose2 predicted;   ///< q_g of eq. 4 at the nominal look-ahead
  core::Pose2 goal;        ///< q_g after extension (Algorithm 1, lines 2–5)
  double t_ahead = 0.0;
  int extensions = 0;
  std::int64_t points = 0; ///< poses in the planned path
};

/// The guidance controller's current path P changed (swap or clear).
struct PathEvent {
  std::int64_t step = 0;
  double t = 0.0;
  std::vector<core::Pose2> poses;  ///< empty: P cleared
};

/// The plans and paths of one episode: DIR/plans.csv, DIR/paths.csv and DIR/config.yaml.
struct PathLog {
  core::Params params;   ///< as run (DIR/config.yaml)
  bool has_params = false;
  std::vector<PlanEvent> plans;
  std::vector<PathEvent> paths;
};

/// The headers of plans.csv (one row per plan) and paths.csv (one row per pose of each new P, long form:
/// rows i = 0 .. n−1 of a P share step, t and n; a cleared P is one row with n = 0 and empty pose columns).
const char* plansCsvHeader();
const char* pathsCsvHeader();

/// A row of plans.csv (without the newline), and back.
std::string formatPlanRow(std::int64_t step, double t, const core::PlanResult& plan);
PlanEvent parsePlanRow(const std::string& line, const std::string& source = "<line>", std::int64_t line_no = 0);
/// The rows of paths.csv for one P (each ending in a newline), and back. Throws LogError.
std::string formatPathRows(std::int64_t step, double t, const core::Path& path);
PathEvent parsePathRows(const std::string& rows, const std::string& source = "<rows>");

/// Throws LogError unless DIR/summary.json, where present, has format_version kRunFormatVersion.
void checkRunFormat(const std::filesystem::path& dir);

/// Reads DIR/plans.csv and DIR/paths.csv, and DIR/config.yaml where present (has_params); checks the
/// folder's format (checkRunFormat). Throws LogError.
PathLog readPathLog(const std::filesystem::path& dir);

/// Tells when the guidance controller's path P changed since the last call:
/// P changes only on a tick that brought a plan (swap) or when it runs out (clear).
class PathChangeTracker {
 public:
  /// `planned` = a plan arrived since the last call.
  bool changed(const core::Path& path, bool planned);

 private:
  std::vector<core::Pose2> last_;
};

/// Writes DIR/plans.csv, DIR/paths.csv and DIR/config.yaml (the parameters as run) as the episode runs,
/// under .partial names renamed in onEnd.
class PathLogWriter final : public EpisodeObserver {
 public:
  explicit PathLogWriter(const std::filesystem::path& dir);
  ~PathLogWriter() override;
  PathLogWriter(const PathLogWriter&) = delete;
  PathLogWriter& operator=(const PathLogWriter&) = delete;
  void onStart(const Scenario& scenario, const core::Params& params) override;
  void onPlan(const core::PlanResult& result, double t) override;
  void onStep(const StepRecord& record, const core::GuidanceController& guidance) override;
  void onEnd(const EpisodeSummary& summary) override;

 private:
  PartialFile plans_, paths_, config_;
  PathChangeTracker tracker_;
  bool planned_ = false;
  std::int64_t next_step_ = 0;
  std::string line_;
};

}  // namespace conav::io
