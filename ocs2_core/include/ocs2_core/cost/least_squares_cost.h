#pragma once

#include <memory>

#include "ocs2_core/cost/cost_terms.h"

namespace ocs2 {

/// Residual eps(x, u, t) of a nonlinear least-squares cost, with its Jacobians.
class LeastSquaresResidual {
 public:
  virtual ~LeastSquaresResidual() = default;
  virtual int residualDim() const = 0;
  virtual void residual(const StageInfo& info, const vector_t& x, const vector_t& u,
                        vector_t& eps) const = 0;
  virtual void residualLinearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                                     VectorFunctionLinearApproximation& out) const = 0;
};

/// L = 1/2 ||eps(x, u, t)||^2_W with the Generalized Gauss-Newton Hessian (6.31):
///   d2L ~ J' W J, J = [deps/dx deps/du]; gradient J' W eps (exact).
/// The GGN model is p.s.d. for W p.s.d., so the QP stays convex.
class LeastSquaresCost : public StageCost {
 public:
  /// Throws std::invalid_argument if W is not square of size residualDim().
  LeastSquaresCost(std::shared_ptr<const LeastSquaresResidual> residual, matrix_t W);
  scalar_t value(const StageInfo& info, const vector_t& x, const vector_t& u) const override;
  void addQuadraticApproximation(const StageInfo& info, const vector_t& x, const vector_t& u,
                                 ScalarFunctionQuadraticApproximation& acc) const override;

 private:
  std::shared_ptr<const LeastSquaresResidual> residual_;
  matrix_t W_;
};

}  // namespace ocs2
