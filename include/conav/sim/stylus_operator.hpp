// The virtual pilot holding the MuJoCo stylus (models/stylus.xml, a Geomagic
// Touch stand-in), as an Operator. Every tick:
//   1. the pilot forms its intent q̇_u (eq. 9's PD pilot, VirtualPilot);
//   2. the device renders the feedback f as motor forces on the stylus:
//      F_x = force_scale · f_v / v_at_limit, F_y = force_scale · f_ω / w_at_limit
//      (clipped to the device's ±3.3 N);
//   3. the hand, a spring-damper of stiffness K_h, pulls the stylus toward where
//      the person wants it: the position of the intent, moved by force_gain
//      times the force it feels (the "reasonable human" of Assumption 3 goes
//      along with f: gain 1), both as they were reaction_delay ago; it also
//      holds against the centring spring. The intent carries seeded noise
//      (stylus.intent_noise_v/w, an Ornstein-Uhlenbeck process of correlation
//      time intent_noise_tau): a person's wandering aim;
//   4. one physics step of the stylus; its travel maps back to the command:
//      v = v_at_limit · x / x_range, ω = w_at_limit · y / y_range.
// The operator models (operator_models.hpp, docs/operators.md), each off by default, make the hand a person's:
// a reaction time drawn per trial and per event, intermittent re-planning of the aim held between re-plans,
// signal-dependent noise on the aim, an impedance drawn per trial, and an adversary's excursions toward the
// nearest obstacle with the force ignored. stylus.preset picks a set of them. All draws come from the seed.
// At equilibrium x = x(q̇_u + f) + F/(K_h + k_spring): with a stiff, delay-free
// hand the command tends to eq. 9's q̇_u + f (tests/sim/test_stylus_operator.cpp).
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "conav/core/moving_obstacles.hpp"
#include "conav/core/operator.hpp"
#include "conav/core/pilot.hpp"
#include "conav/core/random.hpp"
#include "conav/sim/mujoco_scene.hpp"
#include "conav/sim/operator_models.hpp"

namespace conav::sim {

/// The stylus's state, for renderers and logs.
struct StylusState {
  double x = 0.0, y = 0.0;            ///< tip travel (m): + forward, + left
  double device_fx = 0.0, device_fy = 0.0;  ///< rendered feedback force (N)
  double hand_fx = 0.0, hand_fy = 0.0;      ///< the hand's force (N)
};

class StylusOperator final : public core::Operator {
 public:
  /// The hand of `stylus` around eq. 9's pilot of `pilot`, stepped every `dt` (sim.dt, one step per
  /// force-loop tick). `seed` draws the intent noise and the operator models (the same seed, the same hand);
  /// `stylus.preset` is applied here. `obstacles` (at t = 0, moving by `motions`, one per obstacle or none) are
  /// what an adversarial hand heads for: the one nearest when an excursion starts, where it is at each tick.
  StylusOperator(const core::StylusParams& stylus, const core::PilotParams& pilot, double dt, std::uint64_t seed = 1,
                 const std::string& models_dir = modelsDir(), std::vector<core::Circle> obstacles = {},
                 std::vector<core::ObstacleMotion> motions = {});
  ~StylusOperator() override;
  void reset(const core::Pose2& start, const core::Pose2& goal) override;
  /// The pilot re-aims; the hand acts on the new intent after its reaction time, through its delay line. A
  /// goal switch is an event, so the reaction time is drawn anew (stylus.reaction: ex_gaussian).
  void setGoal(const core::Pose2& goal) override {
    pilot_.reset(goal);
    onEvent();
  }
  core::OperatorOutput act(const core::OperatorInput& input) override;
  bool finished() const override { return pilot_.arrived(); }
  const char* name() const override { return "stylus"; }

  const StylusState& stylus() const { return stylus_; }
  double rangeX() const { return range_x_; }
  double rangeY() const { return range_y_; }
  /// Stylus travel ↔ command, the device's mapping (both ways).
  core::Twist commandOf(double x, double y) const;
  void travelOf(const core::Twist& command, double& x, double& y) const;

  /// An event the hand reacts to (a goal switch, an adversarial excursion): its reaction time is drawn anew.
  void onEvent();
  /// The effective hand parameters (the preset applied), this trial's reaction time and impedance.
  const core::StylusParams& params() const { return params_; }
  double reactionTime() const { return reaction_time_; }
  const HandImpedance& impedance() const { return impedance_; }
  /// Whether the hand is on an adversarial excursion now.
  bool adversarial() const { return adversary_.active(); }

 private:
  struct Felt {
    core::Twist intent;
    double fx = 0.0, fy = 0.0;
    bool adversarial = false;  ///< the intent was an excursion's: the hand ignores the force
  };
  /// Steps 1 and 3's intent: the pilot's (with its wander), or an excursion's toward the nearest obstacle.
  core::Twist intentOf(const core::OperatorInput& in);
  /// Step 3's aim (stylus travel) from what the hand felt, re-planned when the intermittent clock says so.
  void aimAt(const Felt& felt);
  core::StylusParams params_;
  double dt_;
  core::VirtualPilot pilot_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  int qx_ = -1, qy_ = -1, vx_ = -1, vy_ = -1;
  int motor_x_ = -1, motor_y_ = -1, hand_x_ = -1, hand_y_ = -1;
  double range_x_ = 0.0, range_y_ = 0.0, spring_x_ = 0.0, spring_y_ = 0.0, max_device_force_ = 0.0;
  std::deque<Felt> delay_line_;
  StylusState stylus_;
  std::uint64_t seed_;
  core::Random noise_rng_;
  double noise_v_ = 0.0, noise_w_ = 0.0;
  core::PilotParams pilot_params_;
  std::vector<core::Circle> obstacles_;
  core::Random model_rng_;  ///< the operator models' draws, apart from the intent noise's
  double reaction_time_ = 0.0;
  HandImpedance impedance_;
  IntermittentClock clock_;
  AdversaryClock adversary_;
  std::vector<core::ObstacleMotion> motions_;
  int adversary_target_ = -1;  ///< the obstacle of the excursion, an index into obstacles_
  std::vector<core::Circle> obstacles_now_;  ///< scratch: the obstacles where they are now
  /// Obstacle i's centre at episode time t.
  core::Vec2 obstacleCentre(std::size_t i, double t) const;
  double aim_x_ = 0.0, aim_y_ = 0.0;  ///< the held aim (stylus travel)
};

}  // namespace conav::sim
