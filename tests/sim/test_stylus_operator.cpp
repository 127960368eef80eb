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

// The operator models in the hand: the trial's reaction time and grip drawn from its seed (the same seed, the
// same person), within their bounds, and the reaction times' mean near μ + τ over many trials.
TEST(StylusOperator, PerTrialDrawsComeFromTheSeed) {
  core::Params p;
  p.stylus.preset = core::OperatorPreset::Expert;
  std::vector<double> reactions;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    sim::StylusOperator op(p.stylus, p.pilot, p.sim.dt, seed);
    op.reset(kStart, kGoalAhead);
    const double first = op.reactionTime();
    const double stiffness = op.impedance().stiffness;
    EXPECT_GE(stiffness, 1000.0);
    EXPECT_LE(stiffness, 3000.0);
    op.reset(kStart, kGoalAhead);
    EXPECT_EQ(op.reactionTime(), first) << "a reset redraws the same person";
    EXPECT_EQ(op.impedance().stiffness, stiffness);
    reactions.push_back(first);
  }
  double mean = 0.0;
  for (double r : reactions) mean += r / reactions.size();
  EXPECT_NEAR(mean, 0.28, 0.025);  // expert: μ + τ = 0.20 + 0.08 s; 200 trials, standard error 0.006 s
  EXPECT_NE(reactions[0], reactions[1]);
  EXPECT_EQ(sim::StylusOperator(p.stylus, p.pilot, p.sim.dt, 9).params().reaction, core::ReactionModel::ExGaussian)
      << "the preset is applied in the operator";
}

// A goal switch is an event: the ex-Gaussian hand draws its reaction time anew (and the fixed hand keeps its
// one delay, so paper.yaml's hand is unchanged).
TEST(StylusOperator, AGoalSwitchDrawsTheReactionTimeAnew) {
  core::Params p;
  p.stylus.preset = core::OperatorPreset::Expert;
  sim::StylusOperator op(p.stylus, p.pilot, p.sim.dt, 11);
  op.reset(kStart, kGoalAhead);
  const double first = op.reactionTime();
  op.setGoal({0.0, 2.0, 0.0});
  EXPECT_NE(op.reactionTime(), first);
  EXPECT_GE(op.reactionTime(), 0.0);

  core::Params fixed;
  fixed.stylus.reaction_delay = 0.15;
  sim::StylusOperator late(fixed.stylus, fixed.pilot, fixed.sim.dt, 11);
  late.reset(kStart, kGoalAhead);
  late.setGoal({0.0, 2.0, 0.0});
  EXPECT_DOUBLE_EQ(late.reactionTime(), 0.15);
}

// Intermittent control in the hand: with a 0.3 s interval and no delay, a force that starts between re-plans moves
// the hand's aim only at the next re-plan (t = 0.6 s), so until then the stylus stays where it was.
TEST(StylusOperator, IntermittentHandHoldsItsAimBetweenReplans) {
  core::Params p;
  p.stylus.intermittent_min = p.stylus.intermittent_max = 0.3;
  sim::StylusOperator op(p.stylus, p.pilot, p.sim.dt, 3);
  op.reset(kStart, kGoalAhead);
  const core::ForceCommand push{0.0, 2.0};  // leftward, as ω
  core::OperatorOutput out;
  double y_before = 0.0;
  for (int i = 0; i < 900; ++i) {
    out = op.act({i * p.sim.dt, p.sim.dt, kStart, {}, i >= 400 ? push : core::ForceCommand{}});
    if (i == 399) y_before = op.stylus().y;
    if (i == 598) {
      // 0.2 s of a 3.3 N-scale push with the aim held: only the device's force against the stiff hand moves it.
      EXPECT_LT(std::abs(op.stylus().y - y_before), 0.25 * std::abs(op.rangeY() * push.w / p.stylus.w_at_limit))
          << "held aim";
    }
  }
  EXPECT_NEAR(out.command.w, push.w, 0.1 * p.stylus.w_at_limit) << "after the re-plan the hand goes along with f";
}

// The adversary: on an excursion it heads for the nearest obstacle (here to the left) and ignores the force.
TEST(StylusOperator, AdversaryHeadsForTheNearestObstacle) {
  core::Params p;
  p.stylus.adversary_rate = 10.0;
  p.stylus.adversary_duration = 0.5;
  sim::StylusOperator op(p.stylus, p.pilot, p.sim.dt, 5, sim::modelsDir(), {{{0.0, 1.0}, 0.2}});
  op.reset(kStart, kGoalAhead);
  bool seen = false;
  for (int i = 0; i < 2000 && !seen; ++i) {
    const auto out = op.act({i * p.sim.dt, p.sim.dt, kStart, {}, {0.0, -3.0}});
    if (op.adversarial()) {
      seen = true;
      EXPECT_GT(out.user.w, 0.0) << "the obstacle is to the left; the goal straight ahead";
    }
  }
  EXPECT_TRUE(seen) << "at 10 excursions per second one starts within 2 s";
}

// A mover is followed where it is: an obstacle that starts 1 m to the left and walks to the right at 1 m/s is
// 1 m to the right after 2 s, so an excursion that starts then turns the hand right, not toward where it began.
TEST(StylusOperator, AdversaryHeadsForWhereAMoverIsNow) {
  core::Params p;
  p.stylus.adversary_rate = 10.0;
  p.stylus.adversary_duration = 0.5;
  core::ObstacleMotion walk;
  walk.velocity = core::Vec2(0.0, -1.0);  // kStart faces +x: +y is the left
  sim::StylusOperator op(p.stylus, p.pilot, p.sim.dt, 5, sim::modelsDir(), {{{0.0, 1.0}, 0.2}}, {walk});
  op.reset(kStart, kGoalAhead);
  bool seen = false;
  for (int i = 0; i < 6000 && !seen; ++i) {
    const double t = i * p.sim.dt;
    const auto out = op.act({t, p.sim.dt, kStart, {}, {0.0, 0.0}});
    if (op.adversarial() && t > 2.2) {
      seen = true;
      EXPECT_LT(out.user.w, 0.0) << "at t = " << t << " s the mover is to the right";
    }
  }
  EXPECT_TRUE(seen);
  EXPECT_THROW(sim::StylusOperator(p.stylus, p.pilot, p.sim.dt, 5, sim::modelsDir(), {{{0.0, 1.0}, 0.2}}, {walk, walk}),
               std::invalid_argument);
}
