#include "perceptive_mpc/locomotion/locomotion_model.h"

#include "perceptive_mpc/locomotion/switched_model_state.h"

namespace pmpc::locomotion {

LocomotionModel makeLocomotionModel(const std::string& robotYaml) {
  LocomotionModel m;
  m.description =
      robotYaml.empty() ? model::loadRobotDescription() : model::loadRobotDescription(robotYaml);
  m.model = std::make_shared<const model::Model>(model::buildRobotModel(m.description));
  m.torso = std::make_shared<const model::TorsoModel>(
      model::makeTorsoModel(*m.model, m.description.footFrames, m.description.nominalJointAngles));
  for (int l = 0; l < kNumLegs; ++l) {
    const auto i = static_cast<std::size_t>(l);
    m.footFrames[i] = m.model->frameIndex(m.description.footFrames[i]);
    m.kneeFrames[i] = m.model->frameIndex(m.description.kneeFrames[i]);
    m.hipFrames[i] = m.model->frameIndex(m.description.hipFrames[i]);
  }
  m.totalMass = m.model->totalMass();
  return m;
}

std::vector<ocs2::ShapingFilter> locomotionShapingFilters(double forcePole, double forceGain,
                                                          double jointPole, double jointGain) {
  std::vector<ocs2::ShapingFilter> filters;
  for (int i = 0; i < 12; ++i)
    filters.push_back(ocs2::ShapingFilter::highPass(forceGain, forcePole));
  for (int i = 0; i < 12; ++i)
    filters.push_back(ocs2::ShapingFilter::highPass(jointGain, jointPole));
  return filters;
}

}  // namespace pmpc::locomotion
