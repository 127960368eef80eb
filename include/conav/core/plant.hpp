// The Plant seam: what is driven. Takes a unicycle command [v, ω], advances,
// reports q_r, q̇_r and contact. Implementations: KinematicPlant (eq. 8, here),
// MujocoPlant (sim layer), a hardware plant (ros layer). Nothing above this
// seam knows which one it drives.
#pragma once

#include <limits>

#include "conav/core/geometry.hpp"

namespace conav::core {

struct PlantState {
  double t = 0.0;           ///< plant time (s)
  Pose2 pose;               ///< q_r
  PoseRate velocity;        ///< q̇_r
  Twist twist;              ///< body-frame [v, ω] actually achieved
  bool collided = false;    ///< robot geometry touches an obstacle now
  double clearance = 0.0;   ///< closest robot geometry to any obstacle (m), +inf if none
};

class Plant {
 public:
  virtual ~Plant() = default;
  /// Places the robot at rest at `start`, time 0.
  virtual void reset(const Pose2& start) = 0;
  /// Applies `command` for `dt` seconds.
  virtual void step(const Twist& command, double dt) = 0;
  virtual const PlantState& state() const = 0;
  virtual const char* name() const = 0;
  /// How hard the plant can brake (m/s^2): the guidance's stopping distance
  /// (GuidanceController::setBrakingDeceleration). +inf, the default, for a
  /// plant that stops at once, as eq. 8's kinematic model does.
  virtual double brakingDeceleration() const { return std::numeric_limits<double>::infinity(); }
};

}  // namespace conav::core
