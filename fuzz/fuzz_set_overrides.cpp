// `--set KEY=VALUE` lists (one per line of the input) on paper.yaml's parameters: applied and validated,
// or a ConfigError; nothing else escapes.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "conav/config/params_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::vector<std::string> sets;
  for (std::string line; std::getline(in, line) && sets.size() < 64;) sets.push_back(line);
  conav::core::Params p;
  try {
    conav::config::applyOverrides(p, sets);
  } catch (const conav::config::ConfigError&) {
  }
  return 0;
}
