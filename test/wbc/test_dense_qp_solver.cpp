// Goldfarb-Idnani dense QP: KKT conditions on random feasible problems, brute-force active-set
// enumeration on small ones, redundant / degenerate constraints, infeasible problems, warm start.

#include <gtest/gtest.h>

#include <random>

#include <Eigen/Dense>

#include "pmpc_wbc/dense_qp_solver.h"

namespace pmpc::wbc {
namespace {

struct RandomQp {
  Eigen::MatrixXd hessian;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd aeq;
  Eigen::VectorXd beq;
  Eigen::MatrixXd ain;
  Eigen::VectorXd bin;
};

/// Random strictly convex QP that is feasible by construction (a known point satisfies all
/// constraints, some of them with equality).
RandomQp randomFeasibleQp(std::mt19937& engine, int n, int meq, int min) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const auto randomMatrix = [&](int rows, int cols) {
    Eigen::MatrixXd m(rows, cols);
    for (int i = 0; i < m.size(); ++i) {
      m.data()[i] = normal(engine);
    }
    return m;
  };
  RandomQp qp;
  const Eigen::MatrixXd factor = randomMatrix(n, n);
  qp.hessian = factor * factor.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
  qp.gradient = 5.0 * randomMatrix(n, 1);
  const Eigen::VectorXd feasible = randomMatrix(n, 1);
  qp.aeq = randomMatrix(meq, n);
  qp.beq = qp.aeq * feasible;
  qp.ain = randomMatrix(min, n);
  qp.bin = qp.ain * feasible;
  for (int i = 0; i < min; ++i) {
    if (uniform(engine) < 0.7) {
      qp.bin[i] -= uniform(engine);
    }
  }
  return qp;
}

/// KKT residuals: stationarity, primal feasibility, dual feasibility, complementarity.
struct KktError {
  double stationarity, equality, inequality, dual, complementarity;
};

KktError kktError(const RandomQp& qp, const DenseQpSolver& solver) {
  const Eigen::VectorXd x = solver.solution();
  const Eigen::VectorXd y = solver.equalityMultipliers();
  const Eigen::VectorXd z = solver.inequalityMultipliers();
  KktError e{};
  Eigen::VectorXd stationarity = qp.hessian * x + qp.gradient;
  if (qp.aeq.rows() > 0) {
    stationarity -= qp.aeq.transpose() * y;
    e.equality = (qp.aeq * x - qp.beq).cwiseAbs().maxCoeff();
  }
  if (qp.ain.rows() > 0) {
    stationarity -= qp.ain.transpose() * z;
    const Eigen::VectorXd slack = qp.ain * x - qp.bin;
    e.inequality = std::max(0.0, -slack.minCoeff());
    e.dual = std::max(0.0, -z.minCoeff());
    e.complementarity = slack.cwiseProduct(z).cwiseAbs().maxCoeff();
  }
  e.stationarity = stationarity.cwiseAbs().maxCoeff();
  return e;
}

QpStatus solve(DenseQpSolver& solver, const RandomQp& qp, bool warm = false) {
  return solver.solve(qp.hessian, qp.gradient, qp.aeq, qp.beq, qp.ain, qp.bin, warm);
}

void expectKkt(const RandomQp& qp, const DenseQpSolver& solver, double tolerance) {
  const KktError e = kktError(qp, solver);
  EXPECT_LT(e.stationarity, tolerance);
  EXPECT_LT(e.equality, tolerance);
  EXPECT_LT(e.inequality, tolerance);
  EXPECT_LT(e.dual, tolerance);
  EXPECT_LT(e.complementarity, tolerance);
}

TEST(DenseQpSolver, KktConditionsOnRandomFeasibleProblems) {
  std::mt19937 engine(7);
  DenseQpSolver solver(40, 20, 80);
  int activeTotal = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 39;
    const int meq = trial % std::min(n, 15);
    const int min = (trial * 7) % 80;
    const RandomQp qp = randomFeasibleQp(engine, n, meq, min);
    ASSERT_EQ(solve(solver, qp), QpStatus::kOptimal) << "trial " << trial;
    expectKkt(qp, solver, 1e-7);
    activeTotal += static_cast<int>(solver.activeInequalities().size());
  }
  EXPECT_GT(activeTotal, 200);  // the problems do exercise the active set
}

