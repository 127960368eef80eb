// io::log_reader: log.csv, plans.csv and paths.csv read back exactly as written, and the
// live side's quantization equals reading the file (the renderer's "same
// frames live and from the log" rests on it). The episodes that write the logs come from the simulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "conav/config/params_yaml.hpp"
#include "conav/sim/episode_setup.hpp"
#include "conav/io/log_reader.hpp"
#include "conav/io/logs.hpp"

#include "support/files.hpp"

namespace fs = std::filesystem;
using namespace conav;

namespace {

fs::path tempDir(const std::string& name) { return conav::test::freshDir("conav_log_reader_" + name); }

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

void expectSameRow(const io::LogRow& a, const io::LogRow& b) {
  const double va[] = {a.t, a.pose.x, a.pose.y, a.pose.theta, a.user.v, a.user.w, a.command.v, a.command.w,
                       a.fc.v, a.fc.w, a.fo.v, a.fo.w, a.f.v, a.f.w, a.lambda_o, a.lambda_p, a.goal.x, a.goal.y,
                       a.goal.theta, a.path_length, a.clearance};
  const double vb[] = {b.t, b.pose.x, b.pose.y, b.pose.theta, b.user.v, b.user.w, b.command.v, b.command.w,
                       b.fc.v, b.fc.w, b.fo.v, b.fo.w, b.f.v, b.f.w, b.lambda_o, b.lambda_p, b.goal.x, b.goal.y,
                       b.goal.theta, b.path_length, b.clearance};
  for (std::size_t i = 0; i < sizeof va / sizeof va[0]; ++i) EXPECT_TRUE(sameBits(va[i], vb[i])) << "column " << i;
  EXPECT_EQ(a.has_path, b.has_path);
  EXPECT_EQ(a.supervised, b.supervised);
  EXPECT_EQ(a.step, b.step);
}

io::StepRecord randomRecord(std::mt19937_64& rng, std::int64_t step) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  io::StepRecord r;
  r.step = step;
  r.t = 0.001 * static_cast<double>(step);
  r.pose = {u(rng), u(rng), u(rng)};
  r.user = {u(rng), u(rng)};
  r.command = {u(rng) / 7.0, u(rng) * 1e-7};
  r.fc = {u(rng), u(rng)};
  r.fo = {u(rng), 0.0};
  r.f = {r.fc.v + r.fo.v, r.fc.w};
  r.lambda_o = step % 7 == 0 ? std::numeric_limits<double>::infinity() : u(rng);
  r.lambda_p = step % 5 == 0 ? std::numeric_limits<double>::infinity() : std::abs(u(rng));
  r.clearance = u(rng);
  r.goal = {u(rng), u(rng), u(rng)};
  r.path_length = std::abs(u(rng));
  r.has_path = step % 3 != 0;
  r.supervised = step % 4 == 1;
  return r;
}

}  // namespace

TEST(LogReader, QuantizedRecordsEqualTheWrittenLogBitForBit) {
  const fs::path dir = tempDir("quantize");
  std::mt19937_64 rng(42);
  std::vector<io::StepRecord> records;
  {
    io::CsvLogWriter log(dir / "log.csv");
    core::GuidanceController g(core::Params{});
    for (std::int64_t i = 0; i < 2000; ++i) {
      records.push_back(randomRecord(rng, i));
      log.onStep(records.back(), g);
    }
    log.onEnd({});
  }
  const std::vector<io::LogRow> rows = io::readLog(dir / "log.csv");
  ASSERT_EQ(rows.size(), records.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE(i);
    expectSameRow(rows[i], io::quantizeRecord(records[i]));
  }
  EXPECT_TRUE(std::isinf(rows[0].lambda_o));
}

