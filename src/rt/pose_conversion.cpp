#include "conav/rt/pose_conversion.hpp"

#include <cmath>
#include <cstdio>

namespace conav::rt {

double yawOf(double qx, double qy, double qz, double qw) {
  const double n = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
  if (n > 0.0) {
    qx /= n;
    qy /= n;
    qz /= n;
    qw /= n;
  }
  return std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

bool planarPose(const RigidBodyPose& b, const BodyCalibration& c, core::Pose2& out, char* why, std::size_t why_size) {
  const double values[] = {b.px, b.py, b.pz, b.qx, b.qy, b.qz, b.qw};
  bool finite = true;
  for (double v : values) finite = finite && std::isfinite(v);
  const double qn = std::sqrt(b.qx * b.qx + b.qy * b.qy + b.qz * b.qz + b.qw * b.qw);
  const char* problem = !finite ? "non-finite value" : (qn < 1e-3 ? "zero quaternion (tracking lost?)" : nullptr);
  if (problem != nullptr) {
    if (why != nullptr && why_size > 0)
      std::snprintf(why, why_size, "%s: position [%g, %g, %g], orientation [%g, %g, %g, %g]", problem, b.px, b.py,
                    b.pz, b.qx, b.qy, b.qz, b.qw);
    return false;
  }
  const double theta = core::wrapAngle(yawOf(b.qx, b.qy, b.qz, b.qw) + c.yaw_offset);
  const core::Pose2 q{b.px + c.axle_offset * std::cos(theta), b.py + c.axle_offset * std::sin(theta), theta};
  if (!q.isFinite()) {  // a non-finite calibration, or a position so large that the offset overflows it
    if (why != nullptr && why_size > 0)
      std::snprintf(why, why_size, "no finite pose: position [%g, %g], calibration yaw %g rad, axle %g m", b.px, b.py,
                    c.yaw_offset, c.axle_offset);
    return false;
  }
  out = q;
  return true;
}

}  // namespace conav::rt
