// What conav-ros does with the numbers in incoming messages, ROS-free (conav::rt): a motion-capture pose
// (geometry_msgs/PoseStamped) to q_r, a stylus position (Geomagic Touch) to a command and a force back, and
// an obstacle list (conav/ObstacleArray) onto the board. Rejected or finite, never a crash.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "conav/rt/haptic_mapping.hpp"
#include "conav/rt/obstacle_board.hpp"
#include "conav/rt/pose_conversion.hpp"

namespace {

struct Reader {
  const std::uint8_t* data;
  std::size_t size, at = 0;
  double next() {
    double v = 0.0;
    if (at + sizeof v <= size) std::memcpy(&v, data + at, sizeof v);
    at += sizeof v;
    return v;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader r{data, size};
  conav::rt::RigidBodyPose body{r.next(), r.next(), r.next(), r.next(), r.next(), r.next(), r.next()};
  conav::rt::BodyCalibration cal{r.next(), r.next()};
  conav::core::Pose2 q;
  char why[128];
  if (conav::rt::planarPose(body, cal, q, why, sizeof why) && !q.isFinite()) std::abort();

  conav::rt::HapticMapping map;
  const conav::rt::Vec3 stylus(r.next(), r.next(), r.next());
  const conav::core::Twist u = map.command(stylus);
  const bool finite_in = std::isfinite(stylus.x()) && std::isfinite(stylus.y()) && std::isfinite(stylus.z());
  if (finite_in && (!std::isfinite(u.v) || !std::isfinite(u.w))) std::abort();
  const conav::core::ForceCommand f{r.next(), r.next()};
  const conav::rt::Vec3 F = map.deviceForce(f);
  if (std::isfinite(f.v) && std::isfinite(f.w) && !(F.norm() <= map.force_max * (1.0 + 1e-9))) std::abort();
  (void)map.commandForce(F);

  conav::rt::ObstacleBoard board({{conav::core::Vec2(0.0, 0.0), 0.3}});
  std::vector<conav::core::Circle> dynamic;
  while (r.at + 3 * sizeof(double) <= size && dynamic.size() < 64)
    dynamic.push_back({conav::core::Vec2(r.next(), r.next()), r.next()});
  board.setDynamic(dynamic);
  board.refresh();
  if (board.current().empty()) std::abort();  // the fixed obstacle stays
  return 0;
}
