#include "pmpc_segway/segway_model.h"

#include <cmath>

#include "segway_dynamics_impl.h"

namespace pmpc::segway {

double equilibriumPitch(const SegwayParameters& p) {
  return std::atan(-p.comForward / p.comUp);
}

void controlAffineDynamics(const SegwayParameters& p, const Vector4& x, Vector4& f, Vector4& g) {
  double fa[4], ga[4];
  detail::controlAffine<double>(p, x[1], x[2], x[3], fa, ga);
  f = Vector4(fa[0], fa[1], fa[2], fa[3]);
  g = Vector4(ga[0], ga[1], ga[2], ga[3]);
}

Vector4 flowMap(const SegwayParameters& p, const Vector4& x, double u) {
  Vector4 f, g;
  controlAffineDynamics(p, x, f, g);
  return f + g * u;
}

void flowMapJacobian(const SegwayParameters& p, const Vector4& x, double u, Matrix4& dfdx,
                     Vector4& dfdu) {
  detail::AdScalar z[5];
  detail::seed(x, u, z);
  detail::AdScalar f[4], g[4];
  detail::controlAffine<detail::AdScalar>(p, z[1], z[2], z[3], f, g);
  for (int i = 0; i < 4; ++i) {
    const detail::AdScalar xDot = f[i] + g[i] * z[4];
    dfdx.row(i) = xDot.derivatives().head<4>().transpose();
    dfdu[i] = xDot.derivatives()[4];
  }
}

Vector4 eulerStep(const SegwayParameters& p, const Vector4& x, double u, double dt) {
  return x + dt * flowMap(p, x, u);
}

void eulerStepJacobian(const SegwayParameters& p, const Vector4& x, double u, double dt, Matrix4& A,
                       Vector4& B) {
  Matrix4 dfdx;
  Vector4 dfdu;
  flowMapJacobian(p, x, u, dfdx, dfdu);
  A = Matrix4::Identity() + dt * dfdx;
  B = dt * dfdu;
}

Vector4 simulateInterval(const SegwayParameters& p, const Vector4& x, double u, double dt,
                         int substeps) {
  const double h = dt / substeps;
  Vector4 state = x;
  for (int i = 0; i < substeps; ++i) {
    const Vector4 k1 = flowMap(p, state, u);
    const Vector4 k2 = flowMap(p, state + 0.5 * h * k1, u);
    const Vector4 k3 = flowMap(p, state + 0.5 * h * k2, u);
    const Vector4 k4 = flowMap(p, state + h * k3, u);
    state += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return state;
}

double mechanicalEnergy(const SegwayParameters& p, const Vector4& x) {
  const double mb = p.frameMass;
  const double R = p.wheelRadius;
  const double theta = x[1], rDot = x[2], thetaDot = x[3];
  const double h = p.comUp * std::cos(theta) - p.comForward * std::sin(theta);
  const double m11 = mb + 2.0 * p.wheelMass + 2.0 * p.wheelInertia / (R * R);
  const double m22 = p.framePitchInertia + mb * (p.comForward * p.comForward + p.comUp * p.comUp);
  const double kinetic =
      0.5 * (m11 * rDot * rDot + 2.0 * mb * h * rDot * thetaDot + m22 * thetaDot * thetaDot);
  return kinetic + mb * p.gravity * h;
}

}  // namespace pmpc::segway
