// `conav bench planner`: the NH-RRT* local planner against the baseline (OMPL's
// stock RRT* on a Reeds–Shepp space) on a fixed, seeded set of local planning
// problems drawn from paper-protocol scenes (Section VI-A):
//   - scene i: io::randomScenario(mixSeed(seed ^ mixSeed(i))): 5 random
//     non-overlapping circles, start and goal at least λ_a from every obstacle;
//   - q_r: a point along the way from start toward goal (10–90 % of the way,
//     up to 0.5 m off the line), heading toward the goal ± 45°, at least λ_a
//     from every obstacle edge, moving at the pilot's speed (q̇_r of eq. 1);
//   - obstacles: the active ones (edge within the detection radius d), as the
//     episode runner passes them.
// Five runs per problem: NH-RRT* on the real-time schedule (wall-clock budget,
// --budget-ms) and on the deterministic one (planner.iterations from the
// config), the baseline with --baseline-budget-s and with the NH-RRT*'s
// real-time budget (equal time), and NH-RRT* on the real-time schedule with
// planner.warm_start on, given the path of the replan before this one: the
// deterministic plan from where the robot was one sim.replan_period earlier
// (q_r moved back along its heading at the pilot's speed; none if that plan
// found no path). One core, one call after another.
#include <nlohmann/json.hpp>

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "bench_figures.hpp"
#include "commands.hpp"
#include "conav/config/params_yaml.hpp"
#include "conav/core/local_planner.hpp"
#include "conav/core/nh_rrt_star.hpp"
#include "conav/core/obstacles.hpp"
#include "conav/core/random.hpp"
#include "conav/sim/episode.hpp"
#include "conav/io/scenario.hpp"

