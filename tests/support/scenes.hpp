// A scene the plant tests share.
#pragma once

#include <string>

#include "conav/sim/scenario.hpp"

namespace conav::test {

/// No obstacles, no arena: start at the origin heading +x, goal 2 m ahead.
inline sim::Scenario emptyScenario(const std::string& source = "test") {
  sim::Scenario s;
  s.start = {0.0, 0.0, 0.0};
  s.goal = {2.0, 0.0, 0.0};
  s.source = source;
  return s;
}

}  // namespace conav::test
