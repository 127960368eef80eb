// A scene the plant tests share.
#pragma once

#include <string>

#include "conav/io/scenario.hpp"

namespace conav::test {

/// No obstacles, no arena: start at the origin heading +x, goal 2 m ahead.
inline io::Scenario emptyScenario(const std::string& source = "test") {
  io::Scenario s;
  s.start = {0.0, 0.0, 0.0};
  s.goal = {2.0, 0.0, 0.0};
  s.source = source;
  return s;
}

}  // namespace conav::test
