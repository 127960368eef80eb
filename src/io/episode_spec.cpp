#include "conav/io/episode_spec.hpp"

#include <stdexcept>

namespace conav::io {

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void unknownName(const char* what, const std::string& value, const std::vector<std::string>& names) {
  throw std::invalid_argument(std::string("unknown ") + what + " '" + value + "' (expected one of: " +
                              joinNames(names) + ")");
}

const std::vector<std::string>& plantNames() {
#ifdef CONAV_WITH_MUJOCO
  static const std::vector<std::string> n{"kinematic", "mujoco"};
#else
  static const std::vector<std::string> n{"kinematic"};
#endif
  return n;
}
const std::vector<std::string>& operatorNames() {
#ifdef CONAV_WITH_MUJOCO
  static const std::vector<std::string> n{"pilot", "stylus"};
#else
  static const std::vector<std::string> n{"pilot"};
#endif
  return n;
}
const std::vector<std::string>& plannerNames() {
  static const std::vector<std::string> n{"nh-rrt", "rs-rrt", "direct"};
  return n;
}
const std::vector<std::string>& conditionNames() {
  static const std::vector<std::string> n{"proposed", "collision-only", "none"};
  return n;
}

core::GuidanceMode parseCondition(const std::string& c) {
  if (c == "proposed") return core::GuidanceMode::Proposed;
  if (c == "collision-only") return core::GuidanceMode::CollisionOnly;
  if (c == "none") return core::GuidanceMode::None;
  unknownName("condition", c, conditionNames());
}

}  // namespace conav::io
