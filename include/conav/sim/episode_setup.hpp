// One place that turns names ("kinematic", "pilot", "nh-rrt", "proposed") into
// the objects behind the seams, so `conav run`, `conav batch`, the renderer and
// the viewer build an episode the same way.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "conav/core/local_planner.hpp"
#include "conav/core/operator.hpp"
#include "conav/core/plant.hpp"
#include "conav/sim/episode.hpp"
#include "conav/sim/scenario.hpp"

namespace conav::sim {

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

/// Throws std::invalid_argument naming the value and the accepted ones.
core::GuidanceMode parseCondition(const std::string& condition);
std::unique_ptr<core::Plant> makePlant(const EpisodeSpec& spec);
std::unique_ptr<core::Operator> makeOperator(const EpisodeSpec& spec);
std::unique_ptr<core::LocalPlanner> makePlanner(const EpisodeSpec& spec);

/// Builds plant, operator and planner from `spec` and runs one episode.
EpisodeSummary runEpisode(const EpisodeSpec& spec, const std::vector<EpisodeObserver*>& observers = {});

}  // namespace conav::sim
