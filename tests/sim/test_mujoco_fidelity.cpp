// A fidelity record of the Jetbot in MuJoCo: four measured figures of the plant (braking
// distance, top speed, turn-in-place rate, brake-and-turn stop) must stay within 2 % of the
// values in mujoco_fidelity_reference.json, so a cheaper contact or solver setting that changes
// how the robot drives shows up as a failure. CONAV_MODELS_DIR points the test at another models
// folder; CONAV_UPDATE_REFERENCES=1 (scripts/update-references.sh) measures the source tree's models and
// rewrites the reference, and the comparisons skip until a run without it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "conav/config/params_yaml.hpp"
#include "conav/sim/mujoco_plant.hpp"
#include "conav/sim/mujoco_scene.hpp"

#include "support/references.hpp"
#include "support/scenes.hpp"

namespace fs = std::filesystem;
using namespace conav;

namespace {

constexpr double kTolerance = 0.02;  // relative
const char* const kRegenerate = "scripts/update-references.sh";

fs::path referencePath() { return fs::path(CONAV_SOURCE_DIR) / "tests/sim/mujoco_fidelity_reference.json"; }

// sim.integrator of the measurements: implicit (configs/paper.yaml's), or the one a test sets.
core::MujocoIntegrator g_integrator = core::MujocoIntegrator::Implicit;

core::Params paperParams() {
  core::Params p = config::loadParams(std::string(CONAV_SOURCE_DIR) + "/configs/paper.yaml");
  p.sim.integrator = g_integrator;
  return p;
}

// Steps the plant with a constant command.
void drive(sim::MujocoPlant& plant, const core::Twist& u, int steps, double dt) {
  for (int i = 0; i < steps; ++i) plant.step(u, dt);
}

// Distance travelled after the command switches to `brake`, until twist.v falls to `v_stop`; NaN if it never does.
double stoppingDistance(sim::MujocoPlant& plant, const core::Twist& brake, double v_stop, double dt) {
  const core::Vec2 p0 = plant.state().pose.position();
  for (int i = 0; i < 3000; ++i) {
    plant.step(brake, dt);
    if (plant.state().twist.v <= v_stop) return (plant.state().pose.position() - p0).norm();
  }
  return std::nan("");
}

// Braking distance from v_max: 1 s at v_max (steady), then the zero twist; the plant ramps the wheels down
// at a_max, so this measures the servo lag and the tyres' grip, not the reversal of the motors.
double brakingDistanceFromTopSpeed() {
  const core::Params params = paperParams();
  const double dt = params.sim.dt;
  sim::MujocoPlant plant(test::emptyScenario("fidelity test"), params.robot, sim::physicsStep(params.sim));
  drive(plant, {params.robot.v_max, 0.0}, 1000, dt);
  return stoppingDistance(plant, {0.0, 0.0}, 0.01, dt);
}

// Top speed: mean twist.v over the last 0.5 s of 2.5 s commanding twice v_max (the plant clamps it to the wheels'
// 0.99 m/s; what the robot reaches is set by the tyres' rolling radius, i.e. how far they sink into the floor).
double topSpeed() {
  const core::Params params = paperParams();
  const double dt = params.sim.dt;
  sim::MujocoPlant plant(test::emptyScenario("fidelity test"), params.robot, sim::physicsStep(params.sim));
  drive(plant, {2.0 * params.robot.v_max, 0.0}, 2000, dt);
  double sum = 0.0;
  for (int i = 0; i < 500; ++i) {
    plant.step({2.0 * params.robot.v_max, 0.0}, dt);
    sum += plant.state().twist.v;
  }
  return sum / 500.0;
}

// Turn-in-place rate: mean |twist.w| over the last 0.5 s of 2 s commanding v = 0, w = w_max (10 rad/s, a rim
// speed of 0.56 m/s, inside the wheels' 0.99 m/s); the tyres' rolling radius and slip about their contact
// points set it.
double turnInPlaceRate() {
  const core::Params params = paperParams();
  const double dt = params.sim.dt;
  sim::MujocoPlant plant(test::emptyScenario("fidelity test"), params.robot, sim::physicsStep(params.sim));
  drive(plant, {0.0, params.robot.w_max}, 1500, dt);
  double sum = 0.0;
  for (int i = 0; i < 500; ++i) {
    plant.step({0.0, params.robot.w_max}, dt);
    sum += std::abs(plant.state().twist.w);
  }
  return sum / 500.0;
}

// Brake-and-turn stop, as in test_mujoco.cpp: steady at 0.6 m/s, then v = 0, w = 4 rad/s (left); the distance
// travelled until twist.v <= 0.02 m/s.
double brakeAndTurnStop() {
  const core::Params params = paperParams();
  const double dt = params.sim.dt;
  sim::MujocoPlant plant(test::emptyScenario("fidelity test"), params.robot, sim::physicsStep(params.sim));
  drive(plant, {0.6, 0.0}, 1000, dt);
  return stoppingDistance(plant, {0.0, 4.0}, 0.02, dt);
}

struct Quantity {
  const char* key;
  const char* unit;
  const char* what;
  std::function<double()> measure;
};

const Quantity kQuantities[] = {
    {"braking_distance_from_top_speed", "m",
     "distance travelled from a steady 1 m/s (v_max) after commanding the zero twist, until twist.v <= 0.01 m/s",
     brakingDistanceFromTopSpeed},
    {"top_speed", "m/s", "mean twist.v over 2.0-2.5 s from rest while commanding v = 2 v_max, w = 0", topSpeed},
    {"turn_in_place_rate", "rad/s", "mean |twist.w| over 1.5-2.0 s from rest while commanding v = 0, w = w_max = 10",
     turnInPlaceRate},
    {"brake_and_turn_stop", "m",
     "distance travelled from a steady 0.6 m/s after commanding v = 0, w = 4 rad/s, until twist.v <= 0.02 m/s",
     brakeAndTurnStop},
};

const Quantity& quantity(const std::string& key) {
  for (const Quantity& q : kQuantities)
    if (key == q.key) return q;
  throw std::logic_error("no fidelity quantity " + key);
}

double sixDigits(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return std::stod(buf);
}

// The reference file, or a failure naming the command that writes it (a normal run never writes it).
nlohmann::json loadReference() {
  std::ifstream in(referencePath());
  if (!in) {
    ADD_FAILURE() << referencePath() << " is missing; write it with: " << kRegenerate;
    return nullptr;
  }
  return nlohmann::json::parse(in);
}

void expectMatchesReference(const std::string& key) {
  CONAV_SKIP_WHILE_UPDATING(referencePath());
  const nlohmann::json ref = loadReference();
  ASSERT_FALSE(ref.is_null());
  ASSERT_TRUE(ref["quantities"].contains(key)) << key << " is not in " << referencePath();
  const double reference = ref["quantities"][key]["value"].get<double>();
  const double measured = quantity(key).measure();
  const double deviation = (measured - reference) / std::abs(reference);
  // One line per figure, for comparing model variants by eye or by script.
  std::printf("fidelity %s = %.6g %s (reference %.6g, deviation %+.3f %%)\n", key.c_str(), measured,
              quantity(key).unit, reference, 100.0 * deviation);
  EXPECT_LE(std::abs(deviation), kTolerance)
      << key << ": measured " << measured << ", reference " << reference << " (models from " << sim::modelsDir()
      << "); if the model change is meant, rewrite the reference with: " << kRegenerate;
}

}  // namespace

