// From a motion-capture rigid-body pose (position + unit quaternion in a Z-up
// world frame, as geometry_msgs/PoseStamped carries it) to the planar pose
// q_r = [x, y, θ] of the robot: θ is the rotation about the world z axis, and
// the robot's reference point (the centre of the wheels' axis, eq. 1) may sit
// ahead of or behind the rigid body's origin. ROS-free.
#pragma once

#include <cstddef>

#include "conav/core/geometry.hpp"

namespace conav::rt {

struct RigidBodyPose {
  double px = 0.0, py = 0.0, pz = 0.0;
  double qx = 0.0, qy = 0.0, qz = 0.0, qw = 1.0;
};

/// Where the robot's reference point is relative to the tracked rigid body.
struct BodyCalibration {
  double yaw_offset = 0.0;    ///< θ = yaw(q) + yaw_offset (rad): rigid body axes not aligned with the robot's
  double axle_offset = 0.0;   ///< reference point = body origin + axle_offset · h(θ) (m)
};

/// Yaw (rotation about z) of a quaternion, normalised first: atan2(2(wz + xy), 1 − 2(y² + z²)).
double yawOf(double qx, double qy, double qz, double qw);

/// Converts `body` into `out`. Returns false, with the reason in `why` (if
/// given), when a number is not finite or the quaternion is (near) zero —
/// some motion-capture clients send a zero quaternion when tracking is lost.
bool planarPose(const RigidBodyPose& body, const BodyCalibration& calibration, core::Pose2& out,
                char* why = nullptr, std::size_t why_size = 0);

}  // namespace conav::rt
