#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "perceptive_mpc/model/model.h"

namespace pmpc::model {

/// Contents of config/robot.yaml: which URDF, the canonical joint order, the frames the
/// controller uses per leg (order LF, RF, LH, RH) and the nominal standing configuration.
struct RobotDescription {
  std::string urdfPath;  ///< "default" in the file resolves to pmpc::paths::kAnymalUrdf
  std::vector<std::string> jointNames;
  std::vector<std::string> footFrames;
  std::vector<std::string> kneeFrames;
  std::vector<std::string> hipFrames;
  double nominalBaseHeight = 0.0;      ///< [m]
  Eigen::VectorXd nominalJointAngles;  ///< [rad], canonical order

  /// q of the nominal stance: base at (0, 0, height), level, nominal joint angles.
  Eigen::VectorXd nominalConfiguration() const;
};

/// Reads and validates a robot description (pmpc_config strict loader: unknown keys, missing keys
/// and bad sizes are errors naming file and key). Default: config/robot.yaml.
RobotDescription loadRobotDescription(const std::string& yamlPath);
RobotDescription loadRobotDescription();

/// Builds the model of `description` from `urdfPath` (empty: description.urdfPath) and checks
/// that every listed foot, knee and hip frame exists.
Model buildRobotModel(const RobotDescription& description, const std::string& urdfPath = "");

}  // namespace pmpc::model
