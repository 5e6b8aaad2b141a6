#include "scenario/scenario_loop.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <optional>
#include <stdexcept>

#include "cli/timing.h"
#include "perceptive_mpc/config/config_node.h"
#include "pmpc_perception/perception_params.h"
#include "pmpc_sim/soft_contact.h"
#include "scenario/perception_loop.h"

namespace pmpc::scenario {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
const char* const kLegs[4] = {"LF", "RF", "LH", "RH"};

/// {median_ms, p99_ms, max_ms, mean_ms, samples} by nearest rank (same statistics as the CLI).
nlohmann::json timingStats(std::vector<double> samples) {
  nlohmann::json json;
  json["samples"] = samples.size();
  if (samples.empty()) {
    json["median_ms"] = 0.0;
    json["p99_ms"] = 0.0;
    json["max_ms"] = 0.0;
    json["mean_ms"] = 0.0;
    return json;
  }
  std::sort(samples.begin(), samples.end());
  const auto rank = [&samples](double q) {
    const auto index = static_cast<std::size_t>(std::ceil(q * static_cast<double>(samples.size())));
    return samples[std::min(samples.size() - 1, index == 0 ? 0 : index - 1)];
  };
  double sum = 0.0;
  for (const double s : samples) {
    sum += s;
  }
  json["median_ms"] = rank(0.5);
  json["p99_ms"] = rank(0.99);
  json["max_ms"] = samples.back();
  json["mean_ms"] = sum / static_cast<double>(samples.size());
  return json;
}

double sum(const std::vector<double>& values) {
  double total = 0.0;
  for (const double v : values) {
    total += v;
  }
  return total;
}

Eigen::Vector2d heading(double yaw) {
  return {std::cos(yaw), std::sin(yaw)};
}

double yawOf(const Eigen::Matrix3d& rotation) {
  return std::atan2(rotation(1, 0), rotation(0, 0));
}

void writeLogHeader(std::ostream& log) {
  log.precision(9);  // mm over km-long runs, us over hours
  log << "time_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,vx_mps,vy_mps,vz_mps,cmd_vx_mps,cmd_gait,"
         "distance_m";
  for (const char* leg : kLegs) {
    log << ",contact_" << leg;
  }
  for (const char* leg : kLegs) {
    log << ",stance_" << leg;
  }
  log << ",knee_penetration_m,push_y_n,steps,missteps,terrain_updates,mpc_ok,plan_x_m,plan_y_m,"
         "plan_z_m,failed_mpc_updates,fallbacks";
  // Per leg: measured FOOT frame, the plan's foot reference now, the foothold of the current or
  // next stance (its touch-down time, region, and how far inside a stone's top face it lies,
  // ground truth), the swing apex.
  for (const char* leg : kLegs) {
    for (const char* column :
         {"foot_x", "foot_y", "foot_z", "ref_x", "ref_y", "ref_z", "hold_x", "hold_y", "hold_z",
          "hold_t", "hold_region", "hold_face_margin", "apex_z"}) {
      log << ',' << column << '_' << leg;
    }
  }
  // The MPC solution's FOOT frames (PlannedFootTarget::optimized), last so older scripts keep
  // their column positions.
  for (const char* leg : kLegs) {
    for (const char* column : {"opt_x", "opt_y", "opt_z"}) {
      log << ',' << column << '_' << leg;
    }
  }
  log << '\n';
}

}  // namespace

