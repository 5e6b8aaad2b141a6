// Terminal LQR (6.24) on the controllable subspace (terminal_lqr.h). References: a hand-built
// system whose controllable subspace is known, the LQR of its controllable block by a plain
// Riccati value iteration written here (independent of the doubling in ocs2_core), and a
// brute-force closed-loop rollout of the cost-to-go.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "perceptive_mpc/locomotion/locomotion_problem.h"
#include "perceptive_mpc/locomotion/terminal_lqr.h"

using namespace pmpc::locomotion;

namespace {
/// x1' = x2, x2' = u1 + x3 (a double integrator pushed by the uncontrollable x3),
/// x3' = 0 (uncontrollable integrator), x4' = -x4 + x3 (uncontrollable, stable), in coordinates
/// rotated by an orthogonal T so that the subspaces are not axis-aligned.
struct KnownSystem {
  Eigen::MatrixXd A, B, T;
  KnownSystem() {
    Eigen::MatrixXd A0 = Eigen::MatrixXd::Zero(4, 4), B0 = Eigen::MatrixXd::Zero(4, 1);
    A0(0, 1) = 1.0;
    A0(1, 2) = 1.0;
    A0(3, 3) = -1.0;
    A0(3, 2) = 1.0;
    B0(1, 0) = 1.0;
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(Eigen::MatrixXd::Random(4, 4));
    T = qr.householderQ();
    A = T * A0 * T.transpose();
    B = T * B0;
  }
};

/// One RK4 step of the linear system, as lqrCostToGo transcribes it.
void discretize(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double dt, Eigen::MatrixXd& Ad,
                Eigen::MatrixXd& Bd) {
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(A.rows(), A.rows());
  const Eigen::MatrixXd Ah = A * dt;
  Ad = I + Ah + Ah * Ah / 2.0 + Ah * Ah * Ah / 6.0 + Ah * Ah * Ah * Ah / 24.0;
  Bd = (I + Ah / 2.0 + Ah * Ah / 6.0 + Ah * Ah * Ah / 24.0) * B * dt;
}
}  // namespace

TEST(TerminalLqr, ControllableSubspaceOfAKnownSystem) {
  const KnownSystem s;
  const Eigen::MatrixXd V = controllableSubspace(s.A, s.B);
  ASSERT_EQ(V.cols(), 2);
  EXPECT_LT((V.transpose() * V - Eigen::MatrixXd::Identity(2, 2)).norm(), 1e-12);
  // span(V) = T span{e1, e2}: the projector onto it equals T_12 T_12'.
  const Eigen::MatrixXd T12 = s.T.leftCols(2);
  EXPECT_LT((V * V.transpose() - T12 * T12.transpose()).norm(), 1e-10);
  // Without inputs nothing is controllable.
  EXPECT_EQ(controllableSubspace(s.A, Eigen::MatrixXd::Zero(4, 1)).cols(), 0);
}

TEST(TerminalLqr, CostToGoOfTheControllableBlockAndNoChargeOnTheRest) {
  const KnownSystem s;
  const double dt = 0.05;
  // Q weighs every state, including the uncontrollable ones: the full LQR has no solution.
  const Eigen::MatrixXd Q =
      s.T * Eigen::Vector4d(3.0, 1.0, 2.0, 0.5).asDiagonal() * s.T.transpose();
  const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, 0.2);
  const ControllableLqr lqr = controllableSubspaceLqr(s.A, s.B, Q, R, Eigen::MatrixXd(), dt);
  // Reference: value iteration of the discrete LQR on the controllable block (z = T12' x).
  const Eigen::MatrixXd T12 = s.T.leftCols(2);
  Eigen::MatrixXd Ad, Bd;
  discretize(T12.transpose() * s.A * T12, T12.transpose() * s.B, dt, Ad, Bd);
  const Eigen::MatrixXd Qd = T12.transpose() * Q * T12 * dt, Rd = R * dt;
  Eigen::MatrixXd P = Qd;
  for (int it = 0; it < 20000; ++it) {
    const Eigen::MatrixXd K = (Rd + Bd.transpose() * P * Bd).ldlt().solve(Bd.transpose() * P * Ad);
    P = Qd + Ad.transpose() * P * (Ad - Bd * K);
    P = 0.5 * (P + P.transpose()).eval();
  }
  EXPECT_LT((T12.transpose() * lqr.S * T12 - P).norm(), 1e-6 * P.norm());
  // The uncontrollable directions are not charged.
  const Eigen::MatrixXd T34 = s.T.rightCols(2);
  EXPECT_LT((lqr.S * T34).norm(), 1e-9 * lqr.S.norm());
  // Brute force: the closed loop u = K x from a controllable state costs x'Sx / 2.
  const Eigen::Vector4d x0 = T12 * Eigen::Vector2d(0.3, -0.7);
  Eigen::MatrixXd AdFull, BdFull;
  discretize(s.A, s.B, dt, AdFull, BdFull);
  Eigen::VectorXd x = x0;
  double cost = 0.0;
  for (int k = 0; k < 40000; ++k) {
    const Eigen::VectorXd u = lqr.K * x;
    cost += 0.5 * dt * (x.dot(Q * x) + u.dot(R * u));
    x = AdFull * x + BdFull * u;
  }
  EXPECT_NEAR(cost, 0.5 * x0.dot(lqr.S * x0), 1e-6 * cost);
}

// The ANYmal problem: the stance model's uncontrollable foot positions no longer force the
// fallback to the stage Hessian; S_LQR is p.s.d. on a proper subspace (30 of 48: the 12 stance
// foot positions and 6 joint-velocity filter directions are not reachable).
TEST(TerminalLqr, LocomotionProblemGetsAnLqrTerminalWeight) {
  const auto robot = std::make_shared<const LocomotionModel>(makeLocomotionModel());
  LocomotionSettings settings;
  settings.terminalLqr = true;
  const LocomotionProblem p = makeLocomotionProblem(robot, settings);
  EXPECT_EQ(p.terminalWeightSource, "lqr");
  EXPECT_GT(p.terminalControllableDim, 0);
  EXPECT_LT(p.terminalControllableDim, 48);
  ASSERT_EQ(p.terminalWeight.rows(), 48);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(p.terminalWeight);
  const double largest = es.eigenvalues().cwiseAbs().maxCoeff();
  EXPECT_GT(largest, 0.0);
  EXPECT_GE(es.eigenvalues().minCoeff(), -1e-8 * largest);
  EXPECT_LT((p.terminalWeight - p.terminalWeight.transpose()).norm(), 1e-9 * largest);
}
