// `conav import`: a lab's recording as a run folder (docs/outputs.md, "Imported runs"), for `conav replay` and
// `conav identify`: a conav-ros run folder (checked and copied, config.yaml added from --config where it
// lacks one), a ROS 1 bag of the pose, command and stylus topics (with the ROS build), or a plain CSV pair
// (poses t,x,y,theta at the motion capture's rate, commands t,v,w).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "conav/config/params_yaml.hpp"
#include "conav/io/logs.hpp"
#include "conav/io/recorded_run.hpp"
#include "conav/replay/bag_import.hpp"

namespace fs = std::filesystem;

namespace conav::app {

namespace {

struct ImportArgs {
  std::string run, poses, commands, bag, scenario, config, out;
  replay::BagTopics topics;
  std::vector<std::string> sets;
  double max_gap_factor = 1.5;
};

/// A conav-ros (or conav run) folder: read in full to check it, then its files copied as they are.
void importFolder(const ImportArgs& a) {
  const io::RecordedRun run = io::readRunFolder(a.run, a.config);  // throws before anything is written
  io::prepareOutputDir(a.out);
  for (const auto& e : fs::directory_iterator(a.run))
    if (e.is_regular_file() && e.path().extension() != ".partial")
      fs::copy_file(e.path(), fs::path(a.out) / e.path().filename(), fs::copy_options::overwrite_existing);
  if (!fs::exists(fs::path(a.run) / "config.yaml"))
    io::writeFileAtomic(fs::path(a.out) / "config.yaml", config::dumpParams(run.params));
  std::printf("%s: %zu steps, %zu with a pose; copied to %s\n", a.run.c_str(), run.t.size(), run.valid(),
              a.out.c_str());
}

int runImport(const ImportArgs& a) {
  const bool folder = !a.run.empty(), pair = !a.poses.empty() || !a.commands.empty(), bag = !a.bag.empty();
  if (int(folder) + int(pair) + int(bag) != 1) {
    std::fprintf(stderr, "conav import: give one of --run DIR, --bag FILE, or --poses FILE --commands FILE\n");
    return kExitBadInput;
  }
  if (folder && !a.scenario.empty()) {
    std::fprintf(stderr, "conav import: --scenario is for a bag or a CSV pair (a run folder has its scenario.yaml)\n");
    return kExitBadInput;
  }
  if (pair && (a.poses.empty() || a.commands.empty())) {
    std::fprintf(stderr, "conav import: a CSV pair needs both --poses and --commands\n");
    return kExitBadInput;
  }
  if ((pair || bag) && a.config.empty()) {
    std::fprintf(stderr, "conav import: --config FILE: the parameters of the robot and the run's clock (sim.dt)\n");
    return kExitBadInput;
  }
  if (!(a.max_gap_factor >= 1.0)) {
    std::fprintf(stderr, "conav import: --max-gap-factor %g must be at least 1 (a median spacing is no gap)\n",
                 a.max_gap_factor);
    return kExitBadInput;
  }
  try {
    if (folder) {
      importFolder(a);
      return 0;
    }
    const core::Params params = loadEffectiveParams(a.config, "", a.sets);
    io::ResampleOptions opt;
    opt.max_gap_factor = a.max_gap_factor;
    io::RecordedRun run = bag ? replay::importBag(a.bag, a.topics, params, opt)
                              : io::importCsvPair(a.poses, a.commands, params, opt);
    if (!a.scenario.empty()) {
      // The scene driven in (obstacles, goal: closed-loop replay needs them); the start is where the robot stood.
      const core::Pose2 start = run.scenario.start;
      run.scenario = io::loadScenario(a.scenario, params);
      run.scenario.start = start;
    }
    io::writeRunFolder(run, a.out);
    std::printf("%s: %zu steps of %g s, %zu with a pose (%zu in gaps)%s; wrote %s/{log.csv,commands.csv,config.yaml,"
                "scenario.yaml,summary.json}\n",
                run.source.c_str(), run.t.size(), params.sim.dt, run.valid(), run.t.size() - run.valid(),
                run.hand.empty() ? "" : ", with the stylus", a.out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav import: %s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace

void addImportCommand(CLI::App& app, Registry& registry) {
  auto a = std::make_shared<ImportArgs>();
  auto* sub = app.add_subcommand(
      "import", "Turn a recorded run into a run folder for conav replay and conav identify: a conav-ros folder, a ROS 1 bag "
                "(--bag), or a CSV pair (poses t,x,y,theta; commands t,v,w; docs/outputs.md)");
  sub->add_option("--run", a->run, "a conav-ros (or conav run) run folder: checked and copied");
  sub->add_option("--poses", a->poses,
                  "CSV t,x,y,theta (s, m, m, rad) at the motion capture's rate; a row of NaN is a lost measurement");
  sub->add_option("--commands", a->commands, "CSV t,v,w (s, m/s, rad/s), on the poses' clock; each held until the next");
  sub->add_option("--bag", a->bag,
                  std::string("a ROS 1 bag (rosbag record) of the pose, command and stylus topics") +
                      (replay::bagSupported() ? "" : " (not in this build: it needs -DCONAV_WITH_ROS=ON)"));
  sub->add_option("--pose-topic", a->topics.pose, "the bag's robot pose (geometry_msgs/PoseStamped)")
      ->capture_default_str();
  sub->add_option("--cmd-topic", a->topics.command, "the bag's command sent (geometry_msgs/Twist)")
      ->capture_default_str();
  sub->add_option("--stylus-topic", a->topics.stylus,
                  "the bag's stylus tip (geometry_msgs/PoseStamped); given: required, else used where recorded")
      ->capture_default_str()
      ->each([a](const std::string&) { a->topics.stylus_required = true; });
  sub->add_option("--scenario", a->scenario,
                  "with --bag or a CSV pair: the scene driven in (obstacles, goal; its start becomes the first pose)");
  sub->add_option("--config", a->config,
                  "parameters of the run (YAML): sim.dt is the run's clock; with --run, for a folder without config.yaml");
  addSetOption(sub, a->sets);
  sub->add_option("--max-gap-factor", a->max_gap_factor,
                  "pose samples farther apart than this many median spacings leave a gap (no pose) between them")
      ->capture_default_str();
  sub->add_option("--out", a->out, "the run folder to write (created if missing)")->required();
  registry.add(sub, [a]() { return runImport(*a); });
}

}  // namespace conav::app
