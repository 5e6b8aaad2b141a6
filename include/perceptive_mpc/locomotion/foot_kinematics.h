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
///
/// It is also a cache: the cost and constraint terms of one node are evaluated one after the
/// other on the same (x, u) by the same worker thread, so forward kinematics runs once per
/// (q) and each frame's derivatives once per (q, v) instead of once per term ("one shared
/// kinematics pass per node"). The key is the exact (bitwise) state, so a cache hit returns
/// exactly what a fresh evaluation would.
struct KinematicsScratch {
  explicit KinematicsScratch(const model::Model& model);
  /// Forgets the cached state (call after using `data` for anything else, e.g. IK iterations).
  void invalidate() {
    kinematicsValid = false;
    numCachedFrames = 0;
  }

  static constexpr int kMaxCachedFrames = 12;  ///< feet + knees + spare
  const model::Model* owner;
  model::Data data;
  model::FrameStateDerivatives derivatives;
  Eigen::VectorXd q, v;
  bool kinematicsValid = false;  ///< data holds forwardKinematics(q)
  int numCachedFrames = 0;       ///< frames below are valid for (q, v)
  int nextSlot = 0;
  std::array<int, kMaxCachedFrames> cachedFrames{};
  std::array<FrameKinematics, kMaxCachedFrames> cachedKinematics;
  /// Cache statistics (bench / tests).
  long kinematicsEvaluations = 0, frameEvaluations = 0, frameHits = 0;
};

/// Turns the (q, v) cache off (process-wide) to measure what it saves (`pmpc bench mpc
/// --no-kinematics-cache`); on by default.
void setKinematicsCaching(bool enabled);

/// This thread's scratch for `model` (created on first use; terms of the problem are const and
/// evaluated in parallel, so each worker thread gets its own).
KinematicsScratch& threadScratch(const model::Model& model);

/// Forward kinematics for state x (24 or more entries) and original input u (24); a no-op when
/// (q, v) equal the cached ones.
void updateKinematics(const model::Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                      KinematicsScratch& scratch);
/// Kinematics of `frame` after updateKinematics (same scratch); computed once per (q, v). The
/// reference stays valid until the next updateKinematics with another state.
const FrameKinematics& frameKinematics(const model::Model& model, int frame,
                                       KinematicsScratch& scratch);
/// Same, copied into `out`.
void frameKinematics(const model::Model& model, int frame, KinematicsScratch& scratch,
                     FrameKinematics& out);

}  // namespace pmpc::locomotion
