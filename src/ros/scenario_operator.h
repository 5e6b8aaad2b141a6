#pragma once
// The operator of `pmpc scenario NAME` for a robot run outside the scenario harness (the ROS
// launch): the command schedule of ScenarioSpec::commandAt (stand, the gait in place, the
// forward speed until the distance goal, then stop and stand) with the course holding of
// ScenarioSpec::steered, and the distance goal along the start heading measured from the base at
// the first call. Plain C++ (no ROS); controller_node calls it once per control tick, as the
// scenario loop does, so the launch walks the course as `pmpc scenario` does.

#include <limits>

#include <Eigen/Core>

#include "scenario/scenario_definition.h"

namespace pmpc::ros_layer {

class ScenarioOperator {
 public:
  explicit ScenarioOperator(scenario::ScenarioSpec spec);

  /// The command for the measured base pose at time t [s since the start of the run]. The first
  /// call fixes the start (as the scenario loop's base at t = 0); the distance goal is checked on
  /// this measurement before the command is made (the loop checks it on the observation that the
  /// next command answers).
  scenario::ScenarioCommand command(double t, const Eigen::Vector3d& basePosition,
                                    const Eigen::Matrix3d& baseRotation);

  const scenario::ScenarioSpec& spec() const { return spec_; }
  /// Distance of the last measured base from the start along the start heading [m].
  double distance() const { return distance_; }
  bool goalReached() const { return goalReachedAt_ < kNever; }
  /// Time the distance goal was reached [s] (+infinity before).
  double goalReachedAt() const { return goalReachedAt_; }
  /// The scenario's end: stopTime after the goal (the robot stopped and stands again).
  bool finished(double t) const { return goalReached() && t >= goalReachedAt_ + spec_.stopTime; }

 private:
  static constexpr double kNever = std::numeric_limits<double>::infinity();
  scenario::ScenarioSpec spec_;
  bool started_ = false;
  Eigen::Vector2d startBase_ = Eigen::Vector2d::Zero();
  double distance_ = 0.0;
  double goalReachedAt_ = kNever;
};

}  // namespace pmpc::ros_layer
