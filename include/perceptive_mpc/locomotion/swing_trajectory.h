#pragma once

#include <Eigen/Core>

namespace pmpc::locomotion {

/// Quintic polynomial on [0, T] through (p0, v0, a0) and (p1, v1, a1).
struct QuinticPolynomial {
  double T = 1.0;
  double c[6] = {0, 0, 0, 0, 0, 0};
  static QuinticPolynomial fit(double T, double p0, double v0, double a0, double p1, double v1,
                               double a1);
  double position(double t) const;
  double velocity(double t) const;
};

/// Swing reference of section 6.4.5: horizontal motion by one quintic from lift-off to
/// touch-down (rest to rest), vertical motion by two quintics lift-off -> apex -> touch-down with
/// the lift-off velocity `liftoffSpeed` (up) and touch-down velocity `touchdownSpeed` (down).
struct SwingTrajectory {
  double start = 0.0, end = 1.0;
  QuinticPolynomial x, y, zUp, zDown;

  SwingTrajectory() = default;
  SwingTrajectory(double start, double end, const Eigen::Vector3d& liftoff,
                  const Eigen::Vector3d& touchdown, double apexHeight, double liftoffSpeed,
                  double touchdownSpeed);
  Eigen::Vector3d position(double t) const;
  Eigen::Vector3d velocity(double t) const;
};

}  // namespace pmpc::locomotion
