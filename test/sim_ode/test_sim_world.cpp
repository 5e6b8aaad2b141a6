// The ODE world of ANYmal C against pmpc_model: joint conventions, free fall, forward dynamics
// (M^-1 (tau - h) with Richardson extrapolation), standing on every ground preset, sensors and
// bad input.
#include <gtest/gtest.h>

#include <cmath>

#include <iostream>
#include "perceptive_mpc/model/data.h"
#include "perceptive_mpc/model/dynamics.h"
#include "perceptive_mpc/model/euler_zyx.h"
#include "perceptive_mpc/model/kinematics.h"
#include "pmpc_sim/anymal_sim.h"
#include "pmpc_sim/random.h"
#include "pmpc_sim/stand_controller.h"
#include "pmpc_sim/terrain_generators.h"

namespace {

using namespace pmpc::sim;
namespace model = pmpc::model;

const RobotSetup& robot() {
  static const RobotSetup setup = loadRobotSetup();
  return setup;
}

/// A random configuration in the air: base 2 m up, tilted, joints inside their limits.
Eigen::VectorXd randomConfiguration(Rng& rng) {
  const model::Model& m = robot().model;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nq());
  q.head<3>() = Eigen::Vector3d(rng.symmetric(1.0), rng.symmetric(1.0), 2.0);
  q.segment<3>(3) = Eigen::Vector3d(rng.symmetric(3.0), rng.symmetric(0.6), rng.symmetric(0.6));
  for (int j = 0; j < m.numJoints(); ++j) {
    const auto& limits = m.jointLimits[static_cast<std::size_t>(j)];
    const double low = std::max(limits.lower, -2.5);
    const double high = std::min(limits.upper, 2.5);
    q[6 + j] = rng.uniform(low, high);
  }
  return q;
}

Eigen::VectorXd randomVelocity(Rng& rng, double scale) {
  Eigen::VectorXd v(robot().model.nv());
  for (int i = 0; i < v.size(); ++i) {
    v[i] = rng.symmetric(scale);
  }
  return v;
}

TEST(SimWorld, BuildsTheMergedBodiesWithFeetAndCollisionShapes) {
  SimWorld world(robot().model, robot().description.urdfPath, robot().description.footFrames,
                 makeFlat(), SimConfig{});
  const auto shapes = world.collisionShapeCount();
  ASSERT_EQ(shapes.size(), 13U);
  EXPECT_GE(shapes[0], 5);  // base box + 4 cylinders (+ faces)
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_GE(shapes[static_cast<std::size_t>(3 + 3 * leg)], 3)
        << "shank + foot shapes, leg " << leg;
  }
  EXPECT_NEAR(robot().model.totalMass(), 52.135, 1e-3);
}

TEST(SimWorld, HingeAnglesEqualModelJointAnglesAndFeetMatchKinematics) {
  SimWorld world(robot().model, robot().description.urdfPath, robot().description.footFrames,
                 makeFlat(), SimConfig{});
  const model::Model& m = robot().model;
  model::Data data(m);
  Rng rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(rng);
    world.reset(q, randomVelocity(rng, 0.3));
    EXPECT_LT((world.rawHingeAngles() - q.tail(12)).cwiseAbs().maxCoeff(), 1e-9);
    // Let ODE move the robot with random torques, then compare its feet with the model's
    // kinematics at the joint angles ODE reports.
    const Eigen::VectorXd tau = 5.0 * randomVelocity(rng, 1.0).tail(12);
    for (int i = 0; i < 10; ++i) {
      world.step(tau);
    }
    const Observation& obs = world.observation();
    model::forwardKinematics(m, data, obs.q);
    for (int foot = 0; foot < 4; ++foot) {
      const int frame =
          m.frameIndex(robot().description.footFrames[static_cast<std::size_t>(foot)]);
      const Eigen::Vector3d expected = model::framePlacement(m, data, frame).translation;
      EXPECT_LT((obs.feet[static_cast<std::size_t>(foot)].position - expected).norm(), 1e-4)
          << "trial " << trial << " foot " << foot;
    }
    // Joint rates: positive child rotation about the axis gives a positive rate (finite
    // difference of the unwrapped angles over one more step).
    const Eigen::VectorXd before = obs.q.tail(12);
    const Eigen::VectorXd rate = obs.v.tail(12);
    world.step(tau);
    const Eigen::VectorXd fd = (world.observation().q.tail(12) - before) / 0.0025;
    EXPECT_LT((fd - 0.5 * (rate + world.observation().v.tail(12))).cwiseAbs().maxCoeff(),
              0.05 * (1.0 + rate.cwiseAbs().maxCoeff()));
  }
}

