// `conav import --bag`: a bag written here with rosbag's own API (the topics of launch/lab.launch) imports to
// the same run as the CSV pair of the same numbers, its stylus to the commands conav-ros's mapping gives,
// and a bag without a topic is refused naming it, with nothing written. Only with -DCONAV_WITH_ROS=ON.
#include <gtest/gtest.h>

#include <unistd.h>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <rosbag/bag.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "conav/config/params_yaml.hpp"
#include "conav/io/recorded_run.hpp"
#include "conav/replay/bag_import.hpp"
#include "support/conav_cli.hpp"
#include "support/errors.hpp"

namespace fs = std::filesystem;
using namespace conav;

namespace {

// One folder per process, so that two builds testing on one machine do not share it.
const fs::path kDir = fs::temp_directory_path() / ("conav_test_bag_import_" + std::to_string(::getpid()));
const double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The recording, on one clock from 0: the robot's pose at 100 Hz on an arc (frame 7 lost, frames 20-29
/// a blackout), the command at 50 Hz, the stylus at 100 Hz from t = 0.05 s.
struct Recording {
  std::vector<double> pose_t, x, y, theta, cmd_t, v, w, stylus_t;
};

Recording recording() {
  Recording r;
  for (int i = 0; i < 60; ++i) {
    const double t = 0.01 * i;
    r.pose_t.push_back(t);
    const bool lost = i == 7 || (i >= 20 && i < 30);
    r.x.push_back(lost ? kNaN : 0.3 * t + 0.1);
    r.y.push_back(lost ? kNaN : 0.05 * t * t - 0.2);
    r.theta.push_back(lost ? kNaN : 0.4 * t + 3.0);  // wraps past pi: the import keeps it continuous
  }
  for (int i = 0; i < 30; ++i) {
    r.cmd_t.push_back(0.02 * i);
    r.v.push_back(0.01 * i);
    r.w.push_back(-0.02 * i);
  }
  for (int i = 5; i < 60; ++i) r.stylus_t.push_back(0.01 * i);
  return r;
}

/// ros::Time of recording time t on an epoch clock, in whole nanoseconds.
ros::Time stamp(double t) { return ros::Time(1766300000, 0) + ros::Duration(t); }

void writeBag(const fs::path& path, const Recording& r, bool with_stylus) {
  rosbag::Bag bag;
  bag.open(path.string(), rosbag::bagmode::Write);
  for (std::size_t i = 0; i < r.cmd_t.size(); ++i) {
    geometry_msgs::Twist m;
    m.linear.x = r.v[i];
    m.angular.z = r.w[i];
    bag.write("/jetbot/cmd_vel", stamp(r.cmd_t[i]), m);
  }
  for (std::size_t i = 0; i < r.pose_t.size(); ++i) {
    geometry_msgs::PoseStamped m;
    m.header.stamp = stamp(r.pose_t[i]);
    m.pose.position.x = r.x[i];
    m.pose.position.y = r.y[i];
    m.pose.orientation.z = std::isnan(r.theta[i]) ? kNaN : std::sin(r.theta[i] / 2);
    m.pose.orientation.w = std::isnan(r.theta[i]) ? kNaN : std::cos(r.theta[i] / 2);
    bag.write("/vrpn_client_node/jetbot/pose", stamp(r.pose_t[i]), m);
  }
  if (with_stylus)
    for (const double t : r.stylus_t) {
      // 1/8 of the forward travel past the 2 mm dead band (+y), 1/20 of the left travel (-x).
      geometry_msgs::PoseStamped m;
      m.pose.position.y = 0.002 + 0.125 * 0.033;
      m.pose.position.x = -(0.002 + 0.05 * 0.078);
      bag.write("/phantom/pose", stamp(t), m);
    }
  bag.close();
}

void writeCsvPair(const fs::path& poses, const fs::path& commands, const Recording& r) {
  std::FILE* p = std::fopen(poses.c_str(), "w");
  std::fprintf(p, "t,x,y,theta\n");
  for (std::size_t i = 0; i < r.pose_t.size(); ++i)
    std::fprintf(p, "%.17g,%.17g,%.17g,%.17g\n", r.pose_t[i], r.x[i], r.y[i], std::remainder(r.theta[i], 2 * M_PI));
  std::fclose(p);
  std::FILE* c = std::fopen(commands.c_str(), "w");
  std::fprintf(c, "t,v,w\n");
  for (std::size_t i = 0; i < r.cmd_t.size(); ++i) std::fprintf(c, "%.17g,%.17g,%.17g\n", r.cmd_t[i], r.v[i], r.w[i]);
  std::fclose(c);
}

core::Params params() { return config::loadParams(std::string(CONAV_SOURCE_DIR) + "/configs/lab.yaml"); }

void expectSame(double a, double b, const char* what, std::size_t k) {
  if (std::isnan(a) || std::isnan(b)) {
    EXPECT_TRUE(std::isnan(a) && std::isnan(b)) << what << " at step " << k << ": " << a << " vs " << b;
    return;
  }
  EXPECT_NEAR(a, b, 1e-12) << what << " at step " << k;
}

}  // namespace

