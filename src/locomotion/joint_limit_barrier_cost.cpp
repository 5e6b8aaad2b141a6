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

void JointLimitBarrierCost::addQuadraticApproximation(
    const ocs2::StageInfo&, const ocs2::vector_t& x, const ocs2::vector_t& u,
    ocs2::ScalarFunctionQuadraticApproximation& acc) const {
  for (int j = 0; j < 12; ++j) {
    const int iq = S::kJoints + j, iv = S::kJointVelocities + j;
    // h = upper - q (dh/dq = -1) and h = q - lower (dh/dq = +1); same for the velocity rows.
    const auto up = ocs2::relaxedBarrier(upper_[j] - x[iq], mu_, delta_);
    const auto lo = ocs2::relaxedBarrier(x[iq] - lower_[j], mu_, delta_);
    const auto vUp = ocs2::relaxedBarrier(velocity_[j] - u[iv], mu_, delta_);
    const auto vLo = ocs2::relaxedBarrier(u[iv] + velocity_[j], mu_, delta_);
    acc.f += up.value + lo.value + vUp.value + vLo.value;
    acc.dfdx[iq] += lo.first - up.first;
    acc.dfdxx(iq, iq) += up.second + lo.second;
    acc.dfdu[iv] += vLo.first - vUp.first;
    acc.dfduu(iv, iv) += vUp.second + vLo.second;
  }
}

}  // namespace pmpc::locomotion
