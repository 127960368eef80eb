// `conav sweep`: axes from --grid and --variants, the cells' order and names, the table against the batches
// the cells stand for, skipping complete cells, bad input before any run, and `conav report` on a sweep.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "conav/config/params_yaml.hpp"
#include "conav/experiment/batch.hpp"
#include "conav/experiment/sweep.hpp"
#include "support/conav_cli.hpp"
#include "support/files.hpp"
#include "support/paper_values.hpp"

using namespace conav;
namespace fs = std::filesystem;
using conav::test::deterministicTrials;
using conav::test::slurp;

namespace {

conav::test::CliResult run(const std::string& args) { return conav::test::runConav(CONAV_EXE, args); }


fs::path tmp(const std::string& name) { return conav::test::scratch("conav_sweep", name); }


std::vector<std::vector<std::string>> csvRows(const fs::path& file) {
  std::istringstream in(slurp(file));
  std::string line;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    if (!line.empty() && line.back() == ',') f.push_back("");
    rows.push_back(f);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

const std::string kConfig = CONAV_SOURCE_DIR "/configs/paper.yaml";

}  // namespace

TEST(Sweep, GridAxesAndTheirErrors) {
  const experiment::SweepAxis a = experiment::parseGrid("guidance.k=3,4.5");
  EXPECT_EQ(a.name, "guidance.k");
  ASSERT_EQ(a.variants.size(), 2u);
  EXPECT_EQ(a.variants[1].label, "4.5");
  EXPECT_EQ(a.variants[1].sets, std::vector<std::string>{"guidance.k=4.5"});
  EXPECT_THROW(experiment::parseGrid("guidance.k"), experiment::BatchError);
  EXPECT_THROW(experiment::parseGrid("guidance.k=3,,4"), experiment::BatchError);
  EXPECT_THROW(experiment::parseGrid("guidance.k=3,3"), experiment::BatchError);
  EXPECT_THROW(experiment::parseGrid("=3"), experiment::BatchError);
}

TEST(Sweep, CellsAreEveryCombinationFirstAxisSlowest) {
  const std::vector<experiment::SweepAxis> axes{experiment::parseGrid("a.x=1,2"), experiment::parseGrid("b.y=p,q,r")};
  const auto cells = experiment::sweepCells(axes, {"kinematic", "mujoco"}, {"proposed"});
  ASSERT_EQ(cells.size(), 12u);
  EXPECT_EQ(cells[0].labels, (std::vector<std::string>{"1", "p"}));
  EXPECT_EQ(cells[0].plant, "kinematic");
  EXPECT_EQ(cells[1].plant, "mujoco");
  EXPECT_EQ(cells[2].labels, (std::vector<std::string>{"1", "q"}));
  EXPECT_EQ(cells[11].labels, (std::vector<std::string>{"2", "r"}));
  EXPECT_EQ(cells[11].sets, (std::vector<std::string>{"a.x=2", "b.y=r"}));
  EXPECT_EQ(cells[11].dir, "cells/011-2_r_mujoco_proposed");
  EXPECT_EQ(experiment::sweepCells({}, {"kinematic"}, {"proposed", "none"}).size(), 2u);  // no axes: plants x conditions
  EXPECT_THROW(experiment::sweepCells({axes[0], axes[0]}, {"kinematic"}, {"proposed"}), experiment::BatchError);
}

// An operator axis, and a plant with its own trial count: the cell keys leave the parameter overrides.
TEST(Sweep, CellKeysNameTheOperatorPlantAndTrials) {
  const fs::path file = tmp("cell-keys.yaml");
  std::ofstream(file) << "plant:\n  kinematic: {plant: kinematic, trials: 1000}\n  mujoco: {plant: mujoco, trials: 200}\n"
                         "operator:\n  pilot: {operator: pilot}\n"
                         "  late: {operator: stylus, stylus.reaction_delay: 0.2}\n";
  const auto cells = experiment::sweepCells(experiment::readVariants(file), {"kinematic"}, {"cbf", "blend"});
  ASSERT_EQ(cells.size(), 8u);  // 2 plants x 2 operators x 2 conditions
  EXPECT_EQ(cells[0].plant, "kinematic");
  EXPECT_EQ(cells[0].trials, 1000);
  EXPECT_EQ(cells[0].op, "pilot");
  EXPECT_TRUE(cells[0].sets.empty());
  EXPECT_EQ(cells[3].op, "stylus");
  EXPECT_EQ(cells[3].condition, "blend");
  EXPECT_EQ(cells[3].sets, std::vector<std::string>{"stylus.reaction_delay=0.2"});
  EXPECT_EQ(cells[7].plant, "mujoco");
  EXPECT_EQ(cells[7].trials, 200);
  EXPECT_EQ(cells[7].dir, "cells/007-mujoco_late_mujoco_blend");
  // --grid operator=... is an operator axis; the names stay as given (the batch checks them).
  const auto grid = experiment::sweepCells({experiment::parseGrid("operator=pilot,stylus")}, {"kinematic"}, {"none"});
  ASSERT_EQ(grid.size(), 2u);
  EXPECT_EQ(grid[1].op, "stylus");
  EXPECT_TRUE(grid[1].sets.empty());
  // Cells without cell keys keep the sweep's names: op empty, trials 0.
  const auto plain = experiment::sweepCells({experiment::parseGrid("guidance.k=3")}, {"kinematic"}, {"none"});
  EXPECT_EQ(plain[0].op, "");
  EXPECT_EQ(plain[0].trials, 0);
  EXPECT_EQ(plain[0].dir, "cells/000-3_kinematic_none");
  for (const char* bad : {"trials=0", "trials=many", "trials=2.5"})
    EXPECT_THROW(experiment::sweepCells({experiment::parseGrid(bad + std::string(",7"))}, {"kinematic"}, {"none"}),
                 experiment::BatchError)
        << bad;
}

TEST(Sweep, VariantsFileAxes) {
  const fs::path file = tmp("variants.yaml");
  std::ofstream(file) << "departures:\n  paper: {}\n  both: {planner.edge_cost: arc_length, guidance.k: 4}\n"
                         "latency:\n  none: {}\n  lab: {latency.plan_min: 0.3}\n";
  const auto axes = experiment::readVariants(file);
  ASSERT_EQ(axes.size(), 2u);
  EXPECT_EQ(axes[0].name, "departures");
  ASSERT_EQ(axes[0].variants.size(), 2u);
  EXPECT_TRUE(axes[0].variants[0].sets.empty());
  EXPECT_EQ(axes[0].variants[1].sets, (std::vector<std::string>{"planner.edge_cost=arc_length", "guidance.k=4"}));
  EXPECT_EQ(axes[1].variants[1].label, "lab");
  std::ofstream(file) << "departures: [a, b]\n";
  EXPECT_THROW(experiment::readVariants(file), experiment::BatchError);
  std::ofstream(file) << "departures:\n  x: {guidance.k: [1, 2]}\n";
  EXPECT_THROW(experiment::readVariants(file), experiment::BatchError);
  std::ofstream(file) << "departures:\n  x: {{guidance.k: 1}: 2}\n";
  EXPECT_THROW(experiment::readVariants(file), experiment::BatchError);
}

// The acceptance check: a 2 x 2 grid of 20 trials; each cell is the batch that `conav batch --set` gives.
TEST(Sweep, TableMatchesThePerCellBatches) {
  const fs::path out = tmp("grid");
  const std::string args = "sweep --config " + kConfig +
                           " --grid guidance.k=3,4 --grid planner.edge_cost=arc_length,eq5 --trials 20 --seed 7 -q"
                           " --out " + out.string();
  const auto r = run(args);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto rows = csvRows(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 5u);
  const auto& h = rows[0];
  const std::vector<std::pair<std::string, std::string>> cells{
      {"3", "arc_length"}, {"3", "eq5"}, {"4", "arc_length"}, {"4", "eq5"}};
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto& row = rows[i + 1];
    EXPECT_EQ(row[column(h, "guidance.k")], cells[i].first);
    EXPECT_EQ(row[column(h, "planner.edge_cost")], cells[i].second);
    const fs::path single = tmp("single" + std::to_string(i));
    const auto b = run("batch --config " + kConfig + " --set guidance.k=" + cells[i].first +
                       " --set planner.edge_cost=" + cells[i].second + " --trials 20 --seed 7 -q --out " +
                       single.string());
    ASSERT_EQ(b.code, 0) << b.output;
    const fs::path cell = out / row[column(h, "dir")];
    EXPECT_EQ(deterministicTrials(cell), deterministicTrials(single)) << cell;
    const experiment::BatchAggregate a = experiment::aggregate(experiment::readBatch(single));
    EXPECT_EQ(row[column(h, "trials")], "20");
    EXPECT_EQ(std::stoi(row[column(h, "reached")]), a.reached_goal);
    EXPECT_EQ(std::stoi(row[column(h, "collisions")]), a.collisions);
    EXPECT_EQ(std::stoi(row[column(h, "timeouts")]), a.timeouts);
    EXPECT_NEAR(std::stod(row[column(h, "closest_approach_m")]), a.min_obstacle_distance, 5e-5);
    EXPECT_NEAR(std::stod(row[column(h, "mean_time_to_goal_s")]), a.mean_time_to_goal, 5e-4);
  }
  EXPECT_NE(slurp(out / "sweep.md").find("| 4 | eq5 | kinematic | proposed | 20 |"), std::string::npos);

