#pragma once

#include <memory>

#include "ocs2_core/policy/policy.h"

namespace pmpc::control {

/// Why the executor produced the input it did.
enum class ExecutionStatus {
  kPolicy,       ///< u = u*(t) + K(t) (x - x*(t)) from a fresh policy
  kNoPolicy,     ///< none received yet: stance-hold fallback
  kStalePolicy,  ///< older than maxPolicyAge, or t past its horizon: stance-hold fallback
};

struct PolicyExecutorSettings {
  /// A policy is stale when t - policy.startTime() exceeds this [s] (MPC runs at 100 Hz: a few
  /// missed updates are tolerated, the feedback gains keep the motion stable meanwhile).
  double maxPolicyAge = 0.1;
};

/// Executes the MPC feedback policy at the control rate (thesis 6.6 / ch. 3): linear
/// interpolation of x*, u*, K at t and u = u* + K (x - x*). Never blocks: the caller passes the
/// latest snapshot (PolicyBuffer::latest()); too old or absent -> the caller's stance-hold
/// fallback, counted here. No allocation per call once sized (nx, nu fixed at construction).
class PolicyExecutor {
 public:
  PolicyExecutor(int stateDim, int inputDim, PolicyExecutorSettings settings = {});

  /// Evaluates the policy at (t, x). On kPolicy, input(), nominalState(), nominalInput() hold
  /// the result; otherwise they are left unchanged and the fallback counter is incremented.
  /// Throws std::invalid_argument if x or the policy have the wrong dimensions.
  ExecutionStatus execute(const std::shared_ptr<const ocs2::Policy>& policy, double t,
                          const Eigen::VectorXd& x);

  const Eigen::VectorXd& input() const { return input_; }
  const Eigen::VectorXd& nominalState() const { return nominalState_; }
  const Eigen::VectorXd& nominalInput() const { return nominalInput_; }
  long fallbackCount() const { return fallbacks_; }
  long executedCount() const { return executed_; }
  const PolicyExecutorSettings& settings() const { return settings_; }

 private:
  int nx_, nu_;
  PolicyExecutorSettings settings_;
  Eigen::VectorXd nominalState_, nominalInput_, input_, deviation_;
  long fallbacks_ = 0;
  long executed_ = 0;
};

}  // namespace pmpc::control
