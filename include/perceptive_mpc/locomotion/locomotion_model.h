#pragma once

#include <memory>
#include <string>

#include "ocs2_core/loopshaping/loopshaping.h"
#include "perceptive_mpc/model/model.h"
#include "perceptive_mpc/model/robot_description.h"
#include "perceptive_mpc/model/torso_dynamics.h"

namespace pmpc::locomotion {

/// Everything constant about the robot that the locomotion problem needs, built once.
struct LocomotionModel {
  model::RobotDescription description;
  std::shared_ptr<const model::Model> model;
  std::shared_ptr<const model::TorsoModel> torso;
  std::array<int, 4> footFrames{};
  std::array<int, 4> kneeFrames{};
  std::array<int, 4> hipFrames{};
  double totalMass = 0.0;
};

/// From config/robot.yaml (or `robotYaml`) and its URDF.
LocomotionModel makeLocomotionModel(const std::string& robotYaml = "");

/// The shaping filters of section 6.4.3 for u = [lambda (12); q_j_dot (12)]: r(s) = 4s/(s+100)
/// on forces and 3s/(s+50) on joint velocities. With the inverse pattern of ocs2 loopshaping this
/// gives A = 0, B = I, C_lambda = 100/4, D_lambda = 1/4, C_j = 50/3, D_j = 1/3, as in (6.9).
std::vector<ocs2::ShapingFilter> locomotionShapingFilters(double forcePole = 100.0,
                                                          double forceGain = 4.0,
                                                          double jointPole = 50.0,
                                                          double jointGain = 3.0);

}  // namespace pmpc::locomotion
