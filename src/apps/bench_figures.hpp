// What the self-benchmarks (`conav bench ...`) report of a set of timings.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "conav/io/episode_record.hpp"

namespace conav::app {

/// NAME_median and NAME_p99 of `samples` (io::percentile) into `j`: the typical figure and its slow tail.
inline void addMedianAndP99(nlohmann::json& j, const std::string& name, const std::vector<double>& samples) {
  j[name + "_median"] = io::percentile(samples, 50);
  j[name + "_p99"] = io::percentile(samples, 99);
}

}  // namespace conav::app