TEST(SimWorld, FreeFallCentreOfMassFollowsGravity) {
  SimConfig config;
  SimWorld world(robot().model, robot().description.urdfPath, robot().description.footFrames,
                 makeFlat(), config);
  const model::Model& m = robot().model;
  model::Data data(m);
  Rng rng(2);
  const Eigen::VectorXd q0 = randomConfiguration(rng);
  world.reset(q0, Eigen::VectorXd::Zero(m.nv()));
  model::forwardKinematics(m, data, q0);
  const Eigen::Vector3d com0 = model::centerOfMass(m, data);
  const double h = config.physicsDt();
  const int steps = 120;  // 0.3 s: still in the air from 2 m
  for (int i = 0; i < steps; ++i) {
    world.step(Eigen::VectorXd::Zero(12));
  }
  model::forwardKinematics(m, data, world.observation().q);
  const Eigen::Vector3d com = model::centerOfMass(m, data);
  const double t = world.time();
  const int n = steps * config.substeps;
  // Semi-implicit Euler: z_n = z_0 - g h^2 n (n + 1) / 2, within g h t / 2 of g t^2 / 2.
  EXPECT_NEAR(com.z() - com0.z(), -9.81 * h * h * n * (n + 1) / 2.0, 1e-6);
  EXPECT_NEAR(com.z() - com0.z(), -0.5 * 9.81 * t * t, 0.5 * 9.81 * h * t + 1e-6);
  EXPECT_NEAR(com.x(), com0.x(), 1e-6);
  EXPECT_NEAR(com.y(), com0.y(), 1e-6);
}

/// Reference solution of the model's equations of motion v_dot = M^-1 (tau - h(q, v)): classical
/// RK4 on (base position, base rotation matrix, joint angles, v) with a small step.
struct ReferenceState {
  Eigen::Vector3d position;
  Eigen::Matrix3d rotation;
  Eigen::VectorXd joints;
  Eigen::VectorXd v;

  ReferenceState plus(double h, const ReferenceState& d) const {
    return {position + h * d.position, rotation + h * d.rotation, joints + h * d.joints,
            v + h * d.v};
  }
};

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return m;
}

ReferenceState modelDerivative(const ReferenceState& s, const Eigen::VectorXd& tau,
                               model::Data& data) {
  const model::Model& m = robot().model;
  Eigen::VectorXd q(m.nq());
  q << s.position, model::eulerZyxFromRotation(s.rotation), s.joints;
  Eigen::VectorXd force = Eigen::VectorXd::Zero(m.nv());
  force.tail(12) = tau;
  const Eigen::MatrixXd mass = model::crba(m, data, q);
  const Eigen::VectorXd bias = model::nonlinearEffects(m, data, q, s.v);
  // Base twist in the base frame: p_dot = R v_linear, R_dot = R [omega]x.
  return {s.rotation * s.v.head<3>(), s.rotation * skew(s.v.segment<3>(3)), s.v.tail(12),
          mass.ldlt().solve(force - bias)};
}

ReferenceState integrateModel(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                              const Eigen::VectorXd& tau, double duration, int steps) {
  model::Data data(robot().model);
  ReferenceState s{q.head<3>(), model::rotationFromEulerZyx(q.segment<3>(3)), q.tail(12), v};
  const double h = duration / steps;
  for (int i = 0; i < steps; ++i) {
    const ReferenceState k1 = modelDerivative(s, tau, data);
    const ReferenceState k2 = modelDerivative(s.plus(0.5 * h, k1), tau, data);
    const ReferenceState k3 = modelDerivative(s.plus(0.5 * h, k2), tau, data);
    const ReferenceState k4 = modelDerivative(s.plus(h, k3), tau, data);
    s = s.plus(h / 6.0, k1).plus(h / 3.0, k2).plus(h / 3.0, k3).plus(h / 6.0, k4);
  }
  return s;
}