/// Reference: enumerate every active set, solve its KKT system densely, keep the one that is
/// primal and dual feasible with the lowest objective.
Eigen::VectorXd bruteForceSolution(const RandomQp& qp, double& bestObjective) {
  const int n = static_cast<int>(qp.gradient.size());
  const int meq = static_cast<int>(qp.aeq.rows());
  const int min = static_cast<int>(qp.ain.rows());
  Eigen::VectorXd best;
  bestObjective = std::numeric_limits<double>::infinity();
  for (int mask = 0; mask < (1 << min); ++mask) {
    std::vector<int> set;
    for (int i = 0; i < min; ++i) {
      if (mask & (1 << i)) {
        set.push_back(i);
      }
    }
    const int m = meq + static_cast<int>(set.size());
    if (m > n) {
      continue;
    }
    Eigen::MatrixXd a(m, n);
    Eigen::VectorXd b(m);
    a.topRows(meq) = qp.aeq;
    b.head(meq) = qp.beq;
    for (size_t k = 0; k < set.size(); ++k) {
      a.row(meq + static_cast<int>(k)) = qp.ain.row(set[k]);
      b[meq + static_cast<int>(k)] = qp.bin[set[k]];
    }
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + m, n + m);
    kkt.topLeftCorner(n, n) = qp.hessian;
    kkt.topRightCorner(n, m) = -a.transpose();
    kkt.bottomLeftCorner(m, n) = a;
    Eigen::VectorXd rhs(n + m);
    rhs << -qp.gradient, b;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
    if (lu.rank() < n + m) {
      continue;
    }
    const Eigen::VectorXd sol = lu.solve(rhs);
    const Eigen::VectorXd x = sol.head(n);
    if (min > 0 && (qp.ain * x - qp.bin).minCoeff() < -1e-9) {
      continue;
    }
    if (m > meq && sol.tail(m - meq).minCoeff() < -1e-9) {
      continue;
    }
    const double objective = 0.5 * x.dot(qp.hessian * x) + qp.gradient.dot(x);
    if (objective < bestObjective) {
      bestObjective = objective;
      best = x;
    }
  }
  return best;
}

TEST(DenseQpSolver, MatchesBruteForceActiveSetEnumeration) {
  std::mt19937 engine(11);
  DenseQpSolver solver(4, 2, 8);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 4;
    const int meq = (trial / 4) % std::min(n, 2);
    const int min = 2 + trial % 7;
    RandomQp qp = randomFeasibleQp(engine, n, meq, min);
    double bestObjective = 0.0;
    const Eigen::VectorXd reference = bruteForceSolution(qp, bestObjective);
    ASSERT_EQ(reference.size(), n) << "trial " << trial;
    ASSERT_EQ(solve(solver, qp), QpStatus::kOptimal) << "trial " << trial;
    EXPECT_LT((solver.solution() - reference).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;
    EXPECT_NEAR(solver.objective(), bestObjective, 1e-8 * (1.0 + std::abs(bestObjective)));
  }
}

TEST(DenseQpSolver, RedundantConstraints) {
  std::mt19937 engine(3);
  DenseQpSolver solver(10, 12, 30);
  for (int trial = 0; trial < 50; ++trial) {
    RandomQp qp = randomFeasibleQp(engine, 6, 3, 8);
    // Push the optimum against the constraints, then repeat rows.
    qp.gradient *= 10.0;
    RandomQp redundant = qp;
    redundant.aeq.resize(7, 6);
    redundant.beq.resize(7);
    redundant.aeq << qp.aeq, qp.aeq.row(0), 2.0 * qp.aeq.row(1), qp.aeq.row(0) + qp.aeq.row(2),
        -qp.aeq.row(2);
    redundant.beq << qp.beq, qp.beq[0], 2.0 * qp.beq[1], qp.beq[0] + qp.beq[2], -qp.beq[2];
    redundant.ain.resize(8 + 8 + 2, 6);
    redundant.bin.resize(8 + 8 + 2);
    // every inequality twice (once scaled), plus an equality written as two inequalities
    redundant.ain << qp.ain, 3.0 * qp.ain, qp.aeq.row(1), -qp.aeq.row(1);
    redundant.bin << qp.bin, 3.0 * qp.bin, qp.beq[1], -qp.beq[1];
    ASSERT_EQ(solve(solver, qp), QpStatus::kOptimal);
    const Eigen::VectorXd reference = solver.solution();
    ASSERT_EQ(solve(solver, redundant), QpStatus::kOptimal) << "trial " << trial;
    EXPECT_EQ(solver.redundantEqualities(), 4);
    EXPECT_LT((solver.solution() - reference).cwiseAbs().maxCoeff(), 1e-7);
    expectKkt(redundant, solver, 1e-7);
  }
}

