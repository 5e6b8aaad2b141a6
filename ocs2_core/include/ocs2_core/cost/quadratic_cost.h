#pragma once

#include "ocs2_core/cost/cost_terms.h"

namespace ocs2 {

/// L = 1/2 dx'Q dx + du'P dx + 1/2 du'R du, dx = x - x_ref(t), du = u - u_ref(t).
/// Without targets the references are zero.
class QuadraticStageCost : public StageCost {
 public:
  /// P is nu x nx (zero when empty). Throws std::invalid_argument on inconsistent sizes.
  QuadraticStageCost(matrix_t Q, matrix_t R, matrix_t P = matrix_t());
  scalar_t value(const StageInfo& info, const vector_t& x, const vector_t& u) const override;
  void addQuadraticApproximation(const StageInfo& info, const vector_t& x, const vector_t& u,
                                 ScalarFunctionQuadraticApproximation& acc) const override;

 private:
  matrix_t Q_, R_, P_;
};

/// Phi = 1/2 (x - x_ref(T))' S (x - x_ref(T))   (the form of (6.24)).
class QuadraticTerminalCost : public TerminalCost {
 public:
  explicit QuadraticTerminalCost(matrix_t S);
  scalar_t value(const StageInfo& info, const vector_t& x) const override;
  void addQuadraticApproximation(const StageInfo& info, const vector_t& x,
                                 ScalarFunctionQuadraticApproximation& acc) const override;
  const matrix_t& weight() const { return S_; }

 private:
  matrix_t S_;
};

}  // namespace ocs2
