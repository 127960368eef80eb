// The paper's values as tests check them: the gains and distances it states, and the setting of each choice
// where conav departs from it by default (docs/parameters.md).
#pragma once

#include <gtest/gtest.h>

#include <tuple>

#include "conav/core/params.hpp"

namespace conav::test {

/// The guidance gains and the pilot's stopping distance of Sections V and VI: lambda_a = 0.4, k = 3, 0.25 m.
inline void expectPaperGuidance(const core::Params& p) {
  EXPECT_DOUBLE_EQ(p.guidance.lambda_a, 0.4);
  EXPECT_DOUBLE_EQ(p.guidance.k, 3.0);
  EXPECT_DOUBLE_EQ(p.pilot.stop_distance, 0.25);
}

/// The six departure switches of `p` as one value (planner: edge_cost, direct_first, start_relaxation,
/// goal_extension_test; guidance: path_comparison, new_path_offer).
inline auto departureSwitches(const core::Params& p) {
  return std::make_tuple(p.planner.edge_cost, p.planner.direct_first, p.planner.start_relaxation,
                         p.planner.goal_extension_test, p.guidance.path_comparison, p.guidance.new_path_offer);
}

/// The departure switches at the paper's setting: eq. 5's edge cost, no direct path first, no start relaxation,
/// the goal extension tested against the obstacles, total path lengths compared, a new path offered until taken.
inline void expectPaperSwitches(const core::Params& p) {
  EXPECT_EQ(departureSwitches(p),
            std::make_tuple(core::EdgeCost::Eq5, core::Switch::Off, core::Switch::Off, core::GoalExtensionTest::Obstacle,
                            core::PathComparison::Total, core::NewPathOffer::UntilTaken));
}

}  // namespace conav::test
