// Identities the rigid-body algorithms must satisfy, each against an independent computation.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "model_test_utils.h"
#include "perceptive_mpc/model/dynamics.h"
#include "perceptive_mpc/model/euler_zyx.h"
#include "perceptive_mpc/model/kinematics.h"
#include "perceptive_mpc/model/torso_dynamics.h"

namespace pmpc::model {
namespace {

constexpr int kStates = 20;

/// q after moving for `dt` with constant velocity v (base twist in base frame, exact rotation).
Eigen::VectorXd integrate(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double dt) {
  Eigen::VectorXd out = q;
  const Eigen::Matrix3d rotation = rotationFromEulerZyx(q.segment<3>(3));
  const Eigen::Vector3d omega = v.segment<3>(3);
  const Eigen::Matrix3d step =
      omega.norm() > 0.0 ? Eigen::AngleAxisd(omega.norm() * dt, omega.normalized()).matrix()
                         : Eigen::Matrix3d::Identity();
  // Only the first-order motion matters: the tests take central differences at dt = 0.
  out.head<3>() += rotation * v.head<3>() * dt;
  out.segment<3>(3) = eulerZyxFromRotation(rotation * step);
  out.tail(q.size() - 6) += v.tail(q.size() - 6) * dt;
  return out;
}

TEST(DynamicsIdentities, MassMatrixIsSymmetricPositiveDefinite) {
  const Model& model = test::anymalModel();
  Data data(model);
  test::RandomState random(1);
  for (int s = 0; s < kStates; ++s) {
    const Eigen::MatrixXd& M = crba(model, data, random.configuration(model.nq()));
    EXPECT_LE((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-14);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(M);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0);
    EXPECT_NEAR(M(0, 0), model.totalMass(), 1e-12);  // composite mass of the whole tree
  }
}

TEST(DynamicsIdentities, RneaEqualsMassMatrixTimesAccelerationPlusNonlinearEffects) {
  const Model& model = test::anymalModel();
  Data data(model);
  test::RandomState random(2);
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = random.configuration(model.nq());
    const Eigen::VectorXd v = random.vector(model.nv(), 2.0);
    const Eigen::VectorXd a = random.vector(model.nv(), 3.0);
    const Eigen::MatrixXd M = crba(model, data, q);
    const Eigen::VectorXd h = nonlinearEffects(model, data, q, v);
    const Eigen::VectorXd tau = rnea(model, data, q, v, a);
    EXPECT_LE(test::relativeError(tau, M * a + h), 1e-12);
  }
}

TEST(DynamicsIdentities, GravityIsTheMassMatrixTimesAnUpwardBaseAcceleration) {
  const Model& model = test::anymalModel();
  Data data(model);
  test::RandomState random(3);
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = random.configuration(model.nq());
    Eigen::VectorXd upward = Eigen::VectorXd::Zero(model.nv());
    upward.head<3>() = -rotationFromEulerZyx(q.segment<3>(3)).transpose() * model.gravity;
    const Eigen::VectorXd expected = crba(model, data, q) * upward;
    EXPECT_LE(test::relativeError(gravityVector(model, data, q), expected), 1e-12);
  }
}

