// Small file helpers the tests share: reading a file whole, fresh scratch folders.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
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

/// An empty folder `name` under gtest's temporary folder (whatever was there is removed).
inline std::filesystem::path freshDir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::path(testing::TempDir()) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// `name` inside this process's scratch folder `prefix`_PID under gtest's temporary folder, emptied once, at its
/// first use: tests of one executable share it, two executables running at once do not.
inline std::filesystem::path scratch(const std::string& prefix, const std::string& name) {
  static std::map<std::string, std::filesystem::path> dirs;
  auto it = dirs.find(prefix);
  if (it == dirs.end()) it = dirs.emplace(prefix, freshDir(prefix + "_" + std::to_string(getpid()))).first;
  return it->second / name;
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
