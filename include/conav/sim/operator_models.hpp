// Models of a person's hand from the human-control literature, used by the stylus operator (docs/operators.md).
// Each is a small seeded piece the tests can drive alone: the reaction time's ex-Gaussian distribution, the
// intermittent re-planning clock, signal-dependent motor noise, the arm impedance of a stylus grip and the
// adversary's excursions toward an obstacle.
#pragma once

#include <cstdint>
#include <vector>

#include "conav/core/geometry.hpp"
#include "conav/core/params.hpp"
#include "conav/core/random.hpp"

namespace conav::sim {

/// The longest reaction time a draw may give (s): the tail of an ex-Gaussian is unbounded, the delay line is not.
constexpr double kMaxReactionTime = 2.0;

/// One ex-Gaussian draw (Hohle 1965; Luce 1986): X = μ + σ Z + τ E with Z ~ N(0, 1) and E ~ Exp(1), so
/// E[X] = μ + τ and Var[X] = σ² + τ². Unclipped.
double drawExGaussian(core::Random& rng, double mu, double sigma, double tau);

/// The hand's reaction time for a trial or an event: stylus.reaction_delay when reaction is fixed (no draw), else an
/// ex-Gaussian draw of (reaction_mu, reaction_sigma, reaction_tau) clipped to [0, kMaxReactionTime].
double drawReactionTime(core::Random& rng, const core::StylusParams& stylus);

/// Signal-dependent noise (Harris & Wolpert, Nature 1998: the noise's std dev grows with the command's size):
/// u + k |u| Z, Z ~ N(0, 1). Returns u unchanged (no draw) when k = 0.
double signalDependentNoise(core::Random& rng, double u, double k);

/// The hand's spring-damper toward its aim (N/m, N s/m).
struct HandImpedance {
  double stiffness = 0.0;
  double damping = 0.0;
};

/// The trial's hand impedance: (hand_stiffness, hand_damping) when hand_stiffness_max = 0 (no draw), else one grip
/// level g ~ U[0, 1] setting K = K_min + g (K_max − K_min) and B = B_min + g (B_max − B_min): stiffness and damping
/// of a hand on a haptic handle rise together with grip force (Hasser & Cutkosky 2002; Fu & Çavuşoğlu 2012).
HandImpedance drawImpedance(core::Random& rng, const core::StylusParams& stylus);

/// Intermittent control's sampler (Gawthrop, Loram, Lakie & Gollee, Biol. Cybern. 2011, "continuous observation,
/// intermittent action"): the hand re-plans its aim at instants separated by intervals drawn uniform in
/// [min, max] and holds the aim between them (a zero-order hold). min = max = 0: a re-plan every step (continuous).
class IntermittentClock {
 public:
  IntermittentClock(double min_interval, double max_interval, double dt);
  /// The next step re-plans at once.
  void reset() { remaining_ = 0; }
  /// Advances one step of dt: true when this step re-plans (then the next interval is drawn from `rng`).
  bool tick(core::Random& rng);
  bool continuous() const { return !(max_ > 0.0); }

 private:
  double min_, max_, dt_;
  long remaining_ = 0;
};

/// The adversary's excursions: each step of dt outside one starts an excursion with probability 1 − e^(−rate dt)
/// (a Poisson process of `rate` per second while driving); an excursion lasts `duration`.
class AdversaryClock {
 public:
  AdversaryClock(double rate, double duration, double dt);
  void reset() { remaining_ = 0; }
  /// Advances one step: true on the step an excursion starts.
  bool tick(core::Random& rng);
  bool active() const { return remaining_ > 0; }

 private:
  double start_probability_;
  long steps_;
  long remaining_ = 0;
};

/// The adversary's intent: the pilot's speed, turning toward `target` with the pilot's gain kp (eq. 9's pilot aimed at
/// the obstacle instead of the goal), |ω| ≤ max_turn_rate.
core::Twist headFor(const core::Pose2& pose, const core::Vec2& target, const core::PilotParams& pilot);

}  // namespace conav::sim
