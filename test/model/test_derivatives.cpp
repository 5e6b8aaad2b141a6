// Every analytic / automatic derivative of pmpc_model against central finite differences.

#include <gtest/gtest.h>

#include "model_test_utils.h"
#include "perceptive_mpc/model/frame_derivatives.h"
#include "perceptive_mpc/model/kinematics.h"
#include "perceptive_mpc/model/torso_dynamics.h"

namespace pmpc::model {
namespace {

constexpr int kStates = 10;
constexpr double kTolerance = 1e-6;  // central differences with step 1e-6: error ~1e-9 relative

/// All inputs of the torso dynamics stacked: q (18), v (18), forces (12), disturbance (6).
struct TorsoInputs {
  Vector18d q;
  Vector18d v;
  Vector12d forces;
  Vector6d disturbance;

  Eigen::VectorXd stacked() const {
    Eigen::VectorXd x(54);
    x << q, v, forces, disturbance;
    return x;
  }
  static TorsoInputs from(const Eigen::VectorXd& x) {
    return {x.segment<18>(0), x.segment<18>(18), x.segment<12>(36), x.segment<6>(48)};
  }
};

class TorsoDerivatives : public ::testing::TestWithParam<bool> {};

TEST_P(TorsoDerivatives, MatchCentralDifferences) {
  const bool singleRigidBody = GetParam();
  const TorsoModel& torso = test::anymalTorso();
  auto acceleration = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    const TorsoInputs in = TorsoInputs::from(x);
    return singleRigidBody
               ? singleRigidBodyAcceleration(torso, in.q, in.v, in.forces, in.disturbance)
               : torsoAcceleration(torso, in.q, in.v, in.forces, in.disturbance);
  };
  test::RandomState random(11);
  for (int s = 0; s < kStates; ++s) {
    TorsoInputs in{random.configurationFixed<18>(), random.vectorFixed<18>(2.0),
                   random.vectorFixed<12>(60.0), random.vectorFixed<6>(5.0)};
    const Eigen::MatrixXd fd = test::centralDifferences(acceleration, in.stacked());
    TorsoDynamicsDerivatives d;
    if (singleRigidBody) {
      singleRigidBodyDerivatives(torso, in.q, in.v, in.forces, in.disturbance, d);
    } else {
      torsoDynamicsDerivatives(torso, in.q, in.v, in.forces, in.disturbance, d);
    }
    EXPECT_LE(test::relativeError(d.acceleration, acceleration(in.stacked())), 1e-13);
    EXPECT_LE(fd.leftCols<3>().cwiseAbs().maxCoeff(), 1e-6) << "base position has no effect";
    EXPECT_LE(test::relativeError(d.byEulerAngles, fd.middleCols<3>(3)), kTolerance);
    EXPECT_LE(test::relativeError(d.byJointAngles, fd.middleCols<12>(6)), kTolerance);
    EXPECT_LE(test::relativeError(d.byBaseTwist, fd.middleCols<6>(18)), kTolerance);
    EXPECT_LE(test::relativeError(d.byJointVelocities, fd.middleCols<12>(24)), kTolerance);
    EXPECT_LE(test::relativeError(d.byContactForces, fd.middleCols<12>(36)), kTolerance);
    EXPECT_LE(test::relativeError(d.byDisturbance, fd.middleCols<6>(48)), kTolerance);
    if (!singleRigidBody) {
      EXPECT_GT(d.byJointVelocities.cwiseAbs().maxCoeff(), 1e-3) << "legs must matter";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(FullAndSingleRigidBody, TorsoDerivatives, ::testing::Values(false, true));

TEST(FrameDerivatives, FootAndKneePositionAndVelocityMatchCentralDifferences) {
  const Model& model = test::anymalModel();
  Data data(model);
  const auto& description = test::anymalDescription();
  FrameStateDerivatives derivatives(model);
  test::RandomState random(12);
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = random.configuration(model.nq());
    const Eigen::VectorXd v = random.vector(model.nv(), 2.0);
    for (const auto* frames : {&description.footFrames, &description.kneeFrames}) {
      for (const auto& name : *frames) {
        const int frame = model.frameIndex(name);
        auto position = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
          forwardKinematics(model, data, x);
          return framePlacement(model, data, frame).translation;
        };
        auto velocityOfQ = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
          forwardKinematics(model, data, x, v);
          return frameVelocity(model, data, frame).head<3>();
        };
        auto velocityOfV = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
          forwardKinematics(model, data, q, x);
          return frameVelocity(model, data, frame).head<3>();
        };
        const Eigen::MatrixXd positionByQ = test::centralDifferences(position, q);
        const Eigen::MatrixXd velocityByQ = test::centralDifferences(velocityOfQ, q);
        const Eigen::MatrixXd velocityByV = test::centralDifferences(velocityOfV, v);
        forwardKinematics(model, data, q, v);
        frameStateDerivatives(model, data, frame, q, v, derivatives);
        EXPECT_LE(test::relativeError(derivatives.position, position(q)), 1e-15) << name;
        EXPECT_LE(test::relativeError(derivatives.velocity, velocityOfV(v)), 1e-13) << name;
        EXPECT_LE(test::relativeError(derivatives.positionByQ, positionByQ), kTolerance) << name;
        EXPECT_LE(test::relativeError(derivatives.velocityByQ, velocityByQ), kTolerance) << name;
        EXPECT_LE(test::relativeError(derivatives.velocityByV, velocityByV), kTolerance) << name;
      }
    }
  }
}

}  // namespace
}  // namespace pmpc::model
