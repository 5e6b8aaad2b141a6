#pragma once

// Scalar-generic equations of motion, shared by the double and the automatic-differentiation
// instantiations (private to pmpc_segway).

#include <cmath>

#include <unsupported/Eigen/AutoDiff>

#include "pmpc_segway/segway_model.h"

namespace pmpc::segway::detail {

/// Derivatives with respect to z = [x (4), u (1)].
using AdScalar = Eigen::AutoDiffScalar<Eigen::Matrix<double, 5, 1>>;

/// f(x), g(x) of x_dot = f + g u (see segway_model.h for the derivation).
template <typename S>
void controlAffine(const SegwayParameters& p, const S& theta, const S& rDot, const S& thetaDot,
                   S f[4], S g[4]) {
  using std::cos;
  using std::sin;
  using std::tanh;
  const double mb = p.frameMass;
  const double R = p.wheelRadius;
  const S h = p.comUp * cos(theta) - p.comForward * sin(theta);
  const S hPrime = -(p.comUp * sin(theta) + p.comForward * cos(theta));
  const double m11 = mb + 2.0 * p.wheelMass + 2.0 * p.wheelInertia / (R * R);
  const S m12 = mb * h;
  const double m22 = p.framePitchInertia + mb * (p.comForward * p.comForward + p.comUp * p.comUp);
  const S det = m11 * m22 - m12 * m12;
  // Friction torque on the wheels from the wheel speed relative to the frame.
  const S psiDot = rDot / R - thetaDot;
  const S friction =
      -p.viscousFriction * psiDot - p.dryFriction * tanh(psiDot / p.dryVelocityScale);
  const S driftR = -mb * hPrime * thetaDot * thetaDot + friction / R;
  const S driftTheta = -mb * p.gravity * hPrime - friction;
  // Inverse of the 2x2 mass matrix applied to the generalized forces.
  f[0] = rDot;
  f[1] = thetaDot;
  f[2] = (m22 * driftR - m12 * driftTheta) / det;
  f[3] = (-m12 * driftR + m11 * driftTheta) / det;
  const double inR = p.motorConstant / R;
  const double inTheta = -p.motorConstant;
  g[0] = S(0.0);
  g[1] = S(0.0);
  g[2] = (m22 * inR - m12 * inTheta) / det;
  g[3] = (-m12 * inR + m11 * inTheta) / det;
}

/// Seeds z = [x, u] for forward-mode differentiation.
inline void seed(const Vector4& x, double u, AdScalar z[5]) {
  for (int i = 0; i < 4; ++i) {
    z[i] = AdScalar(x[i], 5, i);
  }
  z[4] = AdScalar(u, 5, 4);
}

}  // namespace pmpc::segway::detail
