// Episode outputs: DIR/log.csv (one row per force update), DIR/summary.json,
// DIR/scenario.yaml. Files are written under a temporary name and renamed
// when complete, so a crash never leaves a file posing as a finished one.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>

#include "conav/sim/episode.hpp"

namespace conav::sim {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Creates DIR (and parents) and checks it is writable; throws OutputError naming the path.
void prepareOutputDir(const std::filesystem::path& dir);

/// Writes `text` to `path` atomically (temporary file, then rename).
void writeFileAtomic(const std::filesystem::path& path, const std::string& text);

/// The header of log.csv.
const char* logCsvHeader();

/// Streams log.csv as the episode runs; complete only after onEnd.
class CsvLogWriter final : public EpisodeObserver {
 public:
  explicit CsvLogWriter(std::filesystem::path path);
  ~CsvLogWriter() override;
  CsvLogWriter(const CsvLogWriter&) = delete;
  CsvLogWriter& operator=(const CsvLogWriter&) = delete;
  void onStep(const StepRecord& record, const core::GuidanceController& guidance) override;
  void onEnd(const EpisodeSummary& summary) override;

 private:
  std::filesystem::path path_, partial_;
  std::FILE* file_ = nullptr;
};

/// summary.json text (nlohmann::json, 2-space indent).
std::string summaryJson(const EpisodeSummary& summary);

}  // namespace conav::sim
