#include "perceptive_mpc/locomotion/joint_limit_barrier_cost.h"

#include <stdexcept>

#include "ocs2_core/constraint/relaxed_barrier.h"
#include "perceptive_mpc/locomotion/switched_model_state.h"

namespace pmpc::locomotion {

using S = SwitchedModelState;

JointLimitBarrierCost::JointLimitBarrierCost(const LocomotionModel& robot, double mu, double delta)
    : mu_(mu), delta_(delta) {
  if (!(mu > 0.0) || !(delta > 0.0))
    throw std::invalid_argument("JointLimitBarrierCost: mu and delta must be > 0");
  for (int j = 0; j < 12; ++j) {
    const auto& lim = robot.model->jointLimits.at(static_cast<std::size_t>(j));
    lower_[j] = lim.lower;
    upper_[j] = lim.upper;
    velocity_[j] = lim.velocity > 0.0 ? lim.velocity : 10.0;  // as JointLimitConstraint
  }
}

double JointLimitBarrierCost::value(const ocs2::StageInfo&, const ocs2::vector_t& x,
                                    const ocs2::vector_t& u) const {
  double sum = 0.0;
  for (int j = 0; j < 12; ++j) {
    const double q = x[S::kJoints + j], qd = u[S::kJointVelocities + j];
    sum += ocs2::relaxedBarrier(upper_[j] - q, mu_, delta_).value +
           ocs2::relaxedBarrier(q - lower_[j], mu_, delta_).value +
           ocs2::relaxedBarrier(velocity_[j] - qd, mu_, delta_).value +
           ocs2::relaxedBarrier(qd + velocity_[j], mu_, delta_).value;
  }
  return sum;
}

JointLimitBarrierCost::JointRows JointLimitBarrierCost::jointRows(int j, const ocs2::vector_t& x,
                                                                  const ocs2::vector_t& u) const {
  const int iq = S::kJoints + j, iv = S::kJointVelocities + j;
  // h = upper - q (dh/dq = -1) and h = q - lower (dh/dq = +1); same for the velocity rows.
  const auto up = ocs2::relaxedBarrier(upper_[j] - x[iq], mu_, delta_);
  const auto lo = ocs2::relaxedBarrier(x[iq] - lower_[j], mu_, delta_);
  const auto vUp = ocs2::relaxedBarrier(velocity_[j] - u[iv], mu_, delta_);
  const auto vLo = ocs2::relaxedBarrier(u[iv] + velocity_[j], mu_, delta_);
  return {up.value + lo.value + vUp.value + vLo.value, lo.first - up.first, up.second + lo.second,
          vLo.first - vUp.first, vUp.second + vLo.second};
}

void JointLimitBarrierCost::addQuadraticApproximation(
    const ocs2::StageInfo&, const ocs2::vector_t& x, const ocs2::vector_t& u,
    ocs2::ScalarFunctionQuadraticApproximation& acc) const {
  for (int j = 0; j < 12; ++j) {
    const int iq = S::kJoints + j, iv = S::kJointVelocities + j;
    const JointRows r = jointRows(j, x, u);
    acc.f += r.value;
    acc.dfdx[iq] += r.positionGradient;
    acc.dfdxx(iq, iq) += r.positionCurvature;
    acc.dfdu[iv] += r.velocityGradient;
    acc.dfduu(iv, iv) += r.velocityCurvature;
  }
}

void JointLimitBarrierCost::addLoopshapedQuadraticApproximation(
    const ocs2::StageInfo&, const ocs2::vector_t& x, const ocs2::vector_t& u,
    const Eigen::VectorXd& C, const Eigen::VectorXd& D,
    ocs2::ScalarFunctionQuadraticApproximation& acc) const {
  // The velocity rows act on u = C s + D nu: gradient g and curvature h of input iv map to
  // s (C g, C h C), nu (D g, D h D) and the cross term (D h C). Values are summed first, as the
  // generic wrapper sums this term's model before adding it.
  const int nx = static_cast<int>(x.size());
  double value = 0.0;
  for (int j = 0; j < 12; ++j) {
    const int iq = S::kJoints + j, iv = S::kJointVelocities + j;
    const JointRows r = jointRows(j, x, u);
    value += r.value;
    acc.dfdx[iq] += r.positionGradient;
    acc.dfdxx(iq, iq) += r.positionCurvature;
    const double g = r.velocityGradient, h = r.velocityCurvature;
    const int is = nx + iv;
    acc.dfdx[is] += C[iv] * g;
    acc.dfdu[iv] += D[iv] * g;
    acc.dfdxx(is, is) += C[iv] * h * C[iv];
    acc.dfdux(iv, is) += D[iv] * h * C[iv];
    acc.dfduu(iv, iv) += D[iv] * h * D[iv];
  }
  acc.f += value;
}

}  // namespace pmpc::locomotion
