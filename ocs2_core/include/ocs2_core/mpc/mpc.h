#pragma once

#include <memory>
#include <string>

#include "ocs2_core/policy/policy.h"
#include "ocs2_core/sqp/sqp_solver.h"

namespace ocs2 {

struct MpcSettings {
  scalar_t horizon = 1.0;  ///< [s] (thesis: 1 s, dt ~ 0.015 s, one SQP iteration per update)
};

/// Timing breakdown of one update [ms].
struct MpcTiming {
  scalar_t lqMs = 0.0;
  scalar_t qpMs = 0.0;
  scalar_t lineSearchMs = 0.0;
  scalar_t totalMs = 0.0;
};

struct MpcUpdate {
  bool success = false;
  SqpStatus status = SqpStatus::IterationLimit;
  std::string message;
  int iterations = 0;
  scalar_t cost = 0.0;
  scalar_t theta = 0.0;
  MpcTiming timing;
  /// Metrics of the last SQP iteration of this update (merit, theta, accepted step size and
  /// line-search branch, min soft constraint): what `pmpc plan --log` records per update.
  SqpIterationMetrics lastIteration;
};

/// Receding-horizon wrapper: (t, x_hat, targets, mode schedule) -> Policy over [t, t + T].
/// Each update warm-starts from the previous solution shifted onto the new grid. A failed
/// update (status + message) keeps the last valid policy, which policy() and the optional
/// PolicyBuffer keep serving.
class Mpc {
 public:
  Mpc(std::shared_ptr<const OptimalControlProblem> problem, SqpSettings sqpSettings,
      MpcSettings mpcSettings, std::shared_ptr<PolicyBuffer> buffer = nullptr);

  MpcUpdate update(scalar_t t, const vector_t& x, const TargetTrajectories& targets,
                   const ModeSchedule& modeSchedule);
  /// Last valid policy (empty before the first successful update).
  const Policy& policy() const { return policy_; }
  const SqpSolver& solver() const { return solver_; }
  void reset();

 private:
  MpcSettings settings_;
  SqpSolver solver_;
  std::shared_ptr<PolicyBuffer> buffer_;
  Policy policy_;
};

}  // namespace ocs2