TEST(DenseQpSolver, DegenerateVertexWithMoreActiveConstraintsThanVariables) {
  // Pyramid apex at the origin: 8 faces through one point in R^3 plus x3 <= 0 and x3 >= 0.
  // min |x - (0, 0, -1)|^2 s.t. x3 >= |x1| + |x2| (linearised) and x3 <= 0 -> x = 0.
  DenseQpSolver solver(3, 0, 12);
  const Eigen::MatrixXd hessian = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::VectorXd gradient = Eigen::Vector3d(0.3, -0.2, 1.0);
  Eigen::MatrixXd ain(10, 3);
  Eigen::VectorXd bin = Eigen::VectorXd::Zero(10);
  int row = 0;
  for (int sx = -1; sx <= 1; sx += 2) {
    for (int sy = -1; sy <= 1; sy += 2) {
      ain.row(row++) << -sx, -sy, 1.0;
      ain.row(row++) << -0.5 * sx, -0.5 * sy, 1.0;
    }
  }
  ain.row(row++) << 0.0, 0.0, -1.0;
  ain.row(row++) << 0.0, 0.0, -1.0;
  const Eigen::MatrixXd noEq(0, 3);
  const Eigen::VectorXd noEqRhs(0);
  ASSERT_EQ(solver.solve(hessian, gradient, noEq, noEqRhs, ain, bin), QpStatus::kOptimal);
  EXPECT_LT(solver.solution().norm(), 1e-9);
  RandomQp qp{hessian, gradient, noEq, noEqRhs, ain, bin};
  expectKkt(qp, solver, 1e-9);
}

TEST(DenseQpSolver, InfeasibleProblemsAreDetected) {
  const Eigen::MatrixXd hessian = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::VectorXd gradient = Eigen::Vector2d(1.0, -1.0);
  const Eigen::MatrixXd noEq(0, 2);
  const Eigen::VectorXd noEqRhs(0);
  DenseQpSolver solver(2, 2, 4);
  {  // x1 >= 1 and x1 <= 0
    Eigen::MatrixXd ain(2, 2);
    ain << 1.0, 0.0, -1.0, 0.0;
    const Eigen::VectorXd bin = Eigen::Vector2d(1.0, 0.0);
    EXPECT_EQ(solver.solve(hessian, gradient, noEq, noEqRhs, ain, bin),
              QpStatus::kInfeasibleInequalities);
  }
  {  // x1 + x2 = 1 twice with different right-hand sides
    Eigen::MatrixXd aeq(2, 2);
    aeq << 1.0, 1.0, 2.0, 2.0;
    const Eigen::VectorXd beq = Eigen::Vector2d(1.0, 3.0);
    const Eigen::MatrixXd noIn(0, 2);
    const Eigen::VectorXd noInRhs(0);
    EXPECT_EQ(solver.solve(hessian, gradient, aeq, beq, noIn, noInRhs),
              QpStatus::kInfeasibleEqualities);
  }
  {  // x1 = 0 with x1 >= 1 (inequality against the equality)
    Eigen::MatrixXd aeq(1, 2);
    aeq << 1.0, 0.0;
    const Eigen::VectorXd beq = Eigen::VectorXd::Zero(1);
    Eigen::MatrixXd ain(1, 2);
    ain << 1.0, 0.0;
    const Eigen::VectorXd bin = Eigen::VectorXd::Ones(1);
    EXPECT_EQ(solver.solve(hessian, gradient, aeq, beq, ain, bin),
              QpStatus::kInfeasibleInequalities);
  }
  {  // triangle with empty interior: x1 >= 1, x2 >= 1, x1 + x2 <= 1
    Eigen::MatrixXd ain(3, 2);
    ain << 1.0, 0.0, 0.0, 1.0, -1.0, -1.0;
    const Eigen::VectorXd bin = Eigen::Vector3d(1.0, 1.0, -1.0);
    EXPECT_EQ(solver.solve(hessian, gradient, noEq, noEqRhs, ain, bin),
              QpStatus::kInfeasibleInequalities);
  }
  std::mt19937 engine(5);
  DenseQpSolver big(12, 0, 40);
  for (int trial = 0; trial < 50; ++trial) {  // random half-spaces plus a contradicting pair
    RandomQp qp = randomFeasibleQp(engine, 12, 0, 30);
    qp.ain.conservativeResize(32, 12);
    qp.bin.conservativeResize(32);
    qp.ain.row(30) = qp.ain.row(trial % 30);
    qp.bin[30] = qp.bin[trial % 30] + 1.0;
    qp.ain.row(31) = -qp.ain.row(trial % 30);
    qp.bin[31] = -qp.bin[trial % 30];
    EXPECT_EQ(solve(big, qp), QpStatus::kInfeasibleInequalities) << "trial " << trial;
    EXPECT_LT(big.iterations(), 3 * (12 + 32) + 10);
  }
}