TEST(SimWorld, AccelerationsMatchModelForwardDynamics) {
  // ODE enforces joints at velocity level, so its very first step lacks the centripetal
  // constraint impulse (it arrives one step later through the joint error correction); the
  // acceleration is therefore compared as the mean over 10 ms, v(T) - v(0) = integral of
  // M^-1 (tau - h), with ODE at two step sizes extrapolated (Richardson) against RK4 of the model.
  SimWorld world(robot().model, robot().description.urdfPath, robot().description.footFrames,
                 makeFlat(), SimConfig{});
  Rng rng(5);
  const double duration = 0.01;
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(rng);
    const Eigen::VectorXd v = randomVelocity(rng, 1.5);
    const Eigen::VectorXd tau = 30.0 * randomVelocity(rng, 1.0).tail(12);
    auto odeMeanAcceleration = [&](double h) {
      world.reset(q, v);
      for (int i = 0; i < static_cast<int>(std::lround(duration / h)); ++i) {
        world.stepPhysics(tau, h);
      }
      return Eigen::VectorXd((world.observation().v - v) / duration);
    };
    const Eigen::VectorXd coarse = odeMeanAcceleration(4e-5);
    const Eigen::VectorXd fine = odeMeanAcceleration(2e-5);
    const Eigen::VectorXd richardson = 2.0 * fine - coarse;  // first-order error removed
    const ReferenceState reference = integrateModel(q, v, tau, duration, 100);
    const Eigen::VectorXd expected = (reference.v - v) / duration;
    EXPECT_LT((richardson - expected).norm(), 1e-3 * expected.norm())
        << "trial " << trial << "\node:   " << richardson.transpose()
        << "\nmodel: " << expected.transpose();
    // The instantaneous M^-1 (tau - h) at t = 0 differs from this mean: the check has teeth.
    model::Data data(robot().model);
    const ReferenceState start{q.head<3>(), model::rotationFromEulerZyx(q.segment<3>(3)),
                               q.tail(12), v};
    EXPECT_GT((modelDerivative(start, tau, data).v - expected).norm(), 1e-3 * expected.norm());
  }
}

/// Stands with joint PD on `preset` for `duration` and returns the final observation.
Observation standOn(const std::string& preset, double duration, int substeps) {
  SimConfig config;
  config.ground = groundPreset(preset);
  config.substeps = substeps;
  SimWorld world(robot().model, robot().description.urdfPath, robot().description.footFrames,
                 makeFlat(), config);
  const double weight = robot().model.totalMass() * 9.81;
  touchdownConfiguration(world, robot(), Eigen::Vector2d::Zero(), 0.25 * weight / config.ground.kp);
  const StandController stand(robot().description.nominalJointAngles, 300.0, 10.0);
  for (int i = 0; i < static_cast<int>(duration / config.controlPeriod); ++i) {
    world.step(stand.torques(world.observation()));
  }
  return world.observation();
}

TEST(SimWorld, StandsOnEveryPresetWithWeightOverStiffnessSink) {
  const double weight = robot().model.totalMass() * 9.81;
  for (const std::string& preset : groundPresetNames()) {
    const double kp = groundPreset(preset).kp;
    const Observation obs = standOn(preset, preset == "soft" ? 3.0 : 1.5, SimConfig{}.substeps);
    double totalFz = 0.0;
    for (int foot = 0; foot < 4; ++foot) {
      const FootContact& contact = obs.feet[static_cast<std::size_t>(foot)];
      ASSERT_TRUE(contact.inContact) << preset << " foot " << foot;
      totalFz += contact.force.z();
      EXPECT_NEAR(contact.sinkDepth, 0.25 * weight / kp, 0.25 * 0.25 * weight / kp)
          << preset << " foot " << foot;
      // Each foot's own spring: F = kp * depth.
      EXPECT_NEAR(contact.force.z(), kp * contact.sinkDepth, 0.02 * contact.force.z())
          << preset << " foot " << foot;
    }
    EXPECT_NEAR(totalFz, weight, 0.01 * weight) << preset;
    EXPECT_GT(obs.basePosition.z(), 0.4) << preset;
  }
}

