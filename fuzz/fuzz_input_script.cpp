// conav-view's input scripts: a list of events or a ScriptError naming the line; nothing else escapes.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "conav/viewer/input_script.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    for (const auto& e : conav::viewer::parseInputScript(std::string(reinterpret_cast<const char*>(data), size), "fuzz"))
      if (!std::isfinite(e.at)) std::abort();
  } catch (const conav::viewer::ScriptError&) {
  }
  return 0;
}
