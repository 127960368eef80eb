// log.csv (conav render --log reads it): the whole file through LogReader, each row a LogRow or a LogError
// naming the line; nothing else escapes.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "conav/sim/log_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/conav_fuzz_log_" + std::to_string(getpid()) + ".csv";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    conav::sim::LogReader reader(path);
    conav::sim::LogRow row;
    while (reader.next(row)) {
    }
  } catch (const conav::sim::LogError&) {
  }
  return 0;
}