TEST(DenseQpSolver, BadInputIsReported) {
  DenseQpSolver solver(3, 1, 2);
  const Eigen::MatrixXd noEq(0, 3);
  const Eigen::VectorXd noEqRhs(0);
  const Eigen::MatrixXd noIn(0, 3);
  const Eigen::VectorXd noInRhs(0);
  Eigen::MatrixXd indefinite = Eigen::MatrixXd::Identity(3, 3);
  indefinite(2, 2) = -1.0;
  EXPECT_EQ(solver.solve(indefinite, Eigen::VectorXd::Zero(3), noEq, noEqRhs, noIn, noInRhs),
            QpStatus::kNotPositiveDefinite);
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(3);
  gradient[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(Eigen::MatrixXd::Identity(3, 3), gradient, noEq, noEqRhs, noIn, noInRhs),
            QpStatus::kNonFiniteInput);
  EXPECT_THROW(solver.solve(Eigen::MatrixXd::Identity(4, 4), Eigen::VectorXd::Zero(4), noEq,
                            noEqRhs, noIn, noInRhs),
               std::invalid_argument);
  EXPECT_THROW(solver.solve(Eigen::MatrixXd::Identity(3, 3), Eigen::VectorXd::Zero(3),
                            Eigen::MatrixXd::Zero(2, 3), Eigen::VectorXd::Zero(2), noIn, noInRhs),
               std::invalid_argument);
  EXPECT_THROW(DenseQpSolver(0, 0, 0), std::invalid_argument);
}

TEST(DenseQpSolver, WarmStartGivesTheSameSolutionWithoutExtraIterations) {
  std::mt19937 engine(17);
  std::normal_distribution<double> normal(0.0, 1.0);
  DenseQpSolver cold(30, 10, 60);
  DenseQpSolver warm(30, 10, 60);
  RandomQp qp = randomFeasibleQp(engine, 30, 10, 60);
  qp.gradient *= 20.0;
  int coldIterations = 0, warmIterations = 0, warmUsed = 0;
  for (int tick = 0; tick < 40; ++tick) {
    // Slowly drifting problem, as between two 400 Hz ticks.
    for (int i = 0; i < qp.gradient.size(); ++i) {
      qp.gradient[i] += 0.01 * normal(engine);
    }
    ASSERT_EQ(solve(cold, qp), QpStatus::kOptimal);
    ASSERT_EQ(solve(warm, qp, true), QpStatus::kOptimal);
    EXPECT_LT((warm.solution() - cold.solution()).cwiseAbs().maxCoeff(), 1e-8);
    expectKkt(qp, warm, 1e-7);
    coldIterations += cold.iterations();
    warmIterations += warm.iterations();
    warmUsed += warm.warmStartUsed() ? 1 : 0;
  }
  EXPECT_GT(warmUsed, 30);
  EXPECT_LE(warmIterations, coldIterations);
}

}  // namespace
}  // namespace pmpc::wbc
