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

struct GuidanceParams {
  double k = 3.0;                  ///< eq. 2 gain (paper: 3.0)
  double lambda_a = 0.4;           ///< f_c activation distance (paper: 0.4)
  double c_min = 0.05;             ///< eq. 7 dead band around the path
  double c_max = 0.30;             ///< eq. 7 saturation distance
  double c_act = 1.0;              ///< eq. 7 cut-off: farther paths are ignored
  double detection_radius = 1.5;   ///< d: obstacles with edge within d are active
  double angular_gain = 1.0;       ///< f_ω = gain · F·n (design brief)
  double path_irrelevance = 0.5;   ///< Alg. 2 line 2: |end(P) − q_g| above this → P irrelevant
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
  double goal_bias = 0.1;           ///< probability of sampling q_g
  double goal_tolerance = 0.05;     ///< goal region radius (m)
  double goal_heading_tolerance = 1.5707963267948966; ///< goal region heading half-width (rad)
  double max_edge_length = 0.6;     ///< steering rollouts stop after this arc length (m)
  double rollout_step = 0.02;       ///< integration/collision-check step along rollouts (m)
  double near_radius = 0.8;         ///< eq. 5 radius of the parent/rewire neighbour sets
  double max_curvature = 5.0;       ///< |κ| limit of every rollout (1/m)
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
struct StylusParams {
  double v_at_limit = 2.0;        ///< v commanded at full forward travel (m/s)
  double w_at_limit = 10.0;       ///< ω commanded at full left travel (rad/s)
  double force_scale = 3.3;       ///< N rendered for a force equal to a full-travel command (Touch peak: 3.3 N)
  double hand_stiffness = 2000.0; ///< the hand as a spring toward where the person wants the stylus (N/m)
  double hand_damping = 19.0;     ///< hand damping (N·s/m), ≈ critical with the 45 g tip
  double reaction_delay = 0.0;    ///< the hand acts on what it intended and felt this long ago (s)
};

struct SimParams {
  double dt = 0.001;           ///< Δt: physics and force-loop step (s), 1 kHz
  double timeout = 60.0;       ///< episode time limit (s)
  double replan_period = 0.1;  ///< deterministic schedule: plan every this many seconds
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

  /// t_ahead = v_max / a_max (Table I).
  double tAhead() const { return robot.v_max / robot.a_max; }
};

/// One introspectable parameter: its dotted key, unit, meaning and a reference.
struct ParamInfo {
  const char* key;
  const char* unit;
  const char* description;
  double* (*real)(Params&);  ///< non-null for real-valued parameters
  int* (*integer)(Params&);  ///< non-null for integer parameters
};

/// All parameters, in document order.
const std::vector<ParamInfo>& paramTable();

/// Looks a parameter up by its dotted key; nullptr when there is none.
const ParamInfo* findParam(const std::string& key);

/// The value of a parameter as a double.
double paramValue(const Params& params, const ParamInfo& info);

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
