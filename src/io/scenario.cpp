#include "conav/io/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "conav/config/yaml_key.hpp"
#include "conav/core/number_format.hpp"
#include "conav/core/random.hpp"

namespace conav::io {

namespace {

std::string num(double v) { return core::formatNumber(v, core::NumberFormat::General6); }

using config::checkKeys;

std::string at(const YAML::Node& n) { return config::yamlLine(n); }

bool readNumber(const YAML::Node& n, double& out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  if (s == ".nan" || s == ".NaN" || s == "nan" || s == "NaN") {
    out = std::nan("");
    return true;
  }
  std::istringstream is(s);
  is.imbue(std::locale::classic());
  is >> out;
  return !is.fail() && is.eof();
}

bool readPoseNode(const YAML::Node& n, const std::string& name, core::Pose2& pose, std::vector<std::string>& problems) {
  if (!n.IsSequence() || n.size() != 3) {
    problems.push_back(name + ": expected [x, y, theta]" + at(n));
    return false;
  }
  double v[3];
  for (std::size_t i = 0; i < 3; ++i) {
    if (!readNumber(n[i], v[i])) {
      problems.push_back(name + "[" + std::to_string(i) + "]: expected a number" + at(n[i]));
      return false;
    }
  }
  pose = {v[0], v[1], v[2]};
  return true;
}

bool readPose(const YAML::Node& root, const char* key, core::Pose2& pose, std::vector<std::string>& problems) {
  const YAML::Node n = root[key];
  if (!n) {
    problems.push_back(std::string("missing key '") + key + "' (expected [x, y, theta])");
    return false;
  }
  return readPoseNode(n, key, pose, problems);
}

/// `goals:`: a list of {pose, at} or {pose, within}; without `goal:` the first entry is the goal from the start.
void readGoals(const YAML::Node& root, Scenario& s, std::vector<std::string>& problems) {
  const YAML::Node list = root["goals"];
  const bool first_from_list = !root["goal"];
  if (!list.IsSequence() || list.size() == 0) {
    problems.push_back("goals: expected a list of {pose: [x, y, theta], at: t} or {pose: [...], within: d}" + at(list));
    return;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = "goals[" + std::to_string(i) + "]";
    const YAML::Node g = list[i];
    if (!g.IsMap()) {
      problems.push_back(where + ": expected {pose: [x, y, theta], at: t} or {pose: [...], within: d}" + at(g));
      continue;
    }
    checkKeys(g, {"pose", "at", "within"}, where + ": ", problems);
    GoalSwitch sw;
    if (!g["pose"]) problems.push_back(where + ": missing key 'pose' (expected [x, y, theta])" + at(g));
    else readPoseNode(g["pose"], where + ".pose", sw.goal, problems);
    // NaN is how the struct says "absent", so a NaN in the file is named here; the other rules (increasing, at
    // least the stop distance) are checkScenario's.
    for (const char* key : {"at", "within"}) {
      double& value = std::string(key) == "at" ? sw.at : sw.within;
      if (!g[key]) continue;
      if (!readNumber(g[key], value)) problems.push_back(where + "." + key + ": expected a number" + at(g[key]));
      else if (std::isnan(value)) problems.push_back(where + "." + key + " = nan: must be a finite number" + at(g[key]));
    }
    if (first_from_list && i == 0) {
      if (g["within"] || (g["at"] && sw.at != 0.0))
        problems.push_back(where + ": the goal from the start (no 'goal:' key) takes no 'within', and 'at' only as 0");
      s.goal = sw.goal;
      continue;
    }
    if (g["at"] && g["within"]) problems.push_back(where + ": give one of 'at' (s) or 'within' (m), not both");
    else if (!g["at"] && !g["within"])
      problems.push_back(where + ": missing the switch: 'at' (episode time, s) or 'within' (m of the goal before)");
    s.switches.push_back(sw);
  }
}

void dumpPose(std::ostream& os, const core::Pose2& p) { os << "[" << p.x << ", " << p.y << ", " << p.theta << "]"; }

/// An obstacle's `velocity: [vx, vy]` or `waypoints: [{t, x, y}, ...]` into `m`; false with a problem on bad shapes
/// (the numbers' ranges are checkScenario's).
bool readMotion(const YAML::Node& o, const std::string& where, core::ObstacleMotion& m, std::vector<std::string>& problems) {
  const YAML::Node v = o["velocity"], w = o["waypoints"];
  if (v && w) {
    problems.push_back(where + "has both 'velocity' and 'waypoints'; an obstacle moves by one of them" + at(o));
    return false;
  }
  if (v) {
    double xy[2];
    if (!v.IsSequence() || v.size() != 2 || !readNumber(v[0], xy[0]) || !readNumber(v[1], xy[1])) {
      problems.push_back(where + "velocity: expected [vx, vy] in m/s" + at(v));
      return false;
    }
    m.velocity = core::Vec2(xy[0], xy[1]);
  }
  if (w) {
    if (!w.IsSequence() || w.size() == 0) {
      problems.push_back(where + "waypoints: expected a non-empty list of {t, x, y}" + at(w));
      return false;
    }
    for (std::size_t k = 0; k < w.size(); ++k) {
      const std::string wk = where + "waypoints[" + std::to_string(k) + "]: ";
      double t = 0.0, x = 0.0, y = 0.0;
      if (!w[k].IsMap()) {
        problems.push_back(wk + "expected {t, x, y}" + at(w[k]));
        return false;
      }
      checkKeys(w[k], {"t", "x", "y"}, wk, problems);
      if (!w[k]["t"] || !w[k]["x"] || !w[k]["y"] || !readNumber(w[k]["t"], t) || !readNumber(w[k]["x"], x) ||
          !readNumber(w[k]["y"], y)) {
        problems.push_back(wk + "t, x and y must be numbers" + at(w[k]));
        return false;
      }
      m.waypoints.push_back({t, core::Vec2(x, y)});
    }
  }
  return true;
}

/// A moving obstacle's numbers: a finite velocity; waypoint times finite, > 0 and increasing; positions finite.
void checkMotion(const core::ObstacleMotion& m, const std::string& name, std::vector<std::string>& problems) {
  if (!std::isfinite(m.velocity.x()) || !std::isfinite(m.velocity.y()))
    problems.push_back(name + ".velocity = [" + num(m.velocity.x()) + ", " + num(m.velocity.y()) +
                       "]: must be finite numbers (m/s)");
  double before = 0.0;
  for (std::size_t k = 0; k < m.waypoints.size(); ++k) {
    const core::ObstacleWaypoint& w = m.waypoints[k];
    const std::string wk = name + ".waypoints[" + std::to_string(k) + "]";
    if (!std::isfinite(w.t) || !std::isfinite(w.position.x()) || !std::isfinite(w.position.y()))
      problems.push_back(wk + ": t, x and y must be finite numbers");
    else if (!(w.t > before))
      problems.push_back(wk + ".t = " + num(w.t) + ": must be > " +
                         (k == 0 ? std::string("0 (x and y are the position at time 0)")
                                 : name + ".waypoints[" + std::to_string(k - 1) + "].t = " + num(before) +
                                       " (waypoint times increase)"));
    else if (std::abs(w.position.x()) > 1000.0 || std::abs(w.position.y()) > 1000.0)
      problems.push_back(wk + ": x and y must lie within +-1000 m");
    if (std::isfinite(w.t)) before = w.t;
  }
}

}  // namespace

std::uint64_t mixSeed(std::uint64_t z) { return core::mixSeed(z); }

ScenarioError::ScenarioError(const std::string& source, std::vector<std::string> problems)
    : std::runtime_error(config::problemsText(source, problems)), problems_(std::move(problems)) {}

namespace {

/// The goal switches: each goal a finite pose within range, clear of the obstacles by more than the robot's
/// radius and inside the arena; exactly one of `at` and `within`, each finite; `at` in [0, sim.timeout) and increasing along
/// the list; `within` ≥ pilot.stop_distance (the pilot stops there: a smaller one never fires). `first` is the
/// index of switches[0] in the file's `goals:` list (1 when the list holds the goal from the start too).
void checkSwitches(const Scenario& s, const core::Params& params, std::size_t first, std::vector<std::string>& problems) {
  double last_at = -std::numeric_limits<double>::infinity();
  std::string last_name;
  for (std::size_t i = 0; i < s.switches.size(); ++i) {
    const GoalSwitch& g = s.switches[i];
    const std::string name = "goals[" + std::to_string(first + i) + "]";
    if (!g.goal.isFinite()) {
      problems.push_back(name + ".pose: every value must be a finite number");
      continue;
    }
    if (std::abs(g.goal.x) > 1000.0 || std::abs(g.goal.y) > 1000.0)
      problems.push_back(name + ".pose: x and y must lie within +-1000 m");
    const bool has_at = !std::isnan(g.at), has_within = !std::isnan(g.within);
    if (has_at == has_within) problems.push_back(name + ": needs exactly one of 'at' (s) and 'within' (m)");
    if (has_at) {
      if (!std::isfinite(g.at) || g.at < 0.0)
        problems.push_back(name + ".at = " + num(g.at) + ": must be a finite time >= 0 s");
      else if (g.at >= params.sim.timeout)
        problems.push_back(name + ".at = " + num(g.at) + ": must be less than sim.timeout = " + num(params.sim.timeout) +
                           " s (the episode ends first, and the switch would never fire)");
      else if (g.at <= last_at)
        problems.push_back(name + ".at = " + num(g.at) + ": must be greater than " + last_name + ".at = " +
                           num(last_at) + " (switch times increase along the list)");
      else {
        last_at = g.at;
        last_name = name;
      }
    }
    if (has_within && !(std::isfinite(g.within) && g.within >= 0.0))
      problems.push_back(name + ".within = " + num(g.within) + ": must be a finite distance >= 0 m");
    else if (has_within && g.within < params.pilot.stop_distance)
      problems.push_back(name + ".within = " + num(g.within) + ": must be >= pilot.stop_distance = " +
                         num(params.pilot.stop_distance) + " (the pilot stops there and would never switch)");
    for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
      const auto& c = s.obstacles[k];
      if (!std::isfinite(c.radius)) continue;
      const double d = core::distanceToEdge(g.goal.position(), c);
      if (d <= params.robot.radius)
        problems.push_back(name + " is " + num(d) + " m from the edge of obstacles[" + std::to_string(k) +
                           "]; it must be more than robot.radius = " + num(params.robot.radius));
    }
    if (s.arena) {
      const Arena& a = *s.arena;
      if (!(g.goal.x >= a.xmin && g.goal.x <= a.xmax && g.goal.y >= a.ymin && g.goal.y <= a.ymax))
        problems.push_back(name + " lies outside the arena");
    }
  }
}

std::vector<std::string> checkScenarioAt(const Scenario& s, const core::Params& params, std::size_t first_switch);

}  // namespace

