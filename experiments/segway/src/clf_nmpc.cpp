#include "pmpc_segway/clf_nmpc.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pmpc::segway {

std::string formulationName(const ClfNmpcSettings& settings) {
  const std::string gn = settings.modifiedHessian ? "" : "^GN";
  switch (settings.formulation) {
    case ClfNmpcFormulation::Clf0:
      return "CLF-0";
    case ClfNmpcFormulation::ClfAll:
      return "CLF-All";
    case ClfNmpcFormulation::LlsN:
      return "LLS-N" + gn;
    case ClfNmpcFormulation::LlsAll:
      return "LLS-All" + gn;
    case ClfNmpcFormulation::NmpcBeta: {
      std::ostringstream s;
      s << "NMPC-" << settings.beta;
      return s.str();
    }
  }
  return "?";
}

ClfNmpcController::ClfNmpcController(const SegwayClf& clf, const ClfNmpcSettings& settings)
    : clf_(clf), settings_(settings), N_(settings.horizon) {
  if (N_ < 1) {
    throw std::invalid_argument("ClfNmpcController: horizon must be >= 1");
  }
  if (!(settings.dt > 0.0) || !(settings.inputBound > 0.0) || settings.beta < 0.0 ||
      settings.slack.linear < 0.0 || !(settings.slack.quadratic > 0.0)) {
    throw std::invalid_argument(
        "ClfNmpcController: need dt > 0, inputBound > 0, beta >= 0, slack z >= 0, Z > 0");
  }
  ocs2::OcpQpDims dims;
  dims.nx.assign(static_cast<std::size_t>(N_ + 1), 4);
  dims.nx.back() = 5;
  dims.nu.assign(static_cast<std::size_t>(N_ + 1), 2);
  dims.nu[static_cast<std::size_t>(N_ - 1)] = 3;
  dims.nu.back() = 0;
  dims.nc.resize(static_cast<std::size_t>(N_ + 1));
  for (int k = 0; k <= N_; ++k) {
    const int base = k < N_ ? 3 : 1;
    dims.nc[static_cast<std::size_t>(k)] = base + ((hasClfRow(k) || hasLlsRow(k)) ? 1 : 0);
  }
  qp_.resize(dims);
  solution_.resize(dims);
  solver_.resize(dims, settings.interiorPoint);
  x_.resize(static_cast<std::size_t>(N_ + 1));
  u_.resize(static_cast<std::size_t>(N_));
  lambda_.resize(static_cast<std::size_t>(N_ + 1));
  z_.resize(static_cast<std::size_t>(N_ + 1));
  for (int k = 0; k <= N_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    x_[i].setZero(dims.nx[i]);
    lambda_[i].setZero(dims.nx[i]);
    z_[i].setZero(dims.nc[i]);
    if (k < N_) {
      u_[i].setZero(dims.nu[i]);
    }
  }
}

double ClfNmpcController::terminalWeight() const {
  return settings_.terminalCostPerNode ? settings_.beta / settings_.dt : settings_.beta;
}

bool ClfNmpcController::hasClfRow(int k) const {
  switch (settings_.formulation) {
    case ClfNmpcFormulation::Clf0:
    case ClfNmpcFormulation::LlsN:
    case ClfNmpcFormulation::LlsAll:
      return k == 0;
    case ClfNmpcFormulation::ClfAll:
      return k < N_;
    case ClfNmpcFormulation::NmpcBeta:
      return false;
  }
  return false;
}

bool ClfNmpcController::hasLlsRow(int k) const {
  switch (settings_.formulation) {
    case ClfNmpcFormulation::LlsN:
      return k == N_;
    case ClfNmpcFormulation::LlsAll:
      return k >= 1;
    default:
      return false;
  }
}

double ClfNmpcController::slack(int k) const {
  return k < N_ ? u_[static_cast<std::size_t>(k)][1] : x_.back()[4];
}

double ClfNmpcController::levelSetConstraint(const Vector4& x, int k) const {
  return clf_.value(x, thetaDesired_) -
         clf_.value(xHat_, thetaDesired_) * std::exp(-clf_.gamma() * k * settings_.dt);
}

