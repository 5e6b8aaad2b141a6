#include "scenario_operator.h"

#include <cmath>
#include <utility>

namespace pmpc::ros_layer {

ScenarioOperator::ScenarioOperator(scenario::ScenarioSpec spec) : spec_(std::move(spec)) {}

scenario::ScenarioCommand ScenarioOperator::command(double t, const Eigen::Vector3d& basePosition,
                                                    const Eigen::Matrix3d& baseRotation) {
  const Eigen::Vector2d base = basePosition.head<2>();
  if (!started_) {
    started_ = true;
    startBase_ = base;
  }
  const Eigen::Vector2d heading(std::cos(spec_.startYaw), std::sin(spec_.startYaw));
  distance_ = (base - startBase_).dot(heading);
  if (spec_.walking && spec_.goalDistance > 0.0 && !goalReached() &&
      distance_ >= spec_.goalDistance) {
    goalReachedAt_ = t;
  }
  const double yaw = std::atan2(baseRotation(1, 0), baseRotation(0, 0));
  return spec_.steered(spec_.commandAt(t, goalReachedAt_), base, yaw);
}

}  // namespace pmpc::ros_layer
