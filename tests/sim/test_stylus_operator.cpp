// The pilot's hand on the MuJoCo stylus: mapping signs, the rendered feedback
// force moving the stylus, eq. 9 reproduced by a stiff delay-free hand, and
// the reaction delay.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "conav/sim/stylus_operator.hpp"

using namespace conav;

namespace {

// The robot at the origin facing the goal 3 m ahead along +x: the pilot's
// intent is q̇_u = [v_u, 0].
const core::Pose2 kStart{0.0, 0.0, 0.0};
const core::Pose2 kGoalAhead{3.0, 0.0, 0.0};

core::OperatorOutput hold(sim::StylusOperator& op, const core::Params& p, const core::ForceCommand& f, double seconds,
                          const core::Pose2& pose = kStart) {
  core::OperatorOutput out;
  const int n = static_cast<int>(std::lround(seconds / p.sim.dt));
  for (int i = 0; i < n; ++i) out = op.act({i * p.sim.dt, p.sim.dt, pose, {}, f});
  return out;
}

}  // namespace

TEST(StylusOperator, ForwardDrivesForwardAndLeftTurnsLeft) {
  core::Params p;
  sim::StylusOperator op(p.stylus, p.pilot, p.sim.dt);
  op.reset(kStart, kGoalAhead);
  const auto ahead = hold(op, p, {}, 0.3);
  EXPECT_GT(op.stylus().x, 0.0) << "the pilot pushes the stylus forward";
  EXPECT_NEAR(ahead.command.v, p.pilot.speed, 0.02);
  EXPECT_NEAR(ahead.command.w, 0.0, 0.02);

  // Goal to the left: the pilot turns left, the stylus moves left (+y), ω > 0.
  op.reset(kStart, {0.0, 3.0, 0.0});
  const auto left = hold(op, p, {}, 0.3);
  EXPECT_GT(left.user.w, 0.0);
  EXPECT_GT(op.stylus().y, 0.0);
  EXPECT_GT(left.command.w, 0.0);
}

TEST(StylusOperator, FeedbackForceMovesTheStylusAsTheContractSays) {
  core::Params p;
  sim::StylusOperator op(p.stylus, p.pilot, p.sim.dt);
  op.reset(kStart, kGoalAhead);
  hold(op, p, {}, 0.3);
  const double x0 = op.stylus().x, y0 = op.stylus().y;
  // A backward, leftward force: the device pushes the stylus back and left.
  hold(op, p, {-0.4, 1.5}, 0.3);
  EXPECT_LT(op.stylus().device_fx, 0.0);
  EXPECT_GT(op.stylus().device_fy, 0.0);
  EXPECT_LT(op.stylus().x, x0 - 0.005);
  EXPECT_GT(op.stylus().y, y0 + 0.005);
}

TEST(StylusOperator, StiffDelayFreeHandReproducesEquation9) {
  // Stated tolerance: within 2 % of the full-travel command once settled (0.3 s).
  core::Params p;
  p.stylus.hand_stiffness = 2000.0;
  p.stylus.reaction_delay = 0.0;
  sim::StylusOperator op(p.stylus, p.pilot, p.sim.dt);
  for (const core::ForceCommand f : {core::ForceCommand{0.3, 1.5}, core::ForceCommand{-0.6, -2.0},
                                     core::ForceCommand{0.0, 4.0}, core::ForceCommand{-1.2, 0.5}}) {
    op.reset(kStart, kGoalAhead);
    const auto out = hold(op, p, f, 0.3);
    EXPECT_NEAR(out.command.v, out.user.v + f.v, 0.02 * p.stylus.v_at_limit) << f.v;
    EXPECT_NEAR(out.command.w, out.user.w + f.w, 0.02 * p.stylus.w_at_limit) << f.w;
  }
}

TEST(StylusOperator, ASofterHandYieldsMoreToTheForce) {
  core::Params stiff, soft;
  soft.stylus.hand_stiffness = 100.0;
  soft.stylus.hand_damping = 4.0;
  sim::StylusOperator a(stiff.stylus, stiff.pilot, stiff.sim.dt), b(soft.stylus, soft.pilot, soft.sim.dt);
  a.reset(kStart, kGoalAhead);
  b.reset(kStart, kGoalAhead);
  const core::ForceCommand f{-0.5, 0.0};
  const auto ca = hold(a, stiff, f, 0.5), cb = hold(b, soft, f, 0.5);
  // Eq. 9 gives 0.5; the physical push adds F/(K_h + k_spring) on top, far more for the soft hand.
  EXPECT_LT(cb.command.v, ca.command.v - 0.05);
}

