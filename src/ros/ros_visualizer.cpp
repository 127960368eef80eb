#include "conav/ros/ros_visualizer.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <utility>

namespace conav::ros {

namespace {

geometry_msgs::Quaternion yawQuaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

visualization_msgs::Marker marker(const std::string& frame, const ::ros::Time& stamp, const char* ns, int id,
                                  int type, float r, float g, float b, float a = 1.0f) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.color.r = r;
  m.color.g = g;
  m.color.b = b;
  m.color.a = a;
  m.lifetime = ::ros::Duration(1.0);  // stale markers vanish when conav-ros stops
  return m;
}

geometry_msgs::Point point(double x, double y, double z = 0.0) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

// The next due time of a stream published at rate_hz off 1 ms log records: one period after the last due
// time, so the rate holds on average (not one period after the record, which rounds every gap up to whole
// milliseconds); a period or more behind, it restarts from now.
double nextDue(double due, double now, double rate_hz) {
  const double period = 1.0 / rate_hz;
  due += period;
  return due <= now ? now + period : due;
}

}  // namespace

RosVisualizer::RosVisualizer(::ros::NodeHandle& nh, RosVisualizerOptions options, const core::Params& params,
                             rt::RealtimeRunner& runner)
    : options_(std::move(options)),
      detection_radius_(params.guidance.detection_radius),
      robot_radius_(params.robot.radius),
      angular_gain_(params.guidance.angular_gain),
      runner_(runner) {
  if (!options_.markers_topic.empty()) markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>(options_.markers_topic, 4);
  if (!options_.robot_frame.empty()) tf_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 16);
  if (!options_.sim_pose_topic.empty()) pose_pub_ = nh.advertise<geometry_msgs::PoseStamped>(options_.sim_pose_topic, 16);
}

void RosVisualizer::onStep(const sim::StepRecord& r, const core::GuidanceController& /*guidance*/) {
  if (pose_pub_ && r.t >= next_pose_t_) {
    next_pose_t_ = nextDue(next_pose_t_, r.t, options_.sim_pose_rate_hz);
    geometry_msgs::PoseStamped p;
    p.header.stamp = ::ros::Time::now();
    p.header.frame_id = options_.frame_id;
    p.pose.position = point(r.pose.x, r.pose.y);
    p.pose.orientation = yawQuaternion(r.pose.theta);
    pose_pub_.publish(p);
    ++poses_published_;
  }
  // The loop hands a view over at the marker rate: publish each one as it arrives (the TF from its pose).
  const rt::GuidanceView* v = runner_.newestView();
  if (v == nullptr) return;
  const ::ros::Time now = ::ros::Time::now();
  if (tf_pub_) {
    tf2_msgs::TFMessage tf;
    geometry_msgs::TransformStamped t;
    t.header.stamp = now;
    t.header.frame_id = options_.frame_id;
    t.child_frame_id = options_.robot_frame;
    t.transform.translation.x = v->pose.x;
    t.transform.translation.y = v->pose.y;
    t.transform.rotation = yawQuaternion(v->pose.theta);
    tf.transforms.push_back(t);
    tf_pub_.publish(tf);
  }
  publishMarkers(*v);
}

void RosVisualizer::publishMarkers(const rt::GuidanceView& v) {
  if (!markers_pub_) return;
  using visualization_msgs::Marker;
  const ::ros::Time now = ::ros::Time::now();
  const std::string& frame = options_.frame_id;
  visualization_msgs::MarkerArray a;
  for (std::size_t i = 0; i < v.all.size(); ++i) {
    Marker m = marker(frame, now, "obstacles", static_cast<int>(i), Marker::CYLINDER, 0.85f, 0.35f, 0.1f);
    m.pose.position = point(v.all[i].center.x(), v.all[i].center.y(), 0.15);
    m.scale.x = m.scale.y = 2.0 * v.all[i].radius;
    m.scale.z = 0.3;
    a.markers.push_back(m);
  }
  Marker path = marker(frame, now, "path", 0, Marker::LINE_STRIP, 0.1f, 0.75f, 0.2f);
  path.scale.x = 0.02;
  for (const core::Pose2& p : v.path) path.points.push_back(point(p.x, p.y, 0.01));
  if (path.points.empty()) path.action = Marker::DELETE;
  a.markers.push_back(path);
  Marker predicted = marker(frame, now, "goal_predicted", 0, Marker::SPHERE, 0.9f, 0.1f, 0.1f, 0.5f);
  predicted.pose.position = point(v.predicted_goal.x, v.predicted_goal.y, 0.05);
  predicted.scale.x = predicted.scale.y = predicted.scale.z = 0.1;
  a.markers.push_back(predicted);
  Marker planned = marker(frame, now, "goal_planned", 0, Marker::ARROW, 0.8f, 0.1f, 0.8f);
  planned.pose.position = point(v.goal.x, v.goal.y, 0.05);
  planned.pose.orientation = yawQuaternion(v.goal.theta);
  planned.scale.x = 0.2;
  planned.scale.y = planned.scale.z = 0.04;
  a.markers.push_back(planned);
  const std::pair<const char*, core::Vec2> forces[] = {{"f_c", v.fc}, {"f_o", v.fo}, {"f", v.f}};
  const float colours[3][3] = {{0.1f, 0.2f, 0.9f}, {0.9f, 0.1f, 0.1f}, {0.0f, 0.0f, 0.0f}};
  for (int k = 0; k < 3; ++k) {
    Marker m = marker(frame, now, forces[k].first, 0, Marker::ARROW, colours[k][0], colours[k][1], colours[k][2]);
    const core::Vec2 tip = v.pose.position() + options_.force_scale * forces[k].second;
    m.points = {point(v.pose.x, v.pose.y, 0.2), point(tip.x(), tip.y(), 0.2)};
    m.scale.x = 0.02;
    m.scale.y = 0.05;
    if (!(forces[k].second.norm() > 1e-6)) m.action = Marker::DELETE;
    a.markers.push_back(m);
  }
  Marker ring = marker(frame, now, "detection_radius", 0, Marker::LINE_STRIP, 0.5f, 0.5f, 0.5f, 0.6f);
  ring.scale.x = 0.01;
  for (int i = 0; i <= 64; ++i) {
    const double a_i = 2.0 * M_PI * i / 64.0;
    ring.points.push_back(point(v.pose.x + detection_radius_ * std::cos(a_i), v.pose.y + detection_radius_ * std::sin(a_i)));
  }
  a.markers.push_back(ring);
  Marker robot = marker(frame, now, "robot", 0, Marker::CYLINDER, 0.2f, 0.4f, 0.9f);
  robot.pose.position = point(v.pose.x, v.pose.y, 0.05);
  robot.pose.orientation = yawQuaternion(v.pose.theta);
  robot.scale.x = robot.scale.y = 2.0 * robot_radius_;
  robot.scale.z = 0.1;
  a.markers.push_back(robot);
  markers_pub_.publish(a);
  ++markers_published_;
}

}  // namespace conav::ros
