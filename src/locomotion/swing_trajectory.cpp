#include "perceptive_mpc/locomotion/swing_trajectory.h"

#include <algorithm>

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

SwingTrajectory::SwingTrajectory(double s, double e, const Eigen::Vector3d& liftoff,
                                 const Eigen::Vector3d& touchdown, double apexHeight,
                                 double liftoffSpeed, double touchdownSpeed)
    : start(s), end(e) {
  const double T = std::max(e - s, 1e-3);
  x = QuinticPolynomial::fit(T, liftoff.x(), 0, 0, touchdown.x(), 0, 0);
  y = QuinticPolynomial::fit(T, liftoff.y(), 0, 0, touchdown.y(), 0, 0);
  zUp = QuinticPolynomial::fit(0.5 * T, liftoff.z(), liftoffSpeed, 0, apexHeight, 0, 0);
  zDown = QuinticPolynomial::fit(0.5 * T, apexHeight, 0, 0, touchdown.z(), -touchdownSpeed, 0);
}

Eigen::Vector3d SwingTrajectory::position(double t) const {
  const double tau = t - start, half = 0.5 * (end - start);
  const double z = tau < half ? zUp.position(tau) : zDown.position(tau - half);
  return {x.position(tau), y.position(tau), z};
}

Eigen::Vector3d SwingTrajectory::velocity(double t) const {
  const double tau = t - start, half = 0.5 * (end - start);
  const double vz = tau < half ? zUp.velocity(tau) : zDown.velocity(tau - half);
  return {x.velocity(tau), y.velocity(tau), vz};
}

}  // namespace pmpc::locomotion
