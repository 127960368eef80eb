// `conav bench ...`: self-benchmarks that report medians and p99.
#include "commands.hpp"

namespace conav::app {

void addBenchCommands(CLI::App& bench, Registry& registry) {
  (void)bench;
  (void)registry;
}

}  // namespace conav::app
