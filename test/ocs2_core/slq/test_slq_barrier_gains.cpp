// Thesis Fig. 3.5 (section 3.4.2): with the friction cone as a relaxed barrier, the optimal
// vertical force of a leg that would pull without the cone stays positive, and the feedback gain
// of that force shrinks toward zero as the force approaches the cone boundary (the barrier's
// curvature enters R in eq. 3.15). Reproduced on a single-rigid-body quadruped performing the
// thesis' "step and reach" task: lift LF and move the body front-left, outside the support
// triangle RF-LH-RH. The cone is the perturbed cone (3.22) under the relaxed barrier (6.18),
// PerturbedConeBarrierCost (exact p.s.d. Hessian; with the Gauss-Newton model of
// RelaxedBarrierCost the SLQ did not converge on this problem within 50 iterations).
// Figures compared: the mean over the swing phase of max_j |K(F_z row, j)| per leg.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ocs2_core/constraint/perturbed_cone.h"
#include "ocs2_core/cost/quadratic_cost.h"
#include "ocs2_core/slq/slq_solver.h"
#include "ocs2_core/sqp/sqp_solver.h"

using namespace ocs2;

namespace {

constexpr int kLF = 0, kRF = 1, kLH = 2, kRH = 3;
constexpr int kStance = 0, kLfSwing = 1;
constexpr scalar_t kMass = 1.0, kGravity = 9.81;

/// x = [p (3), theta (3, small-angle rotation vector), v (3), omega (3)], all world frame;
/// u = [F_LF, F_RF, F_LH, F_RH] contact forces (world frame) at fixed footholds f_i:
///   p' = v, theta' = omega, v' = sum F_i / m + g, omega' = I^-1 sum (f_i - p) x F_i.
/// Bilinear in (p, F): the lever arms shrink as the body moves over a foot.
class RigidBodyOnFourFeet : public SystemDynamics {
 public:
  RigidBodyOnFourFeet() {
    const scalar_t xs[4] = {0.3, 0.3, -0.3, -0.3}, ys[4] = {0.2, -0.2, 0.2, -0.2};
    for (int i = 0; i < 4; ++i)
      feet_[i] = Eigen::Vector3d(xs[i], ys[i], 0.0);
    inertiaInv_ = Eigen::Vector3d(1.0 / 0.02, 1.0 / 0.05, 1.0 / 0.06).asDiagonal();
  }
  int stateDim() const override { return 12; }
  int inputDim() const override { return 12; }
  void flowMap(const StageInfo&, const vector_t& x, const vector_t& u,
               vector_t& dxdt) const override {
    dxdt.resize(12);
    const Eigen::Vector3d p = x.head<3>();
    Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d F = u.segment<3>(3 * i);
      force += F;
      torque += (feet_[i] - p).cross(F);
    }
    dxdt.segment<3>(0) = x.segment<3>(6);
    dxdt.segment<3>(3) = x.segment<3>(9);
    dxdt.segment<3>(6) = force / kMass + Eigen::Vector3d(0.0, 0.0, -kGravity);
    dxdt.segment<3>(9) = inertiaInv_ * torque;
  }
  void flowMapLinearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                            VectorFunctionLinearApproximation& out) const override {
    flowMap(info, x, u, out.f);
    out.dfdx.setZero(12, 12);
    out.dfdu.setZero(12, 12);
    out.dfdx.block<3, 3>(0, 6).setIdentity();
    out.dfdx.block<3, 3>(3, 9).setIdentity();
    const Eigen::Vector3d p = x.head<3>();
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d F = u.segment<3>(3 * i);
      force += F;
      out.dfdu.block<3, 3>(6, 3 * i) = Eigen::Matrix3d::Identity() / kMass;
      out.dfdu.block<3, 3>(9, 3 * i) = inertiaInv_ * skew(feet_[i] - p);
    }
    // d/dp sum (f_i - p) x F_i = sum F_i x (.) = skew(sum F_i).
    out.dfdx.block<3, 3>(9, 0) = inertiaInv_ * skew(force);
  }

 private:
  static Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
    Eigen::Matrix3d s;
    s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
    return s;
  }
  Eigen::Vector3d feet_[4];
  Eigen::Matrix3d inertiaInv_;
};

