#pragma once

#include <memory>
#include <string>

#include "ocs2_core/mpc/mpc.h"
#include "ocs2_core/policy/policy.h"
#include "ocs2_core/slq/slq_solver.h"

namespace ocs2 {

/// Outcome of one SLQ-MPC update. success == false comes with status + message, and the policy
/// served (policy(), the PolicyBuffer) and the next warm start stay the last valid ones.
struct SlqMpcUpdate {
  bool success = false;
  SlqStatus status = SlqStatus::IterationLimit;
  std::string message;
  int iterations = 0;
  scalar_t cost = 0.0;   ///< rollout cost of the published policy (on success)
  scalar_t merit = 0.0;  ///< cost + equality penalty
  /// Merit of the warm start's rollout from the new state, before the first step (an accepted
  /// step always ends below it).
  scalar_t initialMerit = 0.0;
  SlqTiming timing;
};

/// Receding-horizon SLQ (thesis ch. 3: SLQ-MPC): (t, x_hat, targets, mode schedule) -> Policy
/// over [t, t + T], the same Policy type as the SQP's Mpc. Real-time iteration: by default one
/// SLQ iteration per update (SlqSettings::maxIterations). Warm start: the first rollout of an
/// update applies the previous policy u*(t) + K(t)(x - x*(t)) from the new state (held beyond its
/// end), so a feedback policy that was tracking well starts the new solve near the optimum.
/// Failures (rollout divergence, NaN/Inf in the model, no merit decrease, Riccati failure) are
/// data: status + message; the last valid policy keeps being served and warm-starts the next
/// update.
class SlqMpc {
 public:
  /// settings.maxIterations is the number of SLQ iterations per update (1 = RTI).
  SlqMpc(std::shared_ptr<const OptimalControlProblem> problem, SlqSettings settings,
         MpcSettings mpcSettings, std::shared_ptr<PolicyBuffer> buffer = nullptr);

  SlqMpcUpdate update(scalar_t t, const vector_t& x, const TargetTrajectories& targets,
                      const ModeSchedule& modeSchedule);
  /// Warm start of the next update (e.g. a stabilizing LQR policy before the first one: single
  /// shooting rolls it out from the measured state). Does not change the served policy.
  void setInitialGuess(const Policy& guess) { solver_.setInitialGuess(guess); }
  /// Last valid policy (empty before the first successful update).
  const Policy& policy() const { return policy_; }
  const SlqSolver& solver() const { return solver_; }
  /// Number of failed updates since construction / reset (a failed update is never fatal).
  int failedUpdates() const { return failedUpdates_; }
  void reset();

 private:
  MpcSettings settings_;
  SlqSolver solver_;
  std::shared_ptr<PolicyBuffer> buffer_;
  Policy policy_;
  int failedUpdates_ = 0;
};

}  // namespace ocs2