TEST(LogReader, PlanAndPathRowsRoundTrip) {
  core::PlanResult plan;
  plan.status = core::PlanStatus::Found;
  plan.goal.predicted = {1.0 / 3.0, -2.0, 0.5};
  plan.goal.goal = {1.5, -2.25, 0.5};
  plan.goal.t_ahead = 1.3;
  plan.goal.extensions = 3;
  plan.path = core::Path({{0, 0, 0}, {0.1, 0.01, 0.1}, {0.2, 0.03, 0.2}});
  const io::PlanEvent e = io::parsePlanRow(io::formatPlanRow(12, 0.012, plan));
  EXPECT_EQ(e.step, 12);
  EXPECT_DOUBLE_EQ(e.t, 0.012);
  EXPECT_EQ(e.status, core::PlanStatus::Found);
  EXPECT_NEAR(e.predicted.x, 1.0 / 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(e.goal.y, -2.25);
  EXPECT_EQ(e.extensions, 3);
  EXPECT_EQ(e.points, 3);

  plan.status = core::PlanStatus::GoalBlocked;
  EXPECT_EQ(io::parsePlanRow(io::formatPlanRow(1, 0.0, plan)).status, core::PlanStatus::GoalBlocked);
  EXPECT_EQ(io::parsePlanRow(io::formatPlanRow(1, 0.0, plan)).points, 0);  // not found: no path

  const std::string rows = io::formatPathRows(99, 0.099, plan.path);
  // Long form: one row per pose, each with its step, t, n and index.
  EXPECT_EQ(rows.substr(0, rows.find('\n')), "99,0.099000,3,0,0,0,0");
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 3);
  const io::PathEvent p = io::parsePathRows(rows);
  EXPECT_EQ(p.step, 99);
  ASSERT_EQ(p.poses.size(), 3u);
  EXPECT_DOUBLE_EQ(p.poses[2].y, 0.03);
  EXPECT_EQ(io::formatPathRows(5, 0.005, core::Path()), "5,0.005000,0,,,,\n");  // P cleared
  EXPECT_TRUE(io::parsePathRows(io::formatPathRows(5, 0.005, core::Path())).poses.empty());
}

