// The MPC drives the simulated robot: LocomotionController (MPC + loopshaped policy execution +
// contact events + WBC) in lockstep with the ODE simulation on flat hard ground, with the
// ground-truth state and a perfect (flat) terrain. References are the simulator itself (base
// pose, contact forces from ODE's contact joints) and the commanded twist.
// Set PMPC_WALK_LOG=/path.csv to write a per-tick log (time, base pose, contacts planned vs
// measured, forces, torques) for debugging.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "closed_loop_fixture.h"
#include "perceptive_mpc/locomotion/terrain_from_height_field.h"
#include "perceptive_mpc/pmpc_paths.h"
#include "pmpc_perception/perception_params.h"

namespace pmpc::control {
namespace {

using testing::groundTruth;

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
  double maxFootForce = 0.0;  ///< simulator, largest |F| of one foot [N]
  /// Stance samples: planned and measured contact with F_z > 50 N, after the first 0.5 s.
  long stanceSamples = 0;
  long outsideFrictionCone = 0;         ///< of those, |F_t| > 0.7 F_z (the simulation's mu)
  double meanVerticalForceError = 0.0;  ///< |F_z sim - F_z WBC reference| over them [N]
  double meanTotalVerticalForce = 0.0;
  long swingTicks = 0;  ///< foot-ticks the plan had a foot in swing
  long swingFootInContactTicks = 0;
  ControllerStatistics stats;
  double simulatedSeconds = 0.0;
};

WalkResult walk(const std::vector<Phase>& phases, const std::string& logPath,
                const std::string& ground = "hard", StateSource source = StateSource::kGroundTruth,
                bool terrainModel = false) {
  testing::StandingWorld setup = testing::makeStandingWorld(ground);
  setup.controllerSettings.stateSource = source;
  sim::SimWorld* world = setup.world.get();
  const LocomotionControllerSettings& settings = setup.controllerSettings;
  LocomotionController controller(settings);
  if (terrainModel) {  // the flat ground as a segmented terrain model with SDF (perfect terrain)
    const auto params = perception::loadPerceptionParams(std::string(paths::kSourceDir) +
                                                         "/config/perception.yaml");
    controller.setTerrain(locomotion::terrainFromHeightField(
        [](double, double) { return 0.0; }, Eigen::Vector4d(-2.0, -2.0, 6.0, 2.0), 0.04, params));
  }
  controller.reset(groundTruth(world->observation()));

  std::ofstream log;
  if (!logPath.empty()) {
    log.open(logPath);
    log << "t,x,y,z,yaw,pitch,roll,vx,vy,vz,plan_LF,plan_RF,plan_LH,plan_RH,meas_LF,meas_RF,"
           "meas_LH,meas_RH,fz_LF,fz_RF,fz_LH,fz_RH,ref_fz_LF,ref_fz_RF,ref_fz_LH,ref_fz_RH,"
           "mode,max_torque,mpc_failures,ft_LF,ft_RF,ft_LH,ft_RH,plan_x,plan_z,plan_vx_base,"
           "vx_base,footz_LF,footz_RF,footz_LH,footz_RH,reffz_LF,reffz_RF,reffz_LH,reffz_RH,"
           "footx_LF,reffx_LF\n";
  }
  WalkResult result;
  result.startX = world->observation().q[0];
  double lastPhaseStartX = result.startX;
  double totalVerticalForce = 0.0;
  double forceError = 0.0;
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
        if (planned[i] && next.feet[i].inContact && f.z() > 50.0 && t > 0.5) {
          ++result.stanceSamples;
          result.outsideFrictionCone += f.head<2>().norm() > 0.7 * f.z() ? 1 : 0;
          forceError += std::abs(f.z() - controller.lastReference().contactForces[3 * i + 2]);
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
            << s.mpcFailures;
        for (std::size_t i = 0; i < 4; ++i)
          log << ',' << next.feet[i].force.head<2>().norm();
        const locomotion::Vector24d& planned24 = controller.lastPlannedState();
        log << ',' << planned24[3] << ',' << planned24[5] << ',' << planned24[9] << ',' << obs.v[0];
        const PlanSnapshot plan = controller.latestPlan();
        for (std::size_t i = 0; i < 4; ++i)
          log << ',' << next.feet[i].position.z();
        for (int i = 0; i < 4; ++i)
          log << ',' << (plan.feet ? plan.feet->position(i, t).z() : 0.0);
        log << ',' << next.feet[0].position.x() << ','
            << (plan.feet ? plan.feet->position(0, t).x() : 0.0);
        log << '\n';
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
    if (result.fell) {
      break;
    }
  }
  result.stats = controller.statistics();
  result.distanceInLastPhase = world->observation().q[0] - lastPhaseStartX;
  result.meanTotalVerticalForce = totalVerticalForce / std::max<long>(1, forceSamples);
  result.meanVerticalForceError = forceError / std::max<long>(1, result.stanceSamples);
  result.mpcFailuresAfterFirstSecond =
      result.stats.mpcFailures - std::max<long>(0, failuresAtOneSecond);
  result.simulatedSeconds = world->observation().time;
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
      "max tilt %.3f rad, mean sum Fz %.1f N, max |F| %.1f N, stance |Ft| > 0.7 Fz %ld/%ld, mean "
      "|Fz - Fz_ref| %.1f N, swing feet in contact %ld/%ld\n  mpc updates %ld failures %ld (after "
      "1 s: %ld), policy ticks %ld, hold "
      "%ld/%ld, wbc failures %ld, regain %ld early %ld (MPC told %ld) ignored %ld\n  mpc total "
      "%.2f/%.2f ms, "
      "tick %.3f/%.3f ms, wbc %.3f/%.3f ms (median/p99)\n",
      name, r.fell, r.fellAt, r.distanceInLastPhase, r.maxLateral, r.minBaseHeight, r.maxTilt,
      r.meanTotalVerticalForce, r.maxFootForce, r.outsideFrictionCone, r.stanceSamples,
      r.meanVerticalForceError, r.swingFootInContactTicks, r.swingTicks, s.mpcUpdates,
      s.mpcFailures, r.mpcFailuresAfterFirstSecond, s.policyTicks, s.noPolicyTicks,
      s.stalePolicyTicks, s.wbcFailures, s.regainContactTicks, s.earlyContactTicks,
      s.earlyContactReports, s.ignoredContactTicks, s.mpcTotal.medianMs, s.mpcTotal.p99Ms,
      s.tick.medianMs, s.tick.p99Ms, s.wbc.medianMs, s.wbc.p99Ms);
}

