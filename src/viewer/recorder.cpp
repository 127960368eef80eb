#include "conav/viewer/recorder.hpp"

#include "conav/io/scenario.hpp"

namespace conav::viewer {

Recorder::Recorder(std::filesystem::path dir, const io::Scenario& scenario, const core::Params& params)
    : dir_(std::move(dir)) {
  io::prepareOutputDir(dir_);
  io::writeFileAtomic(dir_ / "scenario.yaml", io::dumpScenario(scenario));
  log_ = std::make_unique<io::CsvLogWriter>(dir_ / "log.csv", io::logExtras(params));
  paths_ = std::make_unique<io::PathLogWriter>(dir_);
  log_->onStart(scenario, params);
  paths_->onStart(scenario, params);
}

void Recorder::finish(const io::EpisodeSummary& summary) {
  log_->onEnd(summary);
  paths_->onEnd(summary);
  io::writeFileAtomic(dir_ / "summary.json", io::summaryJson(summary));
}

}  // namespace conav::viewer
