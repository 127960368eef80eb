// One NH-RRT* replan (deterministic schedule, planner.iterations from the
// defaults) on a local problem with an obstacle across the predicted path,
// and the Reeds–Shepp RRT* baseline given the same wall time; the cost of one
// steering rollout step with libm's and fast_trig.hpp's inverse tangents. Run:
//   build/bench/conav_bench_planner --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <utility>
#include <vector>

#include "conav/core/nh_rrt_star.hpp"
#include "conav/core/random.hpp"
#include "conav/core/steering.hpp"

using namespace conav::core;

namespace {
const std::vector<Circle> kObstacles{{Vec2(0.0, 0.05), 0.45}, {Vec2(1.05, -0.75), 0.3}, {Vec2(-0.9, 0.95), 0.35}};
const PlanRequest kRequest{{-1.3, 0.0, 0.0}, {1.0, 0.0, 0.0}, kObstacles};
}  // namespace

static void BM_NhRrtStarReplan(benchmark::State& state) {
  const Params params;
  NhRrtStarPlanner planner(PlannerSetup::from(params));
  PlanBudget budget;
  budget.iterations = params.planner.iterations;
  std::uint64_t seed = 1;
  double length = 0.0, found = 0.0;
  for (auto _ : state) {
    budget.seed = seed++;
    const PlanResult r = planner.plan(kRequest, budget);
    found += r.found() ? 1.0 : 0.0;
    length += r.path.length();
  }
  state.counters["success"] = found / static_cast<double>(state.iterations());
  state.counters["length_m"] = length / std::max(1.0, found);
}
BENCHMARK(BM_NhRrtStarReplan)->Unit(benchmark::kMillisecond);

static void BM_ReedsSheppRrtStarSameTime(benchmark::State& state) {
  const Params params;
  ReedsSheppRrtStarPlanner planner(PlannerSetup::from(params));
  PlanBudget budget;
  budget.seconds = params.planner.time_budget;
  double length = 0.0, found = 0.0;
  for (auto _ : state) {
    const PlanResult r = planner.plan(kRequest, budget);
    found += r.found() ? 1.0 : 0.0;
    length += r.path.length();
  }
  state.counters["success"] = found / static_cast<double>(state.iterations());
  state.counters["length_m"] = length / std::max(1.0, found);
}
BENCHMARK(BM_ReedsSheppRrtStarSameTime)->Unit(benchmark::kMillisecond);

namespace {

/// Seeded pose pairs about a metre apart, the size of the planner's edges and goal connections.
std::vector<std::pair<Pose2, Pose2>> rolloutPairs() {
  Random rng(7);
  std::vector<std::pair<Pose2, Pose2>> pairs;
  for (int i = 0; i < 256; ++i)
    pairs.push_back({{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-kPi, kPi)},
                     {rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-kPi, kPi)}});
  return pairs;
}

/// One steering rollout step (steering.hpp) with `Trig`'s inverse tangents and the paper configuration's limits,
/// every pose accepted: the per-step cost behind the planner's edges, in ns per step (`ns_per_step`).
template <class Trig>
void rolloutSteps(benchmark::State& state) {
  const Params params;
  RolloutLimits lim;
  lim.step = params.planner.rollout_step;
  lim.max_length = 2.0;
  lim.max_curvature = params.planner.max_curvature;
  lim.reach_position = 0.25 * params.planner.goal_tolerance;
  const auto pairs = rolloutPairs();
  double steps = 0.0;
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& [from, to] = pairs[k++ % pairs.size()];
    double n = 0.0;
    const RolloutResult r = rollout<Trig>(from, to, params.control_law, lim, [&n](const Pose2&) {
      n += 1.0;
      return true;
    });
    benchmark::DoNotOptimize(r.end);
    steps += n;
  }
  state.counters["steps"] = benchmark::Counter(steps, benchmark::Counter::kAvgIterations);
  state.counters["ns_per_step"] =
      benchmark::Counter(steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

static void BM_RolloutStepLibm(benchmark::State& state) { rolloutSteps<LibmTrig>(state); }
BENCHMARK(BM_RolloutStepLibm);
static void BM_RolloutStepFastTrig(benchmark::State& state) { rolloutSteps<FastTrig>(state); }
BENCHMARK(BM_RolloutStepFastTrig);
