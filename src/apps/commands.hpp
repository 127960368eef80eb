// The `conav` program's subcommands. Each lives in its own cmd_*.cpp and
// registers itself on the CLI11 app; main() runs the one that was parsed.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "conav/sim/episode_setup.hpp"

namespace conav::render {
struct RenderOptions;
}

namespace conav::app {

/// Exit code for bad input (config, scenario, option, output path). A finished
/// episode exits 0 whatever its outcome.
inline constexpr int kExitBadInput = 2;

using Action = std::function<int()>;

struct Registry {
  std::vector<std::pair<CLI::App*, Action>> commands;
  void add(CLI::App* sub, Action action) { commands.emplace_back(sub, std::move(action)); }
};

/// The options every episode-running command shares (run, batch, render's live mode).
struct EpisodeArgs {
  std::string config, scenario;
  io::PlantKind plant = io::PlantKind::Kinematic;
  io::OperatorKind op = io::OperatorKind::Pilot;
  io::PlannerKind planner = io::PlannerKind::NhRrt;
  core::GuidanceMode condition = core::GuidanceMode::Proposed;
  std::string protocol;  ///< --protocol: a named preset for the random scene's protocol section; empty: the config's
  std::vector<std::string> sets;  ///< --set KEY=VALUE, in order, after the file and --protocol
  std::int64_t seed = -1;
  std::string script;  ///< --script FILE: the command script of --operator script; empty: the built-in drive
};
/// Adds --config, --scenario (if `with_scenario`), --seed, --protocol, --plant, --operator, --condition, --planner.
void addEpisodeOptions(CLI::App* sub, EpisodeArgs& args, bool with_scenario = true);
/// Loads config and scenario (file, or random from --seed). Throws std::runtime_error
/// with the file, the offending value and the rule; callers exit kExitBadInput.
io::EpisodeSpec loadEpisodeSpec(const EpisodeArgs& args);
/// Replaces params.protocol by the named preset (--protocol); throws
/// std::invalid_argument naming the value and the accepted ones.
void applyProtocol(core::Params& params, const std::string& name);
/// --protocol's help text.
std::string protocolHelp();
/// Adds the repeatable `--set KEY=VALUE` to `sub`.
void addSetOption(CLI::App* sub, std::vector<std::string>& sets);
/// Adds `--operator-preset NAME` (after addSetOption): appends stylus.preset=NAME to `sets`.
void addOperatorPresetOption(CLI::App* sub, std::vector<std::string>& sets);
/// Throws std::invalid_argument when stylus.preset is set and `op` is not the stylus operator.
void checkOperatorPreset(const core::Params& params, const std::string& op);
/// The config file with --protocol and --set applied, validated: throws
/// config::ConfigError or std::invalid_argument naming the value and the rule.
core::Params loadEffectiveParams(const std::string& config, const std::string& protocol,
                                 const std::vector<std::string>& sets);
/// The options that changed the file's parameters, as a command line would give them ("--protocol wide --set k=4").
std::string overridesText(const std::string& protocol, const std::vector<std::string>& sets);
/// What DIR/config.yaml records: the file's bytes, or the effective parameters when options changed them.
std::string effectiveConfigText(const std::string& config, const std::string& protocol,
                                const std::vector<std::string>& sets, const core::Params& params);

void addValidateCommand(CLI::App& app, Registry& registry);
/// `conav import`, `conav replay`, `conav identify` (cmd_import.cpp, cmd_replay.cpp, cmd_identify.cpp).
void addImportCommand(CLI::App& app, Registry& registry);
void addReplayCommand(CLI::App& app, Registry& registry);
void addIdentifyCommand(CLI::App& app, Registry& registry);
void addRunCommand(CLI::App& app, Registry& registry);
/// `conav batch` and `conav merge` (cmd_batch.cpp); `conav report` (cmd_report.cpp).
void addBatchCommands(CLI::App& app, Registry& registry);
void addReportCommand(CLI::App& app, Registry& registry);
/// `conav sweep` (cmd_sweep.cpp).
void addSweepCommand(CLI::App& app, Registry& registry);
/// `conav status` (cmd_status.cpp).
void addStatusCommand(CLI::App& app, Registry& registry);
/// `conav suite run|compare|accept` (cmd_suite.cpp; with the renderer only).
void addSuiteCommand(CLI::App& app, Registry& registry);
/// The video options of `conav run --video` and `conav render` (cmd_render.cpp).
struct VideoArgs {
  double fps = 30.0;
  int width = 640, height = 480;
  std::string camera = "top", overlays = "all";
};
void addVideoOptions(CLI::App* sub, VideoArgs& args);
/// Throws render::RenderError naming the bad option; callers exit kExitBadInput.
render::RenderOptions toRenderOptions(const VideoArgs& args);
/// `conav render` (cmd_render.cpp) and `conav bench render` (cmd_bench_render.cpp).
void addRenderCommand(CLI::App& app, Registry& registry);
/// DIR/figure.png and DIR/figure.pdf: the paper's Fig. 5 for the episode in run folder DIR (conav::plot).
/// Throws io::OutputError.
void writeEpisodeFigure(const std::filesystem::path& run_dir);
void addBenchRenderCommand(CLI::App& bench, Registry& registry);
/// `conav bench <what>`: registered on the `bench` subcommand.
void addBenchCommands(CLI::App& bench, Registry& registry);
void addBenchSimCommand(CLI::App& bench, Registry& registry);
/// `conav bench planner` (cmd_bench_planner.cpp).
void addBenchPlannerCommand(CLI::App& bench, Registry& registry);

}  // namespace conav::app
