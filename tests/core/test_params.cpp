#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>
#include <string>

#include "conav/core/params.hpp"

using namespace conav::core;

namespace {

// Returns the messages for a parameter set changed by `edit`.
std::vector<ParamError> errorsAfter(const std::function<void(Params&)>& edit) {
  Params p;
  edit(p);
  return validate(p);
}

bool names(const std::vector<ParamError>& errors, const std::string& key, const std::string& fragment) {
  for (const auto& e : errors)
    if (e.key == key && e.message().find(key) != std::string::npos && e.message().find(fragment) != std::string::npos)
      return true;
  return false;
}

}  // namespace

TEST(Params, DefaultsAreValid) { EXPECT_TRUE(validate(Params{}).empty()); }

TEST(Params, TableCoversEveryKeyOnce) {
  std::set<std::string> keys;
  for (const auto& info : paramTable()) {
    EXPECT_TRUE(keys.insert(info.key).second) << info.key;
    EXPECT_TRUE(info.get != nullptr && info.set != nullptr) << info.key;
    EXPECT_EQ(info.kind == ParamKind::Choice, !info.choices.empty()) << info.key;
  }
  EXPECT_NE(findParam("guidance.k"), nullptr);
  EXPECT_EQ(findParam("guidance.kk"), nullptr);
  EXPECT_EQ(keys.size(), paramTable().size());
}

TEST(Params, SafeDistanceRule) {
  // λ_sf_obs > v_max Δt + R: 0.09 + 1.0·0.001 = 0.091.
  const auto e = errorsAfter([](Params& p) { p.planner.lambda_sf_obs = 0.091; });
  EXPECT_TRUE(names(e, "planner.lambda_sf_obs", "v_max dt + R")) << e.front().message();
  EXPECT_TRUE(errorsAfter([](Params& p) { p.planner.lambda_sf_obs = 0.0915; }).empty());
  // A larger time step tightens it: 0.09 + 1.0·0.05 = 0.14.
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.sim.dt = 0.15; }), "planner.lambda_sf_obs", "0.24"));
}

TEST(Params, Proposition3GainRule) {
  // k > v_u/(e^{λ_a} − 1) = 1/0.49182 = 2.0332.
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.guidance.k = 2.0; }), "guidance.k", "2.0332"));
  EXPECT_NEAR(proposition3MinGain(0.4, 1.0), 2.033244, 1e-6);
  // A slower pilot needs less gain: v_u = 0.5 → 1.0166.
  EXPECT_TRUE(errorsAfter([](Params& p) {
                p.guidance.k = 2.0;
                p.pilot.speed = 0.5;
              }).empty());
}

TEST(Params, Proposition3BoundMustClearRobot) {
  // k = 2.1 satisfies eq. 16 but λ_a − ln(3.1/2.1) = 0.0105 < R = 0.09.
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.guidance.k = 2.1; }), "guidance.k", "robot.radius"));
}

TEST(Params, ForceBandOrdering) {
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.guidance.c_min = -0.1; }), "guidance.c_min", "C_min"));
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.guidance.c_max = 0.05; }), "guidance.c_max", "C_min < C_max"));
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.guidance.c_act = 0.2; }), "guidance.c_act", "C_max <= C_act"));
  EXPECT_TRUE(errorsAfter([](Params& p) { p.guidance.c_act = p.guidance.c_max; }).empty());
}

TEST(Params, PositiveRadiiRatesAndGains) {
  for (const char* key : {"robot.radius", "robot.v_max", "robot.a_max", "guidance.lambda_a",
                          "guidance.detection_radius", "sim.dt", "sim.replan_period", "pilot.speed",
                          "control_law.k_phi", "planner.rollout_step"}) {
    Params p;
    findParam(key)->set(p, 0.0);
    EXPECT_TRUE(names(validate(p), key, "> 0")) << key;
    findParam(key)->set(p, -1.0);
    EXPECT_TRUE(names(validate(p), key, "> 0")) << key;
  }
}

TEST(Params, FiniteNumbers) {
  for (const auto& info : paramTable()) {
    if (info.kind != ParamKind::Real) continue;
    Params p;
    info.set(p, std::nan(""));
    EXPECT_TRUE(names(validate(p), info.key, "finite")) << info.key;
    info.set(p, INFINITY);
    EXPECT_TRUE(names(validate(p), info.key, "finite")) << info.key;
  }
}

TEST(Params, RangesOfPlannerSettings) {
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.planner.iterations = 0; }), "planner.iterations", ">= 1"));
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.planner.psi = 4.0; }), "planner.psi", "(0, pi]"));
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.planner.goal_bias = 1.5; }), "planner.goal_bias", "[0, 1]"));
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.planner.epsilon = -0.1; }), "planner.epsilon", ">= 0"));
  EXPECT_TRUE(
      names(errorsAfter([](Params& p) { p.planner.optimality_gap = -0.1; }), "planner.optimality_gap", ">= 0"));
}

TEST(Params, DetectionRadiusCoversActivation) {
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.guidance.detection_radius = 0.3; }), "guidance.detection_radius",
                    "lambda_a"));
}

