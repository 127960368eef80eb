#include "conav/experiment/batch.hpp"

#include <cstdio>

#include "conav/config/params_yaml.hpp"
#include "conav/io/csv.hpp"

namespace conav::experiment {

std::string Shard::str() const { return std::to_string(index) + "/" + std::to_string(count); }

Shard parseShard(const std::string& text) {
  const auto slash = text.find('/');
  long long i = 0, k = 0;
  if (slash == std::string::npos || !io::parseInteger(text.substr(0, slash), i) || !io::parseInteger(text.substr(slash + 1), k))
    throw BatchError("--shard " + text + ": expected I/K, two integers, e.g. --shard 0/4 for the first of 4 shards");
  if (k < 1 || k > 1000000) throw BatchError("--shard " + text + ": K must be between 1 and 1000000");
  if (i < 0 || i >= k)
    throw BatchError("--shard " + text + ": I must be in 0.." + std::to_string(k - 1) +
                     " (shards are numbered from 0: 0/" + std::to_string(k) + " … " + std::to_string(k - 1) + "/" +
                     std::to_string(k) + ")");
  return {static_cast<int>(i), static_cast<int>(k)};
}

TrialRange shardTrials(int trials, Shard shard) {
  const auto n = static_cast<long long>(trials);
  return {static_cast<int>(n * shard.index / shard.count), static_cast<int>(n * (shard.index + 1) / shard.count)};
}

std::uint64_t trialSeed(std::uint64_t base, int trial) { return base + static_cast<std::uint64_t>(trial); }

std::string textHash(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string configHash(const core::Params& params) { return textHash(config::dumpParams(params)); }

}  // namespace conav::experiment
