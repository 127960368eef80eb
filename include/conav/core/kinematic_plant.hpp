// The paper's exact model: eq. 8, explicit Euler on the unicycle (eq. 1) with
// the total command q̇_tot of eq. 9, a circular footprint of radius R.
#pragma once

#include <vector>

#include "conav/core/plant.hpp"

namespace conav::core {

class KinematicPlant final : public Plant {
 public:
  KinematicPlant(double robot_radius, std::vector<Circle> obstacles);
  void reset(const Pose2& start) override;
  void step(const Twist& command, double dt) override;
  const PlantState& state() const override { return state_; }
  const char* name() const override { return "kinematic"; }

 private:
  void updateContact();
  double radius_;
  std::vector<Circle> obstacles_;
  PlantState state_;
};

}  // namespace conav::core
