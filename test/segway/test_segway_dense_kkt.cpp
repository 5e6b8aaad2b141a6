// Independent check of one Segway SQP step: the OcpQp that ClfNmpcController hands to ocs2's
// interior-point solver is assembled as one dense KKT system (Hessian, dynamics and the active
// hard rows as equalities) and solved with Eigen's dense LU. The dense solution is certified
// optimal on its own (convex Hessian, active multipliers >= 0, inactive rows satisfied), then
// compared with the solver's step and multipliers.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "pmpc_segway/clf_nmpc.h"
#include "pmpc_segway/segway_experiments.h"

using namespace pmpc::segway;

namespace {

const double kPi = 3.14159265358979323846;

/// Offsets of x_k and u_k in the stacked vector w = [x_0, ..., x_N, u_0, ..., u_{N-1}].
struct Layout {
  std::vector<int> x, u;
  int size = 0;
  explicit Layout(const ocs2::OcpQpDims& d) {
    const int N = d.horizon();
    for (int k = 0; k <= N; ++k) {
      x.push_back(size);
      size += d.nx[k];
    }
    for (int k = 0; k <= N; ++k) {
      u.push_back(size);
      size += k < N ? d.nu[k] : 0;
    }
  }
};

struct DenseCheck {
  double primalError = 0.0;      ///< max |w_dense - w_solver|
  double multiplierError = 0.0;  ///< max |mu_dense - z_solver| over the active rows
  double minActiveMultiplier = 0.0;
  double worstInactiveRow = 0.0;  ///< min over inactive rows of C w + c (>= 0 required)
  double minHessianEigenvalue = 0.0;
  double kktResidual = 0.0;  ///< ||K sol - rhs||_inf of the dense solve
  int activeRows = 0;
};

DenseCheck checkAgainstDenseKkt(const ocs2::OcpQp& qp, const ocs2::OcpQpSolution& sol) {
  const ocs2::OcpQpDims d = qp.dims();
  const int N = d.horizon();
  const Layout L(d);
  // Active set from the solver's slacks and multipliers (strict complementarity: z >> s).
  std::vector<std::pair<int, int>> active;
  int equalities = d.nx[0];
  for (int k = 0; k < N; ++k) {
    equalities += d.nx[k + 1];
  }
  for (int k = 0; k <= N; ++k) {
    for (int i = 0; i < d.nc[k]; ++i) {
      if (sol.z[k][i] > sol.s[k][i]) {
        active.emplace_back(k, i);
      }
    }
  }
  const int n = L.size;
  const int m = equalities + static_cast<int>(active.size());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(m, n);  // G w = e
  Eigen::VectorXd e = Eigen::VectorXd::Zero(m);
  for (int k = 0; k <= N; ++k) {
    const ocs2::OcpQpStage& st = qp.stages[k];
    const int nx = d.nx[k];
    const int nu = k < N ? d.nu[k] : 0;
    H.block(L.x[k], L.x[k], nx, nx) += st.Q;
    g.segment(L.x[k], nx) += st.q;
    if (nu > 0) {
      H.block(L.u[k], L.u[k], nu, nu) += st.R;
      H.block(L.u[k], L.x[k], nu, nx) += st.S;
      H.block(L.x[k], L.u[k], nx, nu) += st.S.transpose();
      g.segment(L.u[k], nu) += st.r;
    }
  }
  int row = 0;
  G.block(row, L.x[0], d.nx[0], d.nx[0]).setIdentity();
  e.segment(row, d.nx[0]) = qp.x0;
  row += d.nx[0];
  for (int k = 0; k < N; ++k) {
    const ocs2::OcpQpStage& st = qp.stages[k];
    const int next = d.nx[k + 1];
    G.block(row, L.x[k + 1], next, next).setIdentity();
    G.block(row, L.x[k], next, d.nx[k]) = -st.A;
    G.block(row, L.u[k], next, d.nu[k]) = -st.B;
    e.segment(row, next) = st.b;
    row += next;
  }
  for (const auto& [k, i] : active) {
    const ocs2::OcpQpStage& st = qp.stages[k];
    G.block(row, L.x[k], 1, d.nx[k]) = st.Cx.row(i);
    if (k < N && d.nu[k] > 0) {
      G.block(row, L.u[k], 1, d.nu[k]) = st.Cu.row(i);
    }
    e[row] = -st.c[i];
    ++row;
  }
  // [H  -G'; G  0] [w; y] = [-g; e]  (y: multipliers, L = cost - y'(G w - e)).
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = H;
  K.topRightCorner(n, m) = -G.transpose();
  K.bottomLeftCorner(m, n) = G;
  Eigen::VectorXd rhs(n + m);
  rhs << -g, e;
  const Eigen::VectorXd solution = K.fullPivLu().solve(rhs);
  const Eigen::VectorXd w = solution.head(n);
  const Eigen::VectorXd y = solution.tail(m);

  DenseCheck check;
  check.kktResidual = (K * solution - rhs).lpNorm<Eigen::Infinity>();
  check.activeRows = static_cast<int>(active.size());
  check.minHessianEigenvalue = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues()(0);
  check.minActiveMultiplier = active.empty() ? 0.0 : y.tail(active.size()).minCoeff();
  check.worstInactiveRow = 1e300;
  for (int k = 0; k <= N; ++k) {
    const ocs2::OcpQpStage& st = qp.stages[k];
    check.primalError = std::max(check.primalError,
                                 (w.segment(L.x[k], d.nx[k]) - sol.x[k]).lpNorm<Eigen::Infinity>());
    if (k < N) {
      check.primalError = std::max(
          check.primalError, (w.segment(L.u[k], d.nu[k]) - sol.u[k]).lpNorm<Eigen::Infinity>());
    }
    for (int i = 0; i < d.nc[k]; ++i) {
      double value = st.c[i] + st.Cx.row(i).dot(w.segment(L.x[k], d.nx[k]));
      if (k < N && d.nu[k] > 0) {
        value += st.Cu.row(i).dot(w.segment(L.u[k], d.nu[k]));
      }
      bool isActive = false;
      for (std::size_t a = 0; a < active.size(); ++a) {
        if (active[a].first == k && active[a].second == i) {
          isActive = true;
          const double mu = y[equalities + static_cast<int>(a)];
          check.multiplierError =
              std::max(check.multiplierError, std::abs(mu - sol.z[k][i]) / (1.0 + std::abs(mu)));
        }
      }
      if (!isActive) {
        check.worstInactiveRow = std::min(check.worstInactiveRow, value);
      }
    }
  }
  return check;
}

}  // namespace

