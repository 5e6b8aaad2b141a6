// The MPC drives the simulated robot: LocomotionController (MPC + loopshaped policy execution +
// contact events + WBC) in lockstep with the ODE simulation on flat hard ground, with the
// ground-truth state and a perfect (flat) terrain. References are the simulator itself (base
// pose, contact forces from ODE's contact joints) and the commanded twist.
// Set PMPC_WALK_LOG=/path.csv to write a per-tick log (time, base pose, contacts planned vs
// measured, forces, torques) for debugging.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "perceptive_mpc/control/locomotion_controller.h"
#include "perceptive_mpc/model/euler_zyx.h"
#include "pmpc_sim/anymal_sim.h"
#include "pmpc_sim/sim_config_loader.h"
#include "pmpc_sim/terrain_generators.h"

namespace pmpc::control {
namespace {

/// Ground-truth measurement from the simulator's exact state (pmpc_model coordinates).
RobotMeasurement groundTruth(const sim::Observation& obs) {
  RobotMeasurement m;
  m.time = obs.time;
  m.basePosition = obs.q.head<3>();
  m.baseRotation = model::rotationFromEulerZyx(obs.q.segment<3>(3));
  m.baseLinearVelocityWorld = m.baseRotation * obs.v.head<3>();
  m.baseAngularVelocityWorld = m.baseRotation * obs.v.segment<3>(3);
  m.jointPositions = obs.q.tail<12>();
  m.jointVelocities = obs.v.tail<12>();
  for (std::size_t i = 0; i < 4; ++i) {
    m.footContacts[i] = obs.feet[i].inContact;
  }
  m.imuAngularVelocity = obs.imuAngularVelocity;
  m.imuSpecificForce = obs.imuSpecificForce;
  return m;
}

struct Phase {
  double duration;  ///< [s]
  std::string gait;
  double speed;  ///< [m/s]
};

struct WalkResult {
  bool fell = false;
  double fellAt = -1.0;
  double startX = 0.0;
  double distanceInLastPhase = 0.0;  ///< x travelled during the last phase [m]
  double maxLateral = 0.0;
  double minBaseHeight = 1e9;
  double maxTilt = 0.0;  ///< max |roll|, |pitch| [rad]
  long mpcFailuresAfterFirstSecond = 0;
  double maxFootForce = 0.0;        ///< simulator, largest |F| of one foot [N]
  double maxTangentialRatio = 0.0;  ///< |F_t| / F_z of feet in contact with F_z > 20 N
  double meanTotalVerticalForce = 0.0;
  long swingTicks = 0;  ///< foot-ticks the plan had a foot in swing
  long swingFootInContactTicks = 0;
  ControllerStatistics stats;
  double simulatedSeconds = 0.0;
};

WalkResult walk(const std::vector<Phase>& phases, const std::string& logPath) {
  const sim::RobotSetup robot = sim::loadRobotSetup();
  sim::SimSettings simSettings = sim::loadSimSettings();
  simSettings.sim.depthSensors.clear();  // perfect terrain: no perception in the loop
  auto world = sim::makeSimWorld(robot, sim::makeFlat(), simSettings.sim);
  const double weight = robot.model.totalMass() * 9.81;
  sim::touchdownConfiguration(*world, robot, Eigen::Vector2d::Zero(),
                              0.25 * weight / simSettings.sim.ground.kp);

  LocomotionControllerSettings settings = loadLocomotionControllerSettings();
  settings.controlPeriod = simSettings.sim.controlPeriod;
  LocomotionController controller(settings);
  controller.reset(groundTruth(world->observation()));

  std::ofstream log;
  if (!logPath.empty()) {
    log.open(logPath);
    log << "t,x,y,z,yaw,pitch,roll,vx,vy,vz,plan_LF,plan_RF,plan_LH,plan_RH,meas_LF,meas_RF,"
           "meas_LH,meas_RH,fz_LF,fz_RF,fz_LH,fz_RH,ref_fz_LF,ref_fz_RF,ref_fz_LH,ref_fz_RH,"
           "mode,max_torque,mpc_failures\n";
  }
  WalkResult result;
  result.startX = world->observation().q[0];
  double phaseStart = 0.0;
  double lastPhaseStartX = result.startX;
  double totalVerticalForce = 0.0;
  long forceSamples = 0;
  long failuresAtOneSecond = -1;
  const int ticksPerSecond = static_cast<int>(std::lround(1.0 / settings.controlPeriod));
  for (std::size_t p = 0; p < phases.size(); ++p) {
    const Phase& phase = phases[p];
    controller.setGait(phase.gait);
    controller.setCommand({phase.speed, 0.0, 0.0});
    if (p + 1 == phases.size()) {
      lastPhaseStartX = world->observation().q[0];
    }
    const int ticks = static_cast<int>(std::lround(phase.duration / settings.controlPeriod));
    for (int k = 0; k < ticks; ++k) {
      const sim::Observation& obs = world->observation();
      const RobotMeasurement m = groundTruth(obs);
      if (controller.mpcDue(m.time)) {
        controller.mpcUpdate(m);
      }
      const Vector12d torques = controller.tick(m);
      const Eigen::VectorXd tau = torques;
      const sim::Observation& next = world->step(tau);
      const double t = next.time;
      if (failuresAtOneSecond < 0 && t >= 1.0) {
        failuresAtOneSecond = controller.statistics().mpcFailures;
      }
      const double z = next.q[2];
      const double pitch = next.q[4], roll = next.q[5];
      result.minBaseHeight = std::min(result.minBaseHeight, z);
      result.maxTilt = std::max({result.maxTilt, std::abs(roll), std::abs(pitch)});
      result.maxLateral = std::max(result.maxLateral, std::abs(next.q[1]));
      if (!result.fell && (z < 0.3 || std::abs(roll) > M_PI / 3 || std::abs(pitch) > M_PI / 3)) {
        result.fell = true;
        result.fellAt = t;
      }
      const std::array<bool, 4> planned = controller.plannedContacts(m.time);
      double totalFz = 0.0;
      for (std::size_t i = 0; i < 4; ++i) {
        const Eigen::Vector3d& f = next.feet[i].force;
        totalFz += f.z();
        result.maxFootForce = std::max(result.maxFootForce, f.norm());
        if (next.feet[i].inContact && f.z() > 20.0) {
          result.maxTangentialRatio =
              std::max(result.maxTangentialRatio, f.head<2>().norm() / f.z());
        }
        if (!planned[i] && t > 0.5) {
          ++result.swingTicks;
          result.swingFootInContactTicks += next.feet[i].inContact ? 1 : 0;
        }
      }
      totalVerticalForce += totalFz;
      ++forceSamples;
      if (log.is_open()) {
        const ControllerStatistics& s = controller.statistics();
        const wbc::WbcReference& ref = controller.lastReference();
        log << t << ',' << next.q[0] << ',' << next.q[1] << ',' << z << ',' << next.q[3] << ','
            << pitch << ',' << roll << ',' << next.baseLinearVelocity.x() << ','
            << next.baseLinearVelocity.y() << ',' << next.baseLinearVelocity.z();
        for (std::size_t i = 0; i < 4; ++i)
          log << ',' << planned[i];
        for (std::size_t i = 0; i < 4; ++i)
          log << ',' << next.feet[i].inContact;
        for (std::size_t i = 0; i < 4; ++i)
          log << ',' << next.feet[i].force.z();
        for (int i = 0; i < 4; ++i)
          log << ',' << ref.contactForces[3 * i + 2];
        log << ',' << toString(s.lastTickMode) << ',' << torques.cwiseAbs().maxCoeff() << ','
            << s.mpcFailures << '\n';
      }
      if ((k + 1) % ticksPerSecond == 0) {
        std::printf("t %.2f x %.3f z %.3f roll %.3f pitch %.3f mpc failures %ld (%s)\n", t,
                    next.q[0], z, roll, pitch, controller.statistics().mpcFailures,
                    controller.statistics().lastMpcMessage.c_str());
      }
      if (result.fell) {
        break;
      }
    }
    phaseStart += phase.duration;
    if (result.fell) {
      break;
    }
  }
  result.stats = controller.statistics();
  result.distanceInLastPhase = world->observation().q[0] - lastPhaseStartX;
  result.meanTotalVerticalForce = totalVerticalForce / std::max<long>(1, forceSamples);
  result.mpcFailuresAfterFirstSecond =
      result.stats.mpcFailures - std::max<long>(0, failuresAtOneSecond);
  result.simulatedSeconds = world->observation().time;
  (void)phaseStart;
  (void)weight;
  return result;
}

std::string logPath(const std::string& name) {
  const char* base = std::getenv("PMPC_WALK_LOG");
  return base ? std::string(base) + "_" + name + ".csv" : std::string();
}

void printResult(const char* name, const WalkResult& r) {
  const ControllerStatistics& s = r.stats;
  std::printf(
      "%s: fell %d (at %.2f s), last-phase distance %.3f m, max lateral %.3f m, min z %.3f m, "
      "max tilt %.3f rad, mean sum Fz %.1f N, max |F| %.1f N, max |Ft|/Fz %.2f, swing feet in "
      "contact %ld/%ld\n  mpc updates %ld failures %ld (after 1 s: %ld), policy ticks %ld, hold "
      "%ld/%ld, wbc failures %ld, regain %ld early %ld ignored %ld\n  mpc total %.2f/%.2f ms, "
      "tick %.3f/%.3f ms, wbc %.3f/%.3f ms (median/p99)\n",
      name, r.fell, r.fellAt, r.distanceInLastPhase, r.maxLateral, r.minBaseHeight, r.maxTilt,
      r.meanTotalVerticalForce, r.maxFootForce, r.maxTangentialRatio, r.swingFootInContactTicks,
      r.swingTicks, s.mpcUpdates, s.mpcFailures, r.mpcFailuresAfterFirstSecond, s.policyTicks,
      s.noPolicyTicks, s.stalePolicyTicks, s.wbcFailures, s.regainContactTicks, s.earlyContactTicks,
      s.ignoredContactTicks, s.mpcTotal.medianMs, s.mpcTotal.p99Ms, s.tick.medianMs, s.tick.p99Ms,
      s.wbc.medianMs, s.wbc.p99Ms);
}

TEST(LocomotionControllerWalk, StandsWithTheMpc) {
  const WalkResult r = walk({{1.0, "stance", 0.0}}, logPath("stand"));
  printResult("stand", r);
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.stats.mpcFailures, 0);
  EXPECT_LT(r.maxLateral, 0.02);
  EXPECT_GT(r.minBaseHeight, 0.5);
}

}  // namespace
}  // namespace pmpc::control
