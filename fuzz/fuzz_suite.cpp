// Suite files and suite.json (conav suite run, compare and accept read them): the input is written as a
// suite file (its `config:` replaced by configs/paper.yaml, as --config does) and as a suite.json. loadSuite
// gives a Suite or a SuiteError; readSuiteResult a result or a SuiteError, and a result compared with itself
// has no regression and reads back from its own suite.json with the same cases.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "conav/suite/suite.hpp"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fs::path dir = fs::temp_directory_path() / ("conav_fuzz_suite_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "suite.yaml", json = dir / "suite.json";
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    const conav::suite::Suite s = conav::suite::loadSuite(file, CONAV_SOURCE_DIR "/configs/paper.yaml", {});
    if (s.cases.empty()) std::abort();
  } catch (const conav::suite::SuiteError&) {
  }
  // Written, not copied: libFuzzer's timer signal interrupts copy_file's sendfile, which does not retry.
  std::ofstream(json, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    const conav::suite::SuiteResult r = conav::suite::readSuiteResult(json);
    if (conav::suite::compare(r, r, r.tolerances).exitCode() != 0) std::abort();
    std::ofstream(json, std::ios::binary) << conav::suite::suiteJson(r);
    if (conav::suite::readSuiteResult(json).cases.size() != r.cases.size()) std::abort();
  } catch (const conav::suite::SuiteError&) {
  }
  return 0;
}
