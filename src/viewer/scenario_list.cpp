#include "scenario_list.hpp"

#include <algorithm>

namespace fs = std::filesystem;

namespace conav::viewer {

ScenarioList::ScenarioList(const ViewerOptions& o, const core::Params& params) : params_(params) {
  if (o.scenario.empty()) {
    seeds_ = true;
    seed_ = o.seed;
  } else {
    planner_seed_ = static_cast<std::uint64_t>(o.seed >= 0 ? o.seed : 1);
    const fs::path file(o.scenario);
    files_.push_back(file);
    std::error_code ec;
    const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const auto ext = e.path().extension();
      if ((ext == ".yaml" || ext == ".yml") && !fs::equivalent(e.path(), file, ec)) files_.push_back(e.path());
    }
    std::sort(files_.begin() + 1, files_.end());
    // Start at the given file, then the folder's others in name order after it.
    std::vector<fs::path> ordered{file};
    for (std::size_t i = 1; i < files_.size(); ++i)
      if (files_[i].filename() > file.filename()) ordered.push_back(files_[i]);
    for (std::size_t i = 1; i < files_.size(); ++i)
      if (files_[i].filename() < file.filename()) ordered.push_back(files_[i]);
    files_ = ordered;
  }
  current_ = loadCurrent();  // throws: bad input
}

bool ScenarioList::step(int dir, std::string& error) {
  const std::size_t old_index = index_;
  const std::int64_t old_seed = seed_;
  if (seeds_) {
    seed_ = std::max<std::int64_t>(0, seed_ + dir);
  } else {
    const auto n = static_cast<std::int64_t>(files_.size());
    index_ = static_cast<std::size_t>(((static_cast<std::int64_t>(index_) + dir) % n + n) % n);
  }
  try {
    current_ = loadCurrent();
    return true;
  } catch (const std::exception& e) {
    error = std::string("cannot load the next scenario: ") + e.what();
    index_ = old_index;
    seed_ = old_seed;
    return false;
  }
}

io::Scenario ScenarioList::loadCurrent() const {
  return seeds_ ? io::randomScenario(static_cast<std::uint64_t>(seed_), params_)
                : io::loadScenario(files_[index_].string(), params_);
}

}  // namespace conav::viewer