/// F_LF = 0 while LF is in the air (thesis 3.3.1: zero force at swing legs).
class SwingForceZero : public StateInputConstraint {
 public:
  int numConstraints(const StageInfo& info) const override { return info.mode == kLfSwing ? 3 : 0; }
  void value(const StageInfo& info, const vector_t&, const vector_t& u,
             vector_t& c) const override {
    c = info.mode == kLfSwing ? vector_t(u.segment<3>(3 * kLF)) : vector_t();
  }
  void linearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                     VectorFunctionLinearApproximation& out) const override {
    const int n = numConstraints(info);
    value(info, x, u, out.f);
    out.dfdx.setZero(n, x.size());
    out.dfdu.setZero(n, u.size());
    if (n > 0)
      out.dfdu.block<3, 3>(0, 3 * kLF).setIdentity();
  }
};

struct StepAndReach {
  std::shared_ptr<OptimalControlProblem> problem;
  vector_t x0;
  scalar_t t0 = 0.0, tf = 1.2;
  ModeSchedule modeSchedule;
  TargetTrajectories targets;
};

/// Stand on four feet (0..0.3 s), lift LF (0.3..0.8 s), stand again; body target front-left
/// (0.14, 0.12) outside the swing-phase support triangle. barrierMu <= 0: no cone.
StepAndReach stepAndReach(scalar_t barrierMu, scalar_t barrierDelta) {
  StepAndReach s;
  auto ocp = std::make_shared<OptimalControlProblem>();
  ocp->dynamics = std::make_shared<RigidBodyOnFourFeet>();
  vector_t q(12);
  q << 200.0, 200.0, 10.0, 20.0, 20.0, 20.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0;
  ocp->stageCosts.push_back(std::make_shared<QuadraticStageCost>(
      matrix_t(q.asDiagonal()), 0.05 * matrix_t::Identity(12, 12)));
  ocp->terminalCosts.push_back(
      std::make_shared<QuadraticTerminalCost>(matrix_t((5.0 * q).asDiagonal())));
  ocp->equalityConstraints.push_back(std::make_shared<SwingForceZero>());
  if (barrierMu > 0.0) {
    std::vector<PerturbedConeConstraint::Contact> contacts(4);
    for (int i = 0; i < 4; ++i)
      contacts[i].inputIndex = 3 * i;
    // Thesis 3.3.2: mu_c = 0.7; eps small against the ~2.5 N stance forces of this model.
    auto cone = std::make_shared<PerturbedConeConstraint>(
        contacts, 0.7, 0.05, [](const StageInfo& info, int contact) {
          return !(info.mode == kLfSwing && contact == kLF);
        });
    ocp->stageCosts.push_back(
        std::make_shared<PerturbedConeBarrierCost>(cone, barrierMu, barrierDelta));
  }
  s.problem = ocp;
  s.x0 = vector_t::Zero(12);
  s.x0[2] = 0.5;
  vector_t xRef = s.x0;
  xRef[0] = 0.14;
  xRef[1] = 0.12;
  vector_t uRef = vector_t::Zero(12);
  for (int i = 0; i < 4; ++i)
    uRef[3 * i + 2] = kMass * kGravity / 4.0;
  s.targets = TargetTrajectories::constant(xRef, uRef);
  s.modeSchedule = ModeSchedule({0.3, 0.8}, {kStance, kLfSwing, kStance});
  return s;
}

SlqSettings slqSettings() {
  SlqSettings s;
  s.dt = 0.01;
  s.maxIterations = 50;
  return s;
}

/// max_j |K(row, j)|: the largest feedback gain acting on one input.
scalar_t rowGain(const matrix_t& K, int row) {
  return K.row(row).lpNorm<Eigen::Infinity>();
}

/// Mean over the LF swing phase of max_j |K(row, j)| (the quantity plotted in Fig. 3.5).
scalar_t meanSwingGain(const SlqSolver& slq, int row) {
  scalar_t sum = 0.0;
  int n = 0;
  const auto& grid = slq.grid();
  for (std::size_t k = 0; k + 1 < grid.size(); ++k) {
    if (!grid[k].preEvent && grid[k].mode == kLfSwing) {
      sum += rowGain(slq.policy().gains[k], row);
      ++n;
    }
  }
  return sum / n;
}