TEST(DynamicsIdentities, JacobianAndJdotVMatchFiniteDifferencesAlongTheMotion) {
  const Model& model = test::anymalModel();
  Data data(model);
  test::RandomState random(4);
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, model.nv());
  const double dt = 1e-6;
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = random.configuration(model.nq());
    const Eigen::VectorXd v = random.vector(model.nv(), 1.5);
    for (const auto& name : test::anymalDescription().footFrames) {
      const int frame = model.frameIndex(name);
      forwardKinematics(model, data, integrate(q, v, dt), v);
      const Pose plus = framePlacement(model, data, frame);
      const Vector6d velocityPlus = frameVelocity(model, data, frame);
      forwardKinematics(model, data, integrate(q, v, -dt), v);
      const Pose minus = framePlacement(model, data, frame);
      const Vector6d velocityMinus = frameVelocity(model, data, frame);
      forwardKinematics(model, data, q, v);
      frameJacobian(model, data, frame, jacobian);
      const Vector6d twist = jacobian * v;
      EXPECT_LE(test::relativeError(frameVelocity(model, data, frame), twist), 1e-12);
      const Eigen::Vector3d linear = (plus.translation - minus.translation) / (2.0 * dt);
      const Eigen::AngleAxisd turn(plus.rotation * minus.rotation.transpose());
      const Eigen::Vector3d angular = turn.axis() * turn.angle() / (2.0 * dt);
      EXPECT_LE(test::relativeError(twist.head<3>(), linear), 1e-6) << name;
      EXPECT_LE(test::relativeError(twist.tail<3>(), angular), 1e-6) << name;
      const Vector6d acceleration = (velocityPlus - velocityMinus) / (2.0 * dt);
      EXPECT_LE(test::relativeError(frameJacobianTimeDerivativeTimesVelocity(model, data, frame),
                                    acceleration),
                1e-5)
          << name;
    }
  }
}

TEST(DynamicsIdentities, TorsoDynamicsEqualsTopRowsOfTheFullEquationsOfMotion) {
  const Model& model = test::anymalModel();
  const auto& description = test::anymalDescription();
  const TorsoModel& torso = test::anymalTorso();
  Data data(model);
  test::RandomState random(5);
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, model.nv());
  for (int s = 0; s < kStates; ++s) {
    const Vector18d q = random.configurationFixed<18>();
    const Vector18d v = random.vectorFixed<18>(2.0);
    const Vector12d forces = random.vectorFixed<12>(60.0);
    const Vector6d disturbance = random.vectorFixed<6>(5.0);
    // Reference: M_B^-1 (tau_dist + sum J_B^T lambda - h_B) from CRBA, RNEA and Jacobians.
    const Matrix6d MB = crba(model, data, q).topLeftCorner<6, 6>();
    Vector6d rhs = disturbance - nonlinearEffects(model, data, q, v).head<6>();
    forwardKinematics(model, data, q);
    for (int leg = 0; leg < 4; ++leg) {
      frameJacobian(model, data,
                    model.frameIndex(description.footFrames[static_cast<std::size_t>(leg)]),
                    jacobian);
      rhs += jacobian.topLeftCorner<3, 6>().transpose() * forces.segment<3>(3 * leg);
    }
    const Vector6d expected = MB.llt().solve(rhs);
    EXPECT_LE(test::relativeError(torsoAcceleration(torso, q, v, forces, disturbance), expected),
              1e-12);
    TorsoDynamicsDerivatives derivatives;
    torsoDynamicsDerivatives(torso, q, v, forces, disturbance, derivatives);
    EXPECT_LE(test::relativeError(derivatives.acceleration, expected), 1e-12);
  }
}

TEST(DynamicsIdentities, SingleRigidBodyEqualsFullTorsoAtNominalJointsAndRest) {
  const auto& description = test::anymalDescription();
  const TorsoModel& torso = test::anymalTorso();
  test::RandomState random(6);
  for (int s = 0; s < kStates; ++s) {
    Vector18d q = random.configurationFixed<18>();
    q.tail<12>() = description.nominalJointAngles;
    Vector18d v = random.vectorFixed<18>(2.0);
    v.tail<12>().setZero();
    const Vector12d forces = random.vectorFixed<12>(60.0);
    const Vector6d disturbance = random.vectorFixed<6>(5.0);
    EXPECT_LE(test::relativeError(singleRigidBodyAcceleration(torso, q, v, forces, disturbance),
                                  torsoAcceleration(torso, q, v, forces, disturbance)),
              1e-12);
  }
}

}  // namespace
}  // namespace pmpc::model
