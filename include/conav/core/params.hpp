// The validated parameter set. Parameters are a value type (Drake style): the
// controller, pilot, planner and plants copy what they need at construction.
// Every parameter is introspectable by its dotted key ("guidance.k"), which
// the YAML loader, `conav validate` and the docs use.
#pragma once

#include <string>
#include <vector>

#include "conav/core/control_law.hpp"

namespace conav::core {

struct RobotParams {
  double radius = 0.09;   ///< R: footprint circle (Jetbot ≈ 0.09 m)
  double v_max = 1.0;     ///< maximum linear speed (m/s)
  double a_max = 1.0;     ///< maximum linear acceleration (m/s²)
  double w_max = 10.0;    ///< maximum angular speed (rad/s), for the physical plants
};

/// What f_c (eq. 6) measures its distance from (guidance.fc_reference).
enum class FcReference {
  Nearest,        ///< the paper: λ_o of the nearest active obstacle, on any plant
  StoppingPoint,  ///< λ_c = λ_o − v_n·t_lead − v_n²/2a, against the obstacle with the smallest λ_c
};

/// Where f_c (eq. 6) measures from on the robot (guidance.fc_point).
enum class FcPoint {
  Centre,     ///< the paper: the robot's centre (the wheels' axle)
  Lookahead,  ///< the point l = 1/angular_gain ahead of the axle, which moves with q̇_u + F under the force mapping
};

/// How f_c combines the obstacles (guidance.fc_combine).
enum class FcCombine {
  Single,  ///< the paper: eq. 6 against one obstacle, the one with the smallest λ_c
  Sum,     ///< eq. 6 along each obstacle's own u_c, summed, clipped to eq. 6's largest magnitude
};

/// What Algorithm 2 compares when P_new arrives (guidance.path_comparison).
enum class PathComparison {
  Remaining,  ///< the length of each path still ahead of the robot; P_new wins ties
  Total,      ///< the paper: length(P_new) < length(P), the whole paths
};

/// How long a new plan is offered to Algorithm 2 (guidance.new_path_offer).
enum class NewPathOffer {
  Once,        ///< on the tick it arrives only; declined, it is dropped
  UntilTaken,  ///< the paper ("the most recent path"): every tick until it is taken or a newer plan supersedes it
};

/// fc_combine: sum in a channel: off (the plain clipped sum, where the far wall's push cancels part of the
/// near wall's) | nearest (the sum is never weaker along the nearest edge's direction than eq. 6 on it alone).
enum class FcSumFloor { Off, Nearest };

struct GuidanceParams {
  double k = 3.0;                  ///< eq. 2 gain (paper: 3.0)
  double lambda_a = 0.4;           ///< f_c activation distance (paper: 0.4)
  double c_min = 0.05;             ///< eq. 7 dead band around the path
  double c_max = 0.30;             ///< eq. 7 saturation distance
  double c_act = 1.0;              ///< eq. 7 cut-off: farther paths are ignored
  double detection_radius = 1.5;   ///< d: obstacles with edge within d are active
  double angular_gain = 1.0;       ///< f_ω = gain · F·n (the unit mapping by default)
  double path_irrelevance = 0.5;   ///< Alg. 2 line 2: |end(P) − q_g| above this → P irrelevant
  FcReference fc_reference = FcReference::Nearest;  ///< what f_c's distance is measured from (paper: nearest)
  double fc_lead_time = 0.0;       ///< stopping_point: the operator's reaction allowance t_lead (s); 0: braking only
  double fc_merge_gap = 0.0;       ///< f_c treats two obstacles closer than this as their convex hull (m); 0: off (paper)
  double fc_merge_channel = 0.0;   ///< ... and closer than this too, unless the path being followed passes between them (m); 0: off (paper)
  FcCombine fc_combine = FcCombine::Single;  ///< one obstacle (paper) or the clipped sum over all of them
  FcPoint fc_point = FcPoint::Centre;         ///< where on the robot f_c measures from (paper: the centre)
  double fc_tangential = 0.0;      ///< at a standstill, f_c turned by atan(this) toward the side the robot heads past the obstacle (less with speed); 0: radial (paper)
  FcSumFloor fc_sum_floor = FcSumFloor::Off;  ///< fc_combine: sum: at least eq. 6 of the nearest edge along its direction (off: the plain sum)
  // Departures whose built-in default is conav's (see PlannerParams).
  PathComparison path_comparison = PathComparison::Remaining;  ///< paper: total
  NewPathOffer new_path_offer = NewPathOffer::Once;             ///< paper: until_taken
};

/// Algorithm 1's search area (planner.search_area).
enum class SearchAreaMode {
  Box,    ///< the paper: the box around q_r and q_g grown by ε
  Cover,  ///< that box, grown to hold every active obstacle it meets with room to pass it on either side
};

/// The NH-RRT*'s edge cost (planner.edge_cost).
enum class EdgeCost {
  ArcLength,  ///< the rollout's arc length: the tree minimises path length, which Algorithm 2 compares
  Eq5,        ///< the paper (after Park et al.): eq. 5 from the edge's start to where its rollout ends
};

/// An on/off switch in a parameter file.
enum class Switch { Off, On };

/// What q_g's extension (Alg. 1) tests against (planner.goal_extension_test).
enum class GoalExtensionTest {
  Inflated,  ///< q_g is extended while it lies within λ_sf_obs of an obstacle (the planner could not reach it)
  Obstacle,  ///< the paper: while q_g lies inside an obstacle
};

struct PlannerParams {
  double lambda_sf_obs = 0.20;      ///< obstacle inflation (Remark 1)
  double epsilon = 1.0;             ///< Alg. 1 line 6: xy search box margin (m)
  double psi = 1.5707963267948966;  ///< Alg. 1 line 7: heading window half-width (rad)
  double goal_extension_step = 0.1; ///< Δ: t_ahead increment (s)
  double max_t_ahead = 4.0;         ///< give up extending q_g past this look-ahead (s)
  int iterations = 600;             ///< deterministic schedule: RRT* iterations per plan
  double time_budget = 0.010;       ///< real-time schedule: wall-clock budget per plan (s)
  double optimality_gap = 0.0;      ///< stop early once a path is within (1 + gap) x the straight-line bound; 0: never
  int refine_iterations = 0;        ///< stop this many iterations after the first solution; 0: the whole budget (RRT*)
  double goal_bias = 0.1;           ///< probability of sampling q_g
  double goal_tolerance = 0.05;     ///< goal region radius (m)
  double goal_heading_tolerance = 1.5707963267948966; ///< goal region heading half-width (rad)
  double max_edge_length = 0.6;     ///< steering rollouts stop after this arc length (m)
  double rollout_step = 0.02;       ///< integration/collision-check step along rollouts (m)
  double near_radius = 0.8;         ///< eq. 5 radius of the parent/rewire neighbour sets
  double max_curvature = 5.0;       ///< |κ| limit of every rollout (1/m)
  SearchAreaMode search_area = SearchAreaMode::Box;  ///< Alg. 1 lines 6-7 (paper: box)
  // Departures whose built-in default is conav's (code that builds Params{} keeps its behaviour);
  // configs/paper-exact.yaml sets the paper's value of each.
  EdgeCost edge_cost = EdgeCost::ArcLength;  ///< paper: eq5
  Switch direct_first = Switch::On;          ///< try the direct control-law rollout to q_g before sampling (paper: off)
  Switch start_relaxation = Switch::On;      ///< near q_r, an obstacle whose λ_sf_obs band holds q_r is grown only to q_r's distance (paper: off)
  GoalExtensionTest goal_extension_test = GoalExtensionTest::Inflated;  ///< paper: obstacle
  /// Prove "no path" before sampling where the goal region is walled off in the search area (goalUnreachable):
  /// the same paths, fewer iterations (paper: off, every plan samples its whole budget).
  Switch infeasibility_check = Switch::On;
  /// Start each plan from the path being followed: a chain of rollouts from q_r through its poses ahead, every
  /// edge checked against the current obstacles, before sampling (paper: off, every plan starts from q_r alone).
  Switch warm_start = Switch::Off;
  /// The NH-RRT*'s inverse tangents (rollouts, eq. 5) from fast_trig.hpp, within an ulp of libm's (off: libm's,
  /// the paths of earlier versions bit for bit).
  Switch fast_trig = Switch::Off;
  /// The NH-RRT*'s goal connection (a rollout from a new node to q_g) only from nodes within this distance of
  /// q_g, q_r's direct rollout always; 0: from every node.
  double goal_connect_radius = 0.0;
  /// The NH-RRT*'s rollouts hold the control law's curvature for this arc length, checked every rollout_step
  /// along it; at most rollout_step (0): the law at every step, the paths of earlier versions bit for bit.
  double law_step = 0.0;
  /// The inflation q_g's extension tests against: λ_sf_obs, or 0 (the paper's "inside the obstacle").
  double goalExtensionInflation() const { return goal_extension_test == GoalExtensionTest::Inflated ? lambda_sf_obs : 0.0; }
};

struct PilotParams {
  double speed = 1.0;          ///< v_u: pilot's cruise speed (paper: ‖q̇_u‖ = 1)
  double kp = 2.0;             ///< heading PD proportional gain (1/s)
  double kd = 0.1;             ///< heading PD derivative gain (-)
  double max_turn_rate = 3.0;  ///< |ω_u| limit (rad/s)
  double stop_distance = 0.25; ///< pilot stops this close to the goal (paper: 0.25)
};

/// The virtual haptic stylus (a Geomagic Touch stand-in, models/stylus.xml) and
/// the pilot's hand holding it. Forward/back travel ↔ v, left/right ↔ ω.
/// Named human-operator archetypes (stylus.preset): each fixes the operator-model keys below (docs/operators.md).
enum class OperatorPreset { None, Expert, Novice, Distracted, Adversarial };
/// How the hand's reaction time is set (stylus.reaction): one fixed delay, or an ex-Gaussian draw per trial and event.
enum class ReactionModel { Fixed, ExGaussian };

struct StylusParams {
  double v_at_limit = 2.0;        ///< v commanded at full forward travel (m/s)
  double w_at_limit = 10.0;       ///< ω commanded at full left travel (rad/s)
  double force_scale = 3.3;       ///< N rendered for a force equal to a full-travel command (Touch peak: 3.3 N)
  double hand_stiffness = 2000.0; ///< the hand as a spring toward where the person wants the stylus (N/m)
  double hand_damping = 19.0;     ///< hand damping (N·s/m), ≈ critical with the 45 g tip
  double reaction_delay = 0.0;    ///< the hand acts on what it intended and felt this long ago (s)
  double force_gain = 1.0;        ///< the hand goes along with this multiple of the felt force (1: Assumption 3)
  double intent_noise_v = 0.0;    ///< std dev of the noise on the intended v (m/s), an Ornstein-Uhlenbeck process
  double intent_noise_w = 0.0;    ///< std dev of the noise on the intended ω (rad/s)
  double intent_noise_tau = 0.5;  ///< the noise's correlation time (s)
  // The operator models (docs/operators.md); every default leaves the hand as above.
  OperatorPreset preset = OperatorPreset::None;  ///< none: the keys below as set | an archetype that fixes them
  ReactionModel reaction = ReactionModel::Fixed; ///< fixed: reaction_delay | ex_gaussian: drawn per trial and event
  double reaction_mu = 0.2;       ///< ex-Gaussian: mean of the Gaussian part (s)
  double reaction_sigma = 0.03;   ///< ex-Gaussian: std dev of the Gaussian part (s)
  double reaction_tau = 0.08;     ///< ex-Gaussian: mean of the exponential part (s)
  double intermittent_min = 0.0;  ///< intermittent control: shortest interval between re-plans of the aim (s; 0: continuous)
  double intermittent_max = 0.0;  ///< longest interval (s); each interval uniform in [min, max]
  double motor_noise = 0.0;       ///< signal-dependent noise: std dev of the aimed command per unit of its size (-)
  double hand_stiffness_min = 0.0;  ///< impedance drawn per trial: K_h in [min, max] (N/m; max 0: hand_stiffness)
  double hand_stiffness_max = 0.0;
  double hand_damping_min = 0.0;    ///< B_h in [min, max], drawn with K_h from one grip level (N s/m)
  double hand_damping_max = 0.0;
  double adversary_rate = 0.0;      ///< adversarial excursions per second of driving (1/s; 0: none)
  double adversary_duration = 1.0;  ///< each excursion's length (s): the force ignored, heading for the nearest obstacle
};

/// The names of stylus.preset's values, in enum order.
const std::vector<std::string>& operatorPresetNames();
/// `stylus` with its preset applied: the preset's operator-model values in place of the keys it fixes (none: as is).
StylusParams resolveOperatorPreset(const StylusParams& stylus);

/// The supervisory speed limit (SpeedSupervisor): off in the paper.
enum class SupervisorMode { Off, SpeedLimit };
/// Whether the supervisor's correction is rendered on the device: none (the hand feels only f) | felt
/// (F = K_F (u_exec − u_h) on top of f, the CBF haptic literature's rendering).
enum class SupervisorFeedback { None, Felt };
/// What the limit does once the robot is closer than stop_distance: retreat (the allowed closing speed turns
/// negative, so the robot is driven away whatever the person commands) | hold (closing is forbidden, the robot
/// is never driven).
enum class SupervisorInside { Retreat, Hold };

struct SupervisorParams {
  SupervisorMode mode = SupervisorMode::Off;  ///< off (paper: the person's command is never limited) | speed_limit
  double stop_distance = 0.1;  ///< the robot centre's distance to an obstacle edge the limit defends (m), > R
  double rate = 2.0;           ///< how fast that distance may close per metre above it (1/s)
  SupervisorFeedback feedback = SupervisorFeedback::None;  ///< none (the paper's: nothing felt) | felt
  double feedback_gain = 0.5;  ///< K_F: command-space force per unit of (u_exec − u_h) with feedback: felt
  SupervisorInside inside = SupervisorInside::Retreat;     ///< retreat (drives away inside stop_distance) | hold
};

/// The per-trial metrics' constants (io::TrialMetrics, docs/outputs.md).
struct MetricsParams {
  double heading_tolerance = 0.2617993877991494;  ///< intent latency: |heading − bearing to the goal| ≤ this (rad; 15°)
  double continuous_force = 0.88;  ///< the Geomagic Touch's continuous exertable force (N, 3D Systems spec sheet)
  double stylus_travel = 0.08;     ///< stylus travel for a full-travel command (m; models/stylus.xml's ±80 mm)
};

/// Deterministic models of the lab's delays and rates in the episode loop (docs/latency.md); every key 0 (the
/// default) leaves the loop exactly as without them. The paper's system: 300–600 ms per replan, a 300–400 Hz
/// force loop, motion capture over a network, a Jetbot commanded over WiFi (configs/lab.yaml).
struct LatencyParams {
  double plan_min = 0.0;       ///< planning latency L drawn uniform in [plan_min, plan_max] per plan (s); 0: none
  double plan_max = 0.0;       ///< upper end of L (s); equal to plan_min: a fixed L
  double force_rate = 0.0;     ///< Algorithm 2's (the force loop's) rate, zero-order hold between (Hz); 0: every step
  double pose_delay = 0.0;     ///< age of the pose the guidance and the planner see (s)
  double pose_rate = 0.0;      ///< pose measurement rate (Hz); 0: every step
  double pose_noise = 0.0;     ///< std dev of the measured position, per axis (m)
  double pose_noise_theta = 0.0;  ///< std dev of the measured heading (rad)
  double pose_dropout = 0.0;   ///< probability that a measurement is lost
  double velocity_tau = 0.05;  ///< q̇_r from the measured poses: low-pass time constant (s), as conav-ros
  double command_delay = 0.0;  ///< age of the command the plant executes (s)
  double command_rate = 0.0;   ///< command rate, zero-order hold between (Hz); 0: every step
  bool planModel() const { return plan_max > 0.0; }
  bool poseModel() const {
    return pose_delay > 0.0 || pose_rate > 0.0 || pose_noise > 0.0 || pose_noise_theta > 0.0 || pose_dropout > 0.0;
  }
  bool commandModel() const { return command_delay > 0.0 || command_rate > 0.0; }
  bool any() const { return planModel() || force_rate > 0.0 || poseModel() || commandModel(); }
};

/// The random-scene generator (io::randomScenario): the paper's Section VI-A
/// protocol by default. Start and goal keep at least guidance.lambda_a from
/// every obstacle (paper) and robot.radius from the arena's edge.
/// Where a random scene's goal switch leads (protocol.goal_switch_target).
enum class GoalSwitchTarget {
  Arena,  ///< a free point of the arena, drawn as the goal is, at least goal_switch_min_distance from the goal
  Start,  ///< back to the start, facing the other way: the person turns back
};

struct ProtocolParams {
  double arena_width = 5.0;          ///< x extent of the arena, centred on the origin (m)
  double arena_height = 5.0;         ///< y extent (m)
  int obstacles = 5;                 ///< paper: 5 non-overlapping circles
  double min_radius = 0.2;           ///< obstacle radii ~ U[min_radius, max_radius] (m)
  double max_radius = 0.5;
  double min_start_goal = 3.0;       ///< start and goal at least this far apart (m)
  double start_heading_spread = 0.7853981633974483;  ///< start heading = bearing to the goal ± U(spread) (rad)
  double goal_switch_probability = 0.0;  ///< a trial's person switches goal once with this probability (paper: 0)
  double goal_switch_min_time = 1.0;     ///< the switch's episode time ~ U[min_time, max_time] (s)
  double goal_switch_max_time = 3.0;
  GoalSwitchTarget goal_switch_target = GoalSwitchTarget::Arena;  ///< where the new goal is drawn
  double goal_switch_min_distance = 1.5;  ///< arena: the new goal at least this far from the first goal (m)
  int movers = 0;                    ///< obstacles that cross the start-goal line at mover_speed (paper: none)
  double mover_speed = 0.6;          ///< their speed (m/s)
  double mover_radius = 0.25;        ///< their radius (m): a person's shoulders
};

/// The named protocols of `--protocol`: "paper" (the defaults above) and
/// "wide" (a 6 m × 6 m arena, radii up to 1.0 m, the same start/goal rules).
ProtocolParams protocolPreset(const std::string& name);
const std::vector<std::string>& protocolNames();
/// "paper", "wide", or "custom" when the values match neither preset.
std::string protocolName(const ProtocolParams& protocol);

/// When the deterministic schedule plans (sim.replan).
enum class ReplanMode {
  Periodic,  ///< every sim.replan_period (the paper: a fixed period)
  Event,     ///< on a sim.replan_period tick only when a trigger holds (sim::ReplanTriggers)
};

/// The MuJoCo plant's integrator (sim.integrator).
enum class MujocoIntegrator {
  Implicit,  ///< MuJoCo's implicit-in-velocity integrator
  Euler,     ///< semi-implicit Euler (joint damping implicit): cheaper steps on the Jetbot (docs/physics.md)
};

struct SimParams {
  double dt = 0.001;           ///< Δt: physics and force-loop step (s), 1 kHz
  double timeout = 60.0;       ///< episode time limit (s)
  double replan_period = 0.1;  ///< deterministic schedule: plan every this many seconds (event: check this often)
  ReplanMode replan = ReplanMode::Periodic;
  double replan_max_period = 0.5;  ///< event: plan at least this often (s)
  double replan_goal_shift = 0.1;  ///< event: plan once eq. 4's q_g has moved this far since the last plan (m)
  MujocoIntegrator integrator = MujocoIntegrator::Implicit;
};

/// The robot's physical figures (config section `profile:`, or a file named by `robot_profile:`), from which
/// the MuJoCo plant builds its robot (sim::robotXml). Every figure is at the wheel (after the gearbox), at the
/// battery pack's voltage. The defaults are configs/robots/paper-unit.yaml, the model of the paper's
/// simulations; configs/robots/sparkfun-jetbot-v2.yaml is the paper's robot with a source per figure
/// (docs/physics.md).
struct RobotProfile {
  std::string name = "paper-unit";  ///< a label carried into logs' config.yaml
  double chassis_mass = 1.0;      ///< the chassis with everything on it but the wheels and the caster (kg)
  double chassis_length = 0.11;   ///< its mass as a uniform box: x extent (m)
  double chassis_width = 0.09;    ///< y extent (m)
  double chassis_height = 0.05;   ///< z extent (m)
  double chassis_x = -0.02;       ///< the box's centre ahead of the wheel axle (m; negative: behind)
  double chassis_z = 0.02;        ///< the box's centre above the wheel axle (m)
  double wheel_radius = 0.03;     ///< r (m)
  double track = 0.1125;          ///< b: distance between the wheels' centre planes (m)
  double wheel_mass = 0.2;        ///< each drive wheel with its share of the motor (kg)
  double wheel_armature = 0.0001; ///< reflected inertia of motor and gearbox at the wheel (kg m^2)
  double tyre_friction = 1.0;     ///< tyre-floor sliding friction coefficient
  double caster_radius = 0.0127;  ///< the caster ball's radius (m)
  double caster_x = -0.065;       ///< its centre ahead of the axle (m; negative: behind)
  double caster_mass = 0.01;      ///< kg
  double caster_friction = 0.0;   ///< its sliding friction; 0: a free-rolling ball (frictionless contact)
  double no_load_speed = 33.0;    ///< the wheel's no-load speed at the pack's voltage (rad/s): the servo's ctrlrange
  double stall_torque = 0.08;     ///< the wheel's stall torque at the pack's voltage (N m): the servo's forcerange
  double servo_kv = 0.1;          ///< the wheel's velocity servo gain, torque = kv (ctrl - qdot) (N m s/rad)
  double command_rate = 1000.0;   ///< rate at which the robot's drive takes a new wheel command (Hz), held between
  double braking = 3.9;           ///< the robot's own deceleration limit (m/s^2); the plant brakes at min(this, robot.a_max)
  /// Top speed on the floor: no-load wheel speed x radius (m/s).
  double topSpeed() const { return no_load_speed * wheel_radius; }
};

/// The shared-control literature's laws as guidance conditions (core/assistance.hpp, docs/baselines.md): the
/// conditions cbf, cbf-filter, risk-field and blend read these; the paper's conditions ignore them.
struct AssistParams {
  double cbf_alpha = 2.0;      ///< α of the CBF condition ḣ ≥ −α h (1/s), > 0 (Zhang et al. 2019)
  double cbf_lookahead = 0.1;  ///< ℓ: h is measured at p = q_r + ℓ h(θ), relative degree one in (v, ω) (m), > 0
  double cbf_margin = 0.0;     ///< extra distance h keeps beyond the footprint R + ℓ (m), >= 0
  double cbf_k_f = 1.0;        ///< K_F of F = K_F (u* − u_h) (-), >= 0
  double risk_t_lookahead = 2.0;  ///< t_la of Lam et al.'s look-ahead distance d_la = v t_la (s), >= 0
  double risk_a_max = 1.0;     ///< a_max of the braking distance d_br = v²/(2 a_max) (m/s^2), > 0
  double risk_d_min = 0.4;     ///< d_min: the field's reach at a standstill (m), > 0
  double risk_f_max = 1.5;     ///< F_max: the force at risk 1, in command units (-), >= 0
  double blend_k = 1.0;        ///< K of the rendered F = K (u − u_h) (-), >= 0
  double blend_alpha_max = 1.0;   ///< α at full confidence (-), in [0, 1]
  double blend_c_low = 0.0;    ///< confidence (cos of the angle to P's tangent) at and below which α = 0 (-)
  double blend_c_high = 1.0;   ///< confidence at and above which α = alpha_max (-), > c_low, <= 1
  double blend_lookahead = 0.5;   ///< u_robot steers toward P's pose this far along P ahead of the robot (m), > 0
};

/// The whole parameter set (configs/paper.yaml documents every choice).
struct Params {
  ControlLawGains control_law;
  RobotParams robot;
  GuidanceParams guidance;
  PlannerParams planner;
  PilotParams pilot;
  StylusParams stylus;
  SimParams sim;
  SupervisorParams supervisor;
  MetricsParams metrics;
  LatencyParams latency;
  ProtocolParams protocol;
  RobotProfile profile;
  AssistParams assist;