TEST(BagImport, SameRunAsTheCsvPairOfTheSameNumbers) {
  ASSERT_TRUE(replay::bagSupported());
  fs::create_directories(kDir);
  const Recording r = recording();
  writeBag(kDir / "same.bag", r, false);
  writeCsvPair(kDir / "poses.csv", kDir / "commands.csv", r);
  const io::RecordedRun bag = replay::importBag(kDir / "same.bag", {}, params());
  const io::RecordedRun csv = io::importCsvPair(kDir / "poses.csv", kDir / "commands.csv", params());
  ASSERT_EQ(bag.t.size(), csv.t.size());
  ASSERT_EQ(bag.t.size(), 581u);  // from the first command to the last (0.58 s; the poses go on to 0.59) at 1 ms
  EXPECT_EQ(bag.valid(), csv.valid());
  EXPECT_LT(bag.valid(), bag.t.size());  // the blackout stays a gap
  for (std::size_t k = 0; k < bag.t.size(); ++k) {
    expectSame(bag.t[k], csv.t[k], "t", k);
    expectSame(bag.pose[k].x, csv.pose[k].x, "x", k);
    expectSame(bag.pose[k].y, csv.pose[k].y, "y", k);
    const double a = bag.pose[k].theta, b = csv.pose[k].theta;
    expectSame(std::isnan(a) ? a : std::remainder(a - b, 2 * M_PI), std::isnan(b) ? b : 0.0, "theta", k);
    expectSame(bag.command[k].v, csv.command[k].v, "v", k);
    expectSame(bag.command[k].w, csv.command[k].w, "w", k);
  }
  EXPECT_TRUE(bag.hand.empty());  // no stylus topic in the bag: no stylus
  // Hand-computed from the recording: the pose at 0.105 s halfway between frames 10 and 11, the blackout's
  // steps without a pose, the command of 0.10 s held at 0.119 s.
  EXPECT_NEAR(bag.pose[105].x, 0.3 * 0.105 + 0.1, 1e-12);
  EXPECT_TRUE(std::isnan(bag.pose[250].x));
  EXPECT_NEAR(bag.command[119].v, 0.05, 1e-12);
}

TEST(BagImport, StylusBecomesTheCommandOfConavRosMapping) {
  fs::create_directories(kDir);
  writeBag(kDir / "stylus.bag", recording(), true);
  const io::RecordedRun run = replay::importBag(kDir / "stylus.bag", {}, params());
  ASSERT_EQ(run.hand.size(), run.t.size());
  // Before the stylus's first message (0.05 s) the device sends no command.
  EXPECT_EQ(run.hand[49].v, 0.0);
  // 1/8 of the travel at 2 m/s full travel = 0.25 m/s; 1/20 at 10 rad/s = 0.5 rad/s (under robot.v_max, w_max).
  EXPECT_NEAR(run.hand[50].v, 0.25, 1e-9);
  EXPECT_NEAR(run.hand[300].w, 0.5, 1e-9);
}

TEST(BagImport, MissingTopicIsNamedAndNothingIsWritten) {
  fs::create_directories(kDir);
  writeBag(kDir / "nostylus.bag", recording(), false);
  replay::BagTopics t;
  t.pose = "/mocap/robot/pose";
  const std::string missing =
      test::errorOf<io::RunInputError>([&] { replay::importBag(kDir / "nostylus.bag", t, params()); });
  EXPECT_NE(missing.find("'/mocap/robot/pose'"), std::string::npos) << missing;
  EXPECT_NE(missing.find("--pose-topic"), std::string::npos) << missing;
  // A stylus topic asked for by name is required; a command topic of another type is refused.
  replay::BagTopics s;
  s.stylus_required = true;
  EXPECT_THROW(replay::importBag(kDir / "nostylus.bag", s, params()), io::RunInputError);
  replay::BagTopics c;
  c.command = "/vrpn_client_node/jetbot/pose";
  const std::string wrong_type =
      test::errorOf<io::RunInputError>([&] { replay::importBag(kDir / "nostylus.bag", c, params()); });
  EXPECT_NE(wrong_type.find("not geometry_msgs/Twist"), std::string::npos) << wrong_type;
  // Through the command line: exit 2, the topic named, no folder.
  const fs::path out = kDir / "refused";
  fs::remove_all(out);
  const auto res = test::runConav(CONAV_EXE, "import --bag " + (kDir / "nostylus.bag").string() +
                                                 " --stylus-topic /omni1/pose --config " + CONAV_SOURCE_DIR +
                                                 "/configs/lab.yaml --out " + out.string());
  EXPECT_EQ(res.code, 2) << res.output;
  EXPECT_NE(res.output.find("'/omni1/pose'"), std::string::npos) << res.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(BagImport, CommandLineWritesARunFolderWithTheStylus) {
  fs::create_directories(kDir);
  writeBag(kDir / "cli.bag", recording(), true);
  const fs::path out = kDir / "cli-run";
  fs::remove_all(out);
  const auto res = test::runConav(CONAV_EXE, "import --bag " + (kDir / "cli.bag").string() + " --config " +
                                                 CONAV_SOURCE_DIR + "/configs/lab.yaml --out " + out.string());
  ASSERT_EQ(res.code, 0) << res.output;
  const io::RecordedRun back = io::readRunFolder(out);
  ASSERT_EQ(back.hand.size(), 581u);
  EXPECT_NEAR(back.hand[300].v, 0.25, 1e-9);  // through log.csv's v_op (%.9g)
  EXPECT_TRUE(back.measured);
  // With the stylus the replay runs closed loop too.
  const fs::path rep = kDir / "cli-replay";
  fs::remove_all(rep);
  const auto r = test::runConav(CONAV_EXE, "replay " + out.string() + " --plant kinematic --no-figure --out " + rep.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(rep / "replay.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"available\": true"), std::string::npos) << text;
}
