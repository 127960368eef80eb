// `conav run`'s own runs through `conav replay` and `conav identify`, the calibration drive end to end, and
// the commands' bad input (exit 2, nothing written).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "support/conav_cli.hpp"

namespace fs = std::filesystem;
using conav::test::runConav;

namespace {

const std::string kExe = CONAV_EXE;
const std::string kSrc = CONAV_SOURCE_DIR;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "conav_test_replay_cli" / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

/// `conav run` of seed 3 (the paper's config, the pilot) on `plant` with extra arguments into `out`.
void runEpisode(const std::string& plant, const fs::path& out, const std::string& extra = "") {
  const auto r = runConav(kExe, "run --config " + kSrc + "/configs/paper.yaml --seed 3 --plant " + plant + " --out " +
                                    out.string() + " " + extra);
  ASSERT_EQ(r.code, 0) << r.output;
}

/// `conav run` of the paper's config on the scene `scenario` (under the source tree) with `args` into `out`;
/// returns its summary.json.
nlohmann::json runScene(const std::string& scenario, const std::string& args, const fs::path& out) {
  const auto r = runConav(kExe, "run --config " + kSrc + "/configs/paper.yaml --scenario " + kSrc + "/" + scenario +
                                    " " + args + " --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.output;
  return r.code == 0 ? readJson(out / "summary.json") : nlohmann::json::object();
}

/// A PNG's width and height from its IHDR chunk (bytes 16-23, big-endian).
std::pair<unsigned, unsigned> pngSize(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  unsigned char b[24] = {};
  in.read(reinterpret_cast<char*>(b), 24);
  const auto be = [&](int i) { return (unsigned(b[i]) << 24) | (unsigned(b[i + 1]) << 16) | (unsigned(b[i + 2]) << 8) | b[i + 3]; };
  return {be(16), be(20)};
}

}  // namespace

class OwnRunReplay : public ::testing::TestWithParam<std::string> {};

// The run's commands through the same plant and config reproduce its poses: the log's %.9g poses are the
// only difference, far below a micrometre.
TEST_P(OwnRunReplay, ReproducesTheRun) {
  const std::string plant = GetParam();
  const fs::path run = scratch("own_" + plant), out = scratch("own_" + plant + "_replay");
  runEpisode(plant, run);
  const auto r = runConav(kExe, "replay " + run.string() + " --plant " + plant + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = readJson(out / "replay.json");
  EXPECT_LT(j.at("rms_position_m").get<double>(), 1e-6) << r.output;
  EXPECT_LT(j.at("max_position_m").get<double>(), 1e-6);
  EXPECT_GT(j.at("compared_poses").get<long>(), 1000);
  EXPECT_TRUE(fs::exists(out / "divergence.csv"));
  EXPECT_TRUE(fs::exists(out / "replay.png"));
  // The other plant does not reproduce it: the comparison can fail.
  const std::string other = plant == "mujoco" ? "kinematic" : "mujoco";
  const fs::path out2 = scratch("own_" + plant + "_as_" + other);
  ASSERT_EQ(runConav(kExe, "replay " + run.string() + " --plant " + other + " --out " + out2.string()).code, 0);
  EXPECT_GT(readJson(out2 / "replay.json").at("rms_position_m").get<double>(), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Plants, OwnRunReplay, ::testing::Values("kinematic", "mujoco"));

// A MuJoCo run with a 50 ms command link: identify finds the delay from the poses and the commands as sent.
TEST(Identify, RecoversTheCommandDelay) {
  const fs::path run = scratch("delayed"), out = scratch("delayed_fit");
  runEpisode("mujoco", run, "--set latency.command_delay=0.05");
  // Identify starts from a model without the delay (the paper's config).
  const auto r = runConav(kExe, "identify " + run.string() + " --fit latency.command_delay --plant mujoco --config " +
                                    kSrc + "/configs/paper.yaml --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = readJson(out / "identify.json");
  const double delay = j.at("combinations").at(0).at("estimate").get<double>();
  EXPECT_NEAR(delay, 0.05, 0.005) << r.output;
  EXPECT_LT(j.at("divergence_after").at("mean_rms_position_m").get<double>(), 1e-6);
  EXPECT_GT(j.at("divergence_before").at("mean_rms_position_m").get<double>(), 1e-3);
  // fitted.yaml is a config: the replay with it reproduces the run.
  const fs::path again = scratch("delayed_refit");
  ASSERT_EQ(runConav(kExe, "replay " + run.string() + " --plant mujoco --config " + (out / "fitted.yaml").string() +
                               " --out " + again.string())
                .code,
            0);
  EXPECT_LT(readJson(again / "replay.json").at("rms_position_m").get<double>(), 1e-6);
}

// The mass is fitted with the servo gain only from runs that both drive straight and turn in place (their two
// inertias grow differently with it); from straight runs alone it is reported as not determined, with the
// seconds of each that the runs hold.
TEST(Identify, FitsTheMassWithTheGainsOnlyFromStraightRunsAndTurns) {
  const fs::path dir = scratch("mass");
  fs::create_directories(dir);
  std::ofstream(dir / "straight.csv") << "t,v,w\n0,0,0\n0.2,0.5,0\n1.2,0,0\n1.6,0,0\n";
  std::ofstream(dir / "both.csv") << "t,v,w\n0,0,0\n0.2,0.5,0\n1.2,0,0\n1.6,0,6\n2.4,0,0\n2.8,0,0\n";
  for (const std::string name : {"straight", "both"}) {
    const fs::path run = dir / (name + "_run"), fit = dir / (name + "_fit");
    ASSERT_FALSE(runScene("tests/replay/calibration.yaml", "--operator script --script " + (dir / (name + ".csv")).string() +
                                                               " --condition none --plant mujoco",
                          run)
                     .empty());
    const auto r = runConav(kExe, "identify " + run.string() + " --fit profile.servo_kv,profile.chassis_mass --plant "
                                  "mujoco --max-evaluations 4 --out " + fit.string());
    ASSERT_EQ(r.code, 0) << r.output;
    const nlohmann::json j = readJson(fit / "identify.json");
    bool fitted = false, undetermined = false;
    for (const auto& p : j.at("parameters")) fitted = fitted || p.at("key") == "profile.chassis_mass";
    for (const auto& u : j.at("not_determined"))
      if (u.at("key") == "profile.chassis_mass") {
        undetermined = true;
        // 1.0 s at 0.5 m/s straight (>= 0.2 v_max), no turn.
        EXPECT_NE(u.at("reason").get<std::string>().find("1.00 s straight, 0.00 s turning"), std::string::npos) << u;
      }
    EXPECT_EQ(fitted, name == "both") << j.dump(1);
    EXPECT_EQ(undetermined, name == "straight") << j.dump(1);
  }
}

// The calibration drive through `conav run`, imported back as a CSV pair and replayed on the same plant.
TEST(CalibrationDrive, RunsImportsAndReplays) {
  const fs::path run = scratch("drive");
  const nlohmann::json s =
      runScene("tests/replay/calibration.yaml", "--operator script --condition none --plant kinematic", run);
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(s.at("outcome"), "operator_stopped");
  EXPECT_EQ(s.at("operator"), "script");
  EXPECT_NEAR(s.at("duration_s").get<double>(), 38.5, 0.01);
  // The poses every 10 ms and the commands as two CSV files, as a lab's logger would write them.
  const fs::path dir = scratch("drive_csv");
  fs::create_directories(dir);
  {
    std::ifstream log(run / "log.csv");
    std::ofstream poses(dir / "poses.csv"), commands(dir / "commands.csv");
    poses << "t,x,y,theta\n";
    std::string line;
    std::getline(log, line);
    for (int k = 0; std::getline(log, line); ++k)
      if (k % 10 == 0) poses << line.substr(0, line.find(',', line.find(',', line.find(',', line.find(',') + 1) + 1) + 1)) << "\n";
    std::ifstream cmd(run / "commands.csv");
    commands << cmd.rdbuf();
  }
  const fs::path imported = scratch("drive_imported"), out = scratch("drive_replay");
  const auto i = runConav(kExe, "import --poses " + (dir / "poses.csv").string() + " --commands " +
                                    (dir / "commands.csv").string() + " --config " + kSrc +
                                    "/configs/paper.yaml --out " + imported.string());
  ASSERT_EQ(i.code, 0) << i.output;
  ASSERT_EQ(runConav(kExe, "replay " + imported.string() + " --plant kinematic --out " + out.string()).code, 0);
  // Linear interpolation of 100 Hz poses is all that differs (turns at up to 10 rad/s): well under a millimetre.
  const nlohmann::json j = readJson(out / "replay.json");
  EXPECT_LT(j.at("rms_position_m").get<double>(), 1e-3);
  EXPECT_GT(j.at("compared_poses").get<long>(), 38000);
  // A script, not a person: no stylus, no closed loop.
  EXPECT_FALSE(j.at("closed_loop").at("available").get<bool>());
  EXPECT_FALSE(fs::exists(out / "closed_loop"));
}

// Closed loop: a run of the virtual pilot's hand on the stylus (kinematic, the proposed guidance), replayed with
// the recorded hand through the same guidance, plant and config, arrives as the run did; with the supervisor
// switched on at 0.35 m the same hand is held off the obstacle the run passed at 0.22 m.
TEST(ClosedLoop, ReproducesTheRunAndFeelsTodaysSupervisor) {
  const fs::path run = scratch("stylus"), out = scratch("stylus_replay"), sup = scratch("stylus_supervised");
  const nlohmann::json s = runScene("configs/scenarios/showcase_gap.yaml",
                                    "--operator stylus --plant kinematic --condition proposed", run);
  ASSERT_FALSE(s.empty());
  ASSERT_EQ(s.at("outcome"), "reached_goal");
  ASSERT_EQ(runConav(kExe, "replay " + run.string() + " --plant kinematic --out " + out.string()).code, 0);
  const nlohmann::json c = readJson(out / "replay.json").at("closed_loop");
  ASSERT_TRUE(c.at("available").get<bool>()) << c.dump();
  EXPECT_EQ(c.at("condition"), "proposed");
  EXPECT_EQ(c.at("outcome"), "reached_goal");
  // The hand comes back from log.csv's %.9g: the same closest approach to far below a micrometre, the same step.
  EXPECT_NEAR(c.at("recorded").at("closest_approach_m").get<double>(), s.at("min_obstacle_distance").get<double>(), 1e-6);
  EXPECT_LT(std::abs(c.at("closest_approach_difference_m").get<double>()), 1e-6);
  EXPECT_NEAR(c.at("simulated").at("time_to_goal_s").get<double>(), s.at("duration_s").get<double>(), 0.5e-3);
  EXPECT_LT(std::abs(c.at("time_to_goal_difference_s").get<double>()), 0.5e-3);
  EXPECT_TRUE(fs::exists(out / "closed_loop" / "summary.json"));  // a run folder of its own

  ASSERT_EQ(runConav(kExe, "replay " + run.string() + " --plant kinematic --set supervisor.mode=speed_limit --set "
                               "supervisor.stop_distance=0.35 --out " + sup.string())
                .code,
            0);
  const nlohmann::json h = readJson(sup / "replay.json").at("closed_loop");
  EXPECT_LT(h.at("recorded").at("closest_approach_m").get<double>(), 0.3);
  EXPECT_GT(h.at("simulated").at("closest_approach_m").get<double>(), 0.35 - 0.005);
  EXPECT_GT(h.at("closest_approach_difference_m").get<double>(), 0.1);

  // --video (where this conav renders): the recording left, each simulation right, on one clock.
  if (runConav(kExe, "replay --help").output.find("--video") != std::string::npos) {
    const fs::path vid = scratch("stylus_video");
    const auto v = runConav(kExe, "replay " + run.string() + " --plant kinematic --video --width 160 --height 120 "
                                  "--no-figure --out " + vid.string());
    ASSERT_EQ(v.code, 0) << v.output;
    for (const char* f : {"replay_video.mp4", "closed_loop.mp4"}) EXPECT_GT(fs::file_size(vid / f), 1000u) << f;
    // The still: both summary stills side by side, each the size of one side.
    EXPECT_EQ(pngSize(vid / "replay_video.png"), std::make_pair(320u, 120u));
    // The simulated side is a run folder of its own (conav render --log, pandas).
    EXPECT_TRUE(fs::exists(vid / "simulated" / "summary.json"));
    // A bad video option: exit 2 naming it, nothing written.
    const fs::path badv = scratch("stylus_video_bad");
    const auto b = runConav(kExe, "replay " + run.string() + " --plant kinematic --video --width 15 --out " + badv.string());
    conav::test::expectRefused(b, "15", badv);
  }

  // An unknown condition: exit 2 naming it, nothing written.
  const fs::path bad = scratch("stylus_bad");
  const auto b = runConav(kExe, "replay " + run.string() + " --plant kinematic --condition gentle --out " + bad.string());
  conav::test::expectRefused(b, "'gentle'", bad);
}

TEST(BadInput, ExitTwoAndNothingWritten) {
  const fs::path dir = scratch("bad");
  fs::create_directories(dir);
  std::ofstream(dir / "poses.csv") << "t,x,y,theta\n0,0,0,0\n0.02,0,0,0\n0.01,0,0,0\n";
  std::ofstream(dir / "commands.csv") << "t,v,w\n0,0,0\n1,0,0\n";
  const fs::path out = dir / "out";
  auto r = runConav(kExe, "import --poses " + (dir / "poses.csv").string() + " --commands " +
                              (dir / "commands.csv").string() + " --config " + kSrc + "/configs/paper.yaml --out " +
                              out.string());
  conav::test::expectRefused(r, "t = 0.01", out);

  // A run folder of another format version.
  const fs::path old = dir / "old";
  fs::create_directories(old);
  std::ofstream(old / "summary.json") << "{\"format_version\": 1}\n";
  std::ofstream(old / "log.csv") << "t,x\n";
  r = runConav(kExe, "replay " + old.string() + " --plant kinematic --out " + out.string());
  conav::test::expectRefused(r, "format_version 1", out);

  // A key identify does not fit.
  r = runConav(kExe, "identify " + old.string() + " --fit guidance.k --out " + out.string());
  conav::test::expectRefused(r, "'guidance.k' is not a profile or latency key", out);

  // A script that does not end at rest, and --script without --operator script.
  std::ofstream(dir / "script.csv") << "t,v,w\n0,0.5,0\n2,0.5,0\n";
  r = runConav(kExe, "run --config " + kSrc + "/configs/paper.yaml --seed 1 --operator script --script " +
                         (dir / "script.csv").string() + " --out " + out.string());
  conav::test::expectRefused(r, "ends at rest");
  r = runConav(kExe, "run --config " + kSrc + "/configs/paper.yaml --seed 1 --script " + (dir / "script.csv").string() +
                         " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(out));
}