TEST(LocomotionControllerWalk, StandsWithTheMpc) {
  const WalkResult r = walk({{1.0, "stance", 0.0}}, logPath("stand"));
  printResult("stand", r);
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.stats.mpcFailures, 0);
  EXPECT_LT(r.maxLateral, 0.02);
  EXPECT_GT(r.minBaseHeight, 0.5);
}

// Real-time mode: the MPC runs in its own thread as fast as it can, the control loop steps the
// simulation without ever waiting for it. Whatever the interleaving (machine load decides it),
// tick() must keep producing finite torques from the latest policy or the stance hold, and the
// robot must keep standing. (Also the test to run under -fsanitize=thread.)
TEST(LocomotionControllerWalk, RealTimeMpcThreadNeverBlocksTheTick) {
  testing::StandingWorld setup = testing::makeStandingWorld();
  sim::SimWorld* world = setup.world.get();
  LocomotionControllerSettings settings = setup.controllerSettings;
  settings.mpc.threads = 1;
  LocomotionController controller(settings);
  controller.reset(groundTruth(world->observation()));
  std::atomic<bool> stop{false};
  std::atomic<long> published{0};
  std::thread mpcThread([&] {
    while (!stop.load()) {
      published += controller.mpcUpdate() ? 1 : 0;
    }
  });
  bool finite = true;
  double minHeight = 1e9;
  // Until the MPC thread has published a few policies (bounded: 8 s of simulated time).
  for (int k = 0; k < 3200 && (k < 400 || published.load() < 3); ++k) {
    const Vector12d torques = controller.tick(groundTruth(world->observation()));
    finite = finite && torques.allFinite();
    const Eigen::VectorXd tau = torques;
    minHeight = std::min(minHeight, world->step(tau).q[2]);
  }
  stop = true;
  mpcThread.join();
  const ControllerStatistics s = controller.statistics();
  std::printf(
      "real time: %ld ticks (%ld policy, %ld no policy, %ld stale), %ld MPC updates, "
      "min z %.3f m\n",
      s.ticks, s.policyTicks, s.noPolicyTicks, s.stalePolicyTicks, s.mpcUpdates, minHeight);
  EXPECT_TRUE(finite);
  EXPECT_EQ(s.tickExceptions, 0);
  EXPECT_EQ(s.mpcExceptions, 0);
  EXPECT_GE(published.load(), 3);
  // Ticks after the first hand-over saw a policy (executed it, or found it stale because this
  // loop runs faster than real time).
  EXPECT_GT(s.policyTicks + s.stalePolicyTicks, 0);
  EXPECT_GT(minHeight, 0.5);
  EXPECT_EQ(s.ticks, s.policyTicks + s.noPolicyTicks + s.stalePolicyTicks);
}

