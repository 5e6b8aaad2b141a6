#include "perceptive_mpc/locomotion/foot_kinematics.h"

#include <atomic>
#include <memory>

#include "perceptive_mpc/locomotion/switched_model_state.h"
#include "perceptive_mpc/model/kinematics.h"

namespace pmpc::locomotion {

using S = SwitchedModelState;

namespace {
std::atomic<bool> cachingEnabled{true};
}  // namespace

KinematicsScratch::KinematicsScratch(const model::Model& model)
    : owner(&model), data(model), derivatives(model), q(model.nq()), v(model.nv()) {}

void setKinematicsCaching(bool enabled) {
  cachingEnabled.store(enabled);
}

KinematicsScratch& threadScratch(const model::Model& model) {
  thread_local std::unique_ptr<KinematicsScratch> scratch;
  if (!scratch || scratch->owner != &model)
    scratch = std::make_unique<KinematicsScratch>(model);
  return *scratch;
}

namespace {
bool sameConfiguration(const Eigen::VectorXd& q, const Eigen::VectorXd& x) {
  // q = [p; euler; q_j] of toModelConfiguration.
  for (int i = 0; i < 3; ++i) {
    if (q[i] != x[S::kPosition + i] || q[3 + i] != x[S::kEuler + i])
      return false;
  }
  for (int i = 0; i < 12; ++i) {
    if (q[6 + i] != x[S::kJoints + i])
      return false;
  }
  return true;
}
bool sameVelocity(const Eigen::VectorXd& v, const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  // v = [v_lin; omega; q_j_dot] of toModelVelocity.
  for (int i = 0; i < 3; ++i) {
    if (v[i] != x[S::kLinearVelocity + i] || v[3 + i] != x[S::kAngularVelocity + i])
      return false;
  }
  for (int i = 0; i < 12; ++i) {
    if (v[6 + i] != u[S::kJointVelocities + i])
      return false;
  }
  return true;
}
}  // namespace

void updateKinematics(const model::Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                      KinematicsScratch& s) {
  const bool sameQ = s.kinematicsValid && cachingEnabled.load(std::memory_order_relaxed) &&
                     sameConfiguration(s.q, x);
  if (sameQ && sameVelocity(s.v, x, u))
    return;
  s.numCachedFrames = 0;
  s.nextSlot = 0;
  s.v = toModelVelocity(x, u);
  if (sameQ)
    return;
  s.q = toModelConfiguration(x);
  model::forwardKinematics(model, s.data, s.q);
  s.kinematicsValid = true;
  ++s.kinematicsEvaluations;
}

const FrameKinematics& frameKinematics(const model::Model& model, int frame, KinematicsScratch& s) {
  for (int i = 0; i < s.numCachedFrames; ++i) {
    if (s.cachedFrames[static_cast<std::size_t>(i)] == frame) {
      ++s.frameHits;
      return s.cachedKinematics[static_cast<std::size_t>(i)];
    }
  }
  const int slot = s.nextSlot;
  s.nextSlot = (s.nextSlot + 1) % KinematicsScratch::kMaxCachedFrames;
  if (s.numCachedFrames < KinematicsScratch::kMaxCachedFrames)
    ++s.numCachedFrames;
  s.cachedFrames[static_cast<std::size_t>(slot)] = frame;
  FrameKinematics& out = s.cachedKinematics[static_cast<std::size_t>(slot)];
  ++s.frameEvaluations;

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
  return out;
}

void frameKinematics(const model::Model& model, int frame, KinematicsScratch& s,
                     FrameKinematics& out) {
  out = frameKinematics(model, frame, s);
}

}  // namespace pmpc::locomotion
