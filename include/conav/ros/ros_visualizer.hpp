// What conav-ros shows the rest of the lab: RViz markers of the guidance, the
// robot's TF frame, and, when the plant is simulated (hardware in the loop),
// the simulated robot's pose. An EpisodeObserver on the real-time runner's log
// thread, so nothing here ever runs on the force loop; it reads the runner's
// GuidanceView, which the loop hands over wait-free at the marker rate.
//
// MarkerArray on `markers_topic`, frame `frame_id`, one namespace per element:
//   obstacles (cylinders), path (P, a line strip), goal_predicted (q_g of eq. 4),
//   goal_planned (q_g as extended by Algorithm 1, an arrow along its heading),
//   f_c, f_o, f (arrows at the robot, 0.5 m per unit of world force),
//   detection_radius (a circle of radius d), robot (a cylinder of radius R).
// TF: `frame_id` → `robot_frame` on /tf (tf2_msgs/TFMessage).
#pragma once

#include <cstdint>
#include <string>

#include <ros/ros.h>

#include "conav/core/params.hpp"
#include "conav/rt/realtime_runner.hpp"
#include "conav/sim/episode.hpp"

namespace conav::ros {

struct RosVisualizerOptions {
  std::string markers_topic = "conav/markers";  ///< empty: no markers
  std::string frame_id = "world";                ///< the motion-capture (world) frame
  std::string robot_frame = "conav_robot";       ///< the robot's TF child frame (empty: no TF)
  double rate_hz = 20.0;                         ///< markers and TF
  std::string sim_pose_topic;                    ///< the simulated robot's PoseStamped (empty: none)
  double sim_pose_rate_hz = 120.0;
  double force_scale = 0.5;                      ///< marker length per unit of world force (m)
};

class RosVisualizer final : public sim::EpisodeObserver {
 public:
  RosVisualizer(::ros::NodeHandle& nh, RosVisualizerOptions options, const core::Params& params,
                rt::RealtimeRunner& runner);
  void onStep(const sim::StepRecord& record, const core::GuidanceController& guidance) override;

  std::uint64_t markersPublished() const { return markers_published_; }
  std::uint64_t posesPublished() const { return poses_published_; }

 private:
  void publishMarkers(const rt::GuidanceView& view);

  RosVisualizerOptions options_;
  double detection_radius_, robot_radius_, angular_gain_;
  rt::RealtimeRunner& runner_;
  ::ros::Publisher markers_pub_, tf_pub_, pose_pub_;
  double next_pose_t_ = 0.0;
  std::uint64_t markers_published_ = 0, poses_published_ = 0;
};

}  // namespace conav::ros
