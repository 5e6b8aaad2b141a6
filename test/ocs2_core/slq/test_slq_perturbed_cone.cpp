// Perturbed friction cone (3.22): implication (3.23), derivatives, the constraint rows. Its use
// with SLQ as a relaxed barrier: test_slq_barrier_gains.cpp (Fig. 3.5).

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <random>

#include "ocs2_core/constraint/perturbed_cone.h"

using namespace ocs2;

namespace {
/// Written out from (3.22), independently of perturbedCone().
scalar_t coneEps(const Eigen::Vector3d& F, scalar_t mu, scalar_t eps) {
  return mu * F.z() - std::sqrt(F.x() * F.x() + F.y() * F.y() + eps * eps);
}
/// The plain cone (3.21).
scalar_t plainCone(const Eigen::Vector3d& F, scalar_t mu) {
  return mu * F.z() - F.head<2>().norm();
}

Eigen::Matrix3d rotationAbout(const Eigen::Vector3d& axis, scalar_t angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}
}  // namespace

TEST(PerturbedCone, FeasibleImpliesPlainConeFeasible) {
  // (3.23): h_eps >= 0 => h >= 0, and the perturbed boundary lies strictly inside the cone.
  std::mt19937 rng(7);
  std::uniform_real_distribution<scalar_t> f(-50.0, 50.0);
  int feasible = 0;
  for (int i = 0; i < 200000; ++i) {
    const Eigen::Vector3d F(f(rng), f(rng), f(rng));
    const scalar_t he = perturbedCone(F, 0.7, 5.0).value;
    EXPECT_NEAR(he, coneEps(F, 0.7, 5.0), 1e-12);
    EXPECT_LT(he, plainCone(F, 0.7));  // strict lower bound
    if (he >= 0.0) {
      ++feasible;
      EXPECT_GE(plainCone(F, 0.7), 0.0) << F.transpose();
    }
    if (F.z() <= 0.0) {
      EXPECT_LT(he, 0.0);  // infeasible for any Fz <= 0 (no mirrored cone, unlike mu^2 Fz^2 - Ft^2)
    }
  }
  EXPECT_GT(feasible, 10000);  // the implication was exercised
  // On the boundary h_eps = 0 the plain cone has margin sqrt(Ft^2 + eps^2) - |Ft| > 0.
  const Eigen::Vector3d onBoundary(3.0, 4.0, std::sqrt(25.0 + 25.0) / 0.7);
  EXPECT_NEAR(perturbedCone(onBoundary, 0.7, 5.0).value, 0.0, 1e-12);
  EXPECT_NEAR(plainCone(onBoundary, 0.7), std::sqrt(50.0) - 5.0, 1e-12);
}

TEST(PerturbedCone, DerivativesMatchFiniteDifferencesIncludingAtZeroForce) {
  const scalar_t mu = 0.6, eps = 0.5;
  std::mt19937 rng(3);
  std::uniform_real_distribution<scalar_t> f(-5.0, 5.0);
  std::vector<Eigen::Vector3d> points = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 0.0, 3.0),
                                         Eigen::Vector3d(1e-9, -1e-9, 0.0)};
  for (int i = 0; i < 50; ++i)
    points.emplace_back(f(rng), f(rng), f(rng));
  const scalar_t d = 1e-5;
  for (const Eigen::Vector3d& F : points) {
    const PerturbedConeValue c = perturbedCone(F, mu, eps);
    ASSERT_TRUE(std::isfinite(c.value) && c.gradient.allFinite() && c.hessian.allFinite());
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(j) * d;
      EXPECT_NEAR(c.gradient[j], (coneEps(F + e, mu, eps) - coneEps(F - e, mu, eps)) / (2 * d),
                  1e-8)
          << F.transpose();
      const Eigen::Vector3d dg =
          (perturbedCone(F + e, mu, eps).gradient - perturbedCone(F - e, mu, eps).gradient) /
          (2 * d);
      EXPECT_LT((c.hessian.col(j) - dg).lpNorm<Eigen::Infinity>(), 1e-6) << F.transpose();
    }
    // Concave (h_eps is convex-feasible): the Hessian is negative semidefinite.
    EXPECT_LE(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c.hessian).eigenvalues().maxCoeff(),
              1e-12);
  }
  // Defined at F = 0: value -eps, gradient [0, 0, mu] (the plain cone's is undefined there).
  const PerturbedConeValue zero = perturbedCone(Eigen::Vector3d::Zero(), mu, eps);
  EXPECT_DOUBLE_EQ(zero.value, -eps);
  EXPECT_TRUE(zero.gradient.isApprox(Eigen::Vector3d(0.0, 0.0, mu)));
}

