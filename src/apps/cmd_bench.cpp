// `conav bench ...`: self-benchmarks that report medians and p99.
#include "commands.hpp"

namespace conav::app {

void addBenchCommands(CLI::App& bench, Registry& registry) {
  addBenchSimCommand(bench, registry);
  addBenchPlannerCommand(bench, registry);
  addBenchRenderCommand(bench, registry);
}

}  // namespace conav::app