// Rewrites the reference when CONAV_UPDATE_REFERENCES=1; skipped in a normal run. The tests that read the
// reference skip in that mode: the run that writes it does not check it.
TEST(MujocoFidelity, RewritesTheReferenceOnlyWhenAskedTo) {
  if (!test::updatingReferences()) GTEST_SKIP() << "set CONAV_UPDATE_REFERENCES=1 to rewrite " << referencePath();
  // The reference records the source tree's models, never a variant under test.
  std::error_code ec;
  ASSERT_TRUE(fs::equivalent(sim::modelsDir(), fs::path(CONAV_SOURCE_DIR) / "models", ec))
      << "CONAV_UPDATE_REFERENCES=1 with CONAV_MODELS_DIR=" << sim::modelsDir() << ": unset CONAV_MODELS_DIR";
  nlohmann::json out;
  out["about"] =
      "Fidelity record of the Jetbot plant (sim::MujocoPlant on models/jetbot_robot.xml, MuJoCo 2.2.2, "
      "configs/paper.yaml, dt = sim.dt = 0.001 s, an empty scenario). tests/sim/test_mujoco_fidelity.cpp "
      "fails when a measured value leaves its reference by more than tolerance_relative.";
  out["regenerate"] = std::string(kRegenerate) +
                      " (from the repository root; or CONAV_UPDATE_REFERENCES=1 <build>/tests/sim/"
                      "test_sim_mujoco_fidelity, with CONAV_MODELS_DIR unset)";
  out["mujoco_version"] = mj_version();
  out["tolerance_relative"] = kTolerance;
  for (const Quantity& q : kQuantities) {
    const double v = q.measure();
    ASSERT_TRUE(std::isfinite(v)) << q.key;
    out["quantities"][q.key] = {{"value", sixDigits(v)}, {"unit", q.unit}, {"what", q.what}};
  }
  std::ofstream f(referencePath());
  ASSERT_TRUE(f) << "cannot write " << referencePath();
  f << out.dump(2) << "\n";
  std::cout << "wrote " << referencePath() << "\n";
}

