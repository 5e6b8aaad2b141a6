#include "perceptive_mpc/model/robot_description.h"

#include "perceptive_mpc/config/config_node.h"
#include "perceptive_mpc/model/model_error.h"
#include "perceptive_mpc/model/urdf_model_builder.h"
#include "perceptive_mpc/pmpc_paths.h"

namespace pmpc::model {

Eigen::VectorXd RobotDescription::nominalConfiguration() const {
  Eigen::VectorXd q(6 + nominalJointAngles.size());
  q << 0.0, 0.0, nominalBaseHeight, 0.0, 0.0, 0.0, nominalJointAngles;
  return q;
}

RobotDescription loadRobotDescription(const std::string& yamlPath) {
  const config::ConfigNode root = config::loadConfigFile(yamlPath);
  RobotDescription description;
  description.urdfPath = root.getString("urdf");
  if (description.urdfPath == "default") {
    description.urdfPath = paths::kAnymalUrdf;
  }
  description.jointNames = root.getStringList("joint_names", 12);
  description.footFrames = root.getStringList("foot_frames", 4);
  description.kneeFrames = root.getStringList("knee_frames", 4);
  description.hipFrames = root.getStringList("hip_frames", 4);
  description.nominalBaseHeight = root.getDouble("nominal_base_height", {0.05, 2.0});
  description.nominalJointAngles = root.getVector("nominal_joint_angles", 12, {-3.2, 3.2});
  root.finish();
  return description;
}

RobotDescription loadRobotDescription() {
  return loadRobotDescription(config::configPath("robot.yaml"));
}

Model buildRobotModel(const RobotDescription& description, const std::string& urdfPath) {
  Model model = buildModelFromUrdfFile(urdfPath.empty() ? description.urdfPath : urdfPath,
                                       description.jointNames);
  for (const auto* list :
       {&description.footFrames, &description.kneeFrames, &description.hipFrames}) {
    for (const auto& name : *list) {
      model.frameIndex(name);  // throws ModelError naming the frame
    }
  }
  return model;
}

}  // namespace pmpc::model
