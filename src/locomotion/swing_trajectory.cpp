#include "perceptive_mpc/locomotion/swing_trajectory.h"

#include <algorithm>
#include <cmath>

namespace pmpc::locomotion {

QuinticPolynomial QuinticPolynomial::fit(double T, double p0, double v0, double a0, double p1,
                                         double v1, double a1) {
  QuinticPolynomial q;
  q.T = T;
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  q.c[0] = p0;
  q.c[1] = v0;
  q.c[2] = 0.5 * a0;
  const double h = p1 - p0;
  // Standard closed form of the rest-to-rest-with-boundary-derivatives quintic.
  q.c[3] = (20 * h - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T2) / (2 * T3);
  q.c[4] = (-30 * h + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T2) / (2 * T4);
  q.c[5] = (12 * h - 6 * (v1 + v0) * T - (a0 - a1) * T2) / (2 * T5);
  return q;
}

double QuinticPolynomial::position(double t) const {
  t = std::clamp(t, 0.0, T);
  return c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
}

double QuinticPolynomial::velocity(double t) const {
  if (t < 0.0 || t > T)
    return 0.0;
  return c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])));
}

namespace {
/// Apex fraction of the swing time: rise and descent in proportion to their lengths, kept
/// inside [0.15, 0.85] so that neither quintic degenerates. Blended in between 5 and 10 cm of
/// height difference: footholds at about one height (flat ground, stepping stones) keep the
/// symmetric swing.
double apexFraction(double rise, double descent) {
  rise = std::max(rise, 0.0);
  descent = std::max(descent, 0.0);
  const double total = rise + descent;
  if (total < 1e-6)
    return 0.5;
  const double blend = std::clamp((std::abs(rise - descent) - 0.05) / 0.05, 0.0, 1.0);
  return 0.5 + blend * (std::clamp(rise / total, 0.15, 0.85) - 0.5);
}
}  // namespace

SwingTrajectory::SwingTrajectory(double s, double e, const Eigen::Vector3d& liftoff,
                                 const Eigen::Vector3d& touchdown, double apexHeight,
                                 double liftoffSpeed, double touchdownSpeed)
    : start(s), end(e) {
  const double T = std::max(e - s, 1e-3);
  const double fraction = apexFraction(apexHeight - liftoff.z(), apexHeight - touchdown.z());
  apexTime = fraction * T;
  // Horizontal window: a late apex (step up) delays the horizontal start, an early one (step
  // down) advances its end, by up to 40 % of the swing (0 for footholds at one height). The
  // foot then crosses the edge close to the apex height (minimized peak vertical speed with
  // the edge cleared, checked by brute force over the apex fraction and window for a 35 cm
  // box and an 18.5 cm stair in a 0.35 s swing).
  horizontalStart = std::min(0.4, 2.0 * std::max(fraction - 0.5, 0.0)) * T;
  horizontalEnd = (1.0 - std::min(0.4, 2.0 * std::max(0.5 - fraction, 0.0))) * T;
  const double horizontalDuration = horizontalEnd - horizontalStart;
  x = QuinticPolynomial::fit(horizontalDuration, liftoff.x(), 0, 0, touchdown.x(), 0, 0);
  y = QuinticPolynomial::fit(horizontalDuration, liftoff.y(), 0, 0, touchdown.y(), 0, 0);
  zUp = QuinticPolynomial::fit(apexTime, liftoff.z(), liftoffSpeed, 0, apexHeight, 0, 0);
  zDown = QuinticPolynomial::fit(T - apexTime, apexHeight, 0, 0, touchdown.z(), -touchdownSpeed, 0);
}

Eigen::Vector3d SwingTrajectory::position(double t) const {
  const double tau = t - start, th = tau - horizontalStart;
  const double z = tau < apexTime ? zUp.position(tau) : zDown.position(tau - apexTime);
  return {x.position(th), y.position(th), z};
}

Eigen::Vector3d SwingTrajectory::velocity(double t) const {
  const double tau = t - start, th = tau - horizontalStart;
  const double vz = tau < apexTime ? zUp.velocity(tau) : zDown.velocity(tau - apexTime);
  return {x.velocity(th), y.velocity(th), vz};
}

double swingApexHeight(double highestTerrain, double liftoffHeight, double touchdownHeight,
                       double clearance, double minimumClearance) {
  // Unchanged up to 5 cm of height difference (flat ground, stepping stones).
  const double step = std::max(std::abs(touchdownHeight - liftoffHeight) - 0.05, 0.0);
  const double reduced = std::max(std::min(clearance, minimumClearance), clearance - 0.5 * step);
  return highestTerrain + reduced;
}

}  // namespace pmpc::locomotion