  /// t_ahead = v_max / a_max (Table I).
  double tAhead() const { return robot.v_max / robot.a_max; }
};

/// A parameter's value type: a real number, an integer, or one of a few names.
enum class ParamKind { Real, Integer, Choice };

/// One introspectable parameter: its dotted key, unit, meaning, and how to get
/// and set it as a double (an integer's value; a choice's index in `choices`).
struct ParamInfo {
  const char* key;
  const char* unit;
  const char* description;
  ParamKind kind;
  double (*get)(const Params&);
  void (*set)(Params&, double);  ///< callers pass whole numbers for Integer, an index for Choice
  std::vector<std::string> choices;  ///< Choice: the accepted names, by value
};

/// All parameters, in document order.
const std::vector<ParamInfo>& paramTable();

/// Looks a parameter up by its dotted key; nullptr when there is none.
const ParamInfo* findParam(const std::string& key);

/// The value of a parameter as a double (a choice's index).
double paramValue(const Params& params, const ParamInfo& info);
/// The value as the YAML files write it: a choice's name, a number with 17 digits.
std::string paramText(const Params& params, const ParamInfo& info);

/// One violated rule: which parameter, its value, and the rule in words.
struct ParamError {
  std::string key;
  double value = 0.0;
  std::string rule;
  std::string message() const;  ///< "KEY = VALUE: RULE"
};

/// Checks every rule; an empty result means the set is valid.
std::vector<ParamError> validate(const Params& params);

/// Derived bounds the validation and the tests use.
double forceComponentBound(double lambda_a);                      ///< e^{λ_a} − 1 (eqs. 6, 7)
double totalForceBound(const GuidanceParams& g);                  ///< Lemma 1: 2k(e^{λ_a} − 1)
double proposition3Bound(double lambda_a, double k, double v_u);  ///< λ_a − ln((v_u + k)/k)
double proposition3MinGain(double lambda_a, double v_u);          ///< v_u/(e^{λ_a} − 1)

}  // namespace conav::core
