#pragma once
// The suite tests' temporary folder and suite files (test_suite_files.cpp, test_suite_cli.cpp).

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace conav::test {

/// `name` in this process's temporary folder for suite tests.
inline std::filesystem::path tmp(const std::string& name) {
  static const std::filesystem::path root =
      std::filesystem::temp_directory_path() / ("conav_suite_" + std::to_string(getpid()));
  std::filesystem::create_directories(root);
  return root / name;
}

/// A suite file in the temporary folder, its scenario paths absolute.
inline std::filesystem::path writeSuite(const std::string& name, const std::string& body) {
  const std::filesystem::path p = tmp(name);
  std::ofstream(p) << "config: " CONAV_SOURCE_DIR "/configs/paper.yaml\n" << body;
  return p;
}

inline const std::string kThreeCases =
    "cases:\n"
    "  - {name: gap, scenario: " CONAV_SOURCE_DIR "/configs/scenarios/showcase_gap.yaml}\n"
    "  - {name: slalom, scenario: " CONAV_SOURCE_DIR "/configs/scenarios/showcase_slalom.yaml, plant: mujoco}\n"
    "  - {name: seed-7, random: 7}\n";

}  // namespace conav::test