std::vector<std::string> checkScenario(const Scenario& s, const core::Params& params) {
  return checkScenarioAt(s, params, 0);
}

namespace {

std::vector<std::string> checkScenarioAt(const Scenario& s, const core::Params& params, std::size_t first_switch) {
  std::vector<std::string> problems;
  checkSwitches(s, params, first_switch, problems);
  if (!s.start.isFinite()) problems.push_back("start: every value must be a finite number");
  if (!s.goal.isFinite()) problems.push_back("goal: every value must be a finite number");
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const auto& c = s.obstacles[i];
    const std::string name = "obstacles[" + std::to_string(i) + "]";
    if (!std::isfinite(c.center.x()) || !std::isfinite(c.center.y()) || !std::isfinite(c.radius))
      problems.push_back(name + ": x, y and radius must be finite numbers");
    else if (!(c.radius > 0.0))
      problems.push_back(name + ".radius = " + num(c.radius) + ": must be > 0");
    if (i < s.motions.size()) checkMotion(s.motions[i], name, problems);
  }
  if (!s.motions.empty() && s.motions.size() != s.obstacles.size())
    problems.push_back("motions: " + std::to_string(s.motions.size()) + " for " + std::to_string(s.obstacles.size()) +
                       " obstacles; there must be one per obstacle (or none)");
  if (s.arena) {
    const Arena& a = *s.arena;
    if (!(std::isfinite(a.xmin) && std::isfinite(a.xmax) && std::isfinite(a.ymin) && std::isfinite(a.ymax)))
      problems.push_back("arena: bounds must be finite numbers");
    else if (!(a.xmin < a.xmax) || !(a.ymin < a.ymax))
      problems.push_back("arena: needs xmin < xmax and ymin < ymax");
  }
  if (!problems.empty()) return problems;
  // Physical ranges: a scene larger than a kilometre or an obstacle larger than 100 m is a typo (or a unit
  // mistake), and far out of the planner's and the renderer's working range.
  constexpr double kMaxCoordinate = 1000.0, kMaxRadius = 100.0;
  auto far = [&](double v) { return std::abs(v) > kMaxCoordinate; };
  if (far(s.start.x) || far(s.start.y)) problems.push_back("start: x and y must lie within +-1000 m");
  if (far(s.goal.x) || far(s.goal.y)) problems.push_back("goal: x and y must lie within +-1000 m");
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const auto& c = s.obstacles[i];
    const std::string name = "obstacles[" + std::to_string(i) + "]";
    if (far(c.center.x()) || far(c.center.y())) problems.push_back(name + ": x and y must lie within +-1000 m");
    if (c.radius > kMaxRadius) problems.push_back(name + ".radius = " + num(c.radius) + ": must be <= 100 m");
  }
  if (s.arena && (far(s.arena->xmin) || far(s.arena->xmax) || far(s.arena->ymin) || far(s.arena->ymax)))
    problems.push_back("arena: bounds must lie within +-1000 m");
  if (!problems.empty()) return problems;
  const double R = params.robot.radius;
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const auto& c = s.obstacles[i];
    const double ds = core::distanceToEdge(s.start.position(), c);
    if (ds <= R)
      problems.push_back("start is " + num(ds) + " m from the edge of obstacles[" + std::to_string(i) +
                         "]; it must be more than robot.radius = " + num(R) + " (the robot would start in contact)");
    const double dg = core::distanceToEdge(s.goal.position(), c);
    // A mover may pass the goal, for it leaves again; one that comes to rest (its last waypoint) must not rest on it.
    const bool moves = i < s.motions.size() && s.motions[i].moves();
    if (dg <= R && !moves)
      problems.push_back("goal is " + num(dg) + " m from the edge of obstacles[" + std::to_string(i) +
                         "]; it must be more than robot.radius = " + num(R));
    if (moves && !s.motions[i].waypoints.empty()) {
      const core::Circle rest{s.motions[i].waypoints.back().position, c.radius};
      const double dr = core::distanceToEdge(s.finalGoal().position(), rest);
      if (dr <= R)
        problems.push_back("obstacles[" + std::to_string(i) + "] comes to rest at its last waypoint " + num(dr) +
                           " m from the goal's edge; it must be more than robot.radius = " + num(R) +
                           " (the goal could never be reached)");
    }
  }
  if (s.arena) {
    const Arena& a = *s.arena;
    auto inside = [&](const core::Pose2& p) { return p.x >= a.xmin && p.x <= a.xmax && p.y >= a.ymin && p.y <= a.ymax; };
    if (!inside(s.start)) problems.push_back("start lies outside the arena");
    if (!inside(s.goal)) problems.push_back("goal lies outside the arena");
  }
  return problems;
}

}  // namespace