void ClfNmpcController::setProblem(const Vector4& xHat, double thetaDesired) {
  if (!xHat.allFinite() || !std::isfinite(thetaDesired)) {
    throw std::invalid_argument("ClfNmpcController::setProblem: non-finite measured state");
  }
  xHat_ = xHat;
  thetaDesired_ = thetaDesired;
}

void ClfNmpcController::coldStart() {
  for (auto* group : {&x_, &u_, &lambda_, &z_}) {
    for (auto& v : *group) {
      v.setZero();
    }
  }
}

void ClfNmpcController::initializeAtMeasurement() {
  coldStart();
  for (auto& x : x_) {
    x.head<4>() = xHat_;
  }
}

void ClfNmpcController::shiftWarmStart() {
  for (int k = 0; k < N_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    x_[i] = x_[i + 1].head<4>();
    if (k + 1 < N_) {
      u_[i] = u_[i + 1].head(u_[i].size());
      lambda_[i] = lambda_[i + 1];
      if (z_[i].size() == z_[i + 1].size()) {
        z_[i] = z_[i + 1];
      }
    }
  }
  // Last interval: keep its input, predict the terminal state with it.
  const auto last = static_cast<std::size_t>(N_ - 1);
  x_.back().head<4>() = eulerStep(clf_.model(), x_[last].head<4>(), u_[last][0], settings_.dt);
  x_[0] = xHat_;
}

void ClfNmpcController::buildQp() {
  const SegwayParameters& model = clf_.model();
  const double U = settings_.inputBound;
  const double z = settings_.slack.linear, Z = settings_.slack.quadratic;
  const bool nmpc = settings_.formulation == ClfNmpcFormulation::NmpcBeta;
  const bool lls = settings_.formulation == ClfNmpcFormulation::LlsN ||
                   settings_.formulation == ClfNmpcFormulation::LlsAll;
  const bool modified = lls && settings_.modifiedHessian;
  const Matrix4 hessV = clf_.hessian();
  const Eigen::Matrix<double, 2, 4> E = SegwayClf::selection();
  const Matrix4 hessStage = 2.0 * E.transpose() * clf_.Q() * E;

  qp_.x0 = xHat_ - x_[0];
  // CLF-NMPC has no state cost: the state Hessians are zero (or the LLS curvature), so the QP's
  // value Hessians are only semi-definite; ocs2's Riccati recursion handles that exactly.
  for (int k = 0; k < N_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    ocs2::OcpQpStage& st = qp_.stages[i];
    const Vector4 xk = x_[i].head<4>();
    const double uk = u_[i][0];
    const double sk = u_[i][1];
    Matrix4 A;
    Vector4 B;
    eulerStepJacobian(model, xk, uk, settings_.dt, A, B);
    st.A.setZero();
    st.B.setZero();
    st.A.topLeftCorner<4, 4>() = A;
    st.B.col(0).head<4>() = B;
    st.b.head<4>() = eulerStep(model, xk, uk, settings_.dt) - x_[i + 1].head<4>();
    if (k == N_ - 1) {
      st.B(4, 2) = 1.0;  // s_N = sigma
      st.b[4] = u_[i][2] - x_[i + 1][4];
    }
    // Cost: 1/2 u^2 + phi(s) (+ eta'Q eta for NMPC-beta).
    st.Q.setZero();
    st.q.setZero();
    st.R.setZero();
    st.r.setZero();
    st.S.setZero();
    st.R(0, 0) = 1.0;
    st.r[0] = uk;
    st.R(1, 1) = Z;
    st.r[1] = z + Z * sk;
    if (nmpc) {
      const Vector2 e = clf_.eta(xk, thetaDesired_);
      st.Q += hessStage;
      st.q = 2.0 * E.transpose() * clf_.Q() * e;
    }
    // Rows.
    st.Cx.setZero();
    st.Cu.setZero();
    st.Cu(0, 0) = 1.0;
    st.c[0] = uk + U;
    st.Cu(1, 0) = -1.0;
    st.c[1] = U - uk;
    st.Cu(2, 1) = 1.0;
    st.c[2] = sk;
    if (hasClfRow(k)) {
      RowVector4 dhdx;
      double dhdu = 0.0;
      const double h = clf_.clfConstraint(xk, uk, thetaDesired_, dhdx, dhdu);
      st.Cx.row(3) = -dhdx;
      st.Cu(3, 0) = -dhdu;
      st.Cu(3, 1) = 1.0;
      st.c[3] = sk - h;
    } else if (hasLlsRow(k)) {
      st.Cx.row(3) = -clf_.gradient(xk, thetaDesired_);
      st.Cu(3, 1) = 1.0;
      st.c[3] = sk - levelSetConstraint(xk, k);
      if (modified) {
        st.Q += z_[i][3] * hessV;
      }
    }
  }
  // Terminal stage: phi(s_N) (+ beta V for NMPC-beta), s_N >= 0, [s_N - h_LLS >= 0].
  ocs2::OcpQpStage& st = qp_.stages.back();
  const Vector4 xN = x_.back().head<4>();
  const double sN = x_.back()[4];
  st.Q.setZero();
  st.q.setZero();
  st.Q(4, 4) = Z;
  st.q[4] = z + Z * sN;
  if (nmpc) {
    const double weight = terminalWeight();
    st.Q.topLeftCorner<4, 4>() += weight * hessV;
    st.q.head<4>() += weight * clf_.gradient(xN, thetaDesired_).transpose();
  }
  st.Cx.setZero();
  st.Cx(0, 4) = 1.0;
  st.c[0] = sN;
  if (hasLlsRow(N_)) {
    st.Cx.block<1, 4>(1, 0) = -clf_.gradient(xN, thetaDesired_);
    st.Cx(1, 4) = 1.0;
    st.c[1] = sN - levelSetConstraint(xN, N_);
    if (modified) {
      st.Q.topLeftCorner<4, 4>() += z_.back()[1] * hessV;
    }
  }
}

