#include "conav/core/params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "conav/core/number_format.hpp"

namespace conav::core {

#define CONAV_REAL(group, name, unit, desc)                                                          \
  ParamInfo {                                                                                       \
    #group "." #name, unit, desc, ParamKind::Real, [](const Params& p) { return p.group.name; },    \
        [](Params& p, double v) { p.group.name = v; }, {}                                           \
  }
#define CONAV_INT(group, name, unit, desc)                                                          \
  ParamInfo {                                                                                       \
    #group "." #name, unit, desc, ParamKind::Integer,                                               \
        [](const Params& p) { return static_cast<double>(p.group.name); },                          \
        [](Params& p, double v) { p.group.name = static_cast<int>(v); }, {}                         \
  }
// An enum class field whose values are 0..n-1, named in that order.
#define CONAV_CHOICE(group, name, desc, ...)                                                        \
  ParamInfo {                                                                                       \
    #group "." #name, "-", desc, ParamKind::Choice,                                                 \
        [](const Params& p) { return static_cast<double>(static_cast<int>(p.group.name)); },       \
        [](Params& p, double v) { p.group.name = static_cast<decltype(p.group.name)>(static_cast<int>(v)); }, \
        { __VA_ARGS__ }                                                                             \
  }

namespace {

/// The method's sections: the control law through the stylus.
std::vector<ParamInfo> methodParams() {
  return {
      CONAV_REAL(control_law, k_phi, "-", "eq. 5 / control law weight of phi"),
      CONAV_REAL(control_law, k_delta, "-", "eq. 5 / control law weight of delta"),
      CONAV_REAL(control_law, beta, "-", "speed reduction with curvature"),
      CONAV_REAL(control_law, lambda, "-", "speed reduction exponent"),
      CONAV_REAL(robot, radius, "m", "robot footprint radius R"),
      CONAV_REAL(robot, v_max, "m/s", "maximum linear speed"),
      CONAV_REAL(robot, a_max, "m/s^2", "maximum linear acceleration"),
      CONAV_REAL(robot, w_max, "rad/s", "maximum angular speed"),
      CONAV_REAL(guidance, k, "-", "total force gain (eq. 2)"),
      CONAV_REAL(guidance, lambda_a, "m", "collision force activation distance (eq. 6)"),
      CONAV_REAL(guidance, c_min, "m", "obstacle force dead band (eq. 7)"),
      CONAV_REAL(guidance, c_max, "m", "obstacle force saturation distance (eq. 7)"),
      CONAV_REAL(guidance, c_act, "m", "obstacle force cut-off distance (eq. 7)"),
      CONAV_REAL(guidance, detection_radius, "m", "obstacle detection radius d"),
      CONAV_REAL(guidance, angular_gain, "-", "gain of f_w = F.n"),
      CONAV_REAL(guidance, path_irrelevance, "m", "path end farther than this from q_g is irrelevant"),
      CONAV_CHOICE(guidance, fc_reference, "what f_c's distance is measured from (eq. 6)", "nearest", "stopping_point"),
      CONAV_REAL(guidance, fc_lead_time, "s", "stopping_point: reaction allowance t_lead in lambda_c"),
      CONAV_REAL(guidance, fc_merge_gap, "m", "f_c treats obstacles closer than this as their convex hull"),
      CONAV_REAL(guidance, fc_merge_channel, "m", "... and closer than this unless the path passes between them"),
      CONAV_CHOICE(guidance, fc_combine, "f_c from one obstacle (eq. 6) or the clipped sum over all", "single", "sum"),
      CONAV_CHOICE(guidance, fc_point, "where f_c measures from: the centre, or 1/angular_gain ahead", "centre",
                   "lookahead"),
      CONAV_REAL(guidance, fc_tangential, "-", "f_c's tangential share at a standstill (0 at v_max)"),
      CONAV_CHOICE(guidance, fc_sum_floor, "sum: at least eq. 6 of the nearest edge along its direction", "off",
                   "nearest"),
      CONAV_CHOICE(guidance, path_comparison, "Alg. 2: the length of P and P_new still ahead, or the whole (paper)",
                   "remaining", "total"),
      CONAV_CHOICE(guidance, new_path_offer, "Alg. 2: P_new offered on its tick only, or until taken/superseded (paper)",
                   "once", "until_taken"),
      CONAV_REAL(planner, lambda_sf_obs, "m", "obstacle inflation for planning (Remark 1)"),
      CONAV_REAL(planner, epsilon, "m", "search box margin (Alg. 1)"),
      CONAV_REAL(planner, psi, "rad", "search heading half-window (Alg. 1)"),
      CONAV_REAL(planner, goal_extension_step, "s", "t_ahead increment Delta (Alg. 1)"),
      CONAV_REAL(planner, max_t_ahead, "s", "largest extended look-ahead"),
      CONAV_INT(planner, iterations, "-", "RRT* iterations per plan (deterministic)"),
      CONAV_REAL(planner, time_budget, "s", "wall-clock budget per plan (real time)"),
      CONAV_REAL(planner, optimality_gap, "-", "stop once a path is this close to the straight-line bound"),
      CONAV_INT(planner, refine_iterations, "-", "iterations after the first solution before a plan stops (0: all)"),
      CONAV_REAL(planner, goal_bias, "-", "probability of sampling the goal"),
      CONAV_REAL(planner, goal_tolerance, "m", "goal region radius"),
      CONAV_REAL(planner, goal_heading_tolerance, "rad", "goal region heading half-width"),
      CONAV_REAL(planner, max_edge_length, "m", "longest steering rollout"),
      CONAV_REAL(planner, rollout_step, "m", "rollout integration and check step"),
      CONAV_REAL(planner, near_radius, "-", "eq. 5 radius of the neighbour sets"),
      CONAV_REAL(planner, max_curvature, "1/m", "curvature limit of rollouts"),
      CONAV_CHOICE(planner, search_area, "search area: the box of Alg. 1, or it grown to cover the obstacles it meets",
                   "box", "cover"),
      CONAV_CHOICE(planner, edge_cost, "NH-RRT* edge cost: rollout arc length, or eq. 5 (paper)", "arc_length", "eq5"),
      CONAV_CHOICE(planner, direct_first, "try the direct control-law rollout to q_g before sampling (paper: off)",
                   "off", "on"),
      CONAV_CHOICE(planner, start_relaxation, "near q_r, grow an obstacle whose band holds q_r only to q_r (paper: off)",
                   "off", "on"),
      CONAV_CHOICE(planner, goal_extension_test, "extend q_g while it is within lambda_sf_obs of an obstacle, or inside "
                   "one (paper)", "inflated", "obstacle"),
      CONAV_CHOICE(planner, infeasibility_check, "prove no path before sampling when the goal region is walled off "
                   "in the search area (paper: off)", "off", "on"),
      CONAV_CHOICE(planner, warm_start, "start each plan from the path being followed, re-rolled from q_r and "
                   "checked (paper: off)", "off", "on"),
      CONAV_REAL(planner, goal_connect_radius, "m", "NH-RRT* goal connection only from nodes this close to q_g "
                 "(0: from every node)"),
      CONAV_CHOICE(planner, fast_trig, "NH-RRT* rollouts and eq. 5 with inline inverse tangents within an ulp of "
                   "libm's (off: libm's)", "off", "on"),
      CONAV_REAL(planner, law_step, "m", "NH-RRT* rollouts hold the control law's curvature for this arc length, "
                 "checked every rollout_step (0: the law at every step)"),
      CONAV_REAL(pilot, speed, "m/s", "pilot cruise speed v_u"),
      CONAV_REAL(pilot, kp, "1/s", "pilot heading proportional gain"),
      CONAV_REAL(pilot, kd, "-", "pilot heading derivative gain"),
      CONAV_REAL(pilot, max_turn_rate, "rad/s", "pilot turn rate limit"),
      CONAV_REAL(pilot, stop_distance, "m", "pilot stops this close to the goal"),
      CONAV_REAL(stylus, v_at_limit, "m/s", "v at full forward stylus travel"),
      CONAV_REAL(stylus, w_at_limit, "rad/s", "omega at full left stylus travel"),
      CONAV_REAL(stylus, force_scale, "N", "stylus force for a full-travel command"),
      CONAV_REAL(stylus, hand_stiffness, "N/m", "hand stiffness holding the stylus"),
      CONAV_REAL(stylus, hand_damping, "N s/m", "hand damping"),
      CONAV_REAL(stylus, reaction_delay, "s", "hand reaction delay"),
      CONAV_REAL(stylus, force_gain, "-", "the hand follows this multiple of the felt force (1: Assumption 3)"),
      CONAV_REAL(stylus, intent_noise_v, "m/s", "std dev of the noise on the intended v"),
      CONAV_REAL(stylus, intent_noise_w, "rad/s", "std dev of the noise on the intended omega"),
      CONAV_REAL(stylus, intent_noise_tau, "s", "correlation time of the intent noise"),
  };
}

/// The stylus hand's operator models (docs/operators.md), after the stylus keys they extend.
std::vector<ParamInfo> operatorModelParams() {
  return {
      CONAV_CHOICE(stylus, preset, "an operator archetype that fixes the operator-model keys (none: as set)", "none",
                   "expert", "novice", "distracted", "adversarial"),
      CONAV_CHOICE(stylus, reaction, "reaction time: reaction_delay, or ex-Gaussian draws per trial and event", "fixed",
                   "ex_gaussian"),
      CONAV_REAL(stylus, reaction_mu, "s", "ex-Gaussian reaction time: mean of the Gaussian part"),
      CONAV_REAL(stylus, reaction_sigma, "s", "ex-Gaussian reaction time: std dev of the Gaussian part"),
      CONAV_REAL(stylus, reaction_tau, "s", "ex-Gaussian reaction time: mean of the exponential part"),
      CONAV_REAL(stylus, intermittent_min, "s", "intermittent control: shortest interval between re-plans (0: continuous)"),
      CONAV_REAL(stylus, intermittent_max, "s", "intermittent control: longest interval between re-plans"),
      CONAV_REAL(stylus, motor_noise, "-", "signal-dependent motor noise: std dev per unit of the aimed command"),
      CONAV_REAL(stylus, hand_stiffness_min, "N/m", "hand stiffness drawn per trial: lower bound"),
      CONAV_REAL(stylus, hand_stiffness_max, "N/m", "hand stiffness drawn per trial: upper bound (0: hand_stiffness)"),
      CONAV_REAL(stylus, hand_damping_min, "N s/m", "hand damping drawn per trial: lower bound"),
      CONAV_REAL(stylus, hand_damping_max, "N s/m", "hand damping drawn per trial: upper bound (0: hand_damping)"),
      CONAV_REAL(stylus, adversary_rate, "1/s", "adversarial excursions toward the nearest obstacle per second"),
      CONAV_REAL(stylus, adversary_duration, "s", "length of each adversarial excursion"),
  };
}

/// The simulation, supervisor, metrics, latency and protocol sections.
std::vector<ParamInfo> runParams() {
  return {
      CONAV_REAL(sim, dt, "s", "physics and force-loop step"),
      CONAV_REAL(sim, timeout, "s", "episode time limit"),
      CONAV_REAL(sim, replan_period, "s", "planning period (deterministic schedule; event: how often triggers are checked)"),
      CONAV_CHOICE(sim, replan, "plan on every period (paper) or on a period only when a trigger holds", "periodic",
                   "event"),
      CONAV_REAL(sim, replan_max_period, "s", "event: plan at least this often"),
      CONAV_REAL(sim, replan_goal_shift, "m", "event: plan once q_g (eq. 4) moved this far since the last plan"),
      CONAV_CHOICE(sim, integrator, "MuJoCo plant integrator", "implicit", "euler"),
      CONAV_CHOICE(supervisor, mode, "supervisory speed limit near obstacles (paper: off)", "off", "speed_limit"),
      CONAV_REAL(supervisor, stop_distance, "m", "distance to an obstacle edge the speed limit defends"),
      CONAV_REAL(supervisor, rate, "1/s", "closing speed allowed per metre above stop_distance"),
      CONAV_CHOICE(supervisor, feedback, "the correction felt on the device (paper: none)", "none", "felt"),
      CONAV_REAL(supervisor, feedback_gain, "-", "K_F of F = K_F (u_exec - u_h) with feedback: felt"),
      CONAV_CHOICE(supervisor, inside, "inside stop_distance: drive away (retreat) or only forbid closing (hold)",
                   "retreat", "hold"),
      CONAV_REAL(metrics, heading_tolerance, "rad", "intent latency: heading within this of the goal's bearing"),
      CONAV_REAL(metrics, continuous_force, "N", "the device's continuous force limit (Geomagic Touch: 0.88)"),
      CONAV_REAL(metrics, stylus_travel, "m", "stylus travel of a full-travel command (work, conflict)"),
      CONAV_REAL(latency, plan_min, "s", "planning latency: L drawn uniform in [plan_min, plan_max] (0: none)"),
      CONAV_REAL(latency, plan_max, "s", "planning latency: upper end of L"),
      CONAV_REAL(latency, force_rate, "Hz", "Algorithm 2's rate, held between updates (0: every step)"),
      CONAV_REAL(latency, pose_delay, "s", "age of the pose the guidance and the planner see"),
      CONAV_REAL(latency, pose_rate, "Hz", "pose measurement rate (0: every step)"),
      CONAV_REAL(latency, pose_noise, "m", "std dev of the measured position per axis"),
      CONAV_REAL(latency, pose_noise_theta, "rad", "std dev of the measured heading"),
      CONAV_REAL(latency, pose_dropout, "-", "probability that a pose measurement is lost"),
      CONAV_REAL(latency, velocity_tau, "s", "low-pass time constant of the velocity estimated from measured poses"),
      CONAV_REAL(latency, command_delay, "s", "age of the command the plant executes"),
      CONAV_REAL(latency, command_rate, "Hz", "command rate, held between (0: every step)"),
      CONAV_REAL(protocol, arena_width, "m", "random scenes: arena x extent, centred"),
      CONAV_REAL(protocol, arena_height, "m", "random scenes: arena y extent, centred"),
      CONAV_INT(protocol, obstacles, "-", "random scenes: number of non-overlapping circles"),
      CONAV_REAL(protocol, min_radius, "m", "random scenes: smallest obstacle radius"),
      CONAV_REAL(protocol, max_radius, "m", "random scenes: largest obstacle radius"),
      CONAV_REAL(protocol, min_start_goal, "m", "random scenes: least start-goal distance"),
      CONAV_REAL(protocol, start_heading_spread, "rad", "random scenes: start heading spread about the goal bearing"),
      CONAV_REAL(protocol, goal_switch_probability, "-", "random scenes: probability that the person switches goal once"),
      CONAV_REAL(protocol, goal_switch_min_time, "s", "random scenes: earliest goal switch (episode time)"),
      CONAV_REAL(protocol, goal_switch_max_time, "s", "random scenes: latest goal switch"),
      CONAV_CHOICE(protocol, goal_switch_target, "random scenes: the new goal, a free point or the start", "arena",
                   "start"),
      CONAV_REAL(protocol, goal_switch_min_distance, "m", "random scenes: arena: new goal at least this far from the goal"),
      CONAV_INT(protocol, movers, "-", "random scenes: obstacles that cross the start-goal line (0: none)"),
      CONAV_REAL(protocol, mover_speed, "m/s", "random scenes: the movers' speed"),
      CONAV_REAL(protocol, mover_radius, "m", "random scenes: the movers' radius"),
  };
}

/// The robot profile: the physical figures the MuJoCo plant builds its robot from.
std::vector<ParamInfo> profileParams() {
  return {
      CONAV_REAL(profile, chassis_mass, "kg", "robot profile: chassis mass (all but the wheels and caster)"),
      CONAV_REAL(profile, chassis_length, "m", "robot profile: chassis box x extent (its mass distribution)"),
      CONAV_REAL(profile, chassis_width, "m", "robot profile: chassis box y extent"),
      CONAV_REAL(profile, chassis_height, "m", "robot profile: chassis box z extent"),
      CONAV_REAL(profile, chassis_x, "m", "robot profile: chassis box centre ahead of the wheel axle"),
      CONAV_REAL(profile, chassis_z, "m", "robot profile: chassis box centre above the wheel axle"),
      CONAV_REAL(profile, wheel_radius, "m", "robot profile: drive wheel radius r"),
      CONAV_REAL(profile, track, "m", "robot profile: distance between the wheels' centre planes b"),
      CONAV_REAL(profile, wheel_mass, "kg", "robot profile: mass of each drive wheel"),
      CONAV_REAL(profile, wheel_armature, "kg m^2", "robot profile: motor and gearbox inertia reflected to the wheel"),
      CONAV_REAL(profile, tyre_friction, "-", "robot profile: tyre-floor sliding friction"),
      CONAV_REAL(profile, caster_radius, "m", "robot profile: caster ball radius"),
      CONAV_REAL(profile, caster_x, "m", "robot profile: caster centre ahead of the wheel axle"),
      CONAV_REAL(profile, caster_mass, "kg", "robot profile: caster mass"),
      CONAV_REAL(profile, caster_friction, "-", "robot profile: caster-floor sliding friction (0: free-rolling ball)"),
      CONAV_REAL(profile, no_load_speed, "rad/s", "robot profile: wheel no-load speed at the pack's voltage"),
      CONAV_REAL(profile, stall_torque, "N m", "robot profile: wheel stall torque at the pack's voltage"),
      CONAV_REAL(profile, servo_kv, "N m s/rad", "robot profile: wheel velocity servo gain (MuJoCo kv)"),
      CONAV_REAL(profile, command_rate, "Hz", "robot profile: rate the drive takes wheel commands, held between"),
      CONAV_REAL(profile, braking, "m/s^2", "robot profile: the robot's own deceleration limit"),
  };
}

/// The literature's laws as conditions.
std::vector<ParamInfo> assistParams() {
  return {
      CONAV_REAL(assist, cbf_alpha, "1/s", "cbf: alpha of the barrier condition hdot >= -alpha h"),
      CONAV_REAL(assist, cbf_lookahead, "m", "cbf: the look-ahead point's distance ahead of the axle"),
      CONAV_REAL(assist, cbf_margin, "m", "cbf: distance h keeps beyond the footprint R + lookahead"),
      CONAV_REAL(assist, cbf_k_f, "-", "cbf: force gain K_F of F = K_F (u* - u_h)"),
      CONAV_REAL(assist, risk_t_lookahead, "s", "risk-field: look-ahead time t_la of d_la = v t_la"),
      CONAV_REAL(assist, risk_a_max, "m/s^2", "risk-field: deceleration of the braking distance v^2/(2 a_max)"),
      CONAV_REAL(assist, risk_d_min, "m", "risk-field: the field's reach at a standstill"),
      CONAV_REAL(assist, risk_f_max, "-", "risk-field: force at risk 1 (command units)"),
      CONAV_REAL(assist, blend_k, "-", "blend: force gain K of F = K (u - u_h)"),
      CONAV_REAL(assist, blend_alpha_max, "-", "blend: arbitration alpha at full confidence"),
      CONAV_REAL(assist, blend_c_low, "-", "blend: confidence at and below which alpha = 0"),
      CONAV_REAL(assist, blend_c_high, "-", "blend: confidence at and above which alpha = alpha_max"),
      CONAV_REAL(assist, blend_lookahead, "m", "blend: u_robot steers toward P this far ahead along it"),
  };
}

}  // namespace

const std::vector<ParamInfo>& paramTable() {
  static const std::vector<ParamInfo> table = [] {
    std::vector<ParamInfo> t = methodParams();
    for (auto&& part : {operatorModelParams(), runParams(), profileParams(), assistParams()})
      t.insert(t.end(), part.begin(), part.end());
    return t;
  }();
  return table;
}

#undef CONAV_REAL
#undef CONAV_INT
#undef CONAV_CHOICE

const ParamInfo* findParam(const std::string& key) {
  for (const auto& info : paramTable())
    if (key == info.key) return &info;
  return nullptr;
}

double paramValue(const Params& params, const ParamInfo& info) { return info.get(params); }

std::string paramText(const Params& params, const ParamInfo& info) {
  const double v = info.get(params);
  if (info.kind == ParamKind::Choice) {
    const auto i = static_cast<std::size_t>(v);
    return v >= 0.0 && i < info.choices.size() ? info.choices[i] : std::to_string(static_cast<long long>(v));
  }
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

ProtocolParams protocolPreset(const std::string& name) {
  ProtocolParams p;  // paper (Section VI-A)
  if (name == "paper") return p;
  if (name == "wide") {
    p.arena_width = 6.0;
    p.arena_height = 6.0;
    p.max_radius = 1.0;
    return p;
  }
  std::string list;
  for (const auto& n : protocolNames()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown protocol '" + name + "' (expected one of: " + list + ")");
}

const std::vector<std::string>& protocolNames() {
  static const std::vector<std::string> names{"paper", "wide"};
  return names;
}

std::string protocolName(const ProtocolParams& p) {
  for (const auto& name : protocolNames()) {
    const ProtocolParams q = protocolPreset(name);
    if (p.arena_width == q.arena_width && p.arena_height == q.arena_height && p.obstacles == q.obstacles &&
        p.min_radius == q.min_radius && p.max_radius == q.max_radius && p.min_start_goal == q.min_start_goal &&
        p.start_heading_spread == q.start_heading_spread && p.goal_switch_probability == q.goal_switch_probability &&
        (p.goal_switch_probability == 0.0 ||
         (p.goal_switch_min_time == q.goal_switch_min_time && p.goal_switch_max_time == q.goal_switch_max_time &&
          p.goal_switch_target == q.goal_switch_target && p.goal_switch_min_distance == q.goal_switch_min_distance)) &&
        p.movers == q.movers && (p.movers == 0 || (p.mover_speed == q.mover_speed && p.mover_radius == q.mover_radius)))
      return name;
  }
  return "custom";
}

const std::vector<std::string>& operatorPresetNames() {
  static const std::vector<std::string> names{"none", "expert", "novice", "distracted", "adversarial"};
  return names;
}

namespace {

/// The keys a preset fixes (resolveOperatorPreset); with a preset set, each must keep its default.
const char* const kPresetKeys[] = {
    "stylus.reaction",          "stylus.reaction_mu",         "stylus.reaction_sigma",     "stylus.reaction_tau",
    "stylus.intermittent_min",  "stylus.intermittent_max",    "stylus.motor_noise",        "stylus.hand_stiffness_min",
    "stylus.hand_stiffness_max", "stylus.hand_damping_min",   "stylus.hand_damping_max",   "stylus.adversary_rate",
    "stylus.adversary_duration", "stylus.intent_noise_v",     "stylus.intent_noise_w"};

/// One archetype's operator-model values (docs/operators.md gives each number's source or reason).
StylusParams presetModel(OperatorPreset preset) {
  StylusParams m;
  m.reaction = ReactionModel::ExGaussian;
  // A firm to a light stylus grip: K_h in [1000, 3000] N/m about the paper hand's 2000, B_h near critical damping
  // of the 45 g tip at both ends (2 sqrt(K m)); stiffness and damping rise together with grip force.
  m.hand_stiffness_min = 1000.0;
  m.hand_stiffness_max = 3000.0;
  m.hand_damping_min = 13.4;
  m.hand_damping_max = 23.2;
  switch (preset) {
    case OperatorPreset::None: return StylusParams{};
    case OperatorPreset::Expert:
    case OperatorPreset::Adversarial:
      m.reaction_mu = 0.20, m.reaction_sigma = 0.03, m.reaction_tau = 0.08;
      m.intermittent_min = 0.26, m.intermittent_max = 0.31;  // the intervals identified in pursuit tracking
      m.motor_noise = 0.05;
      if (preset == OperatorPreset::Adversarial) m.adversary_rate = 0.2, m.adversary_duration = 1.0;
      return m;
    case OperatorPreset::Novice:
      m.reaction_mu = 0.25, m.reaction_sigma = 0.05, m.reaction_tau = 0.15;
      m.intermittent_min = 0.30, m.intermittent_max = 0.40;  // about the 0.35 s refractory period of 1st-order tracking
      m.motor_noise = 0.15;
      m.intent_noise_v = 0.1, m.intent_noise_w = 0.5;
      return m;
    case OperatorPreset::Distracted:
      m.reaction_mu = 0.22, m.reaction_sigma = 0.04, m.reaction_tau = 0.35;  // lapses lengthen the exponential tail
      m.intermittent_min = 0.30, m.intermittent_max = 0.55;
      m.motor_noise = 0.10;
      m.intent_noise_v = 0.05, m.intent_noise_w = 0.3;
      return m;
  }
  return m;
}

}  // namespace

StylusParams resolveOperatorPreset(const StylusParams& stylus) {
  if (stylus.preset == OperatorPreset::None) return stylus;
  Params from, to;
  from.stylus = presetModel(stylus.preset);
  to.stylus = stylus;
  for (const char* key : kPresetKeys) {
    const ParamInfo& info = *findParam(key);
    info.set(to, info.get(from));
  }
  return to.stylus;
}

std::string ParamError::message() const {
  std::ostringstream os;
  os.precision(6);
  os << key << " = " << value << ": " << rule;
  return os.str();
}

double forceComponentBound(double lambda_a) { return std::exp(lambda_a) - 1.0; }
double totalForceBound(const GuidanceParams& g) { return 2.0 * g.k * forceComponentBound(g.lambda_a); }
double proposition3Bound(double lambda_a, double k, double v_u) {
  return lambda_a - std::log((v_u + k) / k);
}
double proposition3MinGain(double lambda_a, double v_u) { return v_u / forceComponentBound(lambda_a); }

namespace {

std::string num(double v) { return formatNumber(v, NumberFormat::General6); }

class Checker {
 public:
  Checker(const Params& p, std::vector<ParamError>& out) : p_(p), out_(out) {}
  double v(const char* key) const { return paramValue(p_, *findParam(key)); }
  void fail(const char* key, const std::string& rule) { out_.push_back({key, v(key), rule}); }
  void positive(const char* key) {
    if (!(v(key) > 0.0)) fail(key, "must be > 0");
  }
  void nonNegative(const char* key) {
    if (!(v(key) >= 0.0)) fail(key, "must be >= 0");
  }

 private:
  const Params& p_;
  std::vector<ParamError>& out_;
};

/// Every value is a finite number; reports each that is not and returns whether all are.
bool checkFinite(const Params& p, Checker& c) {
  bool all_finite = true;
  for (const auto& info : paramTable()) {
    if (!std::isfinite(paramValue(p, info))) {
      c.fail(info.key, "must be a finite number");
      all_finite = false;
    }
  }
  return all_finite;
}

/// Each value within the physical range of its unit.
void checkRanges(const Params& p, Checker& c) {
  // Physical ranges by unit: far outside them a value is a typo or a unit mistake (mm for m, ms for s).
  struct Range {
    const char* unit;
    double max;
    const char* why;
  };
  static const Range kRanges[] = {
      {"m", 1000.0, "1 km"},          {"s", 86400.0, "a day"},         {"m/s", 100.0, "100 m/s"},
      {"m/s^2", 1000.0, "1000 m/s^2"}, {"rad/s", 1000.0, "1000 rad/s"}, {"rad", 2.0 * kPi, "a full turn"},
      {"1/m", 1.0e4, "a 0.1 mm radius"}, {"1/s", 1.0e4, "1e4 per second"}, {"N", 1000.0, "1 kN"},
      {"N/m", 1.0e7, "1e7 N/m"},       {"N s/m", 1.0e5, "1e5 N s/m"},   {"-", 1.0e6, "1e6"}};
  for (const auto& info : paramTable()) {
    if (info.kind == ParamKind::Choice) continue;
    for (const Range& r : kRanges)
      if (std::string(info.unit) == r.unit && std::abs(paramValue(p, info)) > r.max)
        c.fail(info.key, "must be within +-" + num(r.max) + " " + r.unit + " (" + r.why +
                             "; a larger value is out of any physical range)");
  }
}

/// The signs of the gains, lengths and times, the choices, and the hand model's limits.
void checkSigns(const Params& p, Checker& c) {
  for (const char* key : {"control_law.k_phi", "control_law.k_delta", "control_law.lambda", "robot.radius",
                          "robot.v_max", "robot.a_max", "robot.w_max", "guidance.k", "guidance.lambda_a",
                          "guidance.detection_radius", "guidance.angular_gain", "guidance.path_irrelevance",
                          "planner.lambda_sf_obs", "planner.goal_extension_step", "planner.max_t_ahead",
                          "planner.time_budget", "planner.goal_tolerance", "planner.goal_heading_tolerance",
                          "planner.max_edge_length", "planner.rollout_step", "planner.near_radius",
                          "planner.max_curvature", "pilot.speed", "pilot.max_turn_rate", "pilot.stop_distance",
                          "stylus.v_at_limit", "stylus.w_at_limit", "stylus.force_scale", "stylus.hand_stiffness",
                          "stylus.intent_noise_tau",
                          "sim.dt", "sim.timeout", "sim.replan_period", "sim.replan_max_period", "sim.replan_goal_shift",
                          "supervisor.rate", "metrics.heading_tolerance", "metrics.continuous_force",
                          "metrics.stylus_travel", "protocol.arena_width",
                          "protocol.arena_height", "protocol.min_radius", "protocol.mover_radius"})
    c.positive(key);
  for (const char* key : {"control_law.beta", "planner.epsilon", "planner.optimality_gap", "planner.goal_connect_radius", "planner.law_step", "pilot.kp", "pilot.kd", "stylus.hand_damping",
                          "stylus.reaction_delay", "stylus.force_gain", "supervisor.feedback_gain", "stylus.intent_noise_v", "stylus.intent_noise_w",
                          "guidance.fc_lead_time", "guidance.fc_merge_gap", "guidance.fc_merge_channel", "guidance.fc_tangential",
                          "protocol.min_start_goal", "protocol.start_heading_spread", "protocol.goal_switch_probability",
                          "protocol.goal_switch_min_time", "protocol.goal_switch_min_distance", "protocol.mover_speed"})
    c.nonNegative(key);
  for (const auto& info : paramTable()) {
    const double v = paramValue(p, info);
    if (info.kind == ParamKind::Choice && !(v >= 0.0 && v < static_cast<double>(info.choices.size()))) {
      std::string list;
      for (const auto& n : info.choices) list += (list.empty() ? "" : ", ") + n;
      c.fail(info.key, "must be one of: " + list);
    }
  }
  if (p.stylus.reaction_delay > 1.0) c.fail("stylus.reaction_delay", "must be <= 1 s (a human reacts in 0.1-0.3 s)");
  if (p.stylus.reaction_delay != 0.0 &&
      (p.stylus.reaction == ReactionModel::ExGaussian || p.stylus.preset != OperatorPreset::None))
    c.fail("stylus.reaction_delay", "must be 0 with stylus.reaction: ex_gaussian or a stylus.preset, which draw the "
                                    "reaction time from stylus.reaction_mu, _sigma and _tau instead");
  if (p.stylus.force_gain > 5.0) c.fail("stylus.force_gain", "must be <= 5 (a hand that amplifies the force fivefold)");
}

/// The stylus hand's operator models: distributions, intervals, bounds, and a preset's fixed keys.
void checkOperatorModels(const Params& p, Checker& c) {
  const StylusParams& s = p.stylus;
  for (const char* key : {"stylus.reaction_mu", "stylus.reaction_sigma", "stylus.reaction_tau", "stylus.intermittent_min",
                          "stylus.intermittent_max", "stylus.motor_noise", "stylus.hand_stiffness_min",
                          "stylus.hand_stiffness_max", "stylus.hand_damping_min", "stylus.hand_damping_max",
                          "stylus.adversary_rate"})
    c.nonNegative(key);
  c.positive("stylus.adversary_duration");
  if (s.reaction_mu + s.reaction_tau > 1.0)
    c.fail("stylus.reaction_tau", "reaction_mu + reaction_tau (the mean reaction time) must be <= 1 s");
  if (s.intermittent_max > 2.0) c.fail("stylus.intermittent_max", "must be <= 2 s (a re-plan interval, not a pause)");
  if (s.intermittent_max < s.intermittent_min)
    c.fail("stylus.intermittent_max", "must be >= stylus.intermittent_min = " + num(s.intermittent_min));
  if (s.intermittent_max > 0.0 && !(s.intermittent_min >= p.sim.dt))
    c.fail("stylus.intermittent_min", "must be >= sim.dt = " + num(p.sim.dt) + " when intermittent_max > 0");
  if (s.motor_noise > 1.0) c.fail("stylus.motor_noise", "must be <= 1 (noise as large as the command)");
  for (const auto& [lo, hi] : {std::pair<const char*, const char*>{"stylus.hand_stiffness_min", "stylus.hand_stiffness_max"},
                               {"stylus.hand_damping_min", "stylus.hand_damping_max"}}) {
    if (c.v(hi) > 0.0 && !(c.v(lo) > 0.0)) c.fail(lo, std::string("must be > 0 when ") + hi + " > 0");
    if (c.v(hi) > 0.0 && c.v(hi) < c.v(lo)) c.fail(hi, std::string("must be >= ") + lo + " = " + num(c.v(lo)));
  }
  if ((s.hand_stiffness_max > 0.0) != (s.hand_damping_max > 0.0))
    c.fail("stylus.hand_damping_max", "must be > 0 exactly when stylus.hand_stiffness_max > 0 (both drawn, or neither)");
  if (s.adversary_rate > 10.0) c.fail("stylus.adversary_rate", "must be <= 10 per second");
  const auto preset = static_cast<std::size_t>(static_cast<int>(s.preset));
  if (s.preset == OperatorPreset::None || preset >= operatorPresetNames().size()) return;  // none, or reported above
  Params defaults;
  for (const char* key : kPresetKeys) {
    const ParamInfo& info = *findParam(key);
    if (info.get(p) != info.get(defaults))
      c.fail(key, "is fixed by stylus.preset = " + operatorPresetNames()[preset] +
                      " (leave it at its default " +
                      (info.kind == ParamKind::Choice ? paramText(defaults, info) : num(info.get(defaults))) +
                      ", or set stylus.preset: none to set the operator-model keys one by one)");
  }
}

/// The latency model: delays, rates and the dropout probability.
void checkLatency(const Params& p, Checker& c) {
  const LatencyParams& lat = p.latency;
  for (const char* key : {"latency.plan_min", "latency.plan_max", "latency.force_rate", "latency.pose_delay",
                          "latency.pose_rate", "latency.pose_noise", "latency.pose_noise_theta", "latency.pose_dropout",
                          "latency.velocity_tau", "latency.command_delay", "latency.command_rate"})
    c.nonNegative(key);
  if (lat.plan_max < lat.plan_min) c.fail("latency.plan_max", "must be >= latency.plan_min = " + num(lat.plan_min));
  for (const char* key : {"latency.plan_max", "latency.pose_delay", "latency.command_delay"})
    if (c.v(key) > 10.0) c.fail(key, "must be <= 10 s (a delay, not a schedule)");
  for (const char* key : {"latency.force_rate", "latency.pose_rate", "latency.command_rate"})
    if (c.v(key) * p.sim.dt > 1.0 + 1e-9)
      c.fail(key, "must be <= 1 / sim.dt = " + num(1.0 / p.sim.dt) + " Hz (0: every step), nothing runs faster than the physics");
  if (lat.pose_dropout >= 1.0) c.fail("latency.pose_dropout", "must be < 1 (1 loses every measurement)");
}

/// The planner's iteration counts, replanning, the f_c lead and the supervisor.
void checkPlanningAndSupervisor(const Params& p, Checker& c) {
  if (p.planner.iterations < 1) c.fail("planner.iterations", "must be an integer >= 1");
  if (p.sim.replan == ReplanMode::Event && p.sim.replan_max_period < p.sim.replan_period)
    c.fail("sim.replan_max_period", "must be >= sim.replan_period = " + num(p.sim.replan_period) +
                                        " s (triggers are checked once per period)");
  if (p.planner.refine_iterations < 0) c.fail("planner.refine_iterations", "must be an integer >= 0 (0: the whole budget)");
  if (p.guidance.fc_lead_time > 2.0) c.fail("guidance.fc_lead_time", "must be <= 2 s (a reaction allowance)");
  if (p.guidance.fc_lead_time > 0.0 && p.guidance.fc_reference != FcReference::StoppingPoint)
    c.fail("guidance.fc_lead_time", "acts only with guidance.fc_reference: stopping_point (set it, or set the lead to 0)");

  if (!(p.supervisor.stop_distance > p.robot.radius))
    c.fail("supervisor.stop_distance", "must be > robot.radius = " + num(p.robot.radius) + " (the distance it defends)");
  if (p.supervisor.rate * p.sim.dt > 1.0)
    c.fail("supervisor.rate", "must be <= 1 / sim.dt = " + num(1.0 / p.sim.dt) + " or one step overshoots the limit");
}

/// The random scene protocol: counts, radii and room in the arena.
void checkProtocol(const Params& p, Checker& c) {
  const ProtocolParams& pr = p.protocol;
  if (pr.obstacles < 0 || pr.obstacles > 1000) c.fail("protocol.obstacles", "must be an integer in [0, 1000]");
  if (pr.movers < 0 || pr.movers > 100) c.fail("protocol.movers", "must be an integer in [0, 100]");
  if (pr.mover_speed > 10.0) c.fail("protocol.mover_speed", "must be <= 10 m/s (a person runs at up to about 6)");
  if (pr.max_radius < pr.min_radius)
    c.fail("protocol.max_radius", "must be >= protocol.min_radius = " + num(pr.min_radius));
  if (pr.start_heading_spread > kPi) c.fail("protocol.start_heading_spread", "must lie in [0, pi]");
  if (pr.goal_switch_probability > 1.0) c.fail("protocol.goal_switch_probability", "must lie in [0, 1]");
  // A mover crosses the start-goal line 0.3-0.7 of the way along (addMovers): it must not touch the robot at the
  // start or at the goal while it crosses.
  const double mover_room = (pr.mover_radius + p.robot.radius) / 0.3;
  if (pr.movers > 0 && pr.min_start_goal <= mover_room)
    c.fail("protocol.min_start_goal", "must be > (protocol.mover_radius + robot.radius) / 0.3 = " + num(mover_room) +
                                          " m with protocol.movers: a mover crosses 0.3-0.7 of the way to the goal");
  if (pr.goal_switch_probability > 0.0 && pr.goal_switch_min_time >= p.sim.timeout)
    c.fail("protocol.goal_switch_min_time", "must be < sim.timeout = " + num(p.sim.timeout) +
                                                " s, or no drawn switch fires before the episode ends");
  if (pr.goal_switch_max_time < pr.goal_switch_min_time)
    c.fail("protocol.goal_switch_max_time", "must be >= protocol.goal_switch_min_time = " + num(pr.goal_switch_min_time));
  const double diagonal = std::hypot(pr.arena_width, pr.arena_height) - 2.0 * std::sqrt(2.0) * p.robot.radius;
  if (pr.arena_width > 0.0 && pr.arena_height > 0.0 && pr.min_start_goal >= diagonal)
    c.fail("protocol.min_start_goal", "must be < the arena's diagonal less the robot = " + num(diagonal) +
                                          " m, or no start and goal can be placed");
  if (pr.goal_switch_probability > 0.0 && pr.goal_switch_target == GoalSwitchTarget::Arena && pr.arena_width > 0.0 &&
      pr.arena_height > 0.0 && pr.goal_switch_min_distance >= diagonal)
    c.fail("protocol.goal_switch_min_distance", "must be < the arena's diagonal less the robot = " + num(diagonal) +
                                                    " m, or no switched goal can be placed");
  if (pr.arena_width > 0.0 && pr.arena_height > 0.0 && 2.0 * pr.min_radius >= std::min(pr.arena_width, pr.arena_height))
    c.fail("protocol.min_radius", "must leave room in the arena: 2 x min_radius < min(arena_width, arena_height)");
}

/// The planner's steering cone and goal bias.
void checkPlannerShape(const Params& p, Checker& c) {
  if (p.planner.psi <= 0.0 || p.planner.psi > kPi) c.fail("planner.psi", "must lie in (0, pi]");
  if (p.planner.goal_bias < 0.0 || p.planner.goal_bias > 1.0)
    c.fail("planner.goal_bias", "must lie in [0, 1]");
}

/// The guidance thresholds and the detection radius against the braking reach.
void checkGuidance(const Params& p, Checker& c) {
  const auto& g = p.guidance;
  if (g.c_min < 0.0) c.fail("guidance.c_min", "must be >= 0 (rule 0 <= C_min < C_max <= C_act)");
  if (!(g.c_min < g.c_max))
    c.fail("guidance.c_max", "must be > guidance.c_min = " + num(g.c_min) + " (rule 0 <= C_min < C_max <= C_act)");
  if (!(g.c_max <= g.c_act))
    c.fail("guidance.c_act", "must be >= guidance.c_max = " + num(g.c_max) + " (rule 0 <= C_min < C_max <= C_act)");
  if (g.detection_radius < g.lambda_a)
    c.fail("guidance.detection_radius",
           "must be >= guidance.lambda_a = " + num(g.lambda_a) + " or f_c never sees the obstacle it acts on");
  else if (p.robot.a_max > 0.0 && p.robot.v_max > 0.0) {
    // On a plant that brakes at a_max, f_c acts from lambda_a plus the stopping distance (setBrakingDeceleration).
    const double reach =
        g.lambda_a + p.robot.v_max * g.fc_lead_time + p.robot.v_max * p.robot.v_max / (2.0 * p.robot.a_max);
    if (g.detection_radius < reach)
      c.fail("guidance.detection_radius",
             "must be >= guidance.lambda_a + robot.v_max * guidance.fc_lead_time + robot.v_max^2 / (2 robot.a_max) = " +
                 num(reach) + " or f_c on a plant with inertia misses an obstacle it must brake for");
  }
}

/// Section III's safety margin and Proposition 3's gain and bound.
void checkSafetyMargins(const Params& p, Checker& c) {
  const GuidanceParams& g = p.guidance;
  // Section III: λ_sf_obs > v_max Δt + R, or one step can carry the robot into an obstacle.
  const double sf_min = p.robot.v_max * p.sim.dt + p.robot.radius;
  if (!(p.planner.lambda_sf_obs > sf_min))
    c.fail("planner.lambda_sf_obs", "must be > robot.v_max * sim.dt + robot.radius = " + num(sf_min) +
                                        " (Section III: lambda_sf_obs > v_max dt + R)");

  // Proposition 3, eq. 16 with pilot speed v_u: k > v_u / (e^{λ_a} − 1).
  const double k_min = proposition3MinGain(g.lambda_a, p.pilot.speed);
  if (!(g.k > k_min)) {
    c.fail("guidance.k", "must be > pilot.speed / (e^guidance.lambda_a - 1) = " + num(k_min) +
                             " (Proposition 3, eq. 16)");
  } else {
    // With eq. 16 met, Proposition 3's closest approach must still clear the robot itself.
    const double bound = proposition3Bound(g.lambda_a, g.k, p.pilot.speed);
    if (!(bound > p.robot.radius))
      c.fail("guidance.k", "gives the Proposition 3 bound lambda_a - ln((v_u + k)/k) = " + num(bound) +
                               " which must exceed robot.radius = " + num(p.robot.radius) +
                               " (raise k or lambda_a, or lower pilot.speed)");
  }
}

/// The robot profile: masses, lengths and motor figures positive, and a robot that stands on its wheels and caster
/// inside the footprint circle the guidance assumes.
void checkProfile(const Params& p, Checker& c) {
  const RobotProfile& r = p.profile;
  for (const char* key : {"profile.chassis_mass", "profile.chassis_length", "profile.chassis_width",
                          "profile.chassis_height", "profile.wheel_radius", "profile.track", "profile.wheel_mass",
                          "profile.wheel_armature", "profile.tyre_friction", "profile.caster_radius",
                          "profile.caster_mass", "profile.no_load_speed", "profile.stall_torque", "profile.servo_kv",
                          "profile.command_rate", "profile.braking"})
    c.positive(key);
  c.nonNegative("profile.caster_friction");
  if (!(r.caster_radius < r.wheel_radius))
    c.fail("profile.caster_radius", "must be < profile.wheel_radius = " + num(r.wheel_radius) +
                                        " (a larger ball lifts the wheels off the floor)");
  if (!(std::abs(r.caster_x) > r.caster_radius))
    c.fail("profile.caster_x", "must lie more than profile.caster_radius from the wheel axle (|caster_x| > " +
                                   num(r.caster_radius) + "), or nothing holds the robot level");
  if (!(r.chassis_z - 0.5 * r.chassis_height > -r.wheel_radius))
    c.fail("profile.chassis_z", "must keep the chassis off the floor: chassis_z - chassis_height / 2 > -wheel_radius = " +
                                    num(-r.wheel_radius));
  if (!(r.chassis_width < r.track))
    c.fail("profile.chassis_width", "must be < profile.track = " + num(r.track) + " (the chassis sits between the wheels)");
  // The collision geoms (chassis box, tyre spheres, caster ball) inside robot.radius of the axle's midpoint: the
  // guidance and the planner treat the robot as that disc.
  const double chassis = std::hypot(std::abs(r.chassis_x) + 0.5 * r.chassis_length, 0.5 * r.chassis_width);
  const double wheel = 0.5 * r.track + r.wheel_radius, caster = std::abs(r.caster_x) + r.caster_radius;
  const struct {
    const char* key;
    double reach;
    const char* what;
  } kReach[] = {{"profile.chassis_length", chassis, "the chassis' farthest corner"},
                {"profile.track", wheel, "the tyres' outer edge, track / 2 + wheel_radius,"},
                {"profile.caster_x", caster, "the caster ball's far edge"}};
  for (const auto& k : kReach)
    if (std::isfinite(k.reach) && k.reach > p.robot.radius)
      c.fail(k.key, std::string("puts ") + k.what + " " + num(k.reach) + " m from the axle's midpoint, beyond robot.radius = " +
                        num(p.robot.radius) + " m (raise robot.radius or fix the profile)");
}

/// The literature laws' keys (assist.*): signs, and the blend's arbitration ramp.
void checkAssist(const Params& p, Checker& c) {
  for (const char* key : {"assist.cbf_alpha", "assist.cbf_lookahead", "assist.risk_a_max", "assist.risk_d_min",
                          "assist.blend_lookahead"})
    c.positive(key);
  for (const char* key : {"assist.cbf_margin", "assist.cbf_k_f", "assist.risk_t_lookahead", "assist.risk_f_max",
                          "assist.blend_k"})
    c.nonNegative(key);
  const AssistParams& a = p.assist;
  if (a.blend_alpha_max < 0.0 || a.blend_alpha_max > 1.0) c.fail("assist.blend_alpha_max", "must lie in [0, 1]");
  if (a.blend_c_low < -1.0) c.fail("assist.blend_c_low", "must be >= -1 (a cosine)");
  if (!(a.blend_c_high > a.blend_c_low) || a.blend_c_high > 1.0)
    c.fail("assist.blend_c_high", "must lie in (assist.blend_c_low = " + num(a.blend_c_low) + ", 1] (a cosine)");
}

}  // namespace

std::vector<ParamError> validate(const Params& p) {
  std::vector<ParamError> errors;
  Checker c(p, errors);
  if (!checkFinite(p, c)) return errors;  // the relational rules are meaningless with NaN/inf
  checkRanges(p, c);
  checkSigns(p, c);
  checkLatency(p, c);
  checkOperatorModels(p, c);
  checkPlanningAndSupervisor(p, c);
  checkProtocol(p, c);
  checkPlannerShape(p, c);
  checkGuidance(p, c);
  checkSafetyMargins(p, c);
  checkProfile(p, c);
  checkAssist(p, c);
  return errors;
}

}  // namespace conav::core
