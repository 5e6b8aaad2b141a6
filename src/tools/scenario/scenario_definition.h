#pragma once
// The scenarios of `pmpc scenario NAME` (issue 9): terrain, start pose, command schedule,
// distance goal, gait, disturbances and pass criteria, all from a seed and the command-line
// options, never hand-placed.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pmpc_sim/terrain_scene.h"
#include "scenario/scenario_controller.h"

namespace pmpc::scenario {

/// Length along x of the stepping stones' start (and end) platform [m]: the standing robot's
/// cameras must see the first row of stones (scenario_definition.cpp).
constexpr double kSteppingStonesPlatformLength = 2.0;

/// Default forward speed of the static walk in every scenario (thesis 6.7.2.4) [m/s].
constexpr double kStaticWalkSpeed = 0.2;

/// What the user may override (NaN / empty / 0 = the scenario's default).
struct ScenarioOptions {
  std::string name;
  std::uint64_t seed = 0;
  std::string gait;
  double speed = std::numeric_limits<double>::quiet_NaN();  ///< [m/s]
  std::string ground;                                       ///< hard | medium | soft
  double duration = 0.0;                                    ///< [s]
  std::string terrainPng;
  double resolution = 0.04;  ///< [m/px]
  double heightScale = 1.0;  ///< [m] of gray 255
  /// png: start (x, y, yaw) [m, m, rad]; empty: the map centre facing +x.
  std::vector<double> start;
  double goalDistance = std::numeric_limits<double>::quiet_NaN();  ///< [m]
  double pushForce = std::numeric_limits<double>::quiet_NaN();     ///< [N]
  std::vector<double> pushTimes;                                   ///< [s]
  double pushDuration = 0.2;                                       ///< [s]
  double massError = std::numeric_limits<double>::quiet_NaN();     ///< fraction
};

/// A lateral push: `force` (world) on the base CoM over [start, start + duration).
struct Push {
  double start = 0.0;
  double duration = 0.0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
};

struct ScenarioSpec {
  std::string name;
  std::uint64_t seed = 0;
  sim::TerrainScene scene;
  /// False for scenes of stones or platforms over a floor: a foot on the floor is a misstep.
  bool groundPlaneSteppable = true;
  Eigen::Vector2d startXY = Eigen::Vector2d::Zero();
  double startYaw = 0.0;      ///< [rad]
  std::string gait = "trot";  ///< walking gait
  double speed = 0.0;         ///< commanded forward speed [m/s]
  std::string ground = "hard";
  /// Distance to cover along the start heading [m]; the command stops once it is reached.
  /// 0: none (the run lasts `duration`).
  double goalDistance = 0.0;
  double settleTime = 0.5;  ///< standing (gait "stance") before the command starts [s]
  /// Then the walking gait in place (zero twist) before the speed is commanded [s].
  double inPlaceTime = 1.0;
  double stopTime = 2.0;   ///< run on for this long after the goal is reached [s]
  double duration = 10.0;  ///< simulated time limit [s]
  std::vector<Push> pushes;
  /// The simulated robot is heavier than the controller's model: model mass = (1 - massError)
  /// simulated mass (a payload on the base).
  double massError = 0.0;
  bool walking = true;  ///< false: scenario `stand` (joint PD, no command)
  /// The operator steers along the course (the line through the start along the start heading)
  /// while it commands a forward speed: the reference generator plans from the measured pose, so
  /// heading and lateral drift are never undone by the controller itself (the thesis' operator
  /// does that with the joystick). Stepping stones: without it the yaw wandered by up to
  /// 0.3 rad and the base 0.3 m sideways over 20 s, until right feet took the left stones.
  bool holdCourse = false;

  /// Operator command at simulated time t; `goalReachedAt` is the time the distance goal was
  /// reached (+infinity before).
  ScenarioCommand commandAt(double t, double goalReachedAt) const;
  /// `command` with the course-holding yaw rate and lateral speed for the base at (x, y) with
  /// heading `yaw` (world) added; unchanged unless holdCourse and a forward speed is commanded.
  ScenarioCommand steered(const ScenarioCommand& command, const Eigen::Vector2d& baseXY,
                          double yaw) const;
  /// Sum of the pushes active at t (world) [N].
  Eigen::Vector3d pushForceAt(double t) const;
};

/// Builds a scenario; bad options (unknown name, out-of-range values, missing PNG) throw
/// std::invalid_argument naming the option.
ScenarioSpec makeScenario(const ScenarioOptions& options);
/// flat, soft_ground, stepping_stones, stairs, gaps, box, obstacle_course, push, mass_error, png,
/// stand.
const std::vector<std::string>& scenarioNames();
/// One line per scenario for help texts.
std::string scenarioSummary(const std::string& name);

}  // namespace pmpc::scenario