TEST(LogReader, MalformedInputNamesFileLineAndColumn) {
  const fs::path dir = tempDir("malformed");
  EXPECT_THROW(io::readLog(dir / "missing.csv"), io::LogError);
  try {
    io::readLog(dir / "missing.csv");
  } catch (const io::LogError& e) {
    EXPECT_NE(std::string(e.what()).find("no such log"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "wrong_header.csv") << "a,b,c\n1,2,3\n";
  try {
    io::readLog(dir / "wrong_header.csv");
    FAIL() << "no error for a foreign header";
  } catch (const io::LogError& e) {
    EXPECT_NE(std::string(e.what()).find("not a conav log.csv"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "bad_number.csv") << io::logCsvHeader() << "\n"
                                         << "0.000000,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,1,0\n"
                                         << "0.001000,1,2,x3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,1,0\n";
  try {
    io::readLog(dir / "bad_number.csv");
    FAIL() << "no error for a bad number";
  } catch (const io::LogError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad_number.csv:3"), std::string::npos) << m;
    EXPECT_NE(m.find("'theta'"), std::string::npos) << m;
    EXPECT_NE(m.find("x3"), std::string::npos) << m;
  }
  EXPECT_THROW(io::parsePathRows("1,0.001,2,0,0,0,0\n"), io::LogError);                   // says 2 poses, has 1
  EXPECT_THROW(io::parsePathRows("1,0.001,2,0,0,0,0\n1,0.001,2,2,0,0,0\n"), io::LogError);  // i skips 1
  EXPECT_THROW(io::parsePathRows("1,0.001,0,0,0,0,0\n"), io::LogError);  // cleared P with a pose
  EXPECT_THROW(io::parsePlanRow("1,0.0,flying,0,0,0,0,0,0,1,0,0"), io::LogError);
  EXPECT_THROW(io::readPathLog(dir / "no_such_run"), io::LogError);
  std::ofstream(dir / "plans.csv") << io::plansCsvHeader() << "\n";
  std::ofstream(dir / "paths.csv") << "# conav paths v1\nbogus,1\n";
  EXPECT_THROW(io::readPathLog(dir), io::LogError);  // not the header
  std::ofstream(dir / "paths.csv") << io::pathsCsvHeader() << "\n1,0.001,2,0,0,0,0\n";
  try {
    io::readPathLog(dir);
    FAIL() << "no error for a path cut short";
  } catch (const io::LogError& e) {
    EXPECT_NE(std::string(e.what()).find("1 of its 2 poses"), std::string::npos) << e.what();
  }
  // A folder of another format is refused by its summary.json's format_version.
  std::ofstream(dir / "paths.csv") << io::pathsCsvHeader() << "\n";
  EXPECT_NO_THROW(io::readPathLog(dir));
  std::ofstream(dir / "summary.json") << R"({"outcome": "reached_goal"})";
  try {
    io::readPathLog(dir);
    FAIL() << "no error for a folder without format_version";
  } catch (const io::LogError& e) {
    EXPECT_NE(std::string(e.what()).find("format_version missing"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "summary.json") << R"({"format_version": 1})";
  EXPECT_THROW(io::readPathLog(dir), io::LogError);
  std::ofstream(dir / "summary.json") << R"({"format_version": 2})";
  EXPECT_NO_THROW(io::readPathLog(dir));
}

// An observer that keeps the guidance's path at every step, to check the
// path log against.
class PathSpy final : public io::EpisodeObserver {
 public:
  void onStep(const io::StepRecord& r, const core::GuidanceController& g) override {
    if (r.step % 97 == 0) seen.emplace_back(r.step, g.path().poses());
  }
  std::vector<std::pair<std::int64_t, std::vector<core::Pose2>>> seen;
};

TEST(LogReader, PathLogReplaysTheGuidancePathAtEveryStep) {
  const fs::path dir = tempDir("episode");
  io::EpisodeSpec spec;
  spec.params = config::loadParams(CONAV_SOURCE_DIR "/configs/paper.yaml");
  spec.scenario = io::loadScenario(CONAV_SOURCE_DIR "/configs/scenarios/showcase_gap.yaml", spec.params);
  io::PathLogWriter paths(dir);
  PathSpy spy;
  const io::EpisodeSummary s = sim::runEpisode(spec, {&paths, &spy});
  ASSERT_TRUE(fs::exists(dir / "paths.csv"));
  EXPECT_FALSE(fs::exists(dir / "paths.csv.partial"));
  const io::PathLog log = io::readPathLog(dir);
  ASSERT_TRUE(log.has_params);
  EXPECT_EQ(config::dumpParams(log.params), config::dumpParams(spec.params));
  EXPECT_EQ(static_cast<int>(log.plans.size()), s.plans);
  int failures = 0;
  for (const auto& p : log.plans) failures += p.status != core::PlanStatus::Found;
  EXPECT_EQ(failures, s.plan_failures);
  ASSERT_FALSE(log.paths.empty());
  // Replaying the path events gives the guidance's path (to the logged precision) at every spied step.
  std::size_t next = 0;
  std::vector<core::Pose2> current;
  for (const auto& [step, poses] : spy.seen) {
    while (next < log.paths.size() && log.paths[next].step <= step) current = log.paths[next++].poses;
    ASSERT_EQ(current.size(), poses.size()) << "step " << step;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      EXPECT_NEAR(current[i].x, poses[i].x, 1e-8);
      EXPECT_NEAR(current[i].y, poses[i].y, 1e-8);
    }
  }
  for (std::size_t i = 1; i < log.paths.size(); ++i) EXPECT_GT(log.paths[i].step, log.paths[i - 1].step);
}

TEST(LogReader, UnfinishedPathLogLeavesOnlyThePartialFile) {
  const fs::path dir = tempDir("unfinished");
  {
    io::PathLogWriter paths(dir);
    paths.onStart({}, core::Params{});
  }
  for (const char* f : {"plans.csv", "paths.csv", "config.yaml"}) {
    EXPECT_FALSE(fs::exists(dir / f)) << f;
    EXPECT_TRUE(fs::exists(dir / (std::string(f) + ".partial"))) << f;
  }
}
