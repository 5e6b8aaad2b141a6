// WBC reference from the executed policy: torso acceleration of (6.7)-(6.8) against the full
// model (M_B^-1 (tau_dist,B + J_B^T lambda - h_B - M_Bj qdd_j) with qdd_j = 0).

#include <gtest/gtest.h>

#include <random>

#include <Eigen/Dense>

#include "perceptive_mpc/control/wbc_reference_builder.h"
#include "perceptive_mpc/model/dynamics.h"
#include "perceptive_mpc/model/kinematics.h"
#include "perceptive_mpc/model/robot_description.h"

namespace pmpc::control {
namespace {

TEST(WbcReferenceBuilder, TorsoAccelerationMatchesFullModel) {
  const model::RobotDescription description = model::loadRobotDescription();
  const model::Model robot = model::buildRobotModel(description);
  const model::TorsoModel torso =
      model::makeTorsoModel(robot, description.footFrames, description.nominalJointAngles);
  std::mt19937 engine(4);
  std::normal_distribution<double> normal(0.0, 1.0);
  model::Data data(robot);
  for (int trial = 0; trial < 10; ++trial) {
    wbc::Vector18d q = description.nominalConfiguration();
    wbc::Vector18d v, disturbance;
    for (int i = 0; i < 18; ++i) {
      q[i] += 0.1 * normal(engine);
      v[i] = 0.5 * normal(engine);
      disturbance[i] = 2.0 * normal(engine);
    }
    ExecutedMotion motion;
    motion.contacts = {{true, trial % 2 == 0, trial % 2 == 1, true}};
    for (int i = 0; i < 12; ++i) {
      motion.contactForces[i] = (i % 3 == 2 ? 120.0 : 10.0) + 5.0 * normal(engine);
    }
    const wbc::WbcReference reference = makeWbcReference(torso, q, v, motion, disturbance);
    // Independent: full-model composite inertia, bias and foot Jacobians.
    const Eigen::VectorXd qd = q, vd = v;
    const Eigen::MatrixXd mass = model::crba(robot, data, qd);
    const Eigen::VectorXd bias = model::nonlinearEffects(robot, data, qd, vd);
    model::forwardKinematics(robot, data, qd);
    Eigen::VectorXd wrench = disturbance.head<6>() - bias.head<6>();
    Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, 18);
    for (int i = 0; i < 4; ++i) {
      if (!motion.contacts[static_cast<size_t>(i)]) {
        EXPECT_EQ(reference.contactForces.segment<3>(3 * i).norm(), 0.0);
        continue;
      }
      model::frameJacobian(robot, data, robot.frameIndex(description.footFrames[i]), jacobian);
      wrench += jacobian.topLeftCorner<3, 6>().transpose() * motion.contactForces.segment<3>(3 * i);
    }
    const Eigen::VectorXd expected = mass.topLeftCorner<6, 6>().ldlt().solve(wrench);
    EXPECT_LT((reference.torsoAcceleration - expected).cwiseAbs().maxCoeff(),
              1e-8 * (1.0 + expected.norm()));
  }
}

TEST(WbcReferenceBuilder, RegainMotionMovesTheFootStraightDown) {
  const model::RobotDescription description = model::loadRobotDescription();
  const model::Model robot = model::buildRobotModel(description);
  model::Data data(robot);
  std::mt19937 engine(9);
  std::normal_distribution<double> normal(0.0, 1.0);
  wbc::Vector18d q = description.nominalConfiguration();
  wbc::Vector18d v;
  for (int i = 0; i < 18; ++i) {
    q[i] += 0.1 * normal(engine);
    v[i] = 0.3 * normal(engine);
  }
  const Eigen::VectorXd qd = q;
  model::forwardKinematics(robot, data, qd);
  wbc::WbcReference reference;
  const int leg = 2;
  const int frame = robot.frameIndex(description.footFrames[leg]);
  applyRegainMotion(robot, data, frame, leg, q, v, 0.4, reference);
  EXPECT_FALSE(reference.contact[leg]);
  // Independent check: the foot velocity (model::frameVelocity) with the commanded joint rates.
  Eigen::VectorXd commanded = v;
  commanded.segment<3>(6 + 3 * leg) = reference.jointVelocities.segment<3>(3 * leg);
  model::forwardKinematics(robot, data, qd, commanded);
  const Eigen::Vector3d footVelocity = model::frameVelocity(robot, data, frame).head<3>();
  EXPECT_LT((footVelocity - Eigen::Vector3d(0.0, 0.0, -0.4)).norm(), 1e-9);
}

TEST(WbcReferenceBuilder, FeedForwardAndStanceHold) {
  wbc::Vector12d a = wbc::Vector12d::Constant(1.0), b = wbc::Vector12d::Constant(1.5);
  EXPECT_LT((jointAccelerationFeedForward(a, b, 0.01) - wbc::Vector12d::Constant(50.0)).norm(),
            1e-9);
  EXPECT_THROW(jointAccelerationFeedForward(a, b, 0.0), std::invalid_argument);
  wbc::Vector18d q = wbc::Vector18d::Zero();
  const wbc::Vector18d v = wbc::Vector18d::Zero();
  Eigen::Matrix<double, 6, 1> hold = Eigen::Matrix<double, 6, 1>::Zero();
  hold[2] = 0.1;   // 10 cm higher
  hold[5] = 0.05;  // rolled by 0.05 rad
  const wbc::WbcReference reference =
      stanceHoldReference(wbc::Vector12d::Zero(), 52.0, 9.81, q, v, hold, {100.0, 20.0});
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(reference.contact[static_cast<size_t>(i)]);
    EXPECT_DOUBLE_EQ(reference.contactForces[3 * i + 2], 0.25 * 52.0 * 9.81);
  }
  wbc::Vector6d expected;
  expected << 0.0, 0.0, 10.0, 5.0, 0.0, 0.0;  // up and roll back (about base x)
  EXPECT_LT((reference.torsoAcceleration - expected).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace pmpc::control
