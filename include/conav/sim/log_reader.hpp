// Episode logs read back (DIR/log.csv), and the path log DIR/paths.csv that
// `conav run` writes next to it so that an episode can be re-rendered without
// re-simulating (`conav render --log DIR`).
//
// paths.csv is line oriented:
//
//     # conav paths v1                        first line
//     # params <line of configs/*.yaml>       the parameters as run (config::dumpParams), one line each
//     plan,STEP,T,STATUS,PX,PY,PTH,GX,GY,GTH,T_AHEAD,EXTENSIONS,POINTS   every plan (Algorithm 1)
//     path,STEP,T,N,X0,Y0,TH0,...,XN-1,YN-1,THN-1                      the guidance's P changed (N = 0: cleared)
//
// STEP is the force-loop step (the row index of log.csv); a `plan` line is
// written before the step's log row is processed, a `path` line during it.
// P (predicted goal, eq. 4 at the nominal look-ahead), G (the goal actually
// used, extended out of obstacles as in Algorithm 1). Numbers use the same
// formatting as log.csv (%.9g, time %.6f).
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
#include "conav/sim/episode.hpp"
#include "conav/sim/logs.hpp"

namespace conav::sim {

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

/// Everything paths.csv holds.
struct PathLog {
  core::Params params;   ///< as run
  bool has_params = false;
  std::vector<PlanEvent> plans;
  std::vector<PathEvent> paths;
};

/// The lines of paths.csv (without the newline), and back.
std::string formatPlanLine(std::int64_t step, double t, const core::PlanResult& plan);
std::string formatPathLine(std::int64_t step, double t, const core::Path& path);
PlanEvent parsePlanLine(const std::string& line, const std::string& source = "<line>", std::int64_t line_no = 0);
PathEvent parsePathLine(const std::string& line, const std::string& source = "<line>", std::int64_t line_no = 0);

/// Reads paths.csv. Throws LogError.
PathLog readPathLog(const std::filesystem::path& path);

/// Tells when the guidance controller's path P changed since the last call:
/// P changes only on a tick that brought a plan (swap) or when it runs out (clear).
class PathChangeTracker {
 public:
  /// `planned` = a plan arrived since the last call.
  bool changed(const core::Path& path, bool planned);

 private:
  std::vector<core::Pose2> last_;
};

/// Writes DIR/paths.csv as the episode runs (under a .partial name, renamed in onEnd).
class PathLogWriter final : public EpisodeObserver {
 public:
  explicit PathLogWriter(std::filesystem::path path);
  ~PathLogWriter() override;
  PathLogWriter(const PathLogWriter&) = delete;
  PathLogWriter& operator=(const PathLogWriter&) = delete;
  void onStart(const Scenario& scenario, const core::Params& params) override;
  void onPlan(const core::PlanResult& result, double t) override;
  void onStep(const StepRecord& record, const core::GuidanceController& guidance) override;
  void onEnd(const EpisodeSummary& summary) override;

 private:
  PartialFile out_;
  PathChangeTracker tracker_;
  bool planned_ = false;
  std::int64_t next_step_ = 0;
  std::string line_;
};

}  // namespace conav::sim
