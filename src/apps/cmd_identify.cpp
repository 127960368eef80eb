// `conav identify RUN... --fit KEY,...`: the plant's parameters fitted to recorded runs by minimising the
// open-loop replay's divergence (conav::replay::identify); writes fitted.yaml and identify.json.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "choice_option.hpp"
#include "commands.hpp"
#include "conav/config/params_yaml.hpp"
#include "conav/io/logs.hpp"
#include "conav/replay/identify.hpp"

namespace fs = std::filesystem;

namespace conav::app {

namespace {

struct IdentifyArgs {
  std::vector<std::string> runs, fit, sets;
  std::string config, out;
  replay::FitOptions options;
};

int runIdentify(IdentifyArgs& a) {
  std::vector<io::RecordedRun> runs;
  core::Params base;
  try {
    replay::checkFitKeys(a.fit);
    a.options.keys = a.fit;
    for (const auto& r : a.runs) runs.push_back(io::readRunFolder(r));
    base = a.config.empty() ? runs.front().params : loadEffectiveParams(a.config, "", a.sets);
    if (a.config.empty() && !a.sets.empty()) config::applyOverrides(base, a.sets);
    for (const auto& r : runs)
      if (r.params.sim.dt != base.sim.dt)
        throw std::invalid_argument(r.source + ": sim.dt = " + std::to_string(r.params.sim.dt) + " differs from the " +
                                    "model's " + std::to_string(base.sim.dt) + " (every run on one clock)");
    for (const auto& r : runs)
      if (r.measured != runs.front().measured)
        throw std::invalid_argument(r.source + ": " + (r.measured ? "measured" : "simulated") + " poses, " +
                                    runs.front().source + ": " + (runs.front().measured ? "measured" : "simulated") +
                                    " (fit runs of one kind: their delays mean different things)");
    if (!(a.options.max_delay_s > 0.0 && a.options.max_delay_s <= 2.0))
      throw std::invalid_argument("--max-delay " + std::to_string(a.options.max_delay_s) + " must lie in (0, 2] s");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav identify: %s\n", e.what());
    return kExitBadInput;
  }
  try {
    io::prepareOutputDir(a.out);
    const replay::FitResult r = replay::identify(runs, base, a.options);
    std::string head = "# conav identify --fit";
    for (const auto& k : a.fit) head += " " + k;
    head += " (" + std::to_string(runs.size()) + " runs, plant " + io::name(a.options.plant) + "); identify.json\n";
    io::writeFileAtomic(fs::path(a.out) / "fitted.yaml", head + config::dumpParams(r.fitted));
    io::writeFileAtomic(fs::path(a.out) / "identify.json", r.json);
    std::printf("mean RMS position error %.6g m before, %.6g m after; total delay %.4f s; wrote "
                "%s/{fitted.yaml,identify.json}\n",
                r.rms_before_m, r.rms_after_m, r.total_delay_s, a.out.c_str());
    return 0;
  } catch (const io::OutputError& e) {
    std::fprintf(stderr, "conav identify: %s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace

void addIdentifyCommand(CLI::App& app, Registry& registry) {
  auto a = std::make_shared<IdentifyArgs>();
  auto* sub = app.add_subcommand(
      "identify", "Fit the plant's parameters to recorded runs (the open-loop replay's divergence, minimised): "
                  "writes fitted.yaml, a config every command takes, and identify.json (docs/physics.md)");
  sub->add_option("runs", a->runs, "run folders (conav run, conav-ros, conav import)")->required();
  sub->add_option("--fit", a->fit, "KEY,KEY,...: the keys to fit (" + io::joinNames(replay::fitKeys()) + ")")
      ->delimiter(',')
      ->required();
  addChoiceOption(sub, "--plant", a->options.plant, io::parsePlant, io::plantNames(), "the simulated plant fitted");
  sub->add_option("--config", a->config, "the model's starting parameters; default: the first run's config.yaml");
  addSetOption(sub, a->sets);
  sub->add_option("--max-delay", a->options.max_delay_s, "the delay grid's upper end (s)")->capture_default_str();
  sub->add_option("--max-evaluations", a->options.max_evaluations, "BOBYQA's budget of cost evaluations")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--out", a->out, "output directory (created if missing)")->required();
  registry.add(sub, [a]() { return runIdentify(*a); });
}

}  // namespace conav::app
