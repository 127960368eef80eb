// What determines an episode, as suite files, batch folders and the command line name it: the parameters,
// the scene, the names of the plant, operator, planner and condition, and the seed. The simulation builds
// the objects behind the names (sim::makePlant, ...); this is the data and the names alone.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "conav/core/guidance.hpp"
#include "conav/core/params.hpp"
#include "conav/io/scenario.hpp"

namespace conav::io {

/// Everything that determines an episode: same spec, same log.
struct EpisodeSpec {
  core::Params params;
  Scenario scenario;
  std::string plant = "kinematic";     ///< kinematic | mujoco
  std::string op = "pilot";            ///< pilot | stylus
  std::string planner = "nh-rrt";      ///< nh-rrt | rs-rrt | direct
  std::string condition = "proposed";  ///< proposed | collision-only | none
  std::uint64_t seed = 1;
};

/// The names each option accepts (for --help and validation).
const std::vector<std::string>& plantNames();
const std::vector<std::string>& operatorNames();
const std::vector<std::string>& plannerNames();
const std::vector<std::string>& conditionNames();

/// "a, b, c": the names for a message.
std::string joinNames(const std::vector<std::string>& names);
/// Throws std::invalid_argument "unknown WHAT 'VALUE' (expected one of: ...)".
[[noreturn]] void unknownName(const char* what, const std::string& value, const std::vector<std::string>& names);

/// Throws std::invalid_argument naming the value and the accepted ones.
core::GuidanceMode parseCondition(const std::string& condition);

}  // namespace conav::io
