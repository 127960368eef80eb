#include <cstdio>

#include "conav/config/params_yaml.hpp"
#include "conav/core/guidance.hpp"
#include "conav/sim/scenario.hpp"

int main() {
  const conav::core::Params params = conav::config::parseParams("guidance:\n  k: 3.5\n");
  conav::core::GuidanceController controller(params);
  const conav::sim::Scenario s = conav::sim::randomScenario(1, params);
  const auto& out = controller.update({s.start, {}, s.obstacles, nullptr});
  std::printf("consumer ok: k = %g, %zu obstacles, |f| = %g\n", params.guidance.k, s.obstacles.size(), out.f.norm());
  return params.guidance.k == 3.5 && s.obstacles.size() == 5 ? 0 : 1;
}
