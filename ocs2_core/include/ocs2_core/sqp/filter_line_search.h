#pragma once

#include <string>

#include "ocs2_core/core/types.h"

namespace ocs2 {

/// Constants of Algorithm 4 (thesis defaults).
struct LineSearchSettings {
  scalar_t alphaMin = 1e-4;
  scalar_t thetaMax = 1e-2;
  scalar_t thetaMin = 1e-6;
  scalar_t eta = 1e-4;
  scalar_t gammaPhi = 1e-6;
  scalar_t gammaTheta = 1e-6;
  scalar_t gammaAlpha = 0.5;
};

/// Branch of Algorithm 4 that accepted a step.
enum class StepBranch {
  Rejected,            ///< no alpha >= alphaMin accepted: w_{i+1} = w_i (line 29)
  ConstraintDecrease,  ///< theta above theta_max and decreasing (lines 9-11)
  Armijo,              ///< low violation, descent direction, Armijo decrease (lines 13-15)
  CostOrConstraint,    ///< cost or constraint decrease (line 18, "dual")
};
std::string toString(StepBranch branch);

/// Cost phi and constraint violation theta (6.36) of one candidate.
struct MeritPoint {
  scalar_t cost = 0.0;
  scalar_t theta = 0.0;
};

struct LineSearchResult {
  bool accepted = false;
  scalar_t alpha = 0.0;
  StepBranch branch = StepBranch::Rejected;
  MeritPoint merit;  ///< of the accepted point (of the current one if rejected)
  int evaluations = 0;
};

/// Acceptance test of Algorithm 4, lines 9-21, for one alpha.
StepBranch filterAcceptance(const LineSearchSettings& settings, const MeritPoint& current,
                            const MeritPoint& candidate, scalar_t alpha,
                            scalar_t directionalDerivative);

/// Backtracking filter line search (Algorithm 4): alpha = 1, gammaAlpha, ... >= alphaMin.
/// evaluate(alpha) returns the merit of w_i + alpha dw. directionalDerivative = grad(phi)'dw.
template <typename Evaluate>
LineSearchResult filterLineSearch(const LineSearchSettings& settings, const MeritPoint& current,
                                  scalar_t directionalDerivative, Evaluate&& evaluate) {
  LineSearchResult result;
  result.merit = current;
  for (scalar_t alpha = 1.0; alpha >= settings.alphaMin; alpha *= settings.gammaAlpha) {
    const MeritPoint candidate = evaluate(alpha);
    ++result.evaluations;
    const StepBranch branch =
        filterAcceptance(settings, current, candidate, alpha, directionalDerivative);
    if (branch != StepBranch::Rejected) {
      result.accepted = true;
      result.alpha = alpha;
      result.branch = branch;
      result.merit = candidate;
      return result;
    }
  }
  return result;
}

}  // namespace ocs2
