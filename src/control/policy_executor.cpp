#include "perceptive_mpc/control/policy_executor.h"

#include <stdexcept>
#include <string>

#include "ocs2_core/core/target_trajectories.h"

namespace pmpc::control {

PolicyExecutor::PolicyExecutor(int stateDim, int inputDim, PolicyExecutorSettings settings)
    : nx_(stateDim), nu_(inputDim), settings_(settings) {
  if (stateDim < 1 || inputDim < 1 || !(settings.maxPolicyAge > 0.0)) {
    throw std::invalid_argument("PolicyExecutor: dimensions must be >= 1 and maxPolicyAge > 0");
  }
  nominalState_.setZero(nx_);
  nominalInput_.setZero(nu_);
  input_.setZero(nu_);
  deviation_.setZero(nx_);
}

ExecutionStatus PolicyExecutor::execute(const std::shared_ptr<const ocs2::Policy>& policy, double t,
                                        const Eigen::VectorXd& x) {
  if (x.size() != nx_) {
    throw std::invalid_argument("PolicyExecutor: state has " + std::to_string(x.size()) +
                                " entries, expected " + std::to_string(nx_));
  }
  if (!policy || policy->empty()) {
    ++fallbacks_;
    return ExecutionStatus::kNoPolicy;
  }
  const ocs2::Policy& p = *policy;
  if (t - p.startTime() > settings_.maxPolicyAge || t > p.finalTime() || t < p.startTime()) {
    ++fallbacks_;
    return ExecutionStatus::kStalePolicy;
  }
  if (p.states.front().size() != nx_ || p.inputs.front().size() != nu_ ||
      p.gains.front().rows() != nu_ || p.gains.front().cols() != nx_) {
    throw std::invalid_argument("PolicyExecutor: policy dimensions differ from " +
                                std::to_string(nx_) + " states, " + std::to_string(nu_) +
                                " inputs");
  }
  p.nominal(t, nominalState_, nominalInput_);
  deviation_ = x - nominalState_;
  input_ = nominalInput_;
  // Same interpolation rule as ocs2::Policy (right limit at duplicate event times).
  const ocs2::InterpolationIndex index = ocs2::findInterpolationIndex(p.times, t);
  const auto i = static_cast<size_t>(index.index);
  if (index.weight == 0.0 || i + 1 >= p.times.size()) {
    input_.noalias() += p.gains[i] * deviation_;
  } else {
    input_.noalias() += (1.0 - index.weight) * (p.gains[i] * deviation_);
    input_.noalias() += index.weight * (p.gains[i + 1] * deviation_);
  }
  ++executed_;
  return ExecutionStatus::kPolicy;
}

}  // namespace pmpc::control
