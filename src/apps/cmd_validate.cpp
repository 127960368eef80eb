#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "conav/config/params_yaml.hpp"
#include "conav/core/forces.hpp"
#include "conav/core/params.hpp"

namespace conav::app {

void addValidateCommand(CLI::App& app, Registry& registry) {
  auto config = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto* sub = app.add_subcommand("validate", "Check a parameter file (and --set overrides) against every rule; exit 2 if invalid");
  sub->add_option("--config", *config, "parameter file (YAML)")->required();
  addSetOption(sub, *sets);
  registry.add(sub, [config, sets]() {
    try {
      const core::Params p = loadEffectiveParams(*config, "", *sets);
      std::printf("%s: valid (k = %g, lambda_a = %g, lambda_sf_obs = %g, dt = %g s, Prop. 3 bound = %.4f m, "
                  "Lemma 1 bound |f| <= %.4f)\n",
                  config->c_str(), p.guidance.k, p.guidance.lambda_a, p.planner.lambda_sf_obs, p.sim.dt,
                  core::proposition3Bound(p.guidance.lambda_a, p.guidance.k, p.pilot.speed),
                  core::totalForceBound(p.guidance));
      return 0;
    } catch (const config::ConfigError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return kExitBadInput;
    }
  });
}

}  // namespace conav::app