namespace conav::app {

namespace {

struct BenchPlannerArgs {
  std::string config = "configs/paper.yaml";
  int problems = 200;
  std::int64_t seed = 1;
  double budget_ms = 5.0;
  double baseline_budget_s = 1.0;
  double t_ahead = 0.0;  ///< 0: the config's v_max / a_max
  bool json = false;
};

struct Problem {
  std::uint64_t scene_seed = 0;
  core::Pose2 pose;
  core::PoseRate velocity;
  std::vector<core::Circle> active;
  bool direct_free = false;  ///< the plain control-law rollout already reaches q_g
  std::vector<core::Pose2> previous;  ///< the previous replan's path, for the warm-started run (may be empty)
};

/// The fixed problem set: deterministic for (seed, count, params).
std::vector<Problem> makeProblems(std::uint64_t seed, int count, const core::Params& params) {
  std::vector<Problem> out;
  out.reserve(static_cast<std::size_t>(count));
  core::DirectRolloutPlanner direct(core::PlannerSetup::from(params));
  core::NhRrtStarPlanner before(core::PlannerSetup::from(params));
  const double clearance = params.guidance.lambda_a;
  for (int i = 0; static_cast<int>(out.size()) < count; ++i) {
    Problem p;
    p.scene_seed = core::mixSeed(seed ^ core::mixSeed(static_cast<std::uint64_t>(i)));
    const io::Scenario sc = io::randomScenario(p.scene_seed, params);
    core::Random rng(p.scene_seed);
    const core::Vec2 a = sc.start.position(), b = sc.goal.position();
    const core::Vec2 along = (b - a).normalized(), side(-along.y(), along.x());
    bool placed = false;
    for (int attempt = 0; attempt < 200 && !placed; ++attempt) {
      const core::Vec2 q = a + rng.uniform(0.1, 0.9) * (b - a) + rng.uniform(-0.5, 0.5) * side;
      bool ok = true;
      for (const core::Circle& c : sc.obstacles) ok = ok && core::distanceToEdge(q, c) >= clearance;
      if (sc.arena) {
        const double R = params.robot.radius;
        ok = ok && q.x() >= sc.arena->xmin + R && q.x() <= sc.arena->xmax - R && q.y() >= sc.arena->ymin + R &&
             q.y() <= sc.arena->ymax - R;
      }
      if (!ok) continue;
      const core::Vec2 to_goal = b - q;
      const double heading = std::atan2(to_goal.y(), to_goal.x()) + rng.uniform(-0.25 * core::kPi, 0.25 * core::kPi);
      p.pose = {q.x(), q.y(), core::wrapAngle(heading)};
      placed = true;
    }
    if (!placed) continue;
    p.velocity = core::unicycleRate(p.pose, {params.pilot.speed, 0.0});
    core::selectActive(p.pose.position(), sc.obstacles, params.guidance.detection_radius, p.active);
    p.direct_free = direct.plan({p.pose, p.velocity, p.active}, {}).found();
    // One replan period earlier the robot was this far back along its heading, moving the same way.
    const double back = params.sim.replan_period * params.pilot.speed;
    const core::Pose2 earlier{p.pose.x - back * std::cos(p.pose.theta), p.pose.y - back * std::sin(p.pose.theta),
                              p.pose.theta};
    std::vector<core::Circle> active_then;
    core::selectActive(earlier.position(), sc.obstacles, params.guidance.detection_radius, active_then);
    core::PlanBudget then;
    then.iterations = params.planner.iterations;
    then.seed = p.scene_seed;
    const core::PlanResult prev = before.plan({earlier, core::unicycleRate(earlier, {params.pilot.speed, 0.0}),
                                               active_then}, then);
    if (prev.found()) p.previous = prev.path.poses();
    out.push_back(std::move(p));
  }
  return out;
}

struct Outcome {
  bool found = false;
  core::PlanStatus status = core::PlanStatus::NoPath;
  double first_s = -1.0, total_s = 0.0, cpu_s = 0.0, length = 0.0;
  int iterations = 0;
};

/// CPU time of the calling thread: what a plan costs on its core, whatever
/// else shares the machine (wall time is what the real-time budget limits).
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct RunSpec {
  std::string key, planner, schedule, budget;
};

nlohmann::json stats(const std::vector<Outcome>& runs, const std::vector<Problem>& problems) {
  std::vector<double> first_ms, total_ms, cpu_ms, length, iterations;
  int found = 0, hard = 0, hard_found = 0;
  double sampled_cpu_s = 0.0, sampled_iterations = 0.0;  // plans that ran iterations (the others end before)
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Outcome& o = runs[i];
    if (o.iterations > 0) {
      sampled_cpu_s += o.cpu_s;
      sampled_iterations += o.iterations;
    }
    if (!problems[i].direct_free) {
      ++hard;
      hard_found += o.found ? 1 : 0;
    }
    total_ms.push_back(1e3 * o.total_s);
    cpu_ms.push_back(1e3 * o.cpu_s);
    iterations.push_back(o.iterations);
    if (!o.found) continue;
    ++found;
    first_ms.push_back(1e3 * o.first_s);
    length.push_back(o.length);
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, runs.size()));
  nlohmann::json j = {{"problems", runs.size()},
                      {"found", found},
                      {"success_rate", found / n},
                      {"iterations_median", io::percentile(iterations, 50)},
                      {"path_length_m_median", io::percentile(length, 50)},
                      {"path_length_m_p90", io::percentile(length, 90)},
                      {"iteration_us_mean", sampled_iterations > 0.0 ? 1e6 * sampled_cpu_s / sampled_iterations : 0.0},
                      {"direct_rollout_blocked", hard},
                      {"direct_rollout_blocked_found", hard_found}};
  addMedianAndP99(j, "first_solution_ms", first_ms);
  addMedianAndP99(j, "final_path_ms", total_ms);
  addMedianAndP99(j, "cpu_ms", cpu_ms);
  return j;
}

/// Success of `runs` on the problems where `reference` found a path.
nlohmann::json conditionalSuccess(const std::vector<Outcome>& runs, const std::vector<Outcome>& reference) {
  int n = 0, ok = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!reference[i].found) continue;
    ++n;
    ok += runs[i].found ? 1 : 0;
  }
  return {{"reference_found", n}, {"found", ok}, {"success_rate", n > 0 ? static_cast<double>(ok) / n : 0.0}};
}

