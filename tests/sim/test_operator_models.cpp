// The operator models of a person's hand, each against what it claims: the ex-Gaussian reaction time's moments,
// the intermittent re-plan intervals, the noise's std dev proportional to the command, the impedance draws
// within their bounds, the adversary's excursion rate; the presets and their validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "conav/core/obstacles.hpp"
#include "conav/core/params.hpp"
#include "conav/sim/operator_models.hpp"

using namespace conav;

namespace {

struct Moments {
  double mean = 0.0, variance = 0.0, min = 1e300;
};

template <class Draw>
Moments moments(int n, Draw draw) {
  std::vector<double> xs(static_cast<std::size_t>(n));
  for (auto& x : xs) x = draw();
  Moments m;
  for (double x : xs) m.mean += x / n, m.min = std::min(m.min, x);
  for (double x : xs) m.variance += (x - m.mean) * (x - m.mean) / (n - 1);
  return m;
}

bool hasError(const core::Params& p, const std::string& key) {
  for (const auto& e : core::validate(p))
    if (e.key == key) return true;
  return false;
}

}  // namespace

// Ex-Gaussian: mean μ + τ, variance σ² + τ² (hand-computed below); 10,000 draws put the mean within about 5 standard
// errors (sqrt(Var / n) = 0.00085 s for the first set) and the variance within about 5 of its standard errors.
TEST(OperatorModels, ExGaussianDrawsHaveMeanMuPlusTauAndVarianceSigmaSquaredPlusTauSquared) {
  core::Random rng(11);
  const Moments a = moments(10000, [&] { return sim::drawExGaussian(rng, 0.20, 0.03, 0.08); });
  EXPECT_NEAR(a.mean, 0.28, 0.004);
  EXPECT_NEAR(a.variance, 0.0073, 0.001);  // 0.03² + 0.08² = 0.0009 + 0.0064
  const Moments b = moments(10000, [&] { return sim::drawExGaussian(rng, 0.22, 0.04, 0.35); });
  EXPECT_NEAR(b.mean, 0.57, 0.015);
  EXPECT_NEAR(b.variance, 0.1241, 0.012);  // 0.04² + 0.35² = 0.0016 + 0.1225
  // The parts apart: σ alone is a Gaussian of variance σ²; τ alone an exponential that never undercuts μ.
  const Moments g = moments(10000, [&] { return sim::drawExGaussian(rng, 0.20, 0.05, 0.0); });
  EXPECT_NEAR(g.mean, 0.20, 0.002);
  EXPECT_NEAR(g.variance, 0.0025, 0.0002);
  const Moments e = moments(10000, [&] { return sim::drawExGaussian(rng, 0.20, 0.0, 0.10); });
  EXPECT_NEAR(e.mean, 0.30, 0.005);
  EXPECT_NEAR(e.variance, 0.01, 0.001);
  EXPECT_GE(e.min, 0.20);
}

TEST(OperatorModels, ReactionTimeIsTheFixedDelayOrAClippedDraw) {
  core::StylusParams s;
  s.reaction_delay = 0.15;
  core::Random rng(3);
  EXPECT_EQ(sim::drawReactionTime(rng, s), 0.15);
  s.reaction = core::ReactionModel::ExGaussian;
  s.reaction_mu = 0.0, s.reaction_sigma = 0.5, s.reaction_tau = 0.5;  // wide: draws fall below 0 and above 2 s
  int at_zero = 0, at_max = 0;
  for (int i = 0; i < 10000; ++i) {
    const double d = sim::drawReactionTime(rng, s);
    ASSERT_GE(d, 0.0);
    ASSERT_LE(d, sim::kMaxReactionTime);
    at_zero += d == 0.0 ? 1 : 0;
    at_max += d == sim::kMaxReactionTime ? 1 : 0;
  }
  EXPECT_GT(at_zero, 100) << "negative draws are clipped to 0";
  EXPECT_GT(at_max, 10) << "and the tail to the delay line's 2 s";
}

