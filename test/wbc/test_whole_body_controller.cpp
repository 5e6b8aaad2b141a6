// Whole-body QP: static stance against the model's gravity compensation (J_c^T lambda + tau = g),
// a trotting state against independently computed constraints, the joint-limit CBF on a
// forward-integrated leg, and no allocation per tick.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "../common/malloc_counter.h"  // defines `allocations` (counting malloc)
#include "../model/model_test_utils.h"
#include "perceptive_mpc/model/dynamics.h"
#include "perceptive_mpc/model/euler_zyx.h"
#include "perceptive_mpc/model/kinematics.h"
#include "pmpc_wbc/whole_body_controller.h"

namespace pmpc::wbc {
namespace {

using model::test::anymalDescription;
using model::test::anymalModel;

/// Independent reference: stacked world-aligned linear foot Jacobians (3 per stance foot).
Eigen::MatrixXd contactJacobian(const Eigen::VectorXd& q, const std::array<bool, 4>& contact) {
  const model::Model& robot = anymalModel();
  model::Data data(robot);
  model::forwardKinematics(robot, data, q);
  Eigen::MatrixXd jc = Eigen::MatrixXd::Zero(12, 18);
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, 18);
  for (int i = 0; i < 4; ++i) {
    if (contact[static_cast<size_t>(i)]) {
      model::frameJacobian(robot, data,
                           robot.frameIndex(anymalDescription().footFrames[static_cast<size_t>(i)]),
                           jacobian);
      jc.middleRows<3>(3 * i) = jacobian.topRows<3>();
    }
  }
  return jc;
}

Eigen::VectorXd gravityTorques(const Eigen::VectorXd& q) {
  model::Data data(anymalModel());
  return model::gravityVector(anymalModel(), data, q);
}

Eigen::VectorXd stanceConfiguration(double perturbation, unsigned seed) {
  Eigen::VectorXd q = anymalDescription().nominalConfiguration();
  std::mt19937 engine(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int i = 3; i < 18; ++i) {
    q[i] += perturbation * uniform(engine);
  }
  return q;
}

WbcSettings settingsFor(WbcResolution resolution) {
  WbcSettings settings;
  settings.resolution = resolution;
  return settings;
}

/// Static stance: zero velocity and zero desired acceleration. Returns the solution.
WbcSolution solveStance(WbcResolution resolution, const Eigen::VectorXd& q,
                        const Vector12d& forceReference) {
  WholeBodyController wbc(anymalModel(), anymalDescription().footFrames, settingsFor(resolution));
  WbcReference reference;
  reference.jointPositions = q.tail<12>();
  reference.contactForces = forceReference;
  const Vector18d qFixed = q;
  return wbc.update(qFixed, Vector18d::Zero(), reference, 0.0025);
}

void expectGravityCompensation(const WbcSolution& solution, const Eigen::VectorXd& q) {
  ASSERT_TRUE(solution.success);
  const std::array<bool, 4> all{{true, true, true, true}};
  Eigen::VectorXd generalized = contactJacobian(q, all).transpose() * solution.contactForces;
  generalized.tail<12>() += solution.wbcTorques;
  EXPECT_LT((generalized - gravityTorques(q)).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(solution.accelerations.cwiseAbs().maxCoeff(), 1e-8);
  // At rest on the planned configuration the stance PD adds nothing.
  EXPECT_LT((solution.torques - solution.wbcTorques).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(WholeBodyController, HierarchicalStaticStanceIsGravityCompensation) {
  for (unsigned seed = 0; seed < 4; ++seed) {
    const Eigen::VectorXd q = stanceConfiguration(seed == 0 ? 0.0 : 0.1, seed);
    // Equal vertical split: not in equilibrium in general, the force level can only change
    // internal forces below the torso task.
    Vector12d forces = Vector12d::Zero();
    for (int i = 0; i < 4; ++i) {
      forces[3 * i + 2] = 0.25 * anymalModel().totalMass() * 9.81;
    }
    expectGravityCompensation(solveStance(WbcResolution::kHierarchical, q, forces), q);
  }
}

TEST(WholeBodyController, WeightedStaticStanceIsGravityCompensation) {
  for (unsigned seed = 0; seed < 4; ++seed) {
    const Eigen::VectorXd q = stanceConfiguration(seed == 0 ? 0.0 : 0.1, seed);
    // Forces in equilibrium (minimum-norm solution of the base rows J_B^T lambda = g_B): the
    // weighted optimum is then zero acceleration.
    const std::array<bool, 4> all{{true, true, true, true}};
    const Eigen::MatrixXd jbT = contactJacobian(q, all).leftCols<6>().transpose();
    const Vector12d forces =
        jbT.completeOrthogonalDecomposition().solve(gravityTorques(q).head<6>());
    expectGravityCompensation(solveStance(WbcResolution::kWeighted, q, forces), q);
  }
}

/// Trotting state (LF, RH in contact) with random velocities; checks against independent
/// kinematics and dynamics.
TEST(WholeBodyController, TrotStateSatisfiesConstraints) {
  const model::Model& robot = anymalModel();
  for (const WbcResolution resolution : {WbcResolution::kWeighted, WbcResolution::kHierarchical}) {
    WholeBodyController wbc(robot, anymalDescription().footFrames, settingsFor(resolution));
    std::mt19937 engine(3);
    std::normal_distribution<double> normal(0.0, 1.0);
    int compared = 0;
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = stanceConfiguration(0.1, 10 + static_cast<unsigned>(trial));
      Eigen::VectorXd v(18);
      for (int i = 0; i < 18; ++i) {
        v[i] = 0.3 * normal(engine);
      }
      WbcReference reference;
      reference.contact = {{true, false, false, true}};
      reference.jointPositions = q.tail<12>();
      reference.contactForces << 0, 0, 200, 0, 0, 0, 0, 0, 0, 0, 0, 200;
      for (int i = 0; i < 6; ++i) {
        reference.torsoAcceleration[i] = 0.5 * normal(engine);
      }
      const WbcSolution& s = wbc.update(q, v, reference, 0.0025);
      ASSERT_TRUE(s.success);
      // Equations of motion with the model's own M and h.
      model::Data data(robot);
      const Eigen::MatrixXd mass = model::crba(robot, data, q);
      const Eigen::VectorXd bias = model::nonlinearEffects(robot, data, q, v);
      const Eigen::MatrixXd jc = contactJacobian(q, reference.contact);
      Eigen::VectorXd eom = mass * s.accelerations + bias - jc.transpose() * s.contactForces;
      eom.tail<12>() -= s.wbcTorques;
      EXPECT_LT(eom.cwiseAbs().maxCoeff(), 1e-8);
      // Stance feet do not accelerate: J qdd + Jdot v = 0.
      model::forwardKinematics(robot, data, q, v);
      for (const int foot : {0, 3}) {
        const int frame =
            robot.frameIndex(anymalDescription().footFrames[static_cast<size_t>(foot)]);
        const Eigen::Vector3d acceleration =
            jc.middleRows<3>(3 * foot) * s.accelerations +
            model::frameJacobianTimeDerivativeTimesVelocity(robot, data, frame).head<3>();
        EXPECT_LT(acceleration.norm(), 1e-8);
        const Eigen::Vector3d f = s.contactForces.segment<3>(3 * foot);
        const double mu = wbc.settings().frictionCoefficient / std::sqrt(2.0);
        EXPECT_GE(mu * f.z() - std::abs(f.x()), -1e-7);
        EXPECT_GE(mu * f.z() - std::abs(f.y()), -1e-7);
      }
      EXPECT_LT(s.contactForces.segment<6>(3).cwiseAbs().maxCoeff(), 1e-12);  // swing feet
      EXPECT_LE(s.wbcTorques.cwiseAbs().maxCoeff(), 80.0 + 1e-6);
      // Resolution against a dense KKT solve of the equality-constrained least squares
      // (valid when no inequality is active): weighted = all tasks, hierarchical = priority 1
      // (which, with two stance feet, leaves no freedom for the force level).
      const WbcTasks& t = wbc.tasks();
      const Eigen::VectorXd x =
          (Eigen::VectorXd(30) << s.accelerations, s.contactForces).finished();
      const Eigen::VectorXd slack =
          t.inequality.topRows(t.numInequalities) * x - t.inequalityRhs.head(t.numInequalities);
      if (slack.minCoeff() < 1e-6) {
        continue;
      }
      const WbcSettings& w = wbc.settings();
      Eigen::MatrixXd a(6 + t.numSwingRows + t.numForceRows, 30);
      Eigen::VectorXd b(a.rows());
      a << w.torsoWeight * t.torso, w.swingWeight * t.swing.topRows(t.numSwingRows),
          w.forceWeight * t.force.topRows(t.numForceRows);
      b << w.torsoWeight * t.torsoTarget, w.swingWeight * t.swingTarget.head(t.numSwingRows),
          w.forceWeight * t.forceTarget.head(t.numForceRows);
      // Lexicographic reference: each stage keeps the optimality of the stages above through
      // their normal equations (dependent rows allowed: complete orthogonal decomposition).
      std::vector<std::pair<int, int>> stages;  // (first row, row count) of a
      if (resolution == WbcResolution::kWeighted) {
        stages = {{0, static_cast<int>(a.rows())}};
      } else {
        stages = {{0, 6 + t.numSwingRows}, {6 + t.numSwingRows, t.numForceRows}};
      }
      Eigen::MatrixXd constraint = t.equality;
      Eigen::VectorXd constraintRhs = t.equalityRhs;
      Eigen::VectorXd reference30;
      for (const auto& [first, count] : stages) {
        const Eigen::MatrixXd ak = a.middleRows(first, count);
        const Eigen::VectorXd bk = b.segment(first, count);
        const int m = static_cast<int>(constraint.rows());
        Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(30 + m, 30 + m);
        kkt.topLeftCorner(30, 30) = ak.transpose() * ak;
        kkt.topRightCorner(30, m) = constraint.transpose();
        kkt.bottomLeftCorner(m, 30) = constraint;
        Eigen::VectorXd rhs(30 + m);
        rhs << ak.transpose() * bk, constraintRhs;
        reference30 = kkt.completeOrthogonalDecomposition().solve(rhs).head(30);
        const Eigen::MatrixXd normalEquations = ak.transpose() * ak;
        constraint.conservativeResize(m + 30, 30);
        constraint.bottomRows(30) = normalEquations;
        constraintRhs.conservativeResize(m + 30);
        constraintRhs.tail(30) = normalEquations * reference30;
      }
      // Weights w^2 span 1e4 .. 1e-4: both solves carry ~1e-6 relative rounding.
      EXPECT_LT((x - reference30).cwiseAbs().maxCoeff(), 1e-5 * (1.0 + reference30.norm()))
          << toString(resolution);
      ++compared;
    }
    EXPECT_GE(compared, 5) << toString(resolution);
  }
}

/// Flight phase: every leg swings, LF_HAA is driven 0.5 rad beyond its upper limit. The true
/// dynamics qdd = M^-1 (S^T tau - h) are integrated at 400 Hz with the controller's torques.
double maxJointAngleDrivenPastLimit(WbcResolution resolution, bool barrier, int joint) {
  const model::Model& robot = anymalModel();
  WbcSettings settings = settingsFor(resolution);
  settings.jointLimitBarrier = barrier;
  WholeBodyController wbc(robot, anymalDescription().footFrames, settings);
  Eigen::VectorXd q = anymalDescription().nominalConfiguration();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(18);
  WbcReference reference;
  reference.contact = {{false, false, false, false}};
  reference.jointPositions = q.tail<12>();
  const double upper = robot.jointLimits[static_cast<size_t>(joint)].upper;
  reference.jointPositions[joint] = upper + 0.5;
  model::Data data(robot);
  const double dt = 0.0025;
  double maxAngle = -1e9;
  Eigen::Matrix3d rotation = model::rotationFromEulerZyx(q.segment<3>(3));
  for (int tick = 0; tick < 400; ++tick) {
    const WbcSolution& s = wbc.update(q, v, reference, dt);
    EXPECT_TRUE(s.success);
    Eigen::VectorXd generalized = Eigen::VectorXd::Zero(18);
    generalized.tail<12>() = s.torques;
    const Eigen::MatrixXd mass = model::crba(robot, data, q);
    const Eigen::VectorXd bias = model::nonlinearEffects(robot, data, q, v);
    const Eigen::VectorXd acceleration = mass.ldlt().solve(generalized - bias);
    v += dt * acceleration;  // semi-implicit Euler
    q.head<3>() += dt * (rotation * v.head<3>());
    const Eigen::Vector3d rotationStep = dt * v.segment<3>(3);
    if (rotationStep.norm() > 0.0) {
      rotation = rotation * Eigen::AngleAxisd(rotationStep.norm(), rotationStep.normalized());
    }
    q.segment<3>(3) = model::eulerZyxFromRotation(rotation);
    q.tail<12>() += dt * v.tail<12>();
    maxAngle = std::max(maxAngle, q[6 + joint]);
  }
  return maxAngle;
}

TEST(WholeBodyController, JointLimitBarrierKeepsTheJointInsideItsLimit) {
  const int joint = 0;  // LF_HAA
  const double upper = anymalModel().jointLimits[0].upper;
  for (const WbcResolution resolution : {WbcResolution::kWeighted, WbcResolution::kHierarchical}) {
    EXPECT_LE(maxJointAngleDrivenPastLimit(resolution, true, joint), upper + 1e-3);
  }
  // Without the barrier the same drive does cross the limit (the test can fail).
  EXPECT_GT(maxJointAngleDrivenPastLimit(WbcResolution::kWeighted, false, joint), upper + 0.05);
}

TEST(WholeBodyController, NoAllocationPerTick) {
  for (const WbcResolution resolution : {WbcResolution::kWeighted, WbcResolution::kHierarchical}) {
    WholeBodyController wbc(anymalModel(), anymalDescription().footFrames, settingsFor(resolution));
    const Vector18d q = stanceConfiguration(0.05, 1);
    Vector18d v = Vector18d::Constant(0.1);
    WbcReference reference;
    reference.jointPositions = q.tail<12>();
    reference.contactForces << 0, 0, 120, 0, 0, 120, 0, 0, 120, 0, 0, 120;
    wbc.update(q, v, reference, 0.0025);
    const long before = allocations.load();
    for (int tick = 0; tick < 20; ++tick) {
      reference.contact = {{tick % 2 == 0, tick % 2 == 1, tick % 2 == 1, tick % 2 == 0}};
      v[0] = 0.01 * tick;
      wbc.update(q, v, reference, 0.0025);
    }
    EXPECT_EQ(allocations.load() - before, 0) << toString(resolution);
  }
}

}  // namespace
}  // namespace pmpc::wbc
