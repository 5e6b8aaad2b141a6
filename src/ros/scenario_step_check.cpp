#include "scenario_step_check.h"

namespace pmpc::ros_layer {

ScenarioStepCheck::ScenarioStepCheck(const scenario::ScenarioSpec& spec)
    : truth_(spec.scene, spec.groundPlaneSteppable) {}

void ScenarioStepCheck::update(double t, const std::array<bool, 4>& contacts,
                               const std::array<Eigen::Vector3d, 4>& feet,
                               const locomotion::FootReferences* plan) {
  observation_.time = t;
  for (std::size_t leg = 0; leg < 4; ++leg) {
    observation_.feet[leg].inContact = contacts[leg];
    observation_.feet[leg].position = feet[leg];
  }
  if (!started_) {
    started_ = true;
    tracker_.reset(observation_);
  }
  tracker_.update(observation_,
                  plan != nullptr ? scenario::plannedStancesAt(*plan, t)
                                  : std::vector<scenario::PlannedStance>{},
                  truth_);
}

}  // namespace pmpc::ros_layer
