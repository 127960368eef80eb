// One GuidanceController::update with 10 active obstacles and a 200-point path
// (target: < 2 µs median). Run:
//   build/bench/conav_bench_guidance --benchmark_repetitions=20 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "conav/core/guidance.hpp"

using namespace conav::core;

// state.range(0): 0 = the paper's f_c (the nearest obstacle); 1 = f_c from the
// stopping point on a plant that brakes at robot.a_max (MuJoCo, the real
// Jetbot); 2 = configs/paper.yaml's f_c (the stopping point with a lead,
// merged gaps, the clipped sum at the look-ahead point, the tangential share).
static void BM_GuidanceUpdate(benchmark::State& state) {
  Params params;
  if (state.range(0) >= 1) params.guidance.fc_reference = FcReference::StoppingPoint;
  if (state.range(0) == 2) {
    params.guidance.fc_lead_time = 0.2;
    params.guidance.fc_merge_gap = 0.4;
    params.guidance.fc_combine = FcCombine::Sum;
    params.guidance.fc_point = FcPoint::Lookahead;
    params.guidance.fc_tangential = 0.1;
    params.guidance.angular_gain = 12.0;
  }
  std::vector<Circle> obstacles;
  for (int i = 0; i < 10; ++i) {  // 10 obstacles, all within the 1.5 m detection radius
    const double a = 2.0 * kPi * i / 10.0;
    obstacles.push_back({Vec2(0.9 * std::cos(a), 0.9 * std::sin(a)), 0.12});
  }
  std::vector<Pose2> poses;
  for (int i = 0; i < 200; ++i) {  // 200-point path, a gentle S through the scene
    const double s = 0.01 * i;
    poses.push_back({s, 0.1 * std::sin(3.0 * s), 0.3 * std::cos(3.0 * s)});
  }
  const Path path(poses);
  GuidanceController controller(params);
  if (state.range(0) >= 1) controller.setBrakingDeceleration(params.robot.a_max);
  GuidanceInput in;
  in.pose = {0.5, 0.25, 0.2};
  in.velocity = {0.98, 0.2, 0.1};
  in.obstacles = obstacles;
  in.new_path = &path;
  controller.update(in);
  in.new_path = nullptr;
  int i = 0;
  for (auto _ : state) {
    in.pose.x = 0.5 + 1e-4 * (i++ & 1023);  // vary the pose so nothing is hoisted
    const GuidanceOutput& out = controller.update(in);
    benchmark::DoNotOptimize(out.f.v);
  }
  state.counters["active"] = static_cast<double>(controller.activeObstacles().size());
}
BENCHMARK(BM_GuidanceUpdate)->ArgName("fc")->Arg(0)->Arg(1)->Arg(2);

// The same tick when a new path arrives and is copied in (Algorithm 2, lines 1–4).
static void BM_GuidanceUpdateWithNewPath(benchmark::State& state) {
  Params params;
  params.guidance.path_irrelevance = 1e-9;  // always swap
  std::vector<Circle> obstacles(10, Circle{Vec2(1.0, 1.0), 0.1});
  std::vector<Pose2> poses;
  for (int i = 0; i < 200; ++i) poses.push_back({0.01 * i, 0.0, 0.0});
  const Path path(poses);
  GuidanceController controller(params);
  GuidanceInput in;
  in.pose = {0.5, 0.25, 0.2};
  in.velocity = {1.0, 0.0, 0.0};
  in.obstacles = obstacles;
  in.new_path = &path;
  for (auto _ : state) benchmark::DoNotOptimize(controller.update(in).f.v);
}
BENCHMARK(BM_GuidanceUpdateWithNewPath);
