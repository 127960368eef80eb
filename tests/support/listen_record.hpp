// What the loopback tests' listener nodes (tests/ros/listen_node.cpp, tests/dds/listen_node.cpp) record of the
// lab's markers, TF and simulated pose, and the JSON they write for the loopback scripts to check.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <fstream>
#include <set>
#include <string>

namespace conav::test {

struct ListenRecord {
  std::set<std::string> namespaces, marker_frames, tf_pairs;
  std::size_t marker_messages = 0, tf_messages = 0, poses = 0;
  double first_pose = -1.0, last_pose = -1.0;

  /// A simulated pose arrived at `now` (s, the listener's wall clock).
  void addPose(double now) {
    if (first_pose < 0) first_pose = now;
    last_pose = now;
    ++poses;
  }

  /// OUT as JSON: the counts, the namespaces and frames seen, and the simulated pose's mean rate.
  void write(const std::string& out) const {
    nlohmann::json j;
    j["marker_messages"] = marker_messages;
    j["namespaces"] = namespaces;
    j["marker_frames"] = marker_frames;
    j["tf_messages"] = tf_messages;
    j["tf"] = tf_pairs;
    j["sim_poses"] = poses;
    j["sim_pose_rate_hz"] =
        poses > 1 && last_pose > first_pose ? static_cast<double>(poses - 1) / (last_pose - first_pose) : 0.0;
    std::ofstream(out) << j.dump(2) << "\n";
  }
};

}  // namespace conav::test