TEST(SimWorld, DepthSensorOnTheRobotDropsSelfHits) {
  SimConfig config;
  DepthSensorConfig dome;
  dome.name = "dome";
  dome.pattern = "dome";
  dome.horizontalRays = 36;
  dome.verticalRays = 10;
  dome.minElevation = -1.5;
  dome.maxElevation = -0.2;
  dome.minRange = 0.0;
  dome.rate = 20.0;
  config.depthSensors = {dome};
  SimWorld world(robot().model, robot().description.urdfPath, robot().description.footFrames,
                 makeFlat(), config);
  touchdownConfiguration(world, robot(), Eigen::Vector2d::Zero(), 1e-4);
  const Observation& first = world.observation();
  ASSERT_EQ(first.depthClouds.size(), 1U);  // a scan at t = 0
  const PointCloud& cloud = first.depthClouds[0];
  int selfHits = 0;
  const DepthSensor sensor(dome);
  for (const auto& d : sensor.directions()) {
    selfHits += world.rayCaster()
                    .cast(cloud.sensorInWorld.translation(), cloud.sensorInWorld.linear() * d,
                          dome.maxRange)
                    .hitRobot;
  }
  EXPECT_GT(selfHits, 0);  // the legs are in view...
  EXPECT_EQ(cloud.points.size() + static_cast<std::size_t>(selfHits), sensor.directions().size());
  for (const auto& point : cloud.points) {  // ...but only ground points are returned
    EXPECT_NEAR((cloud.sensorInWorld * point).z(), 0.0, 1e-3);
  }
  // 20 Hz at 400 Hz: the next scan comes 20 ticks later.
  const StandController stand(robot().description.nominalJointAngles, 300.0, 10.0);
  int scans = 0;
  for (int i = 0; i < 40; ++i) {
    scans += static_cast<int>(world.step(stand.torques(world.observation())).depthClouds.size());
  }
  EXPECT_EQ(scans, 2);
}

TEST(SimWorld, TorquesAreSaturatedAndNonFiniteTorquesNeverReachOde) {
  SimWorld world(robot().model, robot().description.urdfPath, robot().description.footFrames,
                 makeFlat(), SimConfig{});
  Rng rng(3);
  const Eigen::VectorXd q = randomConfiguration(rng);
  world.reset(q, Eigen::VectorXd::Zero(18));
  Eigen::VectorXd tau = Eigen::VectorXd::Constant(12, 1000.0);
  tau[4] = -1000.0;
  const Observation& obs = world.step(tau);
  EXPECT_DOUBLE_EQ(obs.jointTorques[0], 80.0);
  EXPECT_DOUBLE_EQ(obs.jointTorques[4], -80.0);
  const Eigen::VectorXd before = obs.q;
  const double time = world.time();
  tau.setZero();
  tau[7] = std::nan("");
  try {
    world.step(tau);
    ADD_FAILURE() << "NaN torque accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("LH_HFE"), std::string::npos) << error.what();
  }
  EXPECT_EQ(world.time(), time);
  EXPECT_EQ(world.observation().q, before);
  EXPECT_THROW(world.step(Eigen::VectorXd::Zero(11)), std::invalid_argument);
  EXPECT_THROW(world.step(Eigen::VectorXd::Constant(12, INFINITY)), std::invalid_argument);
}

TEST(SimWorld, SameSeedSameRunWithNoise) {
  SimConfig config;
  config.noise.jointPosition = 1e-3;
  config.noise.gyroscope = 1e-2;
  config.seed = 42;
  auto run = [&config] {
    SimWorld world(robot().model, robot().description.urdfPath, robot().description.footFrames,
                   makeTerrain("stepping_stones", 1), config);
    touchdownConfiguration(world, robot(), Eigen::Vector2d::Zero(), 1e-4);
    const StandController stand(robot().description.nominalJointAngles, 300.0, 10.0);
    for (int i = 0; i < 100; ++i) {
      world.step(stand.torques(world.observation()));
    }
    return world.observation();
  };
  const Observation a = run();
  const Observation b = run();
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.jointPositions, b.jointPositions);
  EXPECT_EQ(a.imuAngularVelocity, b.imuAngularVelocity);
  EXPECT_NE(a.jointPositions, a.q.tail(12));  // noise is there
}

TEST(SimWorld, BadConfigurationIsRejected) {
  SimConfig config;
  config.ground.kp = -1.0;
  EXPECT_THROW(SimWorld(robot().model, robot().description.urdfPath, robot().description.footFrames,
                        makeFlat(), config),
               std::invalid_argument);
  EXPECT_THROW(SimWorld(robot().model, "/nonexistent.urdf", robot().description.footFrames,
                        makeFlat(), SimConfig{}),
               std::runtime_error);
}

}  // namespace
