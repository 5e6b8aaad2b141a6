#include "ocs2_core/mpc/mpc.h"

#include <stdexcept>

namespace ocs2 {

Mpc::Mpc(std::shared_ptr<const OptimalControlProblem> problem, SqpSettings sqpSettings,
         MpcSettings mpcSettings, std::shared_ptr<PolicyBuffer> buffer)
    : settings_(mpcSettings), solver_(std::move(problem), sqpSettings), buffer_(std::move(buffer)) {
  if (!(settings_.horizon > 0.0)) {
    throw std::invalid_argument("Mpc: horizon must be > 0");
  }
}

void Mpc::reset() {
  solver_.reset();
  policy_ = Policy();
}

MpcUpdate Mpc::update(scalar_t t, const vector_t& x, const TargetTrajectories& targets,
                      const ModeSchedule& modeSchedule) {
  const SqpResult result = solver_.solve(t, x, t + settings_.horizon, modeSchedule, targets);
  MpcUpdate out;
  out.success = result.success;
  out.status = result.status;
  out.message = result.message;
  out.iterations = result.iterations;
  out.cost = result.finalCost;
  out.theta = result.finalTheta;
  out.timing.lqMs = result.timing.lqMs;
  out.timing.qpMs = result.timing.qpMs;
  out.timing.lineSearchMs = result.timing.lineSearchMs;
  out.timing.totalMs = result.timing.totalMs;
  if (!result.metrics.empty()) {
    out.lastIteration = result.metrics.back();
  }
  if (result.success) {
    policy_ = solver_.policy();
    if (buffer_) {
      buffer_->publish(policy_);
    }
  }
  return out;
}

}  // namespace ocs2
