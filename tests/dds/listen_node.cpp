// conav_ros2_listen: what a ROS 2 tool (RViz2, ros2 topic echo) sees of conav-ros2, as a DDS participant of its
// own with the QoS such a tool asks for (markers and TF reliable, the simulated pose best effort): for --seconds
// or until SIGINT, then OUT (JSON, the layout of tests/ros/listen_node.cpp's): the MarkerArray's namespaces and
// frames, the TF frames, the simulated pose's count and rate.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <signal.h>

#include <fstream>
#include <mutex>
#include <set>
#include <string>
#include <pthread.h>
#include <ctime>

#include "conav/dds/dds_entities.hpp"
#include "conav/dds/dds_sim_node.hpp"

#include "../support/listen_record.hpp"

namespace {
/// Waits up to `seconds` for SIGINT or SIGTERM (blocked in every thread, so none is lost to a DDS thread).
void waitForStop(const sigset_t& stops, double seconds) {
  const double end = conav::dds::steadyNow() + seconds;
  for (double left = seconds; left > 0.0; left = end - conav::dds::steadyNow()) {
    timespec ts{static_cast<time_t>(left), static_cast<long>((left - static_cast<double>(static_cast<time_t>(left))) * 1e9)};
    if (sigtimedwait(&stops, nullptr, &ts) > 0) return;  // a stop; -1: the time is up (EAGAIN) or EINTR, re-check
  }
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"conav_ros2_listen: records what conav-ros2 publishes for RViz2 and the lab"};
  std::string out;
  double seconds = 10.0;
  long domain_id = 0;
  app.add_option("--out", out)->required();
  app.add_option("--seconds", seconds)->capture_default_str();
  app.add_option("--domain-id", domain_id)->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  sigset_t stops;
  sigemptyset(&stops);
  sigaddset(&stops, SIGINT);
  sigaddset(&stops, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stops, nullptr);  // before the participant starts its threads
  std::mutex mutex;  // the readers' callbacks and the end
  conav::test::ListenRecord r;
  {
    using conav::dds::QosProfile;
    conav::dds::Participant p(static_cast<std::uint32_t>(domain_id), "/conav_listen");
    conav::dds::Reader markers(p, &visualization_msgs_msg_dds__MarkerArray__desc, "conav/markers", QosProfile::Default,
                               [&](const void* m, const std::string&) {
                                 const auto* a = static_cast<const visualization_msgs_msg_dds__MarkerArray_*>(m);
                                 std::lock_guard<std::mutex> lock(mutex);
                                 ++r.marker_messages;
                                 for (std::uint32_t i = 0; i < a->markers._length; ++i) {
                                   r.namespaces.insert(a->markers._buffer[i].ns);
                                   r.marker_frames.insert(a->markers._buffer[i].header.frame_id);
                                 }
                               });
    conav::dds::Reader tf(p, &tf2_msgs_msg_dds__TFMessage__desc, "/tf", QosProfile::Tf,
                          [&](const void* m, const std::string&) {
                            const auto* t = static_cast<const tf2_msgs_msg_dds__TFMessage_*>(m);
                            std::lock_guard<std::mutex> lock(mutex);
                            ++r.tf_messages;
                            for (std::uint32_t i = 0; i < t->transforms._length; ++i)
                              r.tf_pairs.insert(std::string(t->transforms._buffer[i].header.frame_id) + " -> " +
                                                t->transforms._buffer[i].child_frame_id);
                          });
    conav::dds::Reader pose(p, &geometry_msgs_msg_dds__PoseStamped__desc, "conav/sim_pose", QosProfile::SensorData,
                            [&](const void*, const std::string&) {
                              const double now = conav::dds::steadyNow();
                              std::lock_guard<std::mutex> lock(mutex);
                              r.addPose(now);
                            });
    waitForStop(stops, seconds);
  }
  r.write(out);
  return 0;
}