ScenarioResult runScenario(const ScenarioSpec& spec, const ControllerFactory& makeController,
                           const LoopSettings& settings) {
  if (!(settings.mpcRate >= 15.0 && settings.mpcRate <= 400.0)) {
    throw std::invalid_argument("--mpc-rate must be in [15, 400] Hz");
  }
  if (settings.blind && settings.perfectTerrain) {
    throw std::invalid_argument("--blind and --perfect-terrain exclude each other");
  }
  const bool perceive = !settings.blind && !settings.perfectTerrain;
  const auto progress = [&settings, &spec](const std::string& message) {
    if (settings.progress) {
      std::cerr << "[pmpc scenario " << spec.name << "] " << message << std::endl;
    }
  };

  // --- simulator -------------------------------------------------------------------------
  sim::SimSettings simSettings = sim::loadSimSettings(settings.simConfig);
  simSettings.sim.ground = sim::groundPreset(spec.ground);
  simSettings.groundPreset = spec.ground;
  simSettings.sim.seed = spec.seed;
  if (settings.substeps > 0) {
    simSettings.sim.substeps = settings.substeps;
  }
  if (!perceive) {
    simSettings.sim.depthSensors.clear();  // nothing would read them
  }
  const sim::RobotSetup robot = sim::loadRobotSetup();
  const auto world = sim::makeSimWorld(robot, spec.scene, simSettings.sim);
  const double modelMass = robot.model.totalMass();
  // Model mass = (1 - e) simulated mass.
  const double payload = spec.massError / (1.0 - spec.massError) * modelMass;
  const double weight = (modelMass + payload) * 9.81;
  const double kp = simSettings.sim.ground.kp;
  Eigen::VectorXd q0 = sim::touchdownConfiguration(*world, robot, spec.startXY, 0.25 * weight / kp);
  if (spec.startYaw != 0.0) {
    q0[3] = spec.startYaw;  // ZYX Euler: yaw first
    world->reset(q0, Eigen::VectorXd::Zero(robot.model.nv()));
  }
  world->setBasePayload(payload);

  // --- perception --------------------------------------------------------------------------
  const perception::PerceptionParams perceptionParams = perception::loadPerceptionParams(
      settings.perceptionConfig.empty() ? config::configPath("perception.yaml")
                                        : settings.perceptionConfig);
  PerceptionLoop perceptionLoop(perceptionParams, PerceptionLoop::Settings{});
  const GroundTruthTerrain truth(spec.scene, spec.groundPlaneSteppable);
  const Eigen::Vector2d startHeading = heading(spec.startYaw);
  const Eigen::Vector2d goalXY = spec.startXY + spec.goalDistance * startHeading;

  // --- controller ----------------------------------------------------------------------------
  std::unique_ptr<ScenarioController> controller = makeController(robot, simSettings);
  if (!controller) {
    throw std::invalid_argument("runScenario: the controller factory returned no controller");
  }
  double perfectTerrainMs = 0.0;
  if (settings.perfectTerrain) {
    progress("building the ground-truth terrain model");
    const cli::Stopwatch timer;
    controller->setTerrain(
        perfectTerrainModel(spec.scene, perceptionParams, {spec.startXY, goalXY}));
    perfectTerrainMs = timer.elapsedMs();
  }
  const sim::Observation* obs = &world->observation();
  const Eigen::Vector3d startBase = obs->basePosition;
  ScenarioCommand command = spec.commandAt(0.0, kInfinity);
  controller->setCommand(command);
  controller->reset(*obs);

  const double controlPeriod = simSettings.sim.controlPeriod;
  const int mpcEvery =
      std::max(1, static_cast<int>(std::lround(1.0 / (settings.mpcRate * controlPeriod))));
  const double mpcPeriod = mpcEvery * controlPeriod;
  const long maxTicks = std::lround(spec.duration / controlPeriod);

  StepTracker tracker(settings.steps);
  tracker.reset(*obs);
  KneeSpheres knees(robot.model, robot.description.kneeFrames);

  std::vector<double> simMs, perceptionMs, mpcMs, controllerMs;
  simMs.reserve(static_cast<std::size_t>(maxTicks));
  controllerMs.reserve(static_cast<std::size_t>(maxTicks));
  long loopDeadlineMisses = 0;
  long failedUpdates = 0;
  long terrainUpdates = 0;
  double maxKneePenetration = 0.0;
  double maxKneePenetrationTime = 0.0;
  double positionErrorSum = 0.0;
  long positionErrorSamples = 0;
  double velocityErrorSum = 0.0;
  long velocityErrorSamples = 0;
  double goalReachedAt = kInfinity;
  double fellAt = kInfinity;
  std::string fellReason;
  std::string error;
  double distance = 0.0;
  double maxDistance = 0.0;
  bool mpcOk = true;
  if (settings.log != nullptr) {
    writeLogHeader(*settings.log);
  }

  progress("running " + std::to_string(spec.duration) + " s of simulated time (MPC every " +
           std::to_string(mpcEvery) + " ticks" +
           (settings.perfectTerrain
                ? ", perfect terrain"
                : (settings.blind ? ", blind (no terrain)" : ", perception from depth sensors")) +
           ")");
  const cli::Stopwatch loopTimer;
  long tick = 0;
  for (; tick < maxTicks; ++tick) {
    const double t = obs->time;
    // Operator command and disturbances of this tick.
    const ScenarioCommand next = spec.steered(
        spec.commandAt(t, goalReachedAt), obs->basePosition.head<2>(), yawOf(obs->baseRotation));
    if (next.gait != command.gait || next.forwardSpeed != command.forwardSpeed ||
        next.lateralSpeed != command.lateralSpeed || next.yawRate != command.yawRate) {
      command = next;
      controller->setCommand(command);
    }
    const Eigen::Vector3d push = spec.pushForceAt(t);
    world->setExternalBaseForce(push);

    if (tick % mpcEvery == 0) {
      const cli::Stopwatch timer;
      mpcOk = controller->updateMpc(*obs);
      const double ms = timer.elapsedMs();
      mpcMs.push_back(ms);
      failedUpdates += mpcOk ? 0 : 1;
      if (ms > 1e3 * mpcPeriod) {
        ++loopDeadlineMisses;  // lockstep: simulated time waited; in real time it would be late
      }
    }
    Eigen::VectorXd tau;
    {
      const cli::Stopwatch timer;
      tau = controller->torques(*obs);
      controllerMs.push_back(timer.elapsedMs());
    }
    {
      const cli::Stopwatch timer;
      try {
        obs = &world->step(tau);
      } catch (const std::runtime_error& e) {
        error = e.what();  // diverged: counts as a fall
        simMs.push_back(timer.elapsedMs());
        fellAt = t;
        fellReason = "simulation_diverged";
        break;
      }
      simMs.push_back(timer.elapsedMs());
    }

    if (perceive) {
      const cli::Stopwatch timer;
      perceptionLoop.fuse(obs->depthClouds, obs->basePosition);
      perceptionLoop.initializeUnderFeet(obs->feet);
      perception::TerrainModelPtr terrain = perceptionLoop.update(obs->time, obs->basePosition);
      if (terrain) {
        controller->setTerrain(std::move(terrain));
        ++terrainUpdates;
      }
      if (!obs->depthClouds.empty() || terrain) {
        perceptionMs.push_back(timer.elapsedMs());
      }
    }

    // --- metrics ---
    tracker.update(*obs, controller->plannedStances(obs->time), truth);
    const double penetration =
        maxSpherePenetration(knees.centers(obs->q), settings.kneeRadius, truth);
    if (penetration > maxKneePenetration) {
      maxKneePenetration = penetration;
      maxKneePenetrationTime = obs->time;
    }
    const std::optional<Eigen::Vector3d> plannedBase = controller->plannedBasePosition(obs->time);
    if (plannedBase) {
      positionErrorSum += (obs->basePosition - *plannedBase).norm();
      ++positionErrorSamples;
    }
    if (spec.walking && obs->time >= spec.settleTime) {
      const double yaw = yawOf(obs->baseRotation);
      const Eigen::Vector2d vWorld = obs->baseLinearVelocity.head<2>();
      const Eigen::Vector2d vHeading(std::cos(yaw) * vWorld.x() + std::sin(yaw) * vWorld.y(),
                                     -std::sin(yaw) * vWorld.x() + std::cos(yaw) * vWorld.y());
      velocityErrorSum +=
          (vHeading - Eigen::Vector2d(command.forwardSpeed, command.lateralSpeed)).norm();
      ++velocityErrorSamples;
    }
    distance = (obs->basePosition - startBase).head<2>().dot(startHeading);
    maxDistance = std::max(maxDistance, distance);
    if (spec.walking && spec.goalDistance > 0.0 && !std::isfinite(goalReachedAt) &&
        distance >= spec.goalDistance) {
      goalReachedAt = obs->time;
      progress("distance goal " + std::to_string(spec.goalDistance) + " m reached at " +
               std::to_string(goalReachedAt) + " s");
    }
    const std::string reason =
        fallReason(obs->basePosition, obs->baseRotation, truth, settings.fall);

    if (settings.log != nullptr) {
      const Eigen::Vector2d rp = rollPitch(obs->baseRotation);
      std::ostream& log = *settings.log;
      log << obs->time << ',' << obs->basePosition.x() << ',' << obs->basePosition.y() << ','
          << obs->basePosition.z() << ',' << rp.x() << ',' << rp.y() << ','
          << yawOf(obs->baseRotation) << ',' << obs->baseLinearVelocity.x() << ','
          << obs->baseLinearVelocity.y() << ',' << obs->baseLinearVelocity.z() << ','
          << command.forwardSpeed << ',' << command.gait << ',' << distance;
      for (const auto& foot : obs->feet) {
        log << ',' << (foot.inContact ? 1 : 0);
      }
      for (const bool stance : tracker.inStance()) {
        log << ',' << (stance ? 1 : 0);
      }
      log << ',' << penetration << ',' << push.y() << ',' << tracker.steps() << ','
          << tracker.missteps() << ',' << terrainUpdates << ',' << (mpcOk ? 1 : 0);
      if (plannedBase) {
        log << ',' << plannedBase->x() << ',' << plannedBase->y() << ',' << plannedBase->z();
      } else {
        log << ",,,";
      }
      const ControllerReport counts = controller->report();
      log << ',' << counts.failedMpcUpdates << ',' << counts.fallbacks;
      const std::array<PlannedFootTarget, 4> targets = controller->plannedFootTargets(obs->time);
      for (std::size_t leg = 0; leg < 4; ++leg) {
        const Eigen::Vector3d& foot = obs->feet[leg].position;
        log << ',' << foot.x() << ',' << foot.y() << ',' << foot.z();
        const PlannedFootTarget& target = targets[leg];
        if (!target.valid) {
          log << ",,,,,,,,,,";
          continue;
        }
        // Foothold targets are FOOT frames 7.5 mm above the surface: 3 cm height tolerance.
        const double margin = truth.faceMargin(target.foothold, 0.03);
        log << ',' << target.reference.x() << ',' << target.reference.y() << ','
            << target.reference.z() << ',' << target.foothold.x() << ',' << target.foothold.y()
            << ',' << target.foothold.z() << ',' << target.touchdownTime << ','
            << target.regionIndex << ',' << (std::isfinite(margin) ? margin : -9.0) << ','
            << (target.contact ? std::nan("") : target.apexHeight);
      }
      for (const PlannedFootTarget& target : targets) {
        const Eigen::Vector3d& p = target.optimized;  // NaN without a plan
        log << ',' << p.x() << ',' << p.y() << ',' << p.z();
      }
      log << '\n';
    }
    if (!reason.empty()) {
      fellAt = obs->time;
      fellReason = reason;
      progress("fell (" + reason + ") at " + std::to_string(fellAt) + " s");
      ++tick;
      break;
    }
    if (std::isfinite(goalReachedAt) && obs->time >= goalReachedAt + spec.stopTime) {
      ++tick;
      break;
    }
    if ((tick + 1) % 400 == 0) {
      progress(std::to_string((tick + 1) / 400) + " s simulated, distance " +
               std::to_string(distance) + " m, steps " + std::to_string(tracker.steps()) +
               ", missteps " + std::to_string(tracker.missteps()));
    }
  }
  const double loopWallMs = loopTimer.elapsedMs();
  const double simulated = obs->time;

  // --- figures ---------------------------------------------------------------------------------
  const ControllerReport report = controller->report();
  const bool fell = std::isfinite(fellAt);
  const bool distanceReached = spec.goalDistance <= 0.0 || std::isfinite(goalReachedAt);
  nlohmann::json failReasons = nlohmann::json::array();
  if (fell) {
    failReasons.push_back("fell");
  }
  if (tracker.missteps() > 0) {
    failReasons.push_back("missteps");
  }
  if (!distanceReached) {
    failReasons.push_back("distance_not_reached");
  }
  ScenarioResult result;
  result.pass = failReasons.empty();

  nlohmann::json missteps = nlohmann::json::array();
  for (const Misstep& m : tracker.misstepLog()) {
    if (missteps.size() >= 20) {
      break;  // the count says how many; the first ones say why
    }
    missteps.push_back(
        {{"time_s", m.time},
         {"leg", kLegs[m.leg]},
         {"reason", m.reason},
         {"contact_point_m", {m.contactPoint.x(), m.contactPoint.y(), m.contactPoint.z()}},
         {"polygon_distance_m", m.polygonDistance}});
  }
  nlohmann::json mpcParts = nlohmann::json::object();
  for (const auto& [part, figures] : report.timingSummaries) {
    mpcParts[part] = {{"median_ms", figures.medianMs},
                      {"p99_ms", figures.p99Ms},
                      {"max_ms", figures.maxMs},
                      {"mean_ms", figures.meanMs},
                      {"samples", figures.samples}};
  }
  for (const auto& [part, samples] : report.mpcTimingsMs) {
    mpcParts[part] = timingStats(samples);
  }
  nlohmann::json counters = nlohmann::json::object();
  for (const auto& [name, value] : report.counters) {
    counters[name] = value;
  }
  const double totalWallS = 1e-3 * loopWallMs;

  nlohmann::json& j = result.json;
  j["scenario"] = spec.name;
  j["seed"] = spec.seed;
  j["gait"] = spec.walking ? spec.gait : "stance";
  j["speed_mps"] = spec.speed;
  j["ground"] = spec.ground;
  j["perfect_terrain"] = settings.perfectTerrain;
  j["blind"] = settings.blind;
  j["mpc_rate_hz"] = 1.0 / mpcPeriod;
  j["mass_error"] = spec.massError;
  j["pushes"] = spec.pushes.size();
  j["simulated_s"] = simulated;
  j["fell"] = fell;
  j["fell_at_s"] = fell ? nlohmann::json(fellAt) : nlohmann::json(nullptr);
  j["fell_reason"] = fellReason;
  if (!error.empty()) {
    j["error"] = error;
  }
  j["distance_m"] = distance;
  j["max_distance_m"] = maxDistance;
  j["goal_distance_m"] = spec.goalDistance;
  j["distance_reached"] = distanceReached;
  j["goal_reached_at_s"] =
      std::isfinite(goalReachedAt) ? nlohmann::json(goalReachedAt) : nlohmann::json(nullptr);
  j["steps"] = tracker.steps();
  j["missteps"] = tracker.missteps();
  j["misstep_details"] = missteps;
  j["max_knee_penetration_m"] = maxKneePenetration;
  j["max_knee_penetration_at_s"] = maxKneePenetrationTime;
  j["mean_base_tracking_error_m"] =
      positionErrorSamples > 0 ? positionErrorSum / positionErrorSamples : 0.0;
  j["mean_base_velocity_error_mps"] =
      velocityErrorSamples > 0 ? velocityErrorSum / velocityErrorSamples : 0.0;
  j["final_base_position_m"] = {obs->basePosition.x(), obs->basePosition.y(),
                                obs->basePosition.z()};
  j["mpc_updates"] = static_cast<long>(mpcMs.size());
  j["failed_mpc_updates"] = std::max(failedUpdates, report.failedMpcUpdates);
  j["fallbacks"] = report.fallbacks;
  j["terrain_updates"] = terrainUpdates;
  j["controller"] = counters;
  // Wall-time figures (machine dependent).
  // Real-time deadline misses as the controller counts them (none in lockstep, where simulated
  // time waits for the MPC); lockstep updates longer than the MPC period on this machine are
  // under timing (with the updates' CPU time in timing.parts.mpc_update_cpu).
  j["deadline_misses"] = report.deadlineMisses;
  j["realtime_factor"] = totalWallS > 0.0 ? simulated / totalWallS : 0.0;
  nlohmann::json timing;
  timing["parts"] = mpcParts;  // as the controller reports them (MPC parts, WBC, tick)
  timing["mpc_update"] = timingStats(mpcMs);
  timing["lockstep_updates_over_period"] = loopDeadlineMisses;
  timing["controller_tick"] = timingStats(controllerMs);
  if (!report.wbcTimingsMs.empty()) {
    timing["wbc"] = timingStats(report.wbcTimingsMs);
  }
  timing["sim_step"] = timingStats(simMs);
  timing["perception_update"] = timingStats(perceptionMs);
  nlohmann::json perceptionStages = nlohmann::json::object();
  for (const auto& [stage, samples] : perceptionLoop.timings().stages) {
    perceptionStages[stage] = timingStats(samples);
  }
  timing["perception_stages"] = perceptionStages;
  timing["wall_ms"] = {{"sim", sum(simMs)},
                       {"perception", sum(perceptionMs)},
                       {"perfect_terrain_build", perfectTerrainMs},
                       {"mpc", sum(mpcMs)},
                       {"controller", sum(controllerMs)},
                       {"loop_total", loopWallMs}};
  j["timing"] = timing;

  if (!spec.walking) {
    // The figures `pmpc scenario stand` has always printed: sink and forces vs m g / 4 / kp.
    nlohmann::json feet = nlohmann::json::array();
    double totalFz = 0.0;
    for (int i = 0; i < 4; ++i) {
      const sim::FootContact& foot = obs->feet[static_cast<std::size_t>(i)];
      totalFz += foot.force.z();
      feet.push_back({{"leg", kLegs[i]},
                      {"in_contact", foot.inContact},
                      {"vertical_force_n", foot.force.z()},
                      {"sink_depth_mm", 1e3 * foot.sinkDepth},
                      {"spring_sink_mm", 1e3 * foot.force.z() / kp}});
    }
    j["kp_n_per_m"] = kp;
    j["kd_ns_per_m"] = simSettings.sim.ground.kd;
    j["duration_s"] = simulated;
    j["physics_dt_ms"] = 1e3 * simSettings.sim.physicsDt();
    j["mass_kg"] = modelMass + payload;
    j["weight_n"] = weight;
    j["base_height_m"] = obs->q[2];
    j["total_vertical_force_n"] = totalFz;
    j["total_force_error_percent"] = 100.0 * (totalFz - weight) / weight;
    j["expected_sink_mm"] = 1e3 * 0.25 * weight / kp;
    j["feet"] = feet;
  }
  j["fail_reasons"] = failReasons;
  j["pass"] = result.pass;
  progress(std::string(result.pass ? "PASS" : "FAIL") + ": distance " + std::to_string(distance) +
           " m, steps " + std::to_string(tracker.steps()) + ", missteps " +
           std::to_string(tracker.missteps()) + (fell ? ", fell" : "") + ", " +
           std::to_string(tick) + " ticks, realtime factor " +
           std::to_string(j["realtime_factor"].get<double>()));
  return result;
}

}  // namespace pmpc::scenario