  // A re-run skips every complete cell; one whose batch is gone is run again, to the same result.
  const std::string before = deterministicTrials(out / rows[2][column(h, "dir")]);
  fs::remove(out / rows[2][column(h, "dir")] / "summary.json");
  const auto again = run(args.substr(0, args.size() - std::string(" -q --out " + out.string()).size()) + " --out " +
                         out.string());
  ASSERT_EQ(again.code, 0) << again.output;
  std::size_t skipped = 0;
  for (std::size_t at = again.output.find("complete, skipped"); at != std::string::npos;
       at = again.output.find("complete, skipped", at + 1))
    ++skipped;
  EXPECT_EQ(skipped, 3u) << again.output;
  EXPECT_EQ(deterministicTrials(out / rows[2][column(h, "dir")]), before);

  // conav report on the folder: every cell in the outcome table.
  const auto rep = run("report " + out.string());
  ASSERT_EQ(rep.code, 0) << rep.output;
  const std::string md = slurp(out / "report.md");
  EXPECT_NE(md.find("## Sweep"), std::string::npos);
  for (const auto& c : cells) EXPECT_NE(md.find("| " + c.first + " " + c.second + " kinematic |"), std::string::npos);
}

TEST(Sweep, BadCellFailsBeforeAnythingRuns) {
  const fs::path out = tmp("bad");
  auto r = run("sweep --config " + kConfig + " --grid guidance.k=3,1 --trials 5 -q --out " + out.string());
  test::expectRefused(r, "guidance.k = 1");
  EXPECT_NE(r.output.find("Proposition 3"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  r = run("sweep --config " + kConfig + " --grid guidance.kk=3 --trials 5 -q --out " + out.string());
  test::expectRefused(r, "did you mean 'guidance.k'");
  r = run("sweep --config " + kConfig + " --plants kinematic,,mujoco --trials 5 -q --out " + out.string());
  test::expectRefused(r, "--plants");
  r = run("sweep --config " + kConfig + " --plants wheelchair --trials 5 -q --out " + out.string());
  test::expectRefused(r, "wheelchair", out);
}

// docs/ablation.yaml's `all` on configs/paper-exact.yaml is configs/paper.yaml, and its `lab` latencies on
// paper.yaml are configs/lab.yaml: the ablation table's first and last rows are the configs users run.
TEST(Sweep, AblationVariantsLeadFromPaperExactToPaperYamlAndLab) {
  const auto axes = experiment::readVariants(CONAV_SOURCE_DIR "/docs/ablation.yaml");
  ASSERT_EQ(axes.size(), 2u);
  const experiment::SweepAxis& latency = axes[0];
  const experiment::SweepAxis& departures = axes[1];
  EXPECT_EQ(latency.name, "latency");
  EXPECT_EQ(departures.name, "departures");
  auto find = [](const experiment::SweepAxis& a, const std::string& label) {
    for (const auto& v : a.variants)
      if (v.label == label) return v.sets;
    ADD_FAILURE() << "no variant " << label;
    return std::vector<std::string>{};
  };
  const core::Params exact = config::loadParams(CONAV_SOURCE_DIR "/configs/paper-exact.yaml");
  const core::Params paper = config::loadParams(CONAV_SOURCE_DIR "/configs/paper.yaml");
  const core::Params lab = config::loadParams(CONAV_SOURCE_DIR "/configs/lab.yaml");
  EXPECT_TRUE(find(departures, "paper-exact").empty());
  core::Params all = exact;
  config::applyOverrides(all, find(departures, "all"));
  EXPECT_EQ(config::dumpParams(all), config::dumpParams(paper));
  // lab.yaml is paper.yaml with the lab's latencies and the paper's robot: the sourced profile and the
  // robot: limits within that profile's top speed.
  core::Params in_lab = paper;
  config::applyOverrides(in_lab, find(latency, "lab"));
  EXPECT_EQ(lab.profile.name, "sparkfun-jetbot-v2");
  EXPECT_NE(in_lab.profile.no_load_speed, lab.profile.no_load_speed);
  EXPECT_LE(lab.robot.v_max, lab.profile.topSpeed());
  EXPECT_LE(lab.robot.w_max, 2.0 * lab.profile.topSpeed() / lab.profile.track);
  in_lab.profile = lab.profile;
  in_lab.robot = lab.robot;
  EXPECT_EQ(config::dumpParams(in_lab), config::dumpParams(lab));
  EXPECT_TRUE(lab.latency.any());
  EXPECT_FALSE(paper.latency.any());
  // Every departure switched on alone changes paper-exact, and each is one of all's.
  for (const auto& v : departures.variants) {
    if (v.label == "paper-exact" || v.label == "all") continue;
    core::Params one = exact;
    config::applyOverrides(one, v.sets);
    EXPECT_NE(config::dumpParams(one), config::dumpParams(exact)) << v.label;
    for (const auto& kv : v.sets) {
      const auto& a = find(departures, "all");
      EXPECT_NE(std::find(a.begin(), a.end(), kv), a.end()) << v.label << ": " << kv;
    }
  }
  // The paper's stated values in paper-exact.
  EXPECT_EQ(exact.guidance.fc_reference, core::FcReference::Nearest);
  test::expectPaperSwitches(exact);
  EXPECT_EQ(exact.planner.search_area, core::SearchAreaMode::Box);
  EXPECT_EQ(exact.supervisor.mode, core::SupervisorMode::Off);
  test::expectPaperGuidance(exact);
  EXPECT_DOUBLE_EQ(exact.guidance.angular_gain, 1.0);
  EXPECT_DOUBLE_EQ(exact.planner.optimality_gap, 0.0);
  EXPECT_EQ(exact.protocol.obstacles, 5);
}
