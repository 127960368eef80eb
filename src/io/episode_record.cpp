#include "conav/io/episode_record.hpp"

#include <algorithm>
#include <cmath>

namespace conav::io {

const char* toString(Outcome o) {
  switch (o) {
    case Outcome::ReachedGoal: return "reached_goal";
    case Outcome::Collided: return "collided";
    case Outcome::Timeout: return "timeout";
    case Outcome::OperatorStopped: return "operator_stopped";
    case Outcome::Error: return "error";
  }
  return "unknown";
}

void setOutcome(EpisodeSummary& s, Outcome outcome) {
  s.outcome = outcome;
  s.reached_goal = outcome == Outcome::ReachedGoal;
  s.collided = outcome == Outcome::Collided;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(p / 100.0 * static_cast<double>(v.size()));
  const std::size_t i = rank < 1.0 ? 0 : std::min(v.size() - 1, static_cast<std::size_t>(rank) - 1);
  return v[i];
}

}  // namespace conav::io
