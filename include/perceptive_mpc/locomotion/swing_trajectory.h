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
///
/// Between footholds at one height the apex is at mid-swing and the horizontal quintic spans the
/// whole swing. Between footholds at different heights (a box, stairs) the vertical travel is
/// split unevenly: the apex moves towards the lower end so that rise and descent take time in
/// proportion to their lengths (equal peak vertical speeds instead of, for a 35 cm step in a
/// 0.35 s swing, 4.7 m/s on one side: far beyond the 7.5 rad/s joint limits), and the
/// horizontal motion waits for the rise (step up) or ends before the descent (step down), so
/// that the foot crosses the edge near the apex height and not through it.
struct SwingTrajectory {
  double start = 0.0, end = 1.0;
  double apexTime = 0.5;         ///< apex time after `start` [s]
  double horizontalStart = 0.0;  ///< horizontal motion from start + this [s] ...
  double horizontalEnd = 1.0;    ///< ... to start + this [s]
  QuinticPolynomial x, y, zUp, zDown;

  SwingTrajectory() = default;
  SwingTrajectory(double start, double end, const Eigen::Vector3d& liftoff,
                  const Eigen::Vector3d& touchdown, double apexHeight, double liftoffSpeed,
                  double touchdownSpeed);
  Eigen::Vector3d position(double t) const;
  Eigen::Vector3d velocity(double t) const;
};

/// Apex height of a swing whose path crosses terrain up to `highestTerrain` (the FOOT frame
/// height there): `clearance` above it between footholds at about one height; over a step the
/// clearance above the higher side shrinks with the step height to `minimumClearance` (a 35 cm
/// box would otherwise need a 45 cm rise within one swing).
double swingApexHeight(double highestTerrain, double liftoffHeight, double touchdownHeight,
                       double clearance, double minimumClearance = 0.04);

}  // namespace pmpc::locomotion
