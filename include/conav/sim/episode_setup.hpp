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
#include "conav/io/episode_spec.hpp"
#include "conav/io/scenario.hpp"
#include "conav/sim/episode.hpp"

namespace conav::sim {

// The episode's identity and the names of its choices are plain data (conav::io: suite files and batch
// folders read them without the simulation); the setup below names them as its own.
using io::conditionNames;
using io::EpisodeSpec;
using io::operatorNames;
using io::parseCondition;
using io::plannerNames;
using io::plantNames;

std::unique_ptr<core::Plant> makePlant(const EpisodeSpec& spec);
std::unique_ptr<core::Operator> makeOperator(const EpisodeSpec& spec);
std::unique_ptr<core::LocalPlanner> makePlanner(const EpisodeSpec& spec);

/// Builds plant, operator and planner from `spec` and runs one episode.
EpisodeSummary runEpisode(const EpisodeSpec& spec, const std::vector<EpisodeObserver*>& observers = {});

}  // namespace conav::sim
