// Parameter files: any text is a valid Params or a ConfigError naming the problems; nothing else escapes,
// and a valid result dumps and parses back to itself.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "conav/config/params_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const conav::core::Params p = conav::config::parseParams(text, "fuzz.yaml");
    const std::string dumped = conav::config::dumpParams(p);
    if (conav::config::dumpParams(conav::config::parseParams(dumped, "dump")) != dumped) std::abort();
  } catch (const conav::config::ConfigError&) {
  }
  return 0;
}
