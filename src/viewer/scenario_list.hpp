// The scenarios that ] and [ step through: the given file, then the other YAML files of its folder in name
// order (wrapping around), or random scenarios by seed when the viewer started from --seed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "conav/core/params.hpp"
#include "conav/io/scenario.hpp"
#include "conav/viewer/viewer_app.hpp"

namespace conav::viewer {

class ScenarioList {
 public:
  /// Loads the first scenario; throws on bad input.
  ScenarioList(const ViewerOptions& o, const core::Params& params);

  const io::Scenario& current() const { return current_; }
  std::uint64_t plannerSeed() const { return seeds_ ? static_cast<std::uint64_t>(seed_) : planner_seed_; }
  std::string stem() const { return seeds_ ? "seed" + std::to_string(seed_) : files_[index_].stem().string(); }
  std::string name() const { return seeds_ ? "random seed " + std::to_string(seed_) : files_[index_].string(); }

  /// Moves to the next (+1) or previous (−1) scenario; on a scenario that does not load, stays and says why.
  bool step(int dir, std::string& error);

 private:
  io::Scenario loadCurrent() const;

  core::Params params_;
  bool seeds_ = false;
  std::int64_t seed_ = 0;
  std::uint64_t planner_seed_ = 1;
  std::vector<std::filesystem::path> files_;
  std::size_t index_ = 0;
  io::Scenario current_;
};

}  // namespace conav::viewer
