#pragma once

#include "ocs2_core/loopshaping/loopshaping.h"
#include "ocs2_core/policy/policy.h"

namespace ocs2 {

/// The system-input feedback policy of eq. (3.19) from the policy of the loopshaped problem.
/// For the inverse pattern (state x~ = [x; x_s], input nu, u = C_s x_s + D_s nu) the augmented
/// policy nu(x~, t) = nu* + [K_nu,x  K_nu,xs] (x~ - x~*) substituted into the filter output gives
///   u(x~, t) = C_s x_s* + D_s nu* + [D_s K_nu,x   D_s K_nu,xs + C_s] (x~ - x~*),
/// returned as a Policy over the augmented state whose inputs are u* and whose gains are the
/// first block row of (3.19) (nu x (nx + nu)). The filter state is part of the feedback: the
/// executing loop must propagate x_s (x_s' = A_s x_s + B_s nu) or measure it.
/// For the output pattern the augmented input already is u: the policy is returned unchanged.
/// Throws std::invalid_argument if the policy's dimensions do not match the realization.
Policy loopshapingSystemPolicy(const FilterRealization& inverseRealization,
                               LoopshapingPattern pattern, int originalStateDim,
                               const Policy& augmentedPolicy);

}  // namespace ocs2
