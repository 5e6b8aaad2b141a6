#include "perceptive_mpc/locomotion/torque_limit_constraint.h"

#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "perceptive_mpc/locomotion/foot_kinematics.h"
#include "perceptive_mpc/locomotion/switched_model_state.h"
#include "perceptive_mpc/model/euler_zyx.h"

namespace pmpc::locomotion {

using S = SwitchedModelState;

TorqueLimitConstraint::TorqueLimitConstraint(std::shared_ptr<const LocomotionModel> robot,
                                             double limitScale)
    : robot_(std::move(robot)) {
  if (!(limitScale > 0.0))
    throw std::invalid_argument("TorqueLimitConstraint: limitScale must be > 0");
  for (int j = 0; j < 12; ++j) {
    const double effort = robot_->model->jointLimits.at(static_cast<std::size_t>(j)).effort;
    if (!(effort > 0.0)) {
      throw std::invalid_argument("TorqueLimitConstraint: joint " + std::to_string(j) +
                                  " has no positive effort limit in the URDF");
    }
    limit_[j] = limitScale * effort;
  }
}

void TorqueLimitConstraint::value(const ocs2::StageInfo&, const ocs2::vector_t& x,
                                  const ocs2::vector_t& u, ocs2::vector_t& c) const {
  thread_local ocs2::VectorFunctionLinearApproximation scratch;
  evaluate(x, u, scratch, false);
  c = scratch.f;
}

void TorqueLimitConstraint::linearization(const ocs2::StageInfo&, const ocs2::vector_t& x,
                                          const ocs2::vector_t& u,
                                          ocs2::VectorFunctionLinearApproximation& out) const {
  evaluate(x, u, out, true);
}

void TorqueLimitConstraint::evaluate(const ocs2::vector_t& x, const ocs2::vector_t& u,
                                     ocs2::VectorFunctionLinearApproximation& out,
                                     bool derivatives) const {
  if (derivatives) {
    out.setZero(24, S::kStateDim, S::kInputDim);
  } else {
    out.f.setZero(24);
  }
  const model::Model& m = *robot_->model;
  KinematicsScratch& scratch = threadScratch(m);
  updateKinematics(m, x, u, scratch);
  const Eigen::Matrix3d& R = scratch.data.worldFromBody[0].rotation;
  std::array<Eigen::Matrix3d, 3> dR{};
  if (derivatives)
    dR = model::rotationDerivativesEulerZyx(x.segment<3>(S::kEuler));
  for (int l = 0; l < kNumLegs; ++l) {
    const auto li = static_cast<std::size_t>(l);
    const FrameKinematics& fk = frameKinematics(m, robot_->footFrames[li], scratch);
    const Eigen::Matrix3d J = fk.positionByX.middleCols<3>(S::kJoints + 3 * l);  // world
    const Eigen::Vector3d lambda = u.segment<3>(S::kForces + 3 * l);
    const Eigen::Vector3d tau = J.transpose() * lambda;
    out.f.segment<3>(3 * l) = limit_.segment<3>(3 * l) - tau;
    out.f.segment<3>(12 + 3 * l) = tau + limit_.segment<3>(3 * l);
    if (!derivatives)
      continue;
    Eigen::Matrix<double, 3, 24> dTauDx = Eigen::Matrix<double, 3, 24>::Zero();
    // Joint columns z_j x (o - o_j) in world; their derivative w.r.t. joint m of the same chain
    // is z_a x (z_b x (o - o_b)), a the joint nearer the base, b the other (revolute chain).
    const int footBody = m.frames.at(static_cast<std::size_t>(robot_->footFrames[li])).body;
    std::array<int, 3> bodies{};
    for (int k = footBody, n = 2; k > 0 && n >= 0; k = m.bodies[static_cast<std::size_t>(k)].parent)
      bodies[static_cast<std::size_t>(n--)] = k;  // hip, thigh, shank
    std::array<Eigen::Vector3d, 3> axis, origin;
    for (std::size_t j = 0; j < 3; ++j) {
      const auto& pose = scratch.data.worldFromBody[static_cast<std::size_t>(bodies[j])];
      axis[j] = pose.rotation * m.bodies[static_cast<std::size_t>(bodies[j])].axis;
      origin[j] = pose.translation;
    }
    for (std::size_t j = 0; j < 3; ++j) {
      for (std::size_t k = 0; k < 3; ++k) {
        const std::size_t a = std::min(j, k), b = std::max(j, k);
        const Eigen::Vector3d dColumn = axis[a].cross(axis[b].cross(fk.position - origin[b]));
        dTauDx(static_cast<int>(j), S::kJoints + 3 * l + static_cast<int>(k)) = lambda.dot(dColumn);
      }
    }
    // Base orientation: J_world = R J_base, so dJ/dtheta_e = dR_e R' J.
    for (int e = 0; e < 3; ++e) {
      const Eigen::Matrix3d dJ = dR[static_cast<std::size_t>(e)] * R.transpose() * J;
      dTauDx.col(S::kEuler + e) = dJ.transpose() * lambda;
    }
    out.dfdx.middleRows<3>(3 * l) = -dTauDx;
    out.dfdx.middleRows<3>(12 + 3 * l) = dTauDx;
    out.dfdu.block<3, 3>(3 * l, S::kForces + 3 * l) = -J.transpose();
    out.dfdu.block<3, 3>(12 + 3 * l, S::kForces + 3 * l) = J.transpose();
  }
}

}  // namespace pmpc::locomotion
