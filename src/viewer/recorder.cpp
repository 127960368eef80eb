#include "conav/viewer/recorder.hpp"

#include "conav/sim/scenario.hpp"

namespace conav::viewer {

Recorder::Recorder(std::filesystem::path dir, const sim::Scenario& scenario, const core::Params& params)
    : dir_(std::move(dir)) {
  sim::prepareOutputDir(dir_);
  sim::writeFileAtomic(dir_ / "scenario.yaml", sim::dumpScenario(scenario));
  log_ = std::make_unique<sim::CsvLogWriter>(dir_ / "log.csv", sim::logExtras(params));
  paths_ = std::make_unique<sim::PathLogWriter>(dir_);
  log_->onStart(scenario, params);
  paths_->onStart(scenario, params);
}

void Recorder::finish(const sim::EpisodeSummary& summary) {
  log_->onEnd(summary);
  paths_->onEnd(summary);
  sim::writeFileAtomic(dir_ / "summary.json", sim::summaryJson(summary));
}

}  // namespace conav::viewer
