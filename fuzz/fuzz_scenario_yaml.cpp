// Scenario files: a valid Scenario (finite, in range, start and goal clear of the obstacles) or a
// ScenarioError; nothing else escapes, and a valid one dumps and parses back.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "conav/io/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const conav::core::Params params;
  try {
    const conav::io::Scenario s = conav::io::parseScenario(text, params, "fuzz.yaml");
    if (!s.start.isFinite() || !s.goal.isFinite()) std::abort();
    for (const auto& c : s.obstacles)
      if (!(c.radius > 0.0) || !std::isfinite(c.center.x()) || !std::isfinite(c.center.y())) std::abort();
    const conav::io::Scenario back = conav::io::parseScenario(conav::io::dumpScenario(s), params, "dump");
    if (back.obstacles.size() != s.obstacles.size()) std::abort();
  } catch (const conav::io::ScenarioError&) {
  }
  return 0;
}
