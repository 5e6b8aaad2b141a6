#include "pmpc_segway/segway_clf.h"

#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "segway_dynamics_impl.h"

namespace pmpc::segway {

Matrix2 solveLyapunov2(const Matrix2& A, const Matrix2& Q) {
  if (!Q.isApprox(Q.transpose(), 1e-12) ||
      Eigen::SelfAdjointEigenSolver<Matrix2>(Q).eigenvalues().minCoeff() <= 0.0) {
    throw std::invalid_argument("solveLyapunov2: Q must be symmetric positive definite");
  }
  const Eigen::Vector2cd poles = A.eigenvalues();
  if (poles.real().maxCoeff() >= 0.0) {
    throw std::invalid_argument("solveLyapunov2: A must be Hurwitz (CLF gains kp, kd > 0)");
  }
  // vec(A'P + PA) = (I kron A' + A' kron I) vec(P).
  Eigen::Matrix4d K = Eigen::Matrix4d::Zero();
  const Matrix2 I = Matrix2::Identity();
  const Matrix2 At = A.transpose();
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      K.block<2, 2>(2 * j, 2 * i) += I(j, i) * At;
      K.block<2, 2>(2 * j, 2 * i) += At(j, i) * I;
    }
  }
  Eigen::Vector4d rhs;
  rhs << -Q(0, 0), -Q(1, 0), -Q(0, 1), -Q(1, 1);
  const Eigen::Vector4d vecP = K.partialPivLu().solve(rhs);
  Matrix2 P;
  P << vecP[0], vecP[2], vecP[1], vecP[3];
  return 0.5 * (P + P.transpose());
}

SegwayClf::SegwayClf(const SegwayParameters& model, const ClfSettings& settings)
    : model_(model), settings_(settings) {
  A_ << 0.0, 1.0, -settings.kp, -settings.kd;
  P_ = solveLyapunov2(A_, settings.Q);
  lambdaMinQ_ = Eigen::SelfAdjointEigenSolver<Matrix2>(settings.Q).eigenvalues().minCoeff();
  gamma_ = lambdaMinQ_ / Eigen::SelfAdjointEigenSolver<Matrix2>(P_).eigenvalues().maxCoeff();
}

Eigen::Matrix<double, 2, 4> SegwayClf::selection() {
  Eigen::Matrix<double, 2, 4> E = Eigen::Matrix<double, 2, 4>::Zero();
  E(0, 1) = 1.0;
  E(1, 3) = 1.0;
  return E;
}

Vector2 SegwayClf::eta(const Vector4& x, double thetaDesired) const {
  return Vector2(x[1] - thetaDesired, x[3]);
}

double SegwayClf::value(const Vector4& x, double thetaDesired) const {
  const Vector2 e = eta(x, thetaDesired);
  return e.dot(P_ * e);
}

RowVector4 SegwayClf::gradient(const Vector4& x, double thetaDesired) const {
  return 2.0 * eta(x, thetaDesired).transpose() * P_ * selection();
}

Matrix4 SegwayClf::hessian() const {
  const Eigen::Matrix<double, 2, 4> E = selection();
  return 2.0 * E.transpose() * P_ * E;
}

double SegwayClf::valueDerivative(const Vector4& x, double u, double thetaDesired) const {
  return gradient(x, thetaDesired).dot(flowMap(model_, x, u));
}

double SegwayClf::requiredDecay(const Vector4& x, double thetaDesired) const {
  return settings_.thesisDecay ? lambdaMinQ_ * eta(x, thetaDesired).squaredNorm()
                               : gamma_ * value(x, thetaDesired);
}

double SegwayClf::clfConstraint(const Vector4& x, double u, double thetaDesired) const {
  return valueDerivative(x, u, thetaDesired) + requiredDecay(x, thetaDesired);
}

double SegwayClf::clfConstraint(const Vector4& x, double u, double thetaDesired, RowVector4& dhdx,
                                double& dhdu) const {
  using detail::AdScalar;
  AdScalar z[5];
  detail::seed(x, u, z);
  AdScalar f[4], g[4];
  detail::controlAffine<AdScalar>(model_, z[1], z[2], z[3], f, g);
  const AdScalar e0 = z[1] - thetaDesired;
  const AdScalar e1 = z[3];
  const AdScalar de1 = f[3] + g[3] * z[4];
  // V_dot = 2 eta' P eta_dot with eta_dot = [theta_dot, theta_dd].
  const AdScalar vDot =
      2.0 * (e0 * (P_(0, 0) * e1 + P_(0, 1) * de1) + e1 * (P_(1, 0) * e1 + P_(1, 1) * de1));
  const AdScalar v = e0 * (P_(0, 0) * e0 + P_(0, 1) * e1) + e1 * (P_(1, 0) * e0 + P_(1, 1) * e1);
  const AdScalar decay =
      settings_.thesisDecay ? AdScalar(lambdaMinQ_ * (e0 * e0 + e1 * e1)) : AdScalar(gamma_ * v);
  const AdScalar h = vDot + decay;
  dhdx = h.derivatives().head<4>().transpose();
  dhdu = h.derivatives()[4];
  return h.value();
}

void SegwayClf::clfConstraintAffine(const Vector4& x, double thetaDesired, double& a,
                                    double& b) const {
  Vector4 f, g;
  controlAffineDynamics(model_, x, f, g);
  const RowVector4 dV = gradient(x, thetaDesired);
  a = dV.dot(f) + requiredDecay(x, thetaDesired);
  b = dV.dot(g);
}

}  // namespace pmpc::segway
