// A run folder (conav render --log reads it): the input is split at lines "=== NAME" into log.csv, plans.csv,
// paths.csv, config.yaml and summary.json (an input without such lines is log.csv alone). log.csv goes
// through LogReader, the rest through readPathLog; each gives its rows or a LogError naming the line, and
// nothing else escapes.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "conav/io/log_reader.hpp"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fs::path dir = fs::temp_directory_path() / ("conav_fuzz_run_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string text(reinterpret_cast<const char*>(data), size);
  bool split = false;
  if (text.rfind("=== ", 0) == 0 || text.find("\n=== ") != std::string::npos) {
    std::istringstream in(text);
    std::ofstream out;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("=== ", 0) == 0) {
        const std::string name = line.substr(4);
        if (name == "log.csv" || name == "plans.csv" || name == "paths.csv" || name == "config.yaml" ||
            name == "summary.json") {
          out.close();
          out.open(dir / name, std::ios::binary);
          split = true;
        }
        continue;
      }
      if (out.is_open()) out << line << '\n';
    }
  }
  if (!split) std::ofstream(dir / "log.csv", std::ios::binary) << text;
  try {
    conav::io::LogReader reader(dir / "log.csv");
    conav::io::LogRow row;
    while (reader.next(row)) {
    }
  } catch (const conav::io::LogError&) {
  }
  try {
    const conav::io::PathLog log = conav::io::readPathLog(dir);
    for (const auto& p : log.paths) (void)p.poses.size();
  } catch (const conav::io::LogError&) {
  }
  return 0;
}