Scenario parseScenario(const std::string& text, const core::Params& params, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source, {std::string("not valid YAML: ") + e.what()});
  }
  if (!root.IsMap()) throw ScenarioError(source, {"the top level must be a map with start, goal and obstacles"});
  std::vector<std::string> problems;
  checkKeys(root, {"start", "goal", "goals", "obstacles", "arena"}, "", problems);
  Scenario s;
  s.source = source;
  readPose(root, "start", s.start, problems);
  if (root["goal"] || !root["goals"]) readPose(root, "goal", s.goal, problems);
  if (root["goals"]) readGoals(root, s, problems);
  const YAML::Node obs = root["obstacles"];
  if (!obs) {
    problems.push_back("missing key 'obstacles' (a list of {x, y, radius}; [] for none)");
  } else if (!obs.IsSequence()) {
    problems.push_back("obstacles: expected a list of {x, y, radius}" + at(obs));
  } else {
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const std::string where = "obstacles[" + std::to_string(i) + "]: ";
      const YAML::Node o = obs[i];
      if (!o.IsMap()) {
        problems.push_back(where + "expected {x, y, radius}" + at(o));
        continue;
      }
      checkKeys(o, {"x", "y", "radius", "velocity", "waypoints"}, where, problems);
      core::ObstacleMotion motion;
      if (!readMotion(o, where, motion, problems)) continue;
      double v[3];
      bool ok = true;
      const char* names[3] = {"x", "y", "radius"};
      for (int k = 0; k < 3; ++k) {
        if (!o[names[k]]) {
          problems.push_back(where + "missing key '" + names[k] + "'" + at(o));
          ok = false;
        } else if (!readNumber(o[names[k]], v[k])) {
          problems.push_back(where + names[k] + ": expected a number" + at(o[names[k]]));
          ok = false;
        }
      }
      if (ok) {
        s.obstacles.push_back({core::Vec2(v[0], v[1]), v[2]});
        s.motions.push_back(motion);
      }
    }
    if (!core::anyMoves(s.motions)) s.motions.clear();  // every obstacle static: the scenario of old
  }
  if (const YAML::Node a = root["arena"]) {
    if (!a.IsMap()) {
      problems.push_back("arena: expected {xmin, xmax, ymin, ymax}" + at(a));
    } else {
      checkKeys(a, {"xmin", "xmax", "ymin", "ymax"}, "arena: ", problems);
      Arena arena;
      double* fields[4] = {&arena.xmin, &arena.xmax, &arena.ymin, &arena.ymax};
      const char* names[4] = {"xmin", "xmax", "ymin", "ymax"};
      bool ok = true;
      for (int k = 0; k < 4; ++k) {
        if (!a[names[k]] || !readNumber(a[names[k]], *fields[k])) {
          problems.push_back(std::string("arena: '") + names[k] + "' must be a number" + at(a));
          ok = false;
        }
      }
      if (ok) s.arena = arena;
    }
  }
  if (problems.empty()) problems = checkScenarioAt(s, params, root["goal"] ? 0 : 1);
  if (!problems.empty()) throw ScenarioError(source, problems);
  return s;
}

