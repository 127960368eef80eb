// The two inverse tangents of the planner's inner loops (planner.fast_trig), inline. Every rollout step needs
// atan2 (the line of sight) and atan (the control law's steering heading), and libm's calls cost several times
// the rest of a step. These are a Cephes-style range reduction (|x| ≤ 0.66, or π/4 + atan((x − 1)/(x + 1)), or
// π/2 − atan(1/x)) and a degree 4/5 rational in x², without calls or branches: within an ulp or two of libm
// (tests/core/test_nh_rrt_star_fast.cpp), but not bit-identical, so a plan may take another path.
#pragma once

#include <cmath>

#include "conav/core/geometry.hpp"

namespace conav::core {

#if defined(__GNUC__)
#define CONAV_FAST_INLINE inline __attribute__((always_inline))
#else
#define CONAV_FAST_INLINE inline
#endif

/// atan(t) − y0 for the reduced argument t (|t| ≤ tan(π/8)·(1 + ε) after the reductions below): the rational
/// x + x·z·P(z)/Q(z), z = x², evaluated by Estrin's scheme (a shorter dependency chain than Horner's).
CONAV_FAST_INLINE double atanReduced(double t) {
  const double z = t * t, z2 = z * z;
  const double p = z2 * (z2 * -8.750608600031904122785e-1 + (-1.615753718733365076637e1 * z - 7.500855792314704667340e1)) +
                   (-1.228866684490136173410e2 * z - 6.485021904942025371773e1);
  const double q = (z + 2.485846490142306297962e1) * (z2 * z2) +
                   (1.650270098316988542046e2 * z + 4.328810604912902668951e2) * z2 +
                   (4.853903996359136964868e2 * z + 1.945506571482613964425e2);
  return t * (z * p / q) + t;
}

/// atan(x) for finite x within 1 ulp, no call and no branch: one division reduces |x| to t = x, (x − 1)/(x + 1)
/// (x > 0.66, offset π/4) or −1/x (x > tan(3π/8), offset π/2).
CONAV_FAST_INLINE double fastAtan(double x) {
  constexpr double kTan3PiOver8 = 2.41421356237309504880;
  constexpr double kMoreBits = 6.123233995736765886130e-17;  // π/2 − double(π/2)
  const double ax = std::abs(x);
  const bool far = ax > kTan3PiOver8, mid = ax > 0.66;
  const double num = far ? -1.0 : mid ? ax - 1.0 : ax;
  const double den = far ? ax : mid ? ax + 1.0 : 1.0;
  const double y = far ? 0.5 * kPi : mid ? 0.25 * kPi : 0.0;
  const double extra = far ? kMoreBits : mid ? 0.5 * kMoreBits : 0.0;
  const double r = y + (atanReduced(num / den) + extra);
  return std::copysign(r, x);
}

/// atan2(y, x) for finite (y, x) not both zero, within 2 ulp of libm, with its quadrant rules
/// (atan2(±0, x < 0) = ±π, atan2(y ≠ 0, ±0) = ±π/2): the angle of the smaller over the larger magnitude,
/// reflected.
CONAV_FAST_INLINE double fastAtan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const bool swap = ay > ax;
  double a = fastAtan(swap ? ax / ay : ay / ax);
  a = swap ? 0.5 * kPi - a : a;
  a = x < 0.0 ? kPi - a : a;
  return std::copysign(a, y);
}

/// The inverse tangents and the hypotenuse as libm computes them (planner.fast_trig: off, bit-identical paths).
struct LibmTrig {
  static double atan(double x) { return std::atan(x); }
  static double atan2(double y, double x) { return std::atan2(y, x); }
  static double hypot(double x, double y) { return std::hypot(x, y); }
};

/// fastAtan and fastAtan2, and a plain square root for the hypotenuse (planner.fast_trig: on).
struct FastTrig {
  CONAV_FAST_INLINE static double atan(double x) { return fastAtan(x); }
  CONAV_FAST_INLINE static double atan2(double y, double x) { return fastAtan2(y, x); }
  static double hypot(double x, double y) { return std::sqrt(x * x + y * y); }  ///< no overflow for planner ranges
};

}  // namespace conav::core
