// `conav replay RUN`: the run's recorded commands through a simulated plant, open loop from its start pose on
// its clock, and how far the simulation is from what the robot did (divergence.csv, replay.json, a figure);
// where the run has the person's stylus, also closed loop: the recorded hand through today's guidance, and
// how its closest approach and time to goal differ from the recording's.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "choice_option.hpp"
#include "commands.hpp"
#include "conav/config/params_yaml.hpp"
#include "conav/io/command_table.hpp"
#include "conav/io/log_reader.hpp"
#include "conav/io/logs.hpp"
#include "conav/replay/replay.hpp"
#include "conav/sim/episode.hpp"
#include "conav/sim/episode_setup.hpp"
#ifdef CONAV_WITH_RENDER
#include "conav/render/episode_render.hpp"
#endif

namespace fs = std::filesystem;

namespace conav::app {

namespace {

struct ReplayArgs {
  std::string run, config, out, condition;
  std::vector<std::string> sets;
  io::PlantKind plant = io::PlantKind::Mujoco;
  bool figure = true;
  bool video = false;
  VideoArgs video_args;
};

/// DIR/closed_loop/, a run folder (log.csv, commands.csv, plans.csv, paths.csv, config.yaml, scenario.yaml,
/// summary.json) of the closed-loop replay.
replay::ClosedLoop writeClosedLoop(const fs::path& dir, const io::RecordedRun& run, const core::Params& params,
                                   io::PlantKind plant, const replay::ClosedLoopOptions& options) {
  io::prepareOutputDir(dir);
  io::CsvLogWriter log(dir / "log.csv", io::logExtras(params));
  io::PathLogWriter paths(dir);
  io::CommandLogWriter commands(dir / "commands.csv");
  io::writeFileAtomic(dir / "scenario.yaml", io::dumpScenario(run.scenario));
  const replay::ClosedLoop c = replay::closedLoop(run, params, plant, options, {&log, &paths, &commands});
  io::writeFileAtomic(dir / "summary.json", io::summaryJson(c.summary));
  return c;
}

/// DIR/simulated/: the open-loop simulation on the run's clock as a run folder (for the video's right side).
void writeSimulated(const fs::path& dir, const io::RecordedRun& run, const replay::Divergence& d, io::PlantKind plant,
                    const core::Params& params) {
  io::RecordedRun sim = run;
  sim.pose = d.simulated;
  sim.params = params;
  sim.measured = false;
  sim.plant = io::name(plant);
  sim.source = "conav replay " + run.source + " (open loop)";
  io::writeRunFolder(sim, dir);
}

#ifdef CONAV_WITH_RENDER
/// DIR/STEM.mp4 and DIR/STEM.png: the recording left, `right` (a run folder) right, on one clock.
void writeVideo(const fs::path& out, const std::string& stem, const ReplayArgs& a, const io::RecordedRun& run,
                const fs::path& right, const core::Params& params, const std::string& right_caption) {
  // The parameters given, not looked up again: a recording or the simulation of it need not have plans.csv.
  const render::EpisodeFiles left_files = render::readEpisodeFiles(a.run, run.params);
  const render::EpisodeFiles right_files = render::readEpisodeFiles(right, params);
  const render::RenderStats s =
      render::renderSideBySide(left_files, "recorded", right_files, right_caption, toRenderOptions(a.video_args),
                               out / (stem + ".mp4"), out / (stem + ".png"));
  std::printf("video %s.mp4: %lld frames (%s), wall %.1f s\n", stem.c_str(), static_cast<long long>(s.frames),
              s.encoder.c_str(), s.wall_s);
}
#endif

nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

/// replay.json's closed_loop: both approaches and their differences (simulated − recorded; null where either
/// side never reached the goal, with the reason).
nlohmann::json closedLoopJson(const replay::ClosedLoop& c, const std::string& condition) {
  nlohmann::json j;
  j["available"] = true;
  j["condition"] = condition;
  j["outcome"] = io::toString(c.summary.outcome);
  j["recorded"] = {{"closest_approach_m", number(c.recorded.closest_approach_m)},
                   {"time_to_goal_s", number(c.recorded.time_to_goal_s)}};
  j["simulated"] = {{"closest_approach_m", number(c.simulated.closest_approach_m)},
                    {"time_to_goal_s", number(c.simulated.time_to_goal_s)}};
  j["closest_approach_difference_m"] = number(c.simulated.closest_approach_m - c.recorded.closest_approach_m);
  j["time_to_goal_difference_s"] = number(c.simulated.time_to_goal_s - c.recorded.time_to_goal_s);
  if (std::isnan(c.simulated.time_to_goal_s) || std::isnan(c.recorded.time_to_goal_s))
    j["time_to_goal_reason"] = std::string(std::isnan(c.recorded.time_to_goal_s) ? "the recording" : "the replay") +
                               " never came within pilot.stop_distance of the goal";
  return j;
}

std::string replayJson(const ReplayArgs& a, const io::RecordedRun& run, const replay::Divergence& d,
                       std::int64_t shift, const core::Params& params, const nlohmann::json& closed) {
  nlohmann::json j;
  j["run"] = a.run;
  j["plant"] = io::name(a.plant);
  j["config"] = a.config.empty() ? a.run + "/config.yaml" : a.config;
  j["mode"] = "open_loop";
  j["steps"] = run.t.size();
  j["compared_poses"] = d.compared;
  j["command_delay_s"] = params.latency.command_delay;
  j["pose_delay_shift_s"] = static_cast<double>(shift) * params.sim.dt;
  j["rms_position_m"] = d.rms_position_m;
  j["max_position_m"] = d.max_position_m;
  j["final_pose_error_m"] = d.final_pose_error_m;
  j["rms_heading_rad"] = d.rms_heading_rad;
  j["rms_speed_mps"] = number(d.rms_speed_mps);
  j["closed_loop"] = closed;
  return j.dump(2) + "\n";
}

/// The run's planner from summary.json's name (the planner's own, e.g. "nh-rrt*", or the option's); an
/// imported run's "none": NH-RRT*, the default.
io::PlannerKind plannerOfRun(const io::RecordedRun& run, const core::Params& params) {
  if (run.planner == "none") return io::PlannerKind::NhRrt;
  for (const io::PlannerKind k : {io::PlannerKind::NhRrt, io::PlannerKind::RsRrt, io::PlannerKind::Direct}) {
    io::EpisodeSpec spec;
    spec.params = params;
    spec.planner = k;
    if (run.planner == io::name(k) || run.planner == sim::makePlanner(spec)->name()) return k;
  }
  throw std::invalid_argument(run.source + "/summary.json: planner '" + run.planner + "' is none conav knows (" +
                              io::joinNames(io::plannerNames()) + ")");
}

int runReplay(const ReplayArgs& a) {
  io::RecordedRun run;
  core::Params params;
  replay::ClosedLoopOptions closed;
  try {
    run = io::readRunFolder(a.run);
    params = a.config.empty() ? run.params : loadEffectiveParams(a.config, "", a.sets);
    if (a.config.empty() && !a.sets.empty()) config::applyOverrides(params, a.sets);
    closed.condition = io::parseCondition(a.condition.empty() ? run.condition : a.condition);
    closed.planner = plannerOfRun(run, params);
    closed.seed = run.seed;
#ifdef CONAV_WITH_RENDER
    if (a.video) toRenderOptions(a.video_args);  // bad video options fail before anything is written
#endif
    if (params.sim.dt != run.params.sim.dt)
      throw std::invalid_argument("sim.dt = " + std::to_string(params.sim.dt) + " differs from the run's clock (" +
                                  std::to_string(run.params.sim.dt) + " s): the replay steps on the run's clock");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav replay: %s\n", e.what());
    return kExitBadInput;
  }
  try {
    io::prepareOutputDir(a.out);
    const std::int64_t shift = replay::poseShift(run, params);
    const replay::Divergence d = replay::divergence(run, replay::simulate(run, params, a.plant), shift);
    io::writeFileAtomic(fs::path(a.out) / "divergence.csv", replay::divergenceCsv(d));
    if (a.figure) replay::writeReplayFigure(run, d, fs::path(a.out) / "replay");
    const fs::path out(a.out);
    if (a.video) writeSimulated(out / "simulated", run, d, a.plant, params);
    nlohmann::json cl = {{"available", false},
                         {"reason", "the run has no recorded stylus (operator ros-haptic or stylus, or a bag with the "
                                   "stylus topic)"}};
    if (!run.hand.empty()) {
      const replay::ClosedLoop c = writeClosedLoop(out / "closed_loop", run, params, a.plant, closed);
      cl = closedLoopJson(c, io::name(closed.condition));
      std::printf("closed loop (%s): closest approach %.4g m (recorded %.4g m), time to goal %.4g s (recorded %.4g s)\n",
                  io::name(closed.condition), c.simulated.closest_approach_m, c.recorded.closest_approach_m,
                  c.simulated.time_to_goal_s, c.recorded.time_to_goal_s);
    }
    io::writeFileAtomic(fs::path(a.out) / "replay.json", replayJson(a, run, d, shift, params, cl));
#ifdef CONAV_WITH_RENDER
    if (a.video) {
      writeVideo(out, "replay_video", a, run, out / "simulated", params, std::string("simulated open loop (") + io::name(a.plant) + ")");
      if (!run.hand.empty())
        writeVideo(out, "closed_loop", a, run, out / "closed_loop", params,
                   std::string("simulated closed loop (") + io::name(a.plant) + ")");
    }
#endif
    std::printf("%s on %s: RMS position error %.6g m, max %.6g m, final %.6g m over %zu poses; wrote "
                "%s/{divergence.csv,replay.json%s%s%s}\n",
                a.run.c_str(), io::name(a.plant), d.rms_position_m, d.max_position_m, d.final_pose_error_m,
                d.compared, a.out.c_str(), a.figure ? ",replay.png,replay.pdf" : "",
                run.hand.empty() ? "" : ",closed_loop/", a.video ? ",simulated/,replay_video.mp4,replay_video.png" : "");
    return 0;
  } catch (const std::exception& e) {  // an unwritable output, a video that cannot be made
    std::fprintf(stderr, "conav replay: %s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace

void addReplayCommand(CLI::App& app, Registry& registry) {
  auto a = std::make_shared<ReplayArgs>();
  auto* sub = app.add_subcommand(
      "replay", "Drive a simulated plant with a run's recorded commands (open loop, from its start pose, on its "
                "clock) and, where the run has the person's stylus, with the recorded hand through today's guidance "
                "(closed loop); write divergence.csv, replay.json, replay.png/.pdf and closed_loop/ "
                "(docs/outputs.md)");
  sub->add_option("run", a->run, "run folder (conav run, conav-ros, conav import)")->required();
  addChoiceOption(sub, "--plant", a->plant, io::parsePlant, io::plantNames(), "the simulated plant");
  sub->add_option("--config", a->config,
                  "the model's parameters (e.g. identify's fitted.yaml); default: the run's config.yaml");
  addSetOption(sub, a->sets);
  sub->add_option("--condition", a->condition,
                  "the guidance of the closed-loop replay (" + io::joinNames(io::conditionNames()) +
                      "); default: the run's");
  sub->add_flag("!--no-figure", a->figure, "skip replay.png/.pdf");
#ifdef CONAV_WITH_RENDER
  sub->add_flag("--video", a->video,
                "also replay_video.mp4 (the recording left, the open-loop simulation right, one clock; the simulation "
                "written as the run folder simulated/) and, with a stylus, closed_loop.mp4; off-screen (OSMesa)");
  addVideoOptions(sub, a->video_args);
#endif
  sub->add_option("--out", a->out, "output directory (created if missing)")->required();
  registry.add(sub, [a]() { return runReplay(*a); });
}

}  // namespace conav::app
