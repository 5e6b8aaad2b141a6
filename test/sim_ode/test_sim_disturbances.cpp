// External base push and unmodelled base payload of the ODE world (issue 9's push and
// mass_error scenarios), against Newton's second law for the whole robot: in the air with zero
// joint torques, the total centre of mass (model bodies + payload at the base CoM) accelerates
// by F / (m + payload) horizontally, integrated as ODE does (semi-implicit Euler).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "perceptive_mpc/model/data.h"
#include "perceptive_mpc/model/kinematics.h"
#include "pmpc_sim/anymal_sim.h"
#include "pmpc_sim/terrain_generators.h"

namespace {

using namespace pmpc::sim;
namespace model = pmpc::model;

const RobotSetup& robot() {
  static const RobotSetup setup = loadRobotSetup();
  return setup;
}

/// Total centre of mass of the simulated robot: the model's bodies plus `payload` at the base's
/// centre of mass.
Eigen::Vector3d totalCentreOfMass(const Eigen::VectorXd& q, double payload) {
  const model::Model& m = robot().model;
  model::Data data(m);
  model::forwardKinematics(m, data, q);
  const Eigen::Vector3d bodiesCom = model::centerOfMass(m, data);
  const model::Pose& base = data.worldFromBody[0];
  const Eigen::Vector3d baseCom =
      base.rotation * m.bodies[0].inertia.centreOfMass() + base.translation;
  return (m.totalMass() * bodiesCom + payload * baseCom) / (m.totalMass() + payload);
}

/// Horizontal CoM displacement after `steps` control periods of a constant push, in the air.
Eigen::Vector2d pushedDisplacement(const Eigen::Vector3d& force, double payload, int steps,
                                   double* physicsDt, int* substeps) {
  SimConfig config;
  SimWorld world(robot().model, robot().description.urdfPath, robot().description.footFrames,
                 makeFlat(), config);
  const model::Model& m = robot().model;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(m.nq());
  q0[2] = 3.0;  // high enough to stay in the air
  q0.segment<3>(3) = Eigen::Vector3d(0.3, 0.1, -0.2);
  q0.tail(12) = robot().description.nominalJointAngles;
  world.setBasePayload(payload);
  world.setExternalBaseForce(force);
  world.reset(q0, Eigen::VectorXd::Zero(m.nv()));  // both are kept across reset
  const Eigen::Vector3d com0 = totalCentreOfMass(q0, payload);
  for (int i = 0; i < steps; ++i) {
    world.step(Eigen::VectorXd::Zero(12));
  }
  *physicsDt = config.physicsDt();
  *substeps = config.substeps;
  return (totalCentreOfMass(world.observation().q, payload) - com0).head<2>();
}

TEST(SimDisturbances, PushAcceleratesTheWholeRobotByForceOverMass) {
  const Eigen::Vector3d force(120.0, -80.0, 0.0);
  const int steps = 100;
  for (const double payload : {0.0, 5.0}) {
    double h = 0.0;
    int substeps = 0;
    const Eigen::Vector2d d = pushedDisplacement(force, payload, steps, &h, &substeps);
    const int n = steps * substeps;
    const double mass = robot().model.totalMass() + payload;
    // Semi-implicit Euler from rest: x_n = a h^2 n (n + 1) / 2.
    const double factor = h * h * n * (n + 1) / 2.0 / mass;
    EXPECT_NEAR(d.x(), force.x() * factor, 1e-6) << "payload " << payload;
    EXPECT_NEAR(d.y(), force.y() * factor, 1e-6) << "payload " << payload;
  }
}

TEST(SimDisturbances, NoPushNoHorizontalMotionAndZeroPushClears) {
  SimConfig config;
  SimWorld world(robot().model, robot().description.urdfPath, robot().description.footFrames,
                 makeFlat(), config);
  world.setExternalBaseForce(Eigen::Vector3d(50.0, 0.0, 0.0));
  EXPECT_EQ(world.externalBaseForce().x(), 50.0);
  world.setExternalBaseForce(Eigen::Vector3d::Zero());
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(robot().model.nq());
  q0[2] = 3.0;
  q0.tail(12) = robot().description.nominalJointAngles;
  world.reset(q0, Eigen::VectorXd::Zero(robot().model.nv()));
  for (int i = 0; i < 40; ++i) {
    world.step(Eigen::VectorXd::Zero(12));
  }
  const Eigen::Vector3d com = totalCentreOfMass(world.observation().q, 0.0);
  const Eigen::Vector3d com0 = totalCentreOfMass(q0, 0.0);
  EXPECT_NEAR(com.x(), com0.x(), 1e-9);
  EXPECT_NEAR(com.y(), com0.y(), 1e-9);
}

TEST(SimDisturbances, BadPushOrPayloadIsRejected) {
  SimConfig config;
  SimWorld world(robot().model, robot().description.urdfPath, robot().description.footFrames,
                 makeFlat(), config);
  EXPECT_THROW(world.setExternalBaseForce(Eigen::Vector3d(NAN, 0.0, 0.0)), std::invalid_argument);
  EXPECT_THROW(world.setBasePayload(-1.0), std::invalid_argument);
  EXPECT_THROW(world.setBasePayload(INFINITY), std::invalid_argument);
  EXPECT_EQ(world.basePayload(), 0.0);
  world.setBasePayload(3.0);
  world.setBasePayload(1.0);  // replaces, does not add
  EXPECT_EQ(world.basePayload(), 1.0);
}

}  // namespace