TEST(PerturbedCone, ConstraintRowsInSurfaceFrameVsFiniteDifferences) {
  // Two contacts on tilted surfaces inside a 7-input vector (offsets 1 and 4), one of them
  // active in mode 0 only.
  std::vector<PerturbedConeConstraint::Contact> contacts(2);
  contacts[0].inputIndex = 1;
  contacts[0].surfaceRotation = rotationAbout(Eigen::Vector3d(1.0, 0.3, 0.0), 0.4);
  contacts[1].inputIndex = 4;
  contacts[1].surfaceRotation = rotationAbout(Eigen::Vector3d(-0.2, 1.0, 0.1), -0.7);
  const PerturbedConeConstraint constraint(
      contacts, 0.7, 0.2, [](const StageInfo& info, int i) { return i == 0 || info.mode == 0; });
  StageInfo mode0, mode1;
  mode1.mode = 1;
  EXPECT_EQ(constraint.numConstraints(mode0), 2);
  EXPECT_EQ(constraint.numConstraints(mode1), 1);

  const vector_t x = vector_t::Random(3);
  vector_t u(7);
  u << 0.3, 1.0, -2.0, 8.0, 0.5, 0.0, 0.0;  // second force zero: at the origin of its cone
  vector_t c;
  constraint.value(mode0, x, u, c);
  ASSERT_EQ(c.size(), 2);
  for (int i = 0; i < 2; ++i) {
    // Reference: project onto the surface normal and tangents by hand.
    const Eigen::Matrix3d& R = contacts[i].surfaceRotation;
    const Eigen::Vector3d Fw = u.segment<3>(contacts[i].inputIndex);
    const Eigen::Vector3d local(R.col(0).dot(Fw), R.col(1).dot(Fw), R.col(2).dot(Fw));
    EXPECT_NEAR(c[i], coneEps(local, 0.7, 0.2), 1e-12);
  }
  VectorFunctionLinearApproximation lin;
  constraint.linearization(mode0, x, u, lin);
  EXPECT_TRUE(lin.f.isApprox(c));
  EXPECT_EQ(lin.dfdx.rows(), 2);
  EXPECT_EQ(lin.dfdx.lpNorm<Eigen::Infinity>(), 0.0);
  const scalar_t d = 1e-6;
  for (int j = 0; j < 7; ++j) {
    vector_t up = u, um = u, cp, cm;
    up[j] += d;
    um[j] -= d;
    constraint.value(mode0, x, up, cp);
    constraint.value(mode0, x, um, cm);
    EXPECT_LT((lin.dfdu.col(j) - (cp - cm) / (2 * d)).lpNorm<Eigen::Infinity>(), 1e-8) << j;
  }
  constraint.linearization(mode1, x, u, lin);
  EXPECT_EQ(lin.f.size(), 1);
  EXPECT_NEAR(lin.f[0], c[0], 1e-15);

  EXPECT_THROW(PerturbedConeConstraint(contacts, 0.7, 0.0), std::invalid_argument);
  EXPECT_THROW(PerturbedConeConstraint(contacts, -0.1, 0.1), std::invalid_argument);
  contacts[1].surfaceRotation(0, 0) += 0.1;
  EXPECT_THROW(PerturbedConeConstraint(contacts, 0.7, 0.1), std::invalid_argument);
  const PerturbedConeConstraint tooShort(
      {PerturbedConeConstraint::Contact{5, Eigen::Matrix3d::Identity()}}, 0.7, 0.1);
  EXPECT_THROW(tooShort.value(mode0, x, u, c), std::invalid_argument);
}
