#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "choice_option.hpp"
#include "commands.hpp"
#include "conav/config/params_yaml.hpp"
#include "conav/plot/plot.hpp"
#include "conav/sim/episode_setup.hpp"
#include "conav/sim/script_operator.hpp"
#include "conav/io/command_table.hpp"
#include "conav/io/log_reader.hpp"
#include "conav/io/logs.hpp"
#include "conav/io/scenario.hpp"
#ifdef CONAV_WITH_RENDER
#include "conav/render/episode_render.hpp"
#endif

namespace fs = std::filesystem;

namespace conav::app {

void addEpisodeOptions(CLI::App* sub, EpisodeArgs& a, bool with_scenario) {
  sub->add_option("--config", a.config, "parameter file (YAML), e.g. configs/paper.yaml")->required();
  if (with_scenario) sub->add_option("--scenario", a.scenario, "scenario file (YAML)");
  sub->add_option("--seed", a.seed,
                  "seeds the planner (default 1); without --scenario also draws a random scenario by the paper's "
                  "protocol (Section VI-A). A scenario file plus the seed of a run replays it exactly")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--protocol", a.protocol, protocolHelp());
  addSetOption(sub, a.sets);
  addOperatorPresetOption(sub, a.sets);
  addChoiceOption(sub, "--plant", a.plant, io::parsePlant, io::plantNames(),
                  "what is driven: kinematic (eq. 8, the paper's model), mujoco (Jetbot physics)");
  addChoiceOption(sub, "--operator", a.op, io::parseOperator, io::operatorNames(),
                  "who steers: pilot (eq. 9 virtual pilot), stylus (the pilot's hand on the MuJoCo stylus), script "
                  "(the calibration drive: a command script, docs/physics.md)");
  sub->add_option("--script", a.script,
                  "with --operator script: a t,v,w CSV (s, m/s, rad/s; each row held until the next, from t = 0 to a "
                  "last row 0,0); default: the built-in drive (straight runs at 0.25-1.0 robot.v_max, turns in place, "
                  "an S-curve, hard stops)");
  addChoiceOption(sub, "--condition", a.condition, io::parseCondition, io::conditionNames(),
                  "which forces are fed back: proposed (f_c + f_o, the paper), collision-only (f_c), none");
  addChoiceOption(sub, "--planner", a.planner, io::parsePlanner, io::plannerNames(),
                  "local planner: nh-rrt (the paper's NH-RRT*), rs-rrt (OMPL RRT* on Reeds-Shepp, baseline; "
                  "wall-clock budget, so not deterministic), direct (one control-law rollout)");
}

std::string protocolHelp() {
  std::string names;
  for (const auto& n : core::protocolNames()) names += (names.empty() ? "" : "|") + n;
  return names + ": the random scenes' protocol section (arena, obstacles, radii, start/goal rules) from a named "
                 "preset instead of the config's: paper (Section VI-A: 5 circles of radius 0.2-0.5 m in 5 x 5 m), "
                 "wide (radii up to 1.0 m in 6 x 6 m)";
}

void applyProtocol(core::Params& params, const std::string& name) {
  try {
    params.protocol = core::protocolPreset(name);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--protocol: ") + e.what());
  }
}

void addSetOption(CLI::App* sub, std::vector<std::string>& sets) {
  sub->add_option("--set", sets,
                  "KEY=VALUE: override one parameter of --config (repeatable, applied in order, validated like the "
                  "file), e.g. --set guidance.k=4 --set planner.search_area=box")
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void addOperatorPresetOption(CLI::App* sub, std::vector<std::string>& sets) {
  // Defined after --set, so its callback runs after --set has filled `sets`; a preset fixes its keys whatever the order.
  sub->add_option_function<std::string>(
         "--operator-preset", [&sets](const std::string& name) { sets.push_back("stylus.preset=" + name); },
         "expert | novice | distracted | adversarial: the person holding the stylus (--operator stylus; "
         "docs/operators.md); the same as --set stylus.preset=NAME")
      ->type_name("NAME");
}

void checkOperatorPreset(const core::Params& params, const std::string& op) {
  if (params.stylus.preset == core::OperatorPreset::None || op == "stylus") return;
  throw std::invalid_argument("stylus.preset = " +
                              core::operatorPresetNames()[static_cast<std::size_t>(params.stylus.preset)] +
                              ": a preset is a person's hand on the stylus and needs --operator stylus (got --operator " +
                              op + ")");
}

core::Params loadEffectiveParams(const std::string& config_path, const std::string& protocol,
                                 const std::vector<std::string>& sets) {
  core::Params params = config::loadParams(config_path);
  if (!protocol.empty()) applyProtocol(params, protocol);
  if (!sets.empty()) config::applyOverrides(params, sets);
  return params;
}

std::string overridesText(const std::string& protocol, const std::vector<std::string>& sets) {
  std::string s = protocol.empty() ? "" : "--protocol " + protocol;
  for (const auto& kv : sets) s += (s.empty() ? "" : " ") + std::string("--set ") + kv;
  return s;
}

std::string effectiveConfigText(const std::string& config_path, const std::string& protocol,
                                const std::vector<std::string>& sets, const core::Params& params) {
  const std::string overrides = overridesText(protocol, sets);
  if (!overrides.empty()) return "# " + config_path + " with " + overrides + "\n" + config::dumpParams(params);
  std::ifstream in(config_path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return config::selfContainedConfigText(text.str(), config_path, params);
}

io::EpisodeSpec loadEpisodeSpec(const EpisodeArgs& a) {
  if (a.scenario.empty() && a.seed < 0)
    throw std::runtime_error("give a scenario: --scenario FILE, or --seed N for a random one");
  if (!a.scenario.empty() && !a.protocol.empty())
    throw std::runtime_error("--protocol " + a.protocol + " draws random scenes; it does not apply to --scenario " +
                             a.scenario + " (drop one of them)");
  io::EpisodeSpec spec;
  try {
    spec.params = loadEffectiveParams(a.config, a.protocol, a.sets);
    spec.scenario = a.scenario.empty() ? io::randomScenario(static_cast<std::uint64_t>(a.seed), spec.params)
                                       : io::loadScenario(a.scenario, spec.params);
  } catch (const std::exception& e) {
    throw std::runtime_error(e.what());
  }
  spec.plant = a.plant;
  spec.op = a.op;
  try {
    checkOperatorPreset(spec.params, io::name(spec.op));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  spec.planner = a.planner;
  spec.condition = a.condition;
  spec.seed = static_cast<std::uint64_t>(a.seed >= 0 ? a.seed : 1);
  if (!a.script.empty() && a.op != io::OperatorKind::Script)
    throw std::runtime_error("--script " + a.script + " plays only with --operator script");
  spec.script = a.script;
  if (!spec.script.empty()) {
    try {
      sim::loadScript(spec.script, spec.params.robot);  // bad scripts fail before anything is written
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("--script: ") + e.what());
    }
  }
  return spec;
}

void writeEpisodeFigure(const fs::path& run_dir) {
  try {
    const plot::EpisodeFigure e = plot::readEpisodeFigure(run_dir);
    plot::writeFigure(run_dir / "figure", plot::kEpisodeFigureWidth, plot::kEpisodeFigureHeight, [&](plot::Painter& p) {
      plot::drawEpisodeFigure(p, {0, 0, plot::kEpisodeFigureWidth, plot::kEpisodeFigureHeight}, e);
    });
  } catch (const plot::PlotError& e) {
    throw io::OutputError(e.what());
  }
}

namespace {

struct RunArgs {
  std::string out;
  bool video = false;  ///< --video: DIR/episode.mp4 and DIR/summary.png
  VideoArgs video_args;
};

int runOne(const EpisodeArgs& args, const RunArgs& run) {
  const std::string& out = run.out;
  io::EpisodeSpec spec;
  try {
    spec = loadEpisodeSpec(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav run: %s\n", e.what());
    return kExitBadInput;
  }
  try {
#ifdef CONAV_WITH_RENDER
    // Bad video options fail before anything is written (exit 2).
    const render::RenderOptions video_options = run.video ? toRenderOptions(run.video_args) : render::RenderOptions{};
#endif
    io::prepareOutputDir(out);
#ifdef CONAV_WITH_RENDER
    // Opened before the episode: an unwritable video fails fast. If the run
    // stops early, the recorder removes its episode.mp4.partial.
    std::unique_ptr<render::VideoRecorder> video;
    if (run.video)
      video = std::make_unique<render::VideoRecorder>(spec.scenario, spec.params, video_options,
                                                      fs::path(out) / "episode.mp4", fs::path(out) / "summary.png");
#endif
    io::CsvLogWriter log(fs::path(out) / "log.csv", io::logExtras(spec.params));
    io::PathLogWriter paths(out);  // what `conav render --log` needs besides log.csv
    io::CommandLogWriter commands(fs::path(out) / "commands.csv");  // what `conav replay` drives a plant with
    std::vector<io::EpisodeObserver*> observers{&log, &paths, &commands};
    std::string wrote = "log.csv,commands.csv,plans.csv,paths.csv,config.yaml,summary.json,scenario.yaml";
#ifdef CONAV_WITH_RENDER
    if (video) {
      observers.push_back(video.get());
      wrote += ",episode.mp4,summary.png,figure.png,figure.pdf";
    }
#endif
    io::writeFileAtomic(fs::path(out) / "scenario.yaml", io::dumpScenario(spec.scenario));
    const io::EpisodeSummary s = sim::runEpisode(spec, observers);
    io::writeFileAtomic(fs::path(out) / "summary.json", io::summaryJson(s));
#ifdef CONAV_WITH_RENDER
    if (video) writeEpisodeFigure(out);  // the paper's Fig. 5 for this episode, from the files just written
#endif
    std::printf("%s: %s after %.2f s (%lld steps, %d plans, %d failed), min obstacle distance %.3f m, "
                "final goal distance %.3f m, max |f| %.3f; wrote %s/{%s}\n",
                spec.scenario.source.c_str(), io::toString(s.outcome), s.duration_s,
                static_cast<long long>(s.steps), s.plans, s.plan_failures, s.min_obstacle_distance,
                s.final_goal_distance, s.max_force, out.c_str(), wrote.c_str());
#ifdef CONAV_WITH_RENDER
    if (video) {
      const render::RenderStats& r = video->renderer().stats();
      std::printf("video: %lld frames (%s), render %.2f s, encode %.2f s (own thread), wall %.2f s with the "
                  "simulation\n",
                  static_cast<long long>(r.frames), r.encoder.c_str(), r.render_s, r.encode_s, s.wall_s);
    }
#endif
    return 0;
  } catch (const io::OutputError& e) {
    std::fprintf(stderr, "conav run: %s\n", e.what());
    return kExitBadInput;
#ifdef CONAV_WITH_RENDER
  } catch (const render::RenderError& e) {
    std::fprintf(stderr, "conav run: %s\n", e.what());
    return kExitBadInput;
#endif
  }
}

}  // namespace

void addRunCommand(CLI::App& app, Registry& registry) {
  auto args = std::make_shared<EpisodeArgs>();
  auto run = std::make_shared<RunArgs>();
  auto* sub = app.add_subcommand(
      "run", "Run one episode and write log.csv, plans.csv, paths.csv, config.yaml, scenario.yaml and summary.json "
             "(docs/outputs.md; with --video also "
             "episode.mp4, summary.png and figure.png/.pdf, the paper's Fig. 5 for the episode)");
  addEpisodeOptions(sub, *args);
  sub->add_option("--out", run->out, "output directory (created if missing)")->required();
#ifdef CONAV_WITH_RENDER
  sub->add_flag("--video", run->video,
                "also render DIR/episode.mp4 (H.264, off-screen) and DIR/summary.png; see --fps, --width, "
                "--height, --camera, --overlays");
  addVideoOptions(sub, run->video_args);
#endif
  registry.add(sub, [args, run]() { return runOne(*args, *run); });
}

}  // namespace conav::app