Scenario loadScenario(const std::string& path, const core::Params& params) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path, {"cannot open the file (does it exist and is it readable?)"});
  std::stringstream ss;
  ss << in.rdbuf();
  return parseScenario(ss.str(), params, path);
}

std::string dumpScenario(const Scenario& s) {
  std::ostringstream os;
  os.precision(17);
  os << "# " << s.source << "\n";
  os << "start: [" << s.start.x << ", " << s.start.y << ", " << s.start.theta << "]\n";
  os << "goal: [" << s.goal.x << ", " << s.goal.y << ", " << s.goal.theta << "]\n";
  if (!s.switches.empty()) os << "goals:\n";
  for (const GoalSwitch& g : s.switches) {
    os << "  - {pose: ";
    dumpPose(os, g.goal);
    if (g.timed()) os << ", at: " << g.at << "}\n";
    else os << ", within: " << g.within << "}\n";
  }
  os << "obstacles:" << (s.obstacles.empty() ? " []" : "") << "\n";
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const core::Circle& c = s.obstacles[i];
    os << "  - {x: " << c.center.x() << ", y: " << c.center.y() << ", radius: " << c.radius;
    if (i < s.motions.size() && !s.motions[i].waypoints.empty()) {
      os << ", waypoints: [";
      for (std::size_t k = 0; k < s.motions[i].waypoints.size(); ++k) {
        const core::ObstacleWaypoint& w = s.motions[i].waypoints[k];
        os << (k ? ", " : "") << "{t: " << w.t << ", x: " << w.position.x() << ", y: " << w.position.y() << "}";
      }
      os << "]";
    } else if (i < s.motions.size() && s.motions[i].moves()) {
      os << ", velocity: [" << s.motions[i].velocity.x() << ", " << s.motions[i].velocity.y() << "]";
    }
    os << "}\n";
  }
  if (s.arena)
    os << "arena: {xmin: " << s.arena->xmin << ", xmax: " << s.arena->xmax << ", ymin: " << s.arena->ymin
       << ", ymax: " << s.arena->ymax << "}\n";
  return os.str();
}

