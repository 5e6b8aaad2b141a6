#pragma once

#include <Eigen/Core>

#include "pmpc_segway/segway_model.h"

namespace pmpc::segway {

using Matrix2 = Eigen::Matrix2d;
using Vector2 = Eigen::Vector2d;

/// Gains of the shared CLF (4.20)-(4.23).
struct ClfSettings {
  /// Closed-loop error dynamics of the feedback-linearized output y = theta (relative degree 2):
  /// e_dd = -kp e - kd e_dot, i.e. A = [0 1; -kp -kd] in (4.21).
  double kp = 20.0;
  double kd = 9.0;
  Matrix2 Q = 100.0 * Matrix2::Identity();  ///< (4.22), positive definite
  /// Required decay alpha_3 of the CLF condition V_dot <= -alpha_3:
  /// true: lambda_min(Q) ||eta||^2, the bound (4.23)/(4.24) of the thesis;
  /// false: gamma V with gamma = lambda_min(Q) / lambda_max(P) (weaker, <= the former).
  bool thesisDecay = true;
};

/// Solves the continuous-time Lyapunov equation A'P + PA = -Q (4.22) for 2x2 A (Kronecker form).
/// Throws std::invalid_argument if A is not Hurwitz or Q is not symmetric positive definite.
Matrix2 solveLyapunov2(const Matrix2& A, const Matrix2& Q);

/// Quadratic CLF of the pitch output, shared by every controller (4.20)-(4.24):
///   eta = [theta - theta_d, theta_dot],  V = eta' P eta,
///   V_dot(x, u) = dV/dx (f(x) + g(x) u) = 2 eta' P [theta_dot, f_4(x) + g_4(x) u]',
///   required decay alpha_3 = lambda_min(Q) ||eta||^2 (4.24) or gamma V (ClfSettings::thesisDecay),
///   gamma = lambda_min(Q) / lambda_max(P) being the exponential rate of V that both guarantee and
///   the rate of the level sets (4.16).
class SegwayClf {
 public:
  SegwayClf(const SegwayParameters& model, const ClfSettings& settings);

  const Matrix2& P() const { return P_; }
  const Matrix2& Q() const { return settings_.Q; }
  const Matrix2& A() const { return A_; }
  double gamma() const { return gamma_; }
  const SegwayParameters& model() const { return model_; }

  /// eta(x) = E x - [theta_d, 0]: E selects (theta, theta_dot).
  Vector2 eta(const Vector4& x, double thetaDesired) const;
  static Eigen::Matrix<double, 2, 4> selection();
  double value(const Vector4& x, double thetaDesired) const;
  RowVector4 gradient(const Vector4& x, double thetaDesired) const;
  /// Constant Hessian 2 E'PE.
  Matrix4 hessian() const;

  double valueDerivative(const Vector4& x, double u, double thetaDesired) const;
  /// alpha_3(x) of (4.15).
  double requiredDecay(const Vector4& x, double thetaDesired) const;
  /// h_CLF(x, u) = V_dot(x, u) + alpha_3(x) (<= 0 required), (4.15).
  double clfConstraint(const Vector4& x, double u, double thetaDesired) const;
  /// h_CLF and its gradients (exact, forward-mode AD through the dynamics).
  double clfConstraint(const Vector4& x, double u, double thetaDesired, RowVector4& dhdx,
                       double& dhdu) const;
  /// h_CLF = a(x) + b(x) u: the affine form in u at a given state (CLF-QP data).
  void clfConstraintAffine(const Vector4& x, double thetaDesired, double& a, double& b) const;

 private:
  SegwayParameters model_;
  ClfSettings settings_;
  Matrix2 A_, P_;
  double gamma_ = 0.0;
  double lambdaMinQ_ = 0.0;
};

}  // namespace pmpc::segway