// Intermittent control: re-plans at intervals uniform in [0.26, 0.31] s (whole 1 ms steps), mean 0.285 s, and the
// aim held on every step between.
TEST(OperatorModels, IntermittentClockReplansAtIntervalsWithinItsBounds) {
  const double dt = 0.001;
  sim::IntermittentClock clock(0.26, 0.31, dt);
  core::Random rng(7);
  clock.reset();
  EXPECT_TRUE(clock.tick(rng)) << "the first step re-plans";
  std::vector<double> intervals;
  long last = 0;
  for (long k = 1; k < 300000; ++k)
    if (clock.tick(rng)) {
      intervals.push_back((k - last) * dt);
      last = k;
    }
  ASSERT_GT(intervals.size(), 1000u);
  double mean = 0.0;
  for (double i : intervals) {
    EXPECT_GE(i, 0.26 - 1e-9);
    EXPECT_LE(i, 0.31 + 1e-9);
    mean += i / static_cast<double>(intervals.size());
  }
  EXPECT_NEAR(mean, 0.285, 0.002);
  const auto [lo, hi] = std::minmax_element(intervals.begin(), intervals.end());
  EXPECT_LT(*lo, 0.262) << "the draws reach the lower bound";
  EXPECT_GT(*hi, 0.308) << "and the upper";

  sim::IntermittentClock continuous(0.0, 0.0, dt);
  for (int k = 0; k < 100; ++k) EXPECT_TRUE(continuous.tick(rng));
}

// Signal-dependent noise: std dev k |u| for each command size, the mean u, and no noise on a zero command.
TEST(OperatorModels, MotorNoiseStdDevIsProportionalToTheCommand) {
  core::Random rng(19);
  const double k = 0.1;
  for (double u : {0.25, 1.0, -2.0, 4.0}) {
    const Moments m = moments(10000, [&] { return sim::signalDependentNoise(rng, u, k); });
    EXPECT_NEAR(m.mean, u, 5.0 * k * std::abs(u) / 100.0) << "u = " << u;
    EXPECT_NEAR(std::sqrt(m.variance) / std::abs(u), k, 0.05 * k) << "u = " << u;
  }
  EXPECT_EQ(sim::signalDependentNoise(rng, 0.0, k), 0.0);
  EXPECT_EQ(sim::signalDependentNoise(rng, 1.5, 0.0), 1.5);
}

// Impedance: every draw within [K_min, K_max] x [B_min, B_max], the range covered, K and B from one grip level.
TEST(OperatorModels, ImpedanceDrawsStayWithinTheGripBounds) {
  core::StylusParams s;
  core::Random fixed(1);
  EXPECT_EQ(sim::drawImpedance(fixed, s).stiffness, s.hand_stiffness);
  s.hand_stiffness_min = 1000.0, s.hand_stiffness_max = 3000.0;
  s.hand_damping_min = 13.4, s.hand_damping_max = 23.2;
  core::Random rng(23);
  double k_lo = 1e9, k_hi = 0.0;
  for (int i = 0; i < 10000; ++i) {
    const sim::HandImpedance h = sim::drawImpedance(rng, s);
    ASSERT_GE(h.stiffness, 1000.0);
    ASSERT_LE(h.stiffness, 3000.0);
    ASSERT_GE(h.damping, 13.4);
    ASSERT_LE(h.damping, 23.2);
    EXPECT_NEAR((h.stiffness - 1000.0) / 2000.0, (h.damping - 13.4) / 9.8, 1e-9) << "one grip level sets both";
    k_lo = std::min(k_lo, h.stiffness), k_hi = std::max(k_hi, h.stiffness);
  }
  EXPECT_LT(k_lo, 1010.0);
  EXPECT_GT(k_hi, 2990.0);
}

