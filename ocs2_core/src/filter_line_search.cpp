#include "ocs2_core/sqp/filter_line_search.h"

#include <algorithm>
#include <cmath>

namespace ocs2 {

std::string toString(StepBranch branch) {
  switch (branch) {
    case StepBranch::Rejected:
      return "rejected";
    case StepBranch::ConstraintDecrease:
      return "constraint";
    case StepBranch::Armijo:
      return "armijo";
    case StepBranch::CostOrConstraint:
      return "dual";
  }
  return "?";
}

StepBranch filterAcceptance(const LineSearchSettings& s, const MeritPoint& current,
                            const MeritPoint& candidate, scalar_t alpha,
                            scalar_t directionalDerivative) {
  if (!std::isfinite(candidate.cost) || !std::isfinite(candidate.theta)) {
    return StepBranch::Rejected;
  }
  const bool constraintDecrease = candidate.theta < (1.0 - s.gammaTheta) * current.theta;
  if (candidate.theta > s.thetaMax) {
    // Line 9: high violation, only a decrease of the violation is accepted.
    return constraintDecrease ? StepBranch::ConstraintDecrease : StepBranch::Rejected;
  }
  if (std::max(candidate.theta, current.theta) < s.thetaMin && directionalDerivative < 0.0) {
    // Line 13: low violation and a descent direction: Armijo condition (line 14).
    return candidate.cost < current.cost + s.eta * alpha * directionalDerivative
               ? StepBranch::Armijo
               : StepBranch::Rejected;
  }
  // Line 18.
  if (candidate.cost < current.cost - s.gammaPhi * current.theta || constraintDecrease) {
    return StepBranch::CostOrConstraint;
  }
  return StepBranch::Rejected;
}

}  // namespace ocs2
