#include "pmpc_wbc/whole_body_controller.h"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace pmpc::wbc {

WholeBodyController::WholeBodyController(const model::Model& robot,
                                         const std::vector<std::string>& footFrames,
                                         const WbcSettings& settings)
    : model_(robot, footFrames, settings), data_(model_), resolver_(settings) {
  x_.setZero();
}

void WholeBodyController::reset() {
  inSwing_ = {{false, false, false, false}};
  integratedWbcAcceleration_.setZero();
  swingStartVelocity_.setZero();
}

const WbcSolution& WholeBodyController::update(const Vector18d& q, const Vector18d& v,
                                               const WbcReference& reference, double dt) {
  if (!q.allFinite() || !v.allFinite() || !(dt >= 0.0)) {
    throw std::invalid_argument("WholeBodyController::update: non-finite state or negative dt");
  }
  const WbcSettings& settings = model_.settings;
  buildWbcTasks(model_, data_, q, v, reference);
  const WbcTasks& tasks = data_.tasks;
  solution_.success = resolver_.solve(tasks, settings.resolution, x_);
  solution_.inequalitiesRelaxed = resolver_.inequalitiesRelaxed();
  solution_.accelerations = x_.head<18>();
  solution_.contactForces = x_.tail<12>();
  solution_.wbcTorques.noalias() = tasks.torqueMap * x_;
  solution_.wbcTorques += tasks.torqueOffset;
  solution_.torques = solution_.wbcTorques;

  for (int leg = 0; leg < 4; ++leg) {
    const auto l = static_cast<size_t>(leg);
    const int j = 3 * leg;
    const auto qd = v.segment<3>(6 + j);
    if (!reference.contact[l]) {
      if (!inSwing_[l]) {  // swing starts: t0_sw
        inSwing_[l] = true;
        swingStartVelocity_.segment<3>(j) = qd;
        integratedWbcAcceleration_.segment<3>(j).setZero();
      }
      const Eigen::Vector3d error =
          (qd - swingStartVelocity_.segment<3>(j)) - integratedWbcAcceleration_.segment<3>(j);
      solution_.torques.segment<3>(j) -= settings.swingIntegralGain * error;
      integratedWbcAcceleration_.segment<3>(j) += dt * solution_.accelerations.segment<3>(6 + j);
    } else {
      inSwing_[l] = false;
      // Contact-consistent joint velocity: J_leg qd = -J_base v_base (foot at rest).
      const auto& jacobian = data_.footJacobians[l];
      const Eigen::Matrix3d legJacobian = jacobian.block<3, 3>(0, 6 + j);
      const Eigen::Vector3d baseMotion = jacobian.leftCols<6>() * v.head<6>();
      Eigen::Vector3d consistentVelocity = Eigen::Vector3d::Zero();
      if (std::abs(legJacobian.determinant()) > 1e-9) {
        consistentVelocity = -(legJacobian.inverse() * baseMotion);
      }
      solution_.torques.segment<3>(j) +=
          settings.stanceKp * (reference.jointPositions.segment<3>(j) - q.segment<3>(6 + j)) +
          settings.stanceKd * (consistentVelocity - qd);
    }
  }
  return solution_;
}

}  // namespace pmpc::wbc