TEST(Params, DetectionRadiusCoversTheStoppingDistance) {
  // Defaults: lambda_a 0.4, v_max 1, a_max 1: f_c may act from 0.4 + 1/2 = 0.9 m on a plant that brakes at a_max.
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.guidance.detection_radius = 0.8; }), "guidance.detection_radius",
                    "v_max^2 / (2 robot.a_max) = 0.9"));
  EXPECT_TRUE(errorsAfter([](Params& p) { p.guidance.detection_radius = 0.9; }).empty());
  EXPECT_TRUE(errorsAfter([](Params& p) {
                p.guidance.detection_radius = 0.8;
                p.robot.a_max = 2.5;  // configs/paper.yaml: 0.4 + 0.2 = 0.6
              }).empty());
}

TEST(Params, LemmaOneBoundByHand) {
  GuidanceParams g;
  EXPECT_NEAR(totalForceBound(g), 2 * 3.0 * (std::exp(0.4) - 1), 1e-12);
  EXPECT_NEAR(forceComponentBound(0.4), 0.4918246976412703, 1e-15);
}

TEST(Params, ChoicesAreNamedAndValidated) {
  const ParamInfo* info = findParam("guidance.fc_reference");
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->kind, ParamKind::Choice);
  EXPECT_EQ(info->choices, (std::vector<std::string>{"nearest", "stopping_point"}));
  Params p;
  EXPECT_EQ(paramText(p, *info), "nearest");  // the paper's
  info->set(p, 1.0);
  EXPECT_EQ(p.guidance.fc_reference, FcReference::StoppingPoint);
  EXPECT_EQ(paramText(p, *info), "stopping_point");
  info->set(p, 7.0);
  EXPECT_TRUE(names(validate(p), "guidance.fc_reference", "one of: nearest, stopping_point"));
}

TEST(Params, DepartureRules) {
  // A lead time belongs to the stopping-point reference.
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.guidance.fc_lead_time = 0.2; }), "guidance.fc_lead_time",
                    "stopping_point"));
  EXPECT_TRUE(errorsAfter([](Params& p) {
                p.guidance.fc_reference = FcReference::StoppingPoint;
                p.guidance.fc_lead_time = 0.2;
                p.guidance.detection_radius = 1.5;
              }).empty());
  // ...and f_c's reach grows by v_max·t_lead: 0.4 + 0.5 + 1/2 = 1.4 > 1.3.
  EXPECT_TRUE(names(errorsAfter([](Params& p) {
                      p.guidance.fc_reference = FcReference::StoppingPoint;
                      p.guidance.fc_lead_time = 0.5;
                      p.guidance.detection_radius = 1.3;
                    }),
                    "guidance.detection_radius", "fc_lead_time"));
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.guidance.fc_merge_gap = -0.1; }), "guidance.fc_merge_gap", ">= 0"));
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.guidance.fc_tangential = -1; }), "guidance.fc_tangential", ">= 0"));
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.supervisor.stop_distance = 0.05; }), "supervisor.stop_distance",
                    "robot.radius"));
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.supervisor.rate = 2000; }), "supervisor.rate", "1 / sim.dt"));
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.stylus.force_gain = 9; }), "stylus.force_gain", "<= 5"));
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.stylus.intent_noise_tau = 0; }), "stylus.intent_noise_tau", "> 0"));
}

TEST(Params, AFixedReactionDelayIsRefusedWhereTheReactionTimeIsDrawn) {
  EXPECT_TRUE(errorsAfter([](Params& p) { p.stylus.reaction_delay = 0.2; }).empty());
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.stylus.reaction_delay = 0.2, p.stylus.reaction = ReactionModel::ExGaussian; }),
                    "stylus.reaction_delay", "ex_gaussian"));
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.stylus.reaction_delay = 0.2, p.stylus.preset = OperatorPreset::Novice; }),
                    "stylus.reaction_delay", "stylus.preset"));
}

TEST(Params, ProtocolRules) {
  EXPECT_TRUE(validate(Params{}).empty());
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.protocol.max_radius = 0.1; }), "protocol.max_radius",
                    "protocol.min_radius"));
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.protocol.obstacles = -1; }), "protocol.obstacles", "[0, 1000]"));
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.protocol.min_start_goal = 7.0; }), "protocol.min_start_goal",
                    "diagonal"));
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.protocol.arena_width = 0.3; }), "protocol.min_radius",
                    "room in the arena"));
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.protocol.start_heading_spread = 4; }),
                    "protocol.start_heading_spread", "[0, pi]"));
  // (0.25 + 0.09) / 0.3 = 1.1333 m: a mover crossing 0.3 of the way along a shorter line touches the start.
  EXPECT_TRUE(names(errorsAfter([](Params& p) { p.protocol.movers = 1, p.protocol.min_start_goal = 1.1; }),
                    "protocol.min_start_goal", "1.13333"));
  EXPECT_TRUE(errorsAfter([](Params& p) { p.protocol.movers = 1, p.protocol.min_start_goal = 1.2; }).empty());
  EXPECT_TRUE(names(errorsAfter([](Params& p) {
                      p.protocol.goal_switch_probability = 0.5, p.protocol.goal_switch_min_time = 60.0;
                      p.protocol.goal_switch_max_time = 70.0;
                    }),
                    "protocol.goal_switch_min_time", "sim.timeout = 60"));
  EXPECT_EQ(protocolName(Params{}.protocol), "paper");
  EXPECT_EQ(protocolName(protocolPreset("wide")), "wide");
}
