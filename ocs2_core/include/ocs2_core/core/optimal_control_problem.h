#pragma once

#include <memory>
#include <vector>

#include "ocs2_core/constraint/constraint_terms.h"
#include "ocs2_core/constraint/soft_inequality.h"
#include "ocs2_core/core/initializer.h"
#include "ocs2_core/cost/cost_terms.h"
#include "ocs2_core/dynamics/system_dynamics.h"

namespace ocs2 {

/// The continuous switched optimal control problem (thesis 6.4a):
///   min  Phi(x(T)) + integral L(x, u, t) dt
///   s.t. x' = f(x, u, t; mode), x+ = J(x-) at events,
///        g(x, u, t) = 0        (state-input equalities, full row rank in u; projected, 6.33)
///        h(x, u, t) >= 0       (soft: relaxed barrier costs, 6.18; listed in softInequalities)
///        c(x, u, t) >= 0       (hard, linearized per stage; solved by the interior-point QP)
/// Terms are shared, immutable and thread-safe; several solvers (SQP, SLQ) can hold one problem.
struct OptimalControlProblem {
  std::shared_ptr<const SystemDynamics> dynamics;
  std::vector<std::shared_ptr<const StageCost>> stageCosts;
  std::vector<std::shared_ptr<const RelaxedBarrierCost>> softInequalities;
  std::vector<std::shared_ptr<const TerminalCost>> terminalCosts;
  std::vector<std::shared_ptr<const StateInputConstraint>> equalityConstraints;
  std::vector<std::shared_ptr<const StateInputConstraint>> hardInequalities;
  /// Optional warm start of nodes the shift cannot supply (initializer.h). Not carried over by
  /// makeLoopshapingProblem (its variables differ).
  std::shared_ptr<const Initializer> initializer;

  int stateDim() const { return dynamics->stateDim(); }
  int inputDim() const { return dynamics->inputDim(); }
  /// Throws std::invalid_argument naming the first missing or null term.
  void validate() const;
};

}  // namespace ocs2
