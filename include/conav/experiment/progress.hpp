#pragma once
// How far a batch has come, told after every finished trial (a progress line, a suite's runner).

#include <functional>

namespace conav::experiment {

struct BatchProgress {
  int done = 0, total = 0, reached_goal = 0, collisions = 0;
  int resumed = 0;  ///< of `done`, the trials an earlier run had finished (not timed by elapsed_s)
  double elapsed_s = 0.0;
};
/// Called after every finished trial, serialised (never two at once), from a worker thread.
using ProgressFn = std::function<void(const BatchProgress&)>;

}  // namespace conav::experiment