TEST(LocomotionControllerWalk, TrotsInPlaceThenWalksForward) {
  const double speed = 0.5, walkDuration = 4.0;
  const WalkResult r = walk(
      {{0.5, "stance", 0.0}, {2.0, "trot", 0.0}, {walkDuration, "trot", speed}}, logPath("trot"));
  printResult("trot", r);
  EXPECT_FALSE(r.fell) << "fell at " << r.fellAt << " s";
  EXPECT_GT(r.minBaseHeight, 0.3);
  EXPECT_LT(r.maxTilt, M_PI / 3);
  // The reference accelerates at 1 m/s^2 (0.5 s to full speed): the commanded distance is
  // speed * (duration - 0.25 s).
  const double commanded = speed * (walkDuration - 0.25);
  EXPECT_NEAR(r.distanceInLastPhase, commanded, 0.2 * commanded);
  EXPECT_EQ(r.mpcFailuresAfterFirstSecond, 0);
  EXPECT_EQ(r.stats.wbcFailures, 0);
  EXPECT_EQ(r.stats.stalePolicyTicks, 0);
  // Contact forces (simulator): the weight is carried on average, no foot sees more than
  // 1.5 m g (touchdown impacts included), stance feet stay inside the friction cone (mu 0.7;
  // a few touchdown/lift-off transients excepted) and push what the MPC/WBC asked for.
  const double weight = 52.13 * 9.81;
  EXPECT_NEAR(r.meanTotalVerticalForce, weight, 0.05 * weight);
  EXPECT_LT(r.maxFootForce, 1.5 * weight);
  EXPECT_GT(r.stanceSamples, 1000);
  EXPECT_LT(r.outsideFrictionCone, 0.01 * r.stanceSamples);
  EXPECT_LT(r.meanVerticalForceError, 0.15 * 0.5 * weight);
  // Feet planned in swing are off the ground most of the time.
  EXPECT_LT(r.swingFootInContactTicks, 0.2 * r.swingTicks);
}

// Soft ground (thesis Table 2.1: kp 1e4 N/m, ~13 mm static sink): shorter run, same criteria.
// (It fell at ~2.8 s until the gait schedule kept a trot half cycle too long when an MPC update
// fell on a mode switch, 2dd56f8. The walk on the kinematic state estimator is
// test_locomotion_controller_estimator_walk.)
void expectWalks(const WalkResult& r, double speed, double walkDuration) {
  EXPECT_FALSE(r.fell) << "fell at " << r.fellAt << " s";
  const double commanded = speed * (walkDuration - 0.25);
  EXPECT_NEAR(r.distanceInLastPhase, commanded, 0.2 * commanded);
  EXPECT_EQ(r.mpcFailuresAfterFirstSecond, 0);
  EXPECT_EQ(r.stats.stalePolicyTicks, 0);
}

// The operator's usual command (pmpc scenario flat): from standing straight to 0.5 m/s trot.
TEST(LocomotionControllerWalk, StartsWalkingFromStance) {
  const WalkResult r = walk({{1.0, "stance", 0.0}, {3.0, "trot", 0.5}}, logPath("start"));
  printResult("start", r);
  expectWalks(r, 0.5, 3.0);
}

// Same start on the flat ground given as a terrain model (segmented plane + foothold half-spaces
// (6.21) + torso layer + SDF with the collision term (6.23) as configured), as `pmpc scenario flat
// --perfect-terrain` does. It fell (tilt) at 3.38 s until 2dd56f8: the gait schedule read the
// first mode before an event that it dropped as passed (accumulated 400 Hz clock), so one update
// planned an extra half cycle of stance, the next flipped back and the SQP diverged (negative
// force references, then the fall). The blind start had the same divergence from 3.83 s, just
// after its 3 s of walking. Foothold rows and torso layer were not the cause (bisected before
// the fix: without regions the force references went negative at 3.47 s, without the torso
// layer it fell at 3.22 s); neither was the collision term (4 s walks with and without it).
TEST(LocomotionControllerWalk, StartsWalkingOnATerrainModel) {
  const WalkResult r = walk({{1.0, "stance", 0.0}, {3.0, "trot", 0.5}}, logPath("terrain"), "hard",
                            StateSource::kGroundTruth, true);
  printResult("terrain", r);
  expectWalks(r, 0.5, 3.0);
}

TEST(LocomotionControllerWalk, TrotsOnSoftGround) {
  const WalkResult r =
      walk({{0.5, "stance", 0.0}, {1.0, "trot", 0.0}, {2.5, "trot", 0.5}}, logPath("soft"), "soft");
  printResult("soft", r);
  expectWalks(r, 0.5, 2.5);
}

}  // namespace
}  // namespace pmpc::control
