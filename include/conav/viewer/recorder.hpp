// Recording a live session in `conav run`'s format: DIR/log.csv (one row per
// force-loop tick), DIR/plans.csv and DIR/paths.csv (every plan and every change of P, for
// `conav render --log DIR`), DIR/config.yaml, DIR/scenario.yaml and, at the end, DIR/summary.json.
// Fed from the force-loop thread; files appear under their final names only
// when complete (io::CsvLogWriter, io::PathLogWriter, io::writeFileAtomic).
#pragma once

#include <filesystem>
#include <memory>

#include "conav/sim/episode.hpp"
#include "conav/io/log_reader.hpp"
#include "conav/io/logs.hpp"

namespace conav::viewer {

class Recorder {
 public:
  /// Creates DIR and writes scenario.yaml; throws io::OutputError naming the path.
  Recorder(std::filesystem::path dir, const io::Scenario& scenario, const core::Params& params);
  void onPlan(const core::PlanResult& plan, double t) { paths_->onPlan(plan, t); }
  void onStep(const io::StepRecord& record, const core::GuidanceController& guidance) {
    log_->onStep(record, guidance);
    paths_->onStep(record, guidance);
  }
  /// Completes log.csv, plans.csv, paths.csv and config.yaml and writes summary.json.
  void finish(const io::EpisodeSummary& summary);
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::unique_ptr<io::CsvLogWriter> log_;
  std::unique_ptr<io::PathLogWriter> paths_;
};

}  // namespace conav::viewer