TEST(MujocoFidelity, ReferenceFileSaysWhatEachValueIsItsUnitAndHowToRegenerateIt) {
  CONAV_SKIP_WHILE_UPDATING(referencePath());
  const nlohmann::json ref = loadReference();
  ASSERT_FALSE(ref.is_null());
  EXPECT_TRUE(ref.contains("regenerate"));
  EXPECT_DOUBLE_EQ(ref.value("tolerance_relative", 0.0), kTolerance);
  for (const Quantity& q : kQuantities) {
    SCOPED_TRACE(q.key);
    ASSERT_TRUE(ref["quantities"].contains(q.key));
    const auto& e = ref["quantities"][q.key];
    EXPECT_EQ(e.value("unit", ""), q.unit);
    EXPECT_FALSE(e.value("what", "").empty());
    EXPECT_GT(e.value("value", 0.0), 0.0);
  }
}

TEST(MujocoFidelity, BrakingDistanceFromTopSpeedMatchesTheReference) {
  expectMatchesReference("braking_distance_from_top_speed");
}

TEST(MujocoFidelity, TopSpeedMatchesTheReference) { expectMatchesReference("top_speed"); }

TEST(MujocoFidelity, TurnInPlaceRateMatchesTheReference) { expectMatchesReference("turn_in_place_rate"); }

TEST(MujocoFidelity, BrakeAndTurnStopMatchesTheReference) { expectMatchesReference("brake_and_turn_stop"); }

// sim.integrator: euler is offered as the cheaper plant only because it keeps every figure within the record.
TEST(MujocoFidelity, EulerIntegratorStaysWithinTheRecord) {
  struct Restore {
    ~Restore() { g_integrator = core::MujocoIntegrator::Implicit; }
  } restore;
  g_integrator = core::MujocoIntegrator::Euler;
  for (const Quantity& q : kQuantities) {
    SCOPED_TRACE(q.key);
    expectMatchesReference(q.key);
  }
}

// A reference means something only if the same model gives the same figure every time.
TEST(MujocoFidelity, SameModelGivesBitIdenticalMeasurements) {
  EXPECT_EQ(brakingDistanceFromTopSpeed(), brakingDistanceFromTopSpeed());
  EXPECT_EQ(brakeAndTurnStop(), brakeAndTurnStop());
}