/// Length of `runs` relative to `reference` on the problems both solved.
nlohmann::json pairedLength(const std::vector<Outcome>& runs, const std::vector<Outcome>& reference) {
  std::vector<double> ratio;
  int shorter = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!runs[i].found || !reference[i].found || reference[i].length <= 0.0) continue;
    ratio.push_back(runs[i].length / reference[i].length);
    shorter += runs[i].length <= reference[i].length ? 1 : 0;
  }
  return {{"both_found", ratio.size()},
          {"ratio_median", io::percentile(ratio, 50)},
          {"ratio_p90", io::percentile(ratio, 90)},
          {"no_longer", shorter}};
}

/// The options' rules (exit 2 naming the value); --t-ahead sets a_max by eq. 4. 0 when they hold.
int checkBenchArgs(const BenchPlannerArgs& a, core::Params& params, const char* me) {
  if (a.problems < 1) {
    std::fprintf(stderr, "%s: --problems %d: must be at least 1\n", me, a.problems);
    return kExitBadInput;
  }
  if (!(a.budget_ms > 0.0) || !std::isfinite(a.budget_ms)) {
    std::fprintf(stderr, "%s: --budget-ms %g: must be a positive number of milliseconds\n", me, a.budget_ms);
    return kExitBadInput;
  }
  if (!(a.baseline_budget_s > 0.0) || !std::isfinite(a.baseline_budget_s)) {
    std::fprintf(stderr, "%s: --baseline-budget-s %g: must be a positive number of seconds\n", me,
                 a.baseline_budget_s);
    return kExitBadInput;
  }
  if (a.t_ahead != 0.0) {
    if (!(a.t_ahead > 0.0) || !std::isfinite(a.t_ahead)) {
      std::fprintf(stderr, "%s: --t-ahead %g: must be a positive number of seconds (0: the config's)\n", me,
                   a.t_ahead);
      return kExitBadInput;
    }
    params.robot.a_max = params.robot.v_max / a.t_ahead;  // eq. 4: t_ahead = v_max / a_max
  }
  return 0;
}

/// Every run of `specs` on every problem, one thread, calls back to back; results[run][problem].
std::vector<std::vector<Outcome>> runPlannerSpecs(const BenchPlannerArgs& a, const core::Params& params,
                                                  const std::vector<Problem>& problems,
                                                  const std::vector<RunSpec>& specs, const char* me) {
  const auto seed = static_cast<std::uint64_t>(a.seed);
  core::NhRrtStarPlanner nh(core::PlannerSetup::from(params));
  core::Params warm_params = params;
  warm_params.planner.warm_start = core::Switch::On;
  core::NhRrtStarPlanner nh_warm(core::PlannerSetup::from(warm_params));
  core::ReedsSheppRrtStarPlanner rs(core::PlannerSetup::from(params));
  std::vector<std::vector<Outcome>> results(specs.size(), std::vector<Outcome>(problems.size()));
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const Problem& p = problems[i];
    const core::PlanRequest req{p.pose, p.velocity, p.active};
    core::PlanRequest warm_req = req;
    warm_req.warm_start = p.previous;
    for (std::size_t k = 0; k < specs.size(); ++k) {
      std::fprintf(stderr, "\r%s: problem %zu/%zu, %-22s", me, i + 1, problems.size(), specs[k].key.c_str());
      core::PlanBudget budget;
      budget.seed = core::mixSeed(seed ^ core::mixSeed(1000003u + i));
      switch (k) {
        case 0:
        case 4:
          budget.iterations = 1 << 30;
          budget.seconds = 1e-3 * a.budget_ms;
          break;
        case 1: budget.iterations = params.planner.iterations; break;
        case 2: budget.seconds = a.baseline_budget_s; break;
        default: budget.seconds = 1e-3 * a.budget_ms; break;
      }
      const double cpu0 = threadCpuSeconds();
      const core::PlanResult r = k < 2 ? nh.plan(req, budget) : k == 4 ? nh_warm.plan(warm_req, budget)
                                                                        : rs.plan(req, budget);
      Outcome& o = results[k][i];
      o.cpu_s = threadCpuSeconds() - cpu0;
      o.iterations = r.iterations;
      o.found = r.found();
      o.status = r.status;
      o.first_s = r.first_solution_s;
      o.total_s = r.total_s;
      o.length = r.path.length();
    }
  }
  std::fprintf(stderr, "\r%72s\r", "");
  return results;
}