Arena protocolArena(const core::ProtocolParams& p) {
  return {-0.5 * p.arena_width, 0.5 * p.arena_width, -0.5 * p.arena_height, 0.5 * p.arena_height};
}

namespace {

/// The random protocol's goal switch (protocol.goal_switch_*), from a stream of its own so the scene is the one
/// drawn without it: with goal_switch_probability, one switch at U[min_time, max_time] to the start (facing
/// back) or to a free point of the arena, drawn as the goal is, at least goal_switch_min_distance from it.
void drawGoalSwitch(std::uint64_t seed, const core::Params& params, Scenario& s) {
  const core::ProtocolParams& opt = params.protocol;
  if (!(opt.goal_switch_probability > 0.0)) return;
  core::Random rng(core::mixSeed(seed ^ 0x6f616c73u));
  if (!(rng.uniform(0.0, 1.0) < opt.goal_switch_probability)) return;
  GoalSwitch sw;
  sw.at = rng.uniform(opt.goal_switch_min_time, opt.goal_switch_max_time);
  if (opt.goal_switch_target == core::GoalSwitchTarget::Start) {
    sw.goal = {s.start.x, s.start.y, core::wrapAngle(s.start.theta + core::kPi)};
    s.switches.push_back(sw);
    return;
  }
  const Arena& a = *s.arena;
  const double R = params.robot.radius, clearance = params.guidance.lambda_a;
  for (int attempt = 0; attempt < 10000; ++attempt) {
    sw.goal = {rng.uniform(a.xmin + R, a.xmax - R), rng.uniform(a.ymin + R, a.ymax - R), rng.uniform(-core::kPi, core::kPi)};
    bool ok = (sw.goal.position() - s.goal.position()).norm() >= opt.goal_switch_min_distance;
    for (const auto& c : s.obstacles) ok = ok && core::distanceToEdge(sw.goal.position(), c) >= clearance;
    if (ok) {
      s.switches.push_back(sw);
      return;
    }
  }
  throw ScenarioError(s.source, {"could not place a switched goal protocol.goal_switch_min_distance = " +
                                 num(opt.goal_switch_min_distance) + " m from the goal; lower it or enlarge the arena"});
}

/// protocol.movers people crossing the start-goal line: each crosses it at a point U[0.3, 0.7] of the way,
/// perpendicular to it from either side (even draw), at protocol.mover_speed, timed to be there when a robot at
/// pilot.speed would be, ± U(0.5 s). Drawn from a stream of their own, so the static scene is the one without them.
void addMovers(Scenario& s, std::uint64_t seed, const core::Params& params) {
  const core::ProtocolParams& opt = params.protocol;
  if (opt.movers <= 0) return;
  core::Random rng(core::mixSeed(seed ^ 0x6d6f76657273ULL));  // "movers"
  const core::Vec2 a = s.start.position(), d = s.goal.position() - a;
  const double length = d.norm();
  const core::Vec2 across(-d.y() / length, d.x() / length);
  s.motions.assign(s.obstacles.size(), core::ObstacleMotion{});
  for (int i = 0; i < opt.movers; ++i) {
    const double along = rng.uniform(0.3, 0.7);
    const double side = rng.uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0;
    const double t_cross = std::max(0.0, along * length / params.pilot.speed + rng.uniform(-0.5, 0.5));
    core::ObstacleMotion m;
    m.velocity = across * (side * opt.mover_speed);
    s.obstacles.push_back({a + d * along - m.velocity * t_cross, opt.mover_radius});
    s.motions.push_back(m);
  }
  if (!core::anyMoves(s.motions)) s.motions.clear();  // mover_speed 0: they stand on the line
}

}  // namespace

