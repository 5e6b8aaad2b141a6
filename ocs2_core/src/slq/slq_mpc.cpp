#include "ocs2_core/slq/slq_mpc.h"

#include <stdexcept>

namespace ocs2 {

SlqMpc::SlqMpc(std::shared_ptr<const OptimalControlProblem> problem, SlqSettings settings,
               MpcSettings mpcSettings, std::shared_ptr<PolicyBuffer> buffer)
    : settings_(mpcSettings), solver_(std::move(problem), settings), buffer_(std::move(buffer)) {
  if (!(settings_.horizon > 0.0)) {
    throw std::invalid_argument("SlqMpc: horizon must be > 0");
  }
}

void SlqMpc::reset() {
  solver_.reset();
  policy_ = Policy();
  failedUpdates_ = 0;
}

SlqMpcUpdate SlqMpc::update(scalar_t t, const vector_t& x, const TargetTrajectories& targets,
                            const ModeSchedule& modeSchedule) {
  const SlqResult result = solver_.solve(t, x, t + settings_.horizon, modeSchedule, targets);
  SlqMpcUpdate out;
  out.success = result.success;
  out.status = result.status;
  out.message = result.message;
  out.iterations = result.iterations;
  out.cost = result.finalCost;
  out.merit = result.finalMerit;
  out.initialMerit = result.metrics.empty() ? result.finalMerit : result.metrics.front().merit;
  out.timing = result.timing;
  if (result.success) {
    policy_ = solver_.policy();
    if (buffer_) {
      buffer_->publish(policy_);
    }
  } else {
    ++failedUpdates_;
    // The solver may hold an iterate accepted before the failure: warm-start the next update
    // from the policy that is actually being served.
    if (!policy_.empty()) {
      solver_.setInitialGuess(policy_);
    } else {
      solver_.reset();
    }
  }
  return out;
}

}  // namespace ocs2
