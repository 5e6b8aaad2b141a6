#include "perceptive_mpc/locomotion/locomotion_costs.h"

#include <cmath>

#include <Eigen/Geometry>

#include "perceptive_mpc/locomotion/euler_rates.h"
#include "perceptive_mpc/locomotion/foot_kinematics.h"
#include "perceptive_mpc/locomotion/switched_model_state.h"
#include "perceptive_mpc/model/euler_zyx.h"

namespace pmpc::locomotion {

using S = SwitchedModelState;

namespace {
Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}
}  // namespace

Eigen::Vector3d so3Log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d so3LeftJacobianInverse(const Eigen::Vector3d& phi) {
  const double th = phi.norm();
  const Eigen::Matrix3d P = hat(phi);
  if (th < 1e-6)
    return Eigen::Matrix3d::Identity() - 0.5 * P + P * P / 12.0;
  const double k = 1.0 / (th * th) - (1.0 + std::cos(th)) / (2.0 * th * std::sin(th));
  return Eigen::Matrix3d::Identity() - 0.5 * P + k * P * P;
}

Eigen::VectorXd TrackingWeights::diagonal() const {
  Eigen::VectorXd w(TrackingResidual::kDim);
  w << orientation, position, angularVelocity, linearVelocity, jointPosition, jointVelocity,
      footPosition, footVelocity, contactForce,                                // LF
      jointPosition, jointVelocity, footPosition, footVelocity, contactForce,  // RF
      jointPosition, jointVelocity, footPosition, footVelocity, contactForce,  // LH
      jointPosition, jointVelocity, footPosition, footVelocity, contactForce;  // RH
  return w;
}

TrackingResidual::TrackingResidual(std::shared_ptr<const LocomotionModel> robot,
                                   std::shared_ptr<const ReferenceHolder> references)
    : robot_(std::move(robot)), references_(std::move(references)) {}

void TrackingResidual::residual(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                                const ocs2::vector_t& u, ocs2::vector_t& eps) const {
  thread_local ocs2::VectorFunctionLinearApproximation scratch;
  evaluate(info, x, u, scratch, false);
  eps = scratch.f;
}

void TrackingResidual::residualLinearization(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                                             const ocs2::vector_t& u,
                                             ocs2::VectorFunctionLinearApproximation& out) const {
  evaluate(info, x, u, out, true);
}

void TrackingResidual::evaluate(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                                const ocs2::vector_t& u,
                                ocs2::VectorFunctionLinearApproximation& out,
                                bool derivatives) const {
  if (derivatives) {
    out.setZero(kDim, S::kStateDim, S::kInputDim);
  } else {
    out.f.setZero(kDim);
  }
  thread_local Eigen::VectorXd xr, ur;
  if (info.targets && !info.targets->empty()) {
    info.targets->stateAt(info.time, xr);
  } else {
    xr = Eigen::VectorXd::Zero(S::kStateDim);
  }
  const Eigen::Vector3d euler = x.segment<3>(S::kEuler);
  const Eigen::Matrix3d R = model::rotationFromEulerZyx(euler);
  const Eigen::Matrix3d Rref = model::rotationFromEulerZyx(xr.segment<3>(S::kEuler));
  const Eigen::Vector3d e = so3Log(R * Rref.transpose());
  out.f.segment<3>(0) = e;
  out.f.segment<9>(3) = x.segment<9>(S::kPosition) - xr.segment<9>(S::kPosition);
  if (derivatives) {
    // d log(exp(w^) E) = J_l^-1(e) w with w = R E(theta) dtheta (world angular velocity).
    out.dfdx.block<3, 3>(0, S::kEuler) =
        so3LeftJacobianInverse(e) * R * bodyRatesFromEulerRates(euler);
    out.dfdx.block<9, 9>(3, S::kPosition).setIdentity();
  }
  const FootReferences* feet = references_ ? references_->feet.get() : nullptr;
  const model::Model& m = *robot_->model;
  KinematicsScratch& scratch = threadScratch(m);
  updateKinematics(m, x, u, scratch);
  const int contacts = numContacts(info.mode);
  const double weightShare =
      contacts > 0 ? (feet ? feet->massTimesGravity : robot_->totalMass * 9.81) / contacts : 0.0;
  for (int l = 0; l < kNumLegs; ++l) {
    const int r = 12 + 15 * l;
    const FrameKinematics& fk =
        frameKinematics(m, robot_->footFrames[static_cast<std::size_t>(l)], scratch);
    const Eigen::Vector3d pRef = feet ? feet->position(l, info.time) : fk.position;
    const Eigen::Vector3d vRef = feet ? feet->velocity(l, info.time) : Eigen::Vector3d::Zero();
    out.f.segment<3>(r) = x.segment<3>(S::kJoints + 3 * l) - xr.segment<3>(S::kJoints + 3 * l);
    out.f.segment<3>(r + 3) = u.segment<3>(S::kJointVelocities + 3 * l);
    out.f.segment<3>(r + 6) = fk.position - pRef;
    out.f.segment<3>(r + 9) = fk.velocity - vRef;
    Eigen::Vector3d lambdaRef = Eigen::Vector3d::Zero();
    if (inContact(info.mode, l))
      lambdaRef.z() = weightShare;
    out.f.segment<3>(r + 12) = u.segment<3>(S::kForces + 3 * l) - lambdaRef;
    if (derivatives) {
      out.dfdx.block<3, 3>(r, S::kJoints + 3 * l).setIdentity();
      out.dfdu.block<3, 3>(r + 3, S::kJointVelocities + 3 * l).setIdentity();
      out.dfdx.block<3, 24>(r + 6, 0) = fk.positionByX;
      out.dfdx.block<3, 24>(r + 9, 0) = fk.velocityByX;
      out.dfdu.block<3, 24>(r + 9, 0) = fk.velocityByU;
      out.dfdu.block<3, 3>(r + 12, S::kForces + 3 * l).setIdentity();
    }
  }
}

}  // namespace pmpc::locomotion
