// Small file helpers the CLI and batch tests share.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace conav::test {

/// The whole file, bytes as they are ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A batch folder's trials.csv without its wall-clock columns (the last four), the only ones that may differ
/// between two runs of a sweep.
inline std::string deterministicTrials(const std::filesystem::path& dir) {
  std::istringstream in(slurp(dir / "trials.csv"));
  std::string line, out;
  while (std::getline(in, line)) {
    for (int k = 0; k < 4; ++k) line = line.substr(0, line.rfind(','));
    out += line + "\n";
  }
  return out;
}

}  // namespace conav::test