Scenario randomScenario(std::uint64_t seed, const core::Params& params) {
  core::Random rng(seed);
  auto u = [&rng](double lo, double hi) { return rng.uniform(lo, hi); };
  const core::ProtocolParams& opt = params.protocol;
  const Arena a = protocolArena(opt);
  const double R = params.robot.radius;
  const double clearance = params.guidance.lambda_a;  // paper: start and goal at least λ_a from any obstacle
  for (int attempt = 0; attempt < 100000; ++attempt) {
    Scenario s;
    s.arena = a;
    s.source = "random seed " + std::to_string(seed);
    s.protocol = core::protocolName(opt);
    // Start and goal first, inside the arena by the robot radius and far enough apart.
    s.start = {u(a.xmin + R, a.xmax - R), u(a.ymin + R, a.ymax - R), 0.0};
    s.goal = {u(a.xmin + R, a.xmax - R), u(a.ymin + R, a.ymax - R), u(-core::kPi, core::kPi)};
    const core::Vec2 d = s.goal.position() - s.start.position();
    if (d.norm() < opt.min_start_goal) continue;
    s.start.theta = core::wrapAngle(std::atan2(d.y(), d.x()) + u(-opt.start_heading_spread, opt.start_heading_spread));
    // Obstacles: rejection-sample non-overlapping circles inside the arena.
    int tries = 0;
    while (static_cast<int>(s.obstacles.size()) < opt.obstacles && tries++ < 1000) {
      const double r = u(opt.min_radius, opt.max_radius);
      const core::Circle c{core::Vec2(u(a.xmin + r, a.xmax - r), u(a.ymin + r, a.ymax - r)), r};
      bool ok = core::distanceToEdge(s.start.position(), c) >= clearance &&
                core::distanceToEdge(s.goal.position(), c) >= clearance;
      for (const auto& o : s.obstacles) ok = ok && (c.center - o.center).norm() >= c.radius + o.radius;
      if (ok) s.obstacles.push_back(c);
    }
    if (static_cast<int>(s.obstacles.size()) == opt.obstacles) {
      drawGoalSwitch(seed, params, s);
      addMovers(s, seed, params);
      return s;
    }
  }
  throw ScenarioError("random seed " + std::to_string(seed),
                      {"could not place " + std::to_string(opt.obstacles) + " obstacles with radii up to " +
                       num(opt.max_radius) + " m in the " + num(opt.arena_width) + " m x " + num(opt.arena_height) +
                       " m arena; enlarge protocol.arena_width/arena_height or lower protocol.obstacles"});
}

}  // namespace conav::io
