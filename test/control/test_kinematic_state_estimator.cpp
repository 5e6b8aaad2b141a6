// Kinematics + IMU Kalman filter on recorded simulator data (squatting stance with a moving
// joint PD target) against the simulator's ground-truth base position and velocity. The contact
// settle time and the velocity gate are checked with measurement faults injected into the same
// recording (a touchdown that still slides, a slipping stance foot): the reference stays the
// simulator's base velocity, and each fault is shown to corrupt the estimate without its guard.
// (The closed-loop check on a walk is test_locomotion_controller_estimator_walk.)

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "perceptive_mpc/control/kinematic_state_estimator.h"
#include "pmpc_sim/anymal_sim.h"
#include "pmpc_sim/stand_controller.h"
#include "pmpc_sim/terrain_generators.h"

namespace pmpc::control {
namespace {

struct Recording {
  sim::RobotSetup robot = sim::loadRobotSetup();
  sim::SimConfig config;
  std::vector<sim::Observation> ticks;
};

/// 2.5 s of squatting on four feet (knees and hips follow a 1 Hz sine), recorded once.
const Recording& squatRecording() {
  static const Recording recording = [] {
    Recording r;
    auto world = sim::makeSimWorld(r.robot, sim::makeFlat(), r.config);
    const double weight = r.robot.model.totalMass() * 9.81;
    sim::touchdownConfiguration(*world, r.robot, Eigen::Vector2d::Zero(),
                                0.25 * weight / r.config.ground.kp);
    const Eigen::VectorXd nominal = r.robot.description.nominalJointAngles;
    for (int tick = 0; tick < 1000; ++tick) {
      const double t = tick * r.config.controlPeriod;
      Eigen::VectorXd target = nominal;
      for (int leg = 0; leg < 4; ++leg) {
        const double sign = nominal[3 * leg + 1] > 0.0 ? 1.0 : -1.0;
        target[3 * leg + 1] += sign * 0.15 * std::sin(2.0 * M_PI * t);
        target[3 * leg + 2] -= sign * 0.3 * std::sin(2.0 * M_PI * t);
      }
      const sim::StandController stand(target, 300.0, 10.0);
      r.ticks.push_back(world->step(stand.torques(world->observation())));
    }
    return r;
  }();
  return recording;
}

struct EstimateErrors {
  double velocityRms = 0.0, velocityMax = 0.0, velocityTruthRms = 0.0, positionMax = 0.0;
  long rejected = 0;
};

/// Runs the estimator over the recording; `fault(tick, contacts, jointVelocities)` may change
/// the measured contact flags and joint velocities of a tick before the estimator sees them.
EstimateErrors runEstimator(
    const KinematicEstimatorSettings& settings,
    const std::function<void(int, std::array<bool, 4>&, Eigen::VectorXd&)>& fault = {}) {
  const Recording& r = squatRecording();
  KinematicStateEstimator estimator(r.robot.model, r.robot.description.footFrames, settings);
  const sim::Observation& first = r.ticks.front();
  estimator.reset(first.basePosition, first.baseLinearVelocity, first.baseRotation,
                  first.jointPositions);
  EstimateErrors e;
  double velocitySquared = 0.0, truthSquared = 0.0;
  int samples = 0;
  for (std::size_t k = 1; k < r.ticks.size(); ++k) {
    const sim::Observation& obs = r.ticks[k];
    std::array<bool, 4> contacts{{obs.feet[0].inContact, obs.feet[1].inContact,
                                  obs.feet[2].inContact, obs.feet[3].inContact}};
    Eigen::VectorXd jointVelocities = obs.jointVelocities;
    if (fault) {
      fault(static_cast<int>(k), contacts, jointVelocities);
    }
    estimator.update(obs.baseRotation, obs.imuAngularVelocity, obs.imuSpecificForce,
                     obs.jointPositions, jointVelocities, contacts, r.config.controlPeriod);
    const double velocityError = (estimator.baseVelocity() - obs.baseLinearVelocity).norm();
    e.positionMax = std::max(e.positionMax, (estimator.basePosition() - obs.basePosition).norm());
    e.velocityMax = std::max(e.velocityMax, velocityError);
    velocitySquared += velocityError * velocityError;
    truthSquared += obs.baseLinearVelocity.squaredNorm();
    ++samples;
  }
  e.velocityRms = std::sqrt(velocitySquared / samples);
  e.velocityTruthRms = std::sqrt(truthSquared / samples);
  e.rejected = estimator.rejectedVelocities();
  return e;
}

TEST(KinematicStateEstimator, TracksGroundTruthOnRecordedSimulatorData) {
  const EstimateErrors e = runEstimator(KinematicEstimatorSettings{});
  std::printf("velocity rms error %.4f m/s (truth rms %.4f), max %.4f, max position error %.4f m\n",
              e.velocityRms, e.velocityTruthRms, e.velocityMax, e.positionMax);
  EXPECT_GT(e.velocityTruthRms, 0.05);  // the base does move
  EXPECT_LT(e.velocityRms, 0.2 * e.velocityTruthRms);
  EXPECT_LT(e.positionMax, 0.01);
  EXPECT_EQ(e.rejected, 0);  // nothing slips here: the gate must not drop good feet
}

// LF lifts its flag for 0.1 s and "touches down" at tick 500 still sliding: for the first
// 7.5 ms its measured knee rate carries an extra 3 rad/s (~1 m/s of foot velocity, as the
// sliding touchdowns of a trot). The settle time keeps that foot out until it has stopped.
TEST(KinematicStateEstimator, TouchdownIsTrustedOnlyAfterTheSettleTime) {
  auto slidingTouchdown = [](int tick, std::array<bool, 4>& contacts, Eigen::VectorXd& qd) {
    if (tick >= 460 && tick < 500) {
      contacts[0] = false;
    }
    if (tick >= 500 && tick < 503) {
      qd[2] += 3.0;
    }
  };
  KinematicEstimatorSettings guarded;
  guarded.velocityGate = 0.0;  // the settle time alone
  KinematicEstimatorSettings unguarded = guarded;
  unguarded.contactSettleTime = 0.0;
  const EstimateErrors with = runEstimator(guarded, slidingTouchdown);
  const EstimateErrors without = runEstimator(unguarded, slidingTouchdown);
  std::printf("sliding touchdown: max velocity error %.4f m/s with the settle time, %.4f without\n",
              with.velocityMax, without.velocityMax);
  EXPECT_GT(without.velocityMax, 0.1);  // the fault does corrupt an unguarded estimate
  EXPECT_LT(with.velocityMax, 0.03);
}

// RH slips during its stance (ticks 600..619, 50 ms): its measured HFE rate carries an extra
// 2 rad/s. The chi-square gate drops that foot's velocity rows while it slips.
TEST(KinematicStateEstimator, SlippingStanceFootFailsTheVelocityGate) {
  auto slip = [](int tick, std::array<bool, 4>&, Eigen::VectorXd& qd) {
    if (tick >= 600 && tick < 620) {
      qd[10] += 2.0;
    }
  };
  KinematicEstimatorSettings gated;
  KinematicEstimatorSettings ungated = gated;
  ungated.velocityGate = 0.0;
  const EstimateErrors with = runEstimator(gated, slip);
  const EstimateErrors without = runEstimator(ungated, slip);
  std::printf("slipping foot: max velocity error %.4f m/s gated (%ld rejected), %.4f ungated\n",
              with.velocityMax, with.rejected, without.velocityMax);
  EXPECT_GT(without.velocityMax, 0.1);
  EXPECT_LT(with.velocityMax, 0.03);
  EXPECT_GE(with.rejected, 15);
}

}  // namespace
}  // namespace pmpc::control
