// `conav bench sim`: real-time factor of a showcase episode per plant, with
// guidance on (deterministic planner schedule, as in `conav run`).
#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "commands.hpp"
#include "conav/config/params_yaml.hpp"
#include "conav/sim/episode.hpp"
#include "conav/sim/episode_setup.hpp"

namespace conav::app {

namespace {

struct BenchSimArgs {
  std::string config = "configs/paper.yaml";
  std::string scenario = "configs/scenarios/showcase_gap.yaml";
  int repetitions = 5;
  bool json = false;
};

int benchSim(const BenchSimArgs& a) {
  io::EpisodeSpec base;
  try {
    base.params = config::loadParams(a.config);
    base.scenario = io::loadScenario(a.scenario, base.params);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav bench sim: %s\n", e.what());
    return kExitBadInput;
  }
  nlohmann::json out;
  out["config"] = a.config;
  out["scenario"] = a.scenario;
  out["repetitions"] = a.repetitions;
  if (!a.json)
    std::printf("%-10s %-8s %12s %12s %16s %10s %14s %s\n", "plant", "operator", "RTF median", "RTF p99-low",
                "RTF w/o planner", "plan ms", "planner ms/s", "outcome");
  for (const auto& [plant, op] : std::vector<std::pair<io::PlantKind, io::OperatorKind>>{
           {io::PlantKind::Kinematic, io::OperatorKind::Pilot},
           {io::PlantKind::Mujoco, io::OperatorKind::Pilot},
           {io::PlantKind::Mujoco, io::OperatorKind::Stylus}}) {
    io::EpisodeSpec spec = base;
    spec.plant = plant;
    spec.op = op;
    std::vector<double> rtf, rtf_physics, plan_ms, plan_ms_per_s;
    io::EpisodeSummary last;
    for (int r = 0; r < a.repetitions; ++r) {
      std::fprintf(stderr, "\rconav bench sim: %s/%s %d/%d", io::name(plant), io::name(op), r + 1, a.repetitions);
      last = sim::runEpisode(spec);
      const double plan_s = std::accumulate(last.plan_times_s.begin(), last.plan_times_s.end(), 0.0);
      rtf.push_back(last.duration_s / last.wall_s);
      rtf_physics.push_back(last.duration_s / std::max(1e-9, last.wall_s - plan_s));
      plan_ms_per_s.push_back(1e3 * plan_s / std::max(1e-9, last.duration_s));
      for (double t : last.plan_times_s) plan_ms.push_back(1e3 * t);
    }
    std::fprintf(stderr, "\r%60s\r", "");
    // The slow tail of a real-time factor is its low percentile: report the 1st.
    const double med = io::percentile(rtf, 50), low = io::percentile(rtf, 1);
    const double med_phys = io::percentile(rtf_physics, 50), plan_med = io::percentile(plan_ms, 50);
    const double per_s = io::percentile(plan_ms_per_s, 50);
    out["results"].push_back({{"plant", io::name(plant)},
                              {"operator", io::name(op)},
                              {"sim_seconds", last.duration_s},
                              {"steps", last.steps},
                              {"plans", last.plans},
                              {"rtf_median", med},
                              {"rtf_p1", low},
                              {"rtf_without_planner_median", med_phys},
                              {"plan_ms_median", plan_med},
                              {"plan_ms_p99", io::percentile(plan_ms, 99)},
                              {"planner_ms_per_sim_s_median", per_s},
                              {"outcome", io::toString(last.outcome)}});
    if (!a.json)
      std::printf("%-10s %-8s %11.1fx %11.1fx %15.1fx %10.2f %14.2f %s\n", io::name(plant), io::name(op), med, low,
                  med_phys, plan_med, per_s, io::toString(last.outcome));
  }
  if (a.json) std::printf("%s\n", out.dump(2).c_str());
  else
    std::printf("RTF = simulated seconds per wall second, one core, planner every sim.replan_period = %g s (except "
                "when Algorithm 2 would discard its path) with planner.iterations = %d, planner.optimality_gap = %g; "
                "'w/o planner' excludes the planner's time (physics + force loop only); 'plan ms' is the median "
                "plan, 'planner ms/s' the planner's time per simulated second\n",
                base.params.sim.replan_period, base.params.planner.iterations, base.params.planner.optimality_gap);
  return 0;
}

}  // namespace

void addBenchSimCommand(CLI::App& bench, Registry& registry) {
  auto a = std::make_shared<BenchSimArgs>();
  auto* sub = bench.add_subcommand("sim", "Real-time factor of a showcase episode per plant, guidance on");
  sub->add_option("--config", a->config, "parameter file")->capture_default_str();
  sub->add_option("--scenario", a->scenario, "scenario file")->capture_default_str();
  sub->add_option("--repetitions", a->repetitions, "episodes per plant")->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_flag("--json", a->json, "print JSON instead of a table");
  registry.add(sub, [a]() { return benchSim(*a); });
}

}  // namespace conav::app
