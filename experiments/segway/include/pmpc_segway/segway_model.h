#pragma once

#include <Eigen/Core>

namespace pmpc::segway {

using Vector4 = Eigen::Matrix<double, 4, 1>;
using Matrix4 = Eigen::Matrix<double, 4, 4>;
using RowVector4 = Eigen::Matrix<double, 1, 4>;

/// Planar Segway (Ninebot E+ class, thesis ch. 4.4.1): two wheels on one axle and a rigid frame
/// whose COM sits at (a forward, c up) from the axle in frame coordinates.
/// State x = [r, theta, r_dot, theta_dot]: axle position [m], frame pitch [rad] clockwise from
/// upright (positive = leaning forward, towards +r). Input u = motor current [A] in [-20, 20].
///
/// Equations of motion (Lagrange, rolling without slip, both wheels lumped; derivation in
/// experiments/segway/README.md): with h(theta) = c cos(theta) - a sin(theta) and
/// h'(theta) = -(c sin(theta) + a cos(theta)),
///   M(theta) = [ mb + 2 mw + 2 Jw / R^2,   mb h           ]
///              [ mb h,                     B2 + mb (a^2 + c^2) ]
///   M [r_dd, theta_dd]' = [ -mb h' theta_dot^2 + tau / R,  -mb g h' - tau ]'
/// where tau is the torque of the motors on the wheels (the frame feels -tau):
///   tau = motorConstant * u - viscous * psi_dot - dry * tanh(psi_dot / dryVelocityScale),
///   psi_dot = r_dot / R - theta_dot (wheel speed relative to the frame).
/// Unforced equilibrium: h'(theta_e) = 0, i.e. theta_e = atan(-a / c).
struct SegwayParameters {
  double frameMass = 44.798;            ///< mb [kg]
  double wheelMass = 2.485;             ///< mw, one wheel [kg]
  double wheelInertia = 0.055936595;    ///< Jw, one wheel about its axle [kg m^2]
  double comForward = -0.023227188;     ///< a [m]
  double comUp = 0.166845864;           ///< c [m]
  double framePitchInertia = 2.899459;  ///< B2, about the frame COM [kg m^2]
  double wheelRadius = 0.195;           ///< R [m]
  double gravity = 9.81;                ///< [m/s^2]
  /// Torque on the wheel pair per ampere [N m / A]: both hub motors receive the same current, each
  /// with the torque constant K = 1.26165 N m/A of the published Ninebot model, so 2 K.
  double motorConstant = 2.0 * 1.261650363;
  double viscousFriction = 0.0;    ///< [N m s / rad] on psi_dot (optional)
  double dryFriction = 0.0;        ///< [N m] Coulomb friction, smoothed by tanh (optional)
  double dryVelocityScale = 1e-3;  ///< [rad/s]
};

/// Unforced equilibrium pitch atan(-a / c) [rad].
double equilibriumPitch(const SegwayParameters& p);

/// Control-affine form x_dot = f(x) + g(x) u (4.1).
void controlAffineDynamics(const SegwayParameters& p, const Vector4& x, Vector4& f, Vector4& g);

/// x_dot = f(x) + g(x) u.
Vector4 flowMap(const SegwayParameters& p, const Vector4& x, double u);

/// Jacobians of the flow map: dfdx = d(f + g u)/dx, dfdu = g.
void flowMapJacobian(const SegwayParameters& p, const Vector4& x, double u, Matrix4& dfdx,
                     Vector4& dfdu);

/// Forward Euler transcription of (4.10): x+ = x + dt (f(x) + g(x) u), and its Jacobians.
Vector4 eulerStep(const SegwayParameters& p, const Vector4& x, double u, double dt);
void eulerStepJacobian(const SegwayParameters& p, const Vector4& x, double u, double dt, Matrix4& A,
                       Vector4& B);

/// Accurate simulation of a zero-order-hold interval: RK4 with `substeps` steps over dt.
Vector4 simulateInterval(const SegwayParameters& p, const Vector4& x, double u, double dt,
                         int substeps);

/// Kinetic + potential energy [J] (potential zero at the axle height).
double mechanicalEnergy(const SegwayParameters& p, const Vector4& x);

}  // namespace pmpc::segway