struct Solved {
  std::unique_ptr<SlqSolver> solver;
  int argMinRhForce = -1;  ///< node of the smallest RH vertical force in the swing phase
  scalar_t minRhForce = 0.0;
};

Solved solveSlq(const StepAndReach& s) {
  Solved out;
  out.solver = std::make_unique<SlqSolver>(s.problem, slqSettings());
  const SlqResult r = out.solver->solve(s.t0, s.x0, s.tf, s.modeSchedule, s.targets);
  EXPECT_TRUE(r.success) << toString(r.status) << ": " << r.message;
  EXPECT_EQ(r.status, SlqStatus::Converged) << r.iterations;
  const Policy& p = out.solver->policy();
  const auto& grid = out.solver->grid();
  out.minRhForce = std::numeric_limits<scalar_t>::infinity();
  for (std::size_t k = 0; k + 1 < grid.size(); ++k) {
    if (grid[k].preEvent || grid[k].mode != kLfSwing)
      continue;
    const scalar_t fz = p.inputs[k][3 * kRH + 2];
    if (fz < out.minRhForce) {
      out.minRhForce = fz;
      out.argMinRhForce = static_cast<int>(k);
    }
  }
  return out;
}

}  // namespace

TEST(SlqBarrierGains, Fig35ForceStaysInsideConeAndItsGainShrinks) {
  // Left of Fig. 3.5: without the cone the RH leg pulls (negative vertical force).
  const Solved free = solveSlq(stepAndReach(0.0, 0.0));
  // Right of Fig. 3.5: thesis barrier parameters mu = 0.5, delta = 0.1 (fixed).
  const Solved cone = solveSlq(stepAndReach(0.5, 0.1));
  // A smaller barrier weight lets the force come closer to the boundary (thesis: "the distance
  // to the constraint boundary can be regulated by choosing a different barrier scaling mu").
  const Solved weak = solveSlq(stepAndReach(0.05, 0.01));
  ASSERT_GE(cone.argMinRhForce, 0);
  ASSERT_GE(weak.argMinRhForce, 0);

  const int rhZ = 3 * kRH + 2, rfZ = 3 * kRF + 2, lhZ = 3 * kLH + 2;
  auto report = [&](const char* name, const Solved& s) {
    std::printf(
        "  %-8s min F_RH,z in swing %8.4f N; mean swing gains of the z rows: RF %.2f LH "
        "%.2f RH %.2f\n",
        name, s.minRhForce, meanSwingGain(*s.solver, rfZ), meanSwingGain(*s.solver, lhZ),
        meanSwingGain(*s.solver, rhZ));
  };
  report("no cone", free);
  report("mu 0.5", cone);
  report("mu 0.05", weak);

  EXPECT_LT(free.minRhForce, -1.0);
  EXPECT_GT(cone.minRhForce, 0.0);
  EXPECT_GT(weak.minRhForce, 0.0);
  EXPECT_LT(weak.minRhForce, 0.5 * cone.minRhForce);

  // All cones strictly satisfied along the plans (checked with the plain cone 3.21, independent
  // of the constraint object), and LF carries no force and no force feedback in the air.
  for (const Solved* s : {&cone, &weak}) {
    const auto& grid = s->solver->grid();
    for (std::size_t k = 0; k + 1 < grid.size(); ++k) {
      if (grid[k].preEvent)
        continue;
      const vector_t& u = s->solver->policy().inputs[k];
      for (int i = 0; i < 4; ++i) {
        if (grid[k].mode == kLfSwing && i == kLF) {
          EXPECT_LT(u.segment<3>(3 * i).norm(), 1e-9);
          // D K = -C with C = 0 (eq. 3.15): zero gains on the swing leg's forces.
          EXPECT_LT(s->solver->policy().gains[k].middleRows(3 * kLF, 3).lpNorm<Eigen::Infinity>(),
                    1e-9);
          continue;
        }
        const Eigen::Vector3d F = u.segment<3>(3 * i);
        EXPECT_GT(0.7 * F.z() - F.head<2>().norm(), 0.0) << "leg " << i << " t " << grid[k].time;
      }
    }
  }

  // "Where before the feedback gains are about equal for the three remaining stance legs, now
  // the feedback gains for the right hind leg are significantly reduced."
  const scalar_t rhFree = meanSwingGain(*free.solver, rhZ);
  const scalar_t rhCone = meanSwingGain(*cone.solver, rhZ);
  const scalar_t rhWeak = meanSwingGain(*weak.solver, rhZ);
  EXPECT_GT(rhFree,
            0.75 * std::min(meanSwingGain(*free.solver, rfZ), meanSwingGain(*free.solver, lhZ)));
  EXPECT_LT(rhCone, 0.5 * rhFree);
  EXPECT_LT(rhCone,
            0.75 * std::min(meanSwingGain(*cone.solver, rfZ), meanSwingGain(*cone.solver, lhZ)));
  // "When the contact force approaches zero, the feedback gains go to zero as well."
  EXPECT_LT(rhWeak, 0.7 * rhCone);
  EXPECT_LT(rhWeak,
            0.4 * std::min(meanSwingGain(*weak.solver, rfZ), meanSwingGain(*weak.solver, lhZ)));
}

