#pragma once

#include <vector>

#include "ocs2_core/core/types.h"

namespace ocs2 {

/// One interior-point iteration as the solver saw it (for benchmarks and tuning).
struct InteriorPointIterationLog {
  scalar_t mu = 0.0;           ///< s'z/m before the step
  scalar_t residual = 0.0;     ///< max-abs linear KKT residual before the step
  scalar_t alphaAffine = 0.0;  ///< step to the boundary of the predictor
  scalar_t sigma = 0.0;        ///< centering parameter of the corrector
  scalar_t alpha = 0.0;        ///< step taken
  bool centeredFallback = false;
};

/// Thread CPU time [ms] per phase of InteriorPointSolver::solve and the iteration log; filled
/// only when a profile is attached (InteriorPointSolver::setProfile), so normal solves pay
/// nothing for it.
struct InteriorPointProfile {
  double factorizationMs = 0.0;     ///< Riccati factorization with the fused predictor sweep
  double backSubstitutionMs = 0.0;  ///< corrector (and fallback) vector sweeps
  double residualMs = 0.0;          ///< recomputed KKT residuals
  double newtonSystemMs = 0.0;      ///< W = z/s, Hessian terms and right-hand sides
  double stepMs = 0.0;              ///< ds, dz, step lengths, iterate and residual updates
  double completionMs = 0.0;        ///< active-set completion (factorization + residuals)
  double totalMs = 0.0;
  int residualEvaluations = 0;
  int completionAttempts = 0;
  int completionSolves = 0;  ///< Riccati solves of the completion (attempts + corrections)
  bool completed = false;    ///< the solution is the active-set completion's
  std::vector<InteriorPointIterationLog> iterations;
  void clear() { *this = InteriorPointProfile(); }
};

}  // namespace ocs2