ClfNmpcIteration ClfNmpcController::iterate() {
  buildQp();
  ClfNmpcIteration info;
  const ocs2::QpStatus status = solver_.solve(qp_, solution_);
  info.success = status.success;
  info.message = status.message;
  info.qpIterations = status.iterations;
  if (!status.success) {
    return info;
  }
  double stepSq = 0.0;
  for (int k = 0; k <= N_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (!solution_.x[i].allFinite() || (k < N_ && !solution_.u[i].allFinite())) {
      info.success = false;
      info.message = "non-finite QP solution";
      return info;
    }
    x_[i] += solution_.x[i];
    stepSq += solution_.x[i].squaredNorm();
    if (k < N_) {
      u_[i] += solution_.u[i];
      stepSq += solution_.u[i].squaredNorm();
    }
    lambda_[i] = solution_.lambda[i];
    z_[i] = solution_.z[i];
  }
  info.stepNorm = std::sqrt(stepSq);
  return info;
}

ClfNmpcMetrics ClfNmpcController::evaluateMetrics() {
  buildQp();
  ClfNmpcMetrics m;
  m.constraintViolation = qp_.x0.lpNorm<1>();
  const bool nmpc = settings_.formulation == ClfNmpcFormulation::NmpcBeta;
  const double z = settings_.slack.linear, Z = settings_.slack.quadratic;
  for (int k = 0; k <= N_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const ocs2::OcpQpStage& st = qp_.stages[i];
    m.constraintViolation += (-st.c).cwiseMax(0.0).sum();
    ocs2::vector_t gx = st.q - lambda_[i] - st.Cx.transpose() * z_[i];
    if (k < N_) {
      m.constraintViolation += st.b.lpNorm<1>();
      gx += st.A.transpose() * lambda_[i + 1];
      const ocs2::vector_t gu =
          st.r + st.B.transpose() * lambda_[i + 1] - st.Cu.transpose() * z_[i];
      m.lagrangianGradient += gu.lpNorm<1>();
      const double uk = u_[i][0], sk = u_[i][1];
      m.cost += 0.5 * uk * uk + z * sk + 0.5 * Z * sk * sk;
      if (nmpc) {
        const Vector2 e = clf_.eta(x_[i].head<4>(), thetaDesired_);
        m.cost += e.dot(clf_.Q() * e);
      }
    } else {
      const double sN = x_[i][4];
      m.cost += z * sN + 0.5 * Z * sN * sN;
      if (nmpc) {
        m.cost += terminalWeight() * clf_.value(x_[i].head<4>(), thetaDesired_);
      }
    }
    m.lagrangianGradient += gx.lpNorm<1>();
  }
  return m;
}

}  // namespace pmpc::segway
