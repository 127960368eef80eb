// Batch folders (conav merge, report, --resume and the sweep's skip test read them): the input is split at
// lines "=== NAME" into the folder's files; readBatch gives a result or a BatchError, and runBatchToDir's
// resume of the same folder as an unfinished batch reads it without escaping either.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "conav/experiment/batch.hpp"
#include "conav/io/logs.hpp"
#include "conav/io/scenario.hpp"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fs::path dir = fs::temp_directory_path() / ("conav_fuzz_batch_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::ofstream out;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("=== ", 0) == 0) {
      const std::string name = line.substr(4);
      if (name == "trials.csv" || name == "histograms.csv" || name == "trajectories.csv" || name == "summary.json" ||
          name == "config.yaml" || name == "scenarios.json") {
        out.close();
        out.open(dir / name, std::ios::binary);
      }
      continue;
    }
    if (out.is_open()) out << line << '\n';
  }
  out.close();
  try {
    const conav::experiment::BatchResult b = conav::experiment::readBatch(dir);
    for (const auto& t : b.trials) (void)conav::experiment::trialScenario(b, t);
  } catch (const conav::experiment::BatchError&) {
  } catch (const conav::io::ScenarioError&) {  // a folder without scenarios.json redraws random scenes
  }
  return 0;
}