/// The bench's JSON: the set-up, each run's statistics and the comparisons with the baseline.
nlohmann::json benchJson(const BenchPlannerArgs& a, const core::Params& params, const std::vector<Problem>& problems,
                         const std::vector<RunSpec>& specs, const std::vector<std::vector<Outcome>>& results) {
  int direct_free = 0, with_previous = 0;
  for (const Problem& p : problems) {
    direct_free += p.direct_free ? 1 : 0;
    with_previous += p.previous.empty() ? 0 : 1;
  }
  nlohmann::json out;
  out["config"] = a.config;
  out["seed"] = a.seed;
  out["problems"] = problems.size();
  out["problems_direct_rollout_free"] = direct_free;
  out["problems_with_previous_path"] = with_previous;
  out["budget_ms"] = a.budget_ms;
  out["baseline_budget_s"] = a.baseline_budget_s;
  out["planner_iterations"] = params.planner.iterations;
  out["t_ahead_s"] = params.tAhead();
  out["hardware_threads"] = std::thread::hardware_concurrency();
  for (std::size_t k = 0; k < specs.size(); ++k) {
    nlohmann::json s = stats(results[k], problems);
    s["planner"] = specs[k].planner;
    s["schedule"] = specs[k].schedule;
    s["budget"] = specs[k].budget;
    out["runs"][specs[k].key] = s;
  }
  out["nh_rrt_star_where_baseline_found"] = {{"realtime", conditionalSuccess(results[0], results[2])},
                                             {"iterations", conditionalSuccess(results[1], results[2])}};
  out["length_vs_baseline_equal_time"] = pairedLength(results[0], results[3]);
  out["length_vs_baseline"] = pairedLength(results[0], results[2]);

  return out;
}

/// The bench's table and comparison lines for a terminal.
void printBench(const BenchPlannerArgs& a, const core::Params& params, const nlohmann::json& out,
                const std::vector<RunSpec>& specs, const char* rt_budget, const char* it_budget,
                const char* bl_budget) {
  const int direct_free = out["problems_direct_rollout_free"].get<int>();
  const int with_previous = out["problems_with_previous_path"].get<int>();
  const std::size_t n_problems = out["problems"].get<std::size_t>();
  std::printf("%zu local problems (seed %lld; %d solved by the direct control-law rollout, %d with a previous "
              "path), config %s, t_ahead %.2f s\n",
              n_problems, static_cast<long long>(a.seed), direct_free, with_previous, a.config.c_str(),
              params.tAhead());
  std::printf("%-16s %-13s %-9s %8s %8s %19s %19s %19s %9s %9s %8s\n", "planner", "schedule", "budget", "success",
              "blocked", "first ms med / p99", "final ms med / p99", "cpu ms med / p99", "length m", "p90 m",
              "us/iter");
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const nlohmann::json& s = out["runs"][specs[k].key];
    const int hard = s["direct_rollout_blocked"].get<int>();
    std::printf("%-16s %-13s %-9s %7.1f%% %7.1f%% %8.2f / %8.2f %8.2f / %8.2f %8.2f / %8.2f %9.3f %9.3f %8.2f\n",
                specs[k].planner.c_str(), specs[k].schedule.c_str(), specs[k].budget.c_str(),
                100.0 * s["success_rate"].get<double>(),
                hard > 0 ? 100.0 * s["direct_rollout_blocked_found"].get<int>() / hard : 0.0,
                s["first_solution_ms_median"].get<double>(), s["first_solution_ms_p99"].get<double>(),
                s["final_path_ms_median"].get<double>(), s["final_path_ms_p99"].get<double>(),
                s["cpu_ms_median"].get<double>(), s["cpu_ms_p99"].get<double>(),
                s["path_length_m_median"].get<double>(), s["path_length_m_p90"].get<double>(),
                s["iteration_us_mean"].get<double>());
  }
  for (const char* which : {"realtime", "iterations"}) {
    const nlohmann::json& c = out["nh_rrt_star_where_baseline_found"][which];
    std::printf("nh-rrt* (%s) where the baseline (%s) found a path: %d/%d = %.1f%%\n",
                std::string(which) == "realtime" ? rt_budget : it_budget, bl_budget, c["found"].get<int>(),
                c["reference_found"].get<int>(), 100.0 * c["success_rate"].get<double>());
  }
  for (const auto& [key, label] : std::vector<std::pair<std::string, std::string>>{
           {"length_vs_baseline_equal_time", std::string("baseline ") + rt_budget},
           {"length_vs_baseline", std::string("baseline ") + bl_budget}}) {
    const nlohmann::json& l = out[key];
    std::printf("length nh-rrt* (%s) / %s, both found (%d): median %.3f, p90 %.3f, no longer in %d\n", rt_budget,
                label.c_str(), l["both_found"].get<int>(), l["ratio_median"].get<double>(),
                l["ratio_p90"].get<double>(), l["no_longer"].get<int>());
  }
  std::printf("blocked = success on the problems the direct rollout does not solve; first = wall time to the "
              "first solution (found problems); final = wall time of the whole call; cpu = its thread CPU time; "
              "length = median (p90) over found paths; us/iter = CPU time per iteration of the plans that sampled; warm = planner.warm_start on, from the previous replan's path; "
              "one thread, calls back to back\n");
}