TEST(SlqBarrierGains, GainsNearTheBoundaryMatchSqpSensitivities) {
  // Independent reference for the gains the Fig. 3.5 claim is about: K(t) = du*(t)/dx(t) of the
  // optimal policy. The SQP (multiple shooting, no Riccati ODE) re-solves the tail problem from
  // x*(t_k) +- eps e_j on the same grid; central differences of its first input give K_ref.
  const StepAndReach s = stepAndReach(0.05, 0.01);
  const Solved cone = solveSlq(s);
  // The last regular node of the swing phase: there the RH gain is smallest (Fig. 3.5).
  int k = -1;
  for (std::size_t j = 0; j + 1 < cone.solver->grid().size(); ++j) {
    const GridNode& node = cone.solver->grid()[j];
    if (!node.preEvent && node.mode == kLfSwing)
      k = static_cast<int>(j);
  }
  ASSERT_GE(k, 0);
  const scalar_t tk = cone.solver->grid()[k].time;
  const vector_t xk = cone.solver->policy().states[k];

  SqpSettings q;
  q.dt = 0.01;
  q.maxIterations = 60;
  q.integrator = IntegratorType::RK4;
  q.stepTolerance = 1e-11;
  auto firstInput = [&](const vector_t& x) {
    SqpSolver sqp(s.problem, q);
    sqp.setInitialGuess(cone.solver->policy());  // near the optimum: few iterations
    const SqpResult r = sqp.solve(tk, x, s.tf, s.modeSchedule, s.targets);
    EXPECT_EQ(r.status, SqpStatus::Converged) << r.iterations;
    EXPECT_TRUE(r.success) << r.message;
    return vector_t(sqp.policy().inputs.front());
  };
  const scalar_t eps = 1e-4;
  matrix_t Kref(12, 12);
  for (int j = 0; j < 12; ++j) {
    vector_t xp = xk, xm = xk;
    xp[j] += eps;
    xm[j] -= eps;
    Kref.col(j) = (firstInput(xp) - firstInput(xm)) / (2.0 * eps);
  }
  const matrix_t& K = cone.solver->policy().gains[k];
  const int rhZ = 3 * kRH + 2;
  const scalar_t scale = Kref.lpNorm<Eigen::Infinity>();
  std::printf(
      "  t %.2f: max|K_slq - K_fd| / max|K_fd| = %.3e; RH z row: slq %.4f fd %.4f; "
      "RF z row: slq %.4f fd %.4f\n",
      tk, (K - Kref).lpNorm<Eigen::Infinity>() / scale, rowGain(K, rhZ), rowGain(Kref, rhZ),
      rowGain(K, 3 * kRF + 2), rowGain(Kref, 3 * kRF + 2));
  // O(dt) apart (continuous Riccati ODE vs the discrete transcription; see test_slq.cpp).
  EXPECT_LT((K - Kref).lpNorm<Eigen::Infinity>(), 0.1 * scale);
  // The reference shows the same shrinkage, independently of the SLQ.
  EXPECT_LT(rowGain(Kref, rhZ), 0.2 * rowGain(Kref, 3 * kRF + 2));
}
