#pragma once

#include <array>

#include <Eigen/Core>

#include "perceptive_mpc/locomotion/locomotion_model.h"
#include "perceptive_mpc/model/data.h"
#include "perceptive_mpc/model/frame_derivatives.h"

namespace pmpc::locomotion {

/// Position and velocity (world) of one frame with derivatives in switched-model variables:
/// columns of the x-derivatives follow switched_model_state.h (24), of the u-derivative the
/// input (24; only the joint-velocity columns are non-zero).
struct FrameKinematics {
  Eigen::Vector3d position;
  Eigen::Vector3d velocity;
  Eigen::Matrix<double, 3, 24> positionByX;
  Eigen::Matrix<double, 3, 24> velocityByX;
  Eigen::Matrix<double, 3, 24> velocityByU;
};

/// Scratch space for frame kinematics (one per thread, see threadScratch()).
struct KinematicsScratch {
  explicit KinematicsScratch(const model::Model& model);
  const model::Model* owner;
  model::Data data;
  model::FrameStateDerivatives derivatives;
  Eigen::VectorXd q, v;
};

/// This thread's scratch for `model` (created on first use; terms of the problem are const and
/// evaluated in parallel, so each worker thread gets its own).
KinematicsScratch& threadScratch(const model::Model& model);

/// Runs forward kinematics for state x (24 or more entries) and original input u (24).
void updateKinematics(const model::Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                      KinematicsScratch& scratch);
/// Kinematics of `frame` after updateKinematics (same scratch).
void frameKinematics(const model::Model& model, int frame, KinematicsScratch& scratch,
                     FrameKinematics& out);

}  // namespace pmpc::locomotion