TEST(SegwayDenseKkt, SqpStepEqualsTheDenseKktSolutionOfItsQp) {
  const SegwayParameters model;
  const SegwayClf clf(model, ClfSettings{});
  const double thetaE = equilibriumPitch(model);
  const Vector4 xHat(0.0, kPi / 8.0, 0.0, 0.0);
  for (auto f : {ClfNmpcFormulation::ClfAll, ClfNmpcFormulation::LlsAll, ClfNmpcFormulation::LlsN,
                 ClfNmpcFormulation::NmpcBeta}) {
    ClfNmpcSettings settings;
    settings.formulation = f;
    settings.horizon = 12;
    settings.beta = 10.0;
    ClfNmpcController nmpc(clf, settings);
    nmpc.setProblem(xHat, thetaE);
    nmpc.initializeAtMeasurement();
    // Third SQP iteration: a curved iterate (nonzero defects gone, LLS multipliers in the
    // modified Hessian), with the CLF / level-set rows active somewhere along the horizon.
    for (int i = 0; i < 3; ++i) {
      const ClfNmpcIteration info = nmpc.iterate();
      ASSERT_TRUE(info.success) << formulationName(settings) << ": " << info.message;
    }
    const DenseCheck c = checkAgainstDenseKkt(nmpc.lastQp(), nmpc.lastQpSolution());
    const std::string name = formulationName(settings);
    EXPECT_LT(c.kktResidual, 1e-8) << name;
    EXPECT_GT(c.minHessianEigenvalue, -1e-9) << name << ": QP Hessian not convex";
    EXPECT_GE(c.minActiveMultiplier, -1e-8) << name;
    EXPECT_GE(c.worstInactiveRow, -1e-8) << name;
    EXPECT_LT(c.primalError, 1e-6) << name << " (" << c.activeRows << " active rows)";
    EXPECT_LT(c.multiplierError, 1e-5) << name;
    if (f != ClfNmpcFormulation::NmpcBeta) {
      EXPECT_GT(c.activeRows, 0) << name << ": no active stability or slack row";
    }
  }
}
