#pragma once

#include <complex>
#include <memory>
#include <vector>

#include "ocs2_core/core/optimal_control_problem.h"

namespace ocs2 {

/// First-order SISO shaping function r(s) = (b1 s + b0) / (a1 s + a0) on one input (2.7).
struct ShapingFilter {
  scalar_t b1 = 0.0, b0 = 1.0, a1 = 0.0, a0 = 1.0;
  /// r(s) = (1 + beta s) / (1 + alpha s)   (2.7)
  static ShapingFilter leadLag(scalar_t alpha, scalar_t beta) { return {beta, 1.0, alpha, 1.0}; }
  /// r(s) = gain s / (s + pole): the thesis' 4s/(s+100) (forces) and 3s/(s+50) (joint velocities).
  static ShapingFilter highPass(scalar_t gain, scalar_t pole) { return {gain, 0.0, 1.0, pole}; }
  std::complex<scalar_t> response(scalar_t omega) const;
};

/// Diagonal state-space realization x_f' = A x_f + B w, y = C x_f + D w (one state per input).
struct FilterRealization {
  vector_t A, B, C, D;
  std::complex<scalar_t> response(int input, scalar_t omega) const;
};

/// (A_r, B_r, C_r, D_r) of r: u -> nu (2.12). Needs a1 != 0 (r proper).
FilterRealization realizeShaping(const std::vector<ShapingFilter>& filters);
/// (A_s, B_s, C_s, D_s) of s = r^{-1}: nu -> u (2.14). Needs b1 != 0 (D_s != 0, no pure state
/// constraints).
FilterRealization realizeInverseShaping(const std::vector<ShapingFilter>& filters);

enum class LoopshapingPattern {
  /// (2.12)-(2.13): state [x; x_r], input u, cost on nu = C_r x_r + D_r u; constraints unchanged.
  Output,
  /// (2.14)-(2.15) / (6.9), the thesis' choice: state [x; x_s], input nu, u = C_s x_s + D_s nu
  /// substituted into dynamics, costs and constraints; cost on the auxiliary input nu.
  Inverse,
};

/// Builds the frequency-shaped problem around ANY problem: augmented dynamics (jump maps keep
/// the filter state), every cost, soft inequality, equality and hard inequality re-expressed in
/// the augmented variables (chain rule through u = C_s x_s + D_s nu for the inverse pattern),
/// terminal costs extended with zeros, plus 1/2 nu' R_nu nu on the filtered input. The original
/// targets are used unchanged (terms see the original-size x and u).
std::shared_ptr<OptimalControlProblem> makeLoopshapingProblem(
    const std::shared_ptr<const OptimalControlProblem>& original,
    const std::vector<ShapingFilter>& filters, LoopshapingPattern pattern, const matrix_t& Rnu);

/// Original input u of an augmented (state, input) pair.
vector_t loopshapingSystemInput(const FilterRealization& realization, LoopshapingPattern pattern,
                                int originalStateDim, const vector_t& augmentedState,
                                const vector_t& augmentedInput);

}  // namespace ocs2