// Adversary: starts at rate λ while not on an excursion of length d, so the share of time on one is
// λ d / (1 + λ d) = 1/6 and there are about T / (1/λ + d) = 1667 excursions in T = 10,000 s (λ = 0.2/s, d = 1 s).
TEST(OperatorModels, AdversaryExcursionsComeAtTheirRate) {
  const double dt = 0.001;
  sim::AdversaryClock adversary(0.2, 1.0, dt);
  core::Random rng(29);
  long starts = 0, active = 0;
  const long steps = 10000000;
  for (long k = 0; k < steps; ++k) {
    starts += adversary.tick(rng) ? 1 : 0;
    active += adversary.active() ? 1 : 0;
  }
  EXPECT_NEAR(static_cast<double>(starts), 1667.0, 150.0);
  EXPECT_NEAR(static_cast<double>(active) / steps, 1.0 / 6.0, 0.01);
}

TEST(OperatorModels, NearestObstacleIsByEdgeDistance) {
  const std::vector<core::Circle> obstacles{{{2.0, 0.0}, 0.2}, {{0.0, 2.5}, 1.0}};
  EXPECT_EQ(core::nearestObstacle({0.0, 0.0}, obstacles).index, 1) << "edge 1.5 m away beats the smaller circle's 1.8 m";
  EXPECT_EQ(core::nearestObstacle({0.0, 0.0}, std::vector<core::Circle>{}).index, -1);
  const core::Twist t = sim::headFor({0.0, 0.0, 0.0}, {0.0, 2.5}, core::PilotParams{});
  EXPECT_GT(t.w, 0.0) << "an obstacle to the left: turn left";
}

TEST(OperatorPresets, NoneLeavesTheKeysAndEachPresetSetsItsPerson) {
  core::StylusParams s;
  s.reaction_delay = 0.1;
  const core::StylusParams none = core::resolveOperatorPreset(s);
  EXPECT_EQ(none.reaction, core::ReactionModel::Fixed);
  EXPECT_EQ(none.reaction_delay, 0.1);
  for (auto preset : {core::OperatorPreset::Expert, core::OperatorPreset::Novice, core::OperatorPreset::Distracted,
                      core::OperatorPreset::Adversarial}) {
    s.preset = preset;
    const core::StylusParams r = core::resolveOperatorPreset(s);
    EXPECT_EQ(r.reaction, core::ReactionModel::ExGaussian);
    EXPECT_GE(r.intermittent_min, 0.25);
    EXPECT_LE(r.intermittent_max, 0.55);
    EXPECT_GT(r.motor_noise, 0.0);
    EXPECT_EQ(r.hand_stiffness_min, 1000.0);
    EXPECT_EQ(r.adversary_rate > 0.0, preset == core::OperatorPreset::Adversarial);
    EXPECT_EQ(r.force_gain, s.force_gain) << "the device and the compliance stay the config's";
    core::Params p;
    p.stylus = r;
    p.stylus.preset = core::OperatorPreset::None;
    EXPECT_FALSE(core::validate(p).empty()) << "a fixed reaction_delay beside the drawn reaction time is refused";
    p.stylus.reaction_delay = 0.0;
    EXPECT_TRUE(core::validate(p).empty()) << "a preset's values are valid keys";
  }
  EXPECT_EQ(core::operatorPresetNames().size(), 5u);
}

TEST(OperatorPresets, ValidationNamesTheValueAndTheRule) {
  core::Params p;
  EXPECT_TRUE(core::validate(p).empty());
  p.stylus.reaction_sigma = -0.01;
  EXPECT_TRUE(hasError(p, "stylus.reaction_sigma"));
  p = {};
  p.stylus.intermittent_min = 0.3, p.stylus.intermittent_max = 0.2;
  EXPECT_TRUE(hasError(p, "stylus.intermittent_max"));
  p = {};
  p.stylus.hand_stiffness_min = 1000.0, p.stylus.hand_stiffness_max = 3000.0;
  EXPECT_TRUE(hasError(p, "stylus.hand_damping_max")) << "stiffness drawn, damping not";
  p = {};
  p.stylus.preset = core::OperatorPreset::Novice;
  EXPECT_TRUE(core::validate(p).empty());
  p.stylus.motor_noise = 0.2;
  const auto errors = core::validate(p);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].key, "stylus.motor_noise");
  EXPECT_NE(errors[0].message().find("stylus.preset = novice"), std::string::npos) << errors[0].message();
}