TEST(StylusOperator, ReactionDelayPostponesTheResponse) {
  core::Params p;
  p.stylus.reaction_delay = 0.15;
  sim::StylusOperator op(p.stylus, p.pilot, p.sim.dt);
  op.reset(kStart, kGoalAhead);
  hold(op, p, {}, 0.3);
  const double before = op.stylus().x;
  // 0.1 s into a backward force the hand has not reacted yet: only the device's push (≈1 mm) shows.
  hold(op, p, {-0.8, 0.0}, 0.1);
  EXPECT_GT(op.stylus().x, before - 0.003);
  hold(op, p, {-0.8, 0.0}, 0.3);
  EXPECT_LT(op.stylus().x, before - 0.02);
}

TEST(StylusOperator, MappingRoundTripsAndStopsAtTheGoal) {
  core::Params p;
  sim::StylusOperator op(p.stylus, p.pilot, p.sim.dt);
  double x = 0.0, y = 0.0;
  op.travelOf({0.7, -3.0}, x, y);
  const core::Twist back = op.commandOf(x, y);
  EXPECT_DOUBLE_EQ(back.v, 0.7);
  EXPECT_DOUBLE_EQ(back.w, -3.0);
  EXPECT_DOUBLE_EQ(op.commandOf(op.rangeX(), 0.0).v, p.stylus.v_at_limit);
  // Within stop_distance of the goal the pilot lets go: no command.
  op.reset(kStart, {0.2, 0.0, 0.0});
  const auto out = hold(op, p, {0.5, 0.5}, 0.05);
  EXPECT_TRUE(op.finished());
  EXPECT_EQ(out.command.v, 0.0);
  EXPECT_EQ(out.command.w, 0.0);
}

TEST(StylusOperator, ForceGainScalesHowFarTheHandGoesAlong) {
  // Under-responding (0.5) and over-responding (1.5) people: the command settles at q̇_u + gain·f.
  const core::ForceCommand f{-0.4, 2.0};
  for (const double gain : {0.0, 0.5, 1.5}) {
    core::Params p;
    p.stylus.force_gain = gain;
    sim::StylusOperator op(p.stylus, p.pilot, p.sim.dt);
    op.reset(kStart, kGoalAhead);
    const auto out = hold(op, p, f, 0.3);
    EXPECT_NEAR(out.command.v, out.user.v + gain * f.v, 0.02 * p.stylus.v_at_limit) << gain;
    EXPECT_NEAR(out.command.w, out.user.w + gain * f.w, 0.02 * p.stylus.w_at_limit) << gain;
  }
}

TEST(StylusOperator, IntentNoiseIsSeededAndHasItsStandardDeviation) {
  core::Params p;
  p.stylus.intent_noise_v = 0.2;
  p.stylus.intent_noise_w = 0.5;
  p.stylus.intent_noise_tau = 0.1;
  auto trace = [&p](std::uint64_t seed) {
    sim::StylusOperator op(p.stylus, p.pilot, p.sim.dt, seed);
    op.reset(kStart, {100.0, 0.0, 0.0});  // far away: the pilot's own intent stays [1, 0]
    std::vector<double> v;
    for (int i = 0; i < 20000; ++i) v.push_back(op.act({i * p.sim.dt, p.sim.dt, kStart, {}, {}}).user.v);
    return v;
  };
  const std::vector<double> a = trace(7), b = trace(7), c = trace(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double sum = 0.0, sum2 = 0.0;
  for (const double v : a) {
    sum += v - p.pilot.speed;
    sum2 += (v - p.pilot.speed) * (v - p.pilot.speed);
  }
  const double mean = sum / a.size(), sd = std::sqrt(sum2 / a.size() - mean * mean);
  EXPECT_NEAR(sd, 0.2, 0.05);  // 20 s of a 0.1 s process: ~200 correlation times
  EXPECT_NEAR(mean, 0.0, 0.05);
}