int benchPlanner(const BenchPlannerArgs& a) {
  const char* me = "conav bench planner";
  core::Params params;
  try {
    params = config::loadParams(a.config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", me, e.what());
    return kExitBadInput;
  }
  if (const int rc = checkBenchArgs(a, params, me); rc != 0) return rc;
  const auto seed = static_cast<std::uint64_t>(a.seed);
  const std::vector<Problem> problems = makeProblems(seed, a.problems, params);

  char rt_budget[32], it_budget[32], bl_budget[32];
  std::snprintf(rt_budget, sizeof rt_budget, "%g ms", a.budget_ms);
  std::snprintf(it_budget, sizeof it_budget, "%d it", params.planner.iterations);
  std::snprintf(bl_budget, sizeof bl_budget, "%g ms", 1e3 * a.baseline_budget_s);
  const std::vector<RunSpec> specs{{"nh_rrt_star_realtime", "nh-rrt*", "real time", rt_budget},
                                   {"nh_rrt_star_iterations", "nh-rrt*", "deterministic", it_budget},
                                   {"baseline", "rrt*-reeds-shepp", "real time", bl_budget},
                                   {"baseline_equal_time", "rrt*-reeds-shepp", "real time", rt_budget},
                                   {"nh_rrt_star_realtime_warm", "nh-rrt* warm", "real time", rt_budget}};
  const std::vector<std::vector<Outcome>> results = runPlannerSpecs(a, params, problems, specs, me);
  const nlohmann::json out = benchJson(a, params, problems, specs, results);
  if (a.json) {
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  printBench(a, params, out, specs, rt_budget, it_budget, bl_budget);
  return 0;
}

}  // namespace

void addBenchPlannerCommand(CLI::App& bench, Registry& registry) {
  auto a = std::make_shared<BenchPlannerArgs>();
  auto* sub = bench.add_subcommand(
      "planner", "NH-RRT* (real-time and deterministic budgets) against OMPL RRT* on Reeds-Shepp, on seeded local "
                 "problems from paper-protocol scenes");
  sub->add_option("--config", a->config, "parameter file")->capture_default_str();
  sub->add_option("--problems", a->problems, "number of local planning problems")->capture_default_str();
  sub->add_option("--seed", a->seed, "seeds the problem set and the plans")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--budget-ms", a->budget_ms, "NH-RRT* real-time budget, also the baseline's equal-time budget (ms)")
      ->capture_default_str();
  sub->add_option("--baseline-budget-s", a->baseline_budget_s, "the baseline's long budget (s)")->capture_default_str();
  sub->add_option("--t-ahead", a->t_ahead,
                  "look-ahead of the predicted goal q_g in seconds (eq. 4; 0: the config's v_max / a_max). "
                  "Longer look-aheads put q_g behind more obstacles: harder problems")
      ->capture_default_str();
  sub->add_flag("--json", a->json, "print JSON instead of a table");
  registry.add(sub, [a]() { return benchPlanner(*a); });
}

}  // namespace conav::app
