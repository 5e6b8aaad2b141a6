#include "perceptive_mpc/locomotion/foot_kinematics.h"

#include <memory>

#include "perceptive_mpc/locomotion/switched_model_state.h"
#include "perceptive_mpc/model/kinematics.h"

namespace pmpc::locomotion {

using S = SwitchedModelState;

KinematicsScratch::KinematicsScratch(const model::Model& model)
    : owner(&model), data(model), derivatives(model), q(model.nq()), v(model.nv()) {}

KinematicsScratch& threadScratch(const model::Model& model) {
  thread_local std::unique_ptr<KinematicsScratch> scratch;
  if (!scratch || scratch->owner != &model)
    scratch = std::make_unique<KinematicsScratch>(model);
  return *scratch;
}

void updateKinematics(const model::Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                      KinematicsScratch& s) {
  s.q = toModelConfiguration(x);
  s.v = toModelVelocity(x, u);
  model::forwardKinematics(model, s.data, s.q);
}

void frameKinematics(const model::Model& model, int frame, KinematicsScratch& s,
                     FrameKinematics& out) {
  model::frameStateDerivatives(model, s.data, frame, s.q, s.v, s.derivatives);
  const auto& d = s.derivatives;
  out.position = d.position;
  out.velocity = d.velocity;
  // q columns: [p (0..2), euler (3..5), joints]; v columns: [v_lin, omega, q_j_dot].
  out.positionByX.setZero();
  out.positionByX.middleCols<3>(S::kEuler) = d.positionByQ.middleCols<3>(3);
  out.positionByX.middleCols<3>(S::kPosition) = d.positionByQ.middleCols<3>(0);
  out.positionByX.middleCols<12>(S::kJoints) = d.positionByQ.middleCols<12>(6);
  out.velocityByX.setZero();
  out.velocityByX.middleCols<3>(S::kEuler) = d.velocityByQ.middleCols<3>(3);
  out.velocityByX.middleCols<3>(S::kPosition) = d.velocityByQ.middleCols<3>(0);
  out.velocityByX.middleCols<12>(S::kJoints) = d.velocityByQ.middleCols<12>(6);
  out.velocityByX.middleCols<3>(S::kAngularVelocity) = d.velocityByV.middleCols<3>(3);
  out.velocityByX.middleCols<3>(S::kLinearVelocity) = d.velocityByV.middleCols<3>(0);
  out.velocityByU.setZero();
  out.velocityByU.middleCols<12>(S::kJointVelocities) = d.velocityByV.middleCols<12>(6);
}

}  // namespace pmpc::locomotion
