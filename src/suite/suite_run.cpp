// `conav suite run`: the cases on the batch engine, each writing its run folder (and with `video: all` its
// video, which is why this half of the suite library needs the renderer).
#include <filesystem>
#include <memory>
#include <vector>

#include "conav/experiment/batch.hpp"
#include "conav/render/episode_render.hpp"
#include "conav/io/log_reader.hpp"
#include "conav/io/logs.hpp"
#include "conav/io/scenario.hpp"
#include "conav/suite/suite.hpp"

namespace conav::suite {

namespace fs = std::filesystem;

// ---- running ----------------------------------------------------------------------------------

namespace {

/// summary.json of a case's run folder, with the whole summary (plan times included).
class SummaryWriter final : public io::EpisodeObserver {
 public:
  explicit SummaryWriter(fs::path path) : path_(std::move(path)) {}
  void onEnd(const io::EpisodeSummary& summary) override { io::writeFileAtomic(path_, io::summaryJson(summary)); }

 private:
  fs::path path_;
};

CaseMetrics metricsOf(const Case& c, const experiment::TrialResult& r) {
  CaseMetrics m;
  const io::EpisodeSummary& s = r.summary;
  m.name = c.name;
  m.scene = c.scene;
  m.plant = io::name(c.spec.plant);
  m.op = io::name(c.spec.op);
  m.planner = io::name(c.spec.planner);
  m.condition = io::name(c.spec.condition);
  m.seed = c.spec.seed;
  m.sets = c.sets;
  m.outcome = io::toString(s.outcome);
  m.error = r.error;
  m.reached_goal = s.reached_goal;
  m.collided = s.collided;
  m.duration_s = s.duration_s;
  m.time_to_goal_s = s.reached_goal ? s.duration_s : -1.0;
  m.closest_approach_m = s.min_obstacle_distance;
  m.final_goal_distance_m = s.final_goal_distance;
  m.max_force = s.max_force;
  m.plans = s.plans;
  m.plan_failures = s.plan_failures;
  m.dir = (fs::path("cases") / c.name).string();
  return m;
}

}  // namespace

SuiteResult runSuite(const Suite& suite, const fs::path& dir, int jobs, bool resume, const experiment::ProgressFn& progress,
                     const std::atomic<int>* stop) {
  io::prepareOutputDir(dir);
  experiment::BatchSpec spec;
  spec.params = suite.params;
  spec.config_text = suite.config_text;
  spec.jobs = jobs;
  spec.meta.config_path = suite.config_path;
  std::error_code ec;
  spec.meta.suite = fs::weakly_canonical(suite.file, ec).string();  // the same suite however its path is spelled
  // Until this run has its own, no suite.json: a folder never pairs old metrics with new case folders.
  fs::remove(dir / "suite.json", ec);
  fs::remove(dir / "suite.csv", ec);
  spec.meta.trials = static_cast<int>(suite.cases.size());
  spec.meta.scenarios_hash = experiment::textHash(suite.identity());  // the cases, so that --resume knows its suite
  spec.run_trial = [&suite, &dir](const experiment::BatchSpec& /*batch*/, int trial) {
    const Case& c = suite.cases.at(static_cast<std::size_t>(trial));
    const fs::path out = dir / "cases" / c.name;
    std::error_code gone;
    fs::remove_all(out, gone);  // nothing of an earlier run of this case survives
    io::prepareOutputDir(out);
    io::writeFileAtomic(out / "scenario.yaml", io::dumpScenario(c.spec.scenario));
    io::CsvLogWriter log(out / "log.csv", io::logExtras(c.spec.params));
    io::PathLogWriter paths(out);
    SummaryWriter summary(out / "summary.json");
    std::vector<io::EpisodeObserver*> observers{&log, &paths, &summary};
    std::unique_ptr<render::VideoRecorder> video;
    if (suite.video == VideoPolicy::All) {
      video = std::make_unique<render::VideoRecorder>(c.spec.scenario, c.spec.params, render::RenderOptions{},
                                                      out / "episode.mp4", out / "summary.png");
      observers.push_back(video.get());
    }
    try {
      return experiment::recordTrial(trial, c.spec, 0.05, observers);
    } catch (const std::exception& e) {  // an error row with the case's own identity; the suite goes on
      return experiment::errorTrial(trial, c.spec.seed, c.scene, c.spec, e.what());
    }
  };
  const experiment::BatchResult b = experiment::runBatchToDir(dir / "batch", spec, resume ? experiment::Resume::Same : experiment::Resume::Fresh,
                                                progress, stop);
  SuiteResult r;
  r.suite = suite.file.string();
  r.tolerances = suite.tolerances;
  r.video = suite.video;
  r.complete = b.complete;
  r.root = dir;
  for (const experiment::TrialResult& t : b.trials) r.cases.push_back(metricsOf(suite.cases.at(static_cast<std::size_t>(t.trial)), t));
  io::writeFileAtomic(dir / "suite.csv", suiteCsv(r));
  io::writeFileAtomic(dir / "suite.json", suiteJson(r));  // last: a folder with it holds its cases
  return r;
}

}  // namespace conav::suite
