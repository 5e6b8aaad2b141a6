#include "ocs2_core/loopshaping/loopshaping.h"

#include <stdexcept>

#include "ocs2_core/core/thread_scratch.h"

namespace ocs2 {

std::complex<scalar_t> ShapingFilter::response(scalar_t omega) const {
  const std::complex<scalar_t> s(0.0, omega);
  return (b1 * s + b0) / (a1 * s + a0);
}

std::complex<scalar_t> FilterRealization::response(int i, scalar_t omega) const {
  const std::complex<scalar_t> s(0.0, omega);
  return C[i] * B[i] / (s - A[i]) + D[i];
}

namespace {
/// Realization of (n1 s + n0) / (d1 s + d0), d1 != 0: A = -d0/d1, B = 1,
/// C = (n0 - n1 d0 / d1) / d1, D = n1 / d1.
FilterRealization realize(const std::vector<ShapingFilter>& filters, bool inverse) {
  const int n = static_cast<int>(filters.size());
  FilterRealization r;
  r.A.resize(n);
  r.B.resize(n);
  r.C.resize(n);
  r.D.resize(n);
  for (int i = 0; i < n; ++i) {
    const ShapingFilter& f = filters[static_cast<std::size_t>(i)];
    const scalar_t n1 = inverse ? f.a1 : f.b1;
    const scalar_t n0 = inverse ? f.a0 : f.b0;
    const scalar_t d1 = inverse ? f.b1 : f.a1;
    const scalar_t d0 = inverse ? f.b0 : f.a0;
    if (d1 == 0.0) {
      throw std::invalid_argument(inverse ? "loopshaping: s-inverse realization needs b1 != 0"
                                          : "loopshaping: realization of r needs a1 != 0 (proper)");
    }
    r.A[i] = -d0 / d1;
    r.B[i] = 1.0;
    r.C[i] = (n0 - n1 * d0 / d1) / d1;
    r.D[i] = n1 / d1;
  }
  return r;
}

/// Shared view of the augmentation: sizes and the map between augmented and original variables.
struct Augmentation {
  FilterRealization filter;
  LoopshapingPattern pattern;
  int nx = 0;  ///< original state dimension
  int nu = 0;  ///< original input dimension (= number of filters = filter states)

  /// Original (x, u) from the augmented (X, V).
  void original(const vector_t& X, const vector_t& V, vector_t& x, vector_t& u) const {
    x = X.head(nx);
    if (pattern == LoopshapingPattern::Inverse) {
      u = filter.C.cwiseProduct(X.tail(nu)) + filter.D.cwiseProduct(V);
    } else {
      u = V;
    }
  }
  /// Maps a linearization in (x, u) to the augmented (X, V): for the inverse pattern
  /// d/dx_s = d/du C_s, d/dnu = d/du D_s.
  void mapLinearization(const VectorFunctionLinearApproximation& in,
                        VectorFunctionLinearApproximation& out) const {
    const int m = static_cast<int>(in.f.size());
    out.f = in.f;
    out.dfdx.resize(m, nx + nu);
    out.dfdx.leftCols(nx) = in.dfdx;
    if (pattern == LoopshapingPattern::Inverse) {
      out.dfdx.rightCols(nu) = in.dfdu * filter.C.asDiagonal();
      out.dfdu = in.dfdu * filter.D.asDiagonal();
    } else {
      out.dfdx.rightCols(nu).setZero();
      out.dfdu = in.dfdu;
    }
  }
};

class LoopshapingDynamics : public SystemDynamics {
 public:
  LoopshapingDynamics(std::shared_ptr<const SystemDynamics> d, Augmentation a)
      : dyn_(std::move(d)), aug_(std::move(a)) {}
  int stateDim() const override { return aug_.nx + aug_.nu; }
  int inputDim() const override { return aug_.nu; }
  void flowMap(const StageInfo& info, const vector_t& X, const vector_t& V,
               vector_t& dXdt) const override {
    thread_local vector_t x, u, dx;
    aug_.original(X, V, x, u);
    dyn_->flowMap(info, x, u, dx);
    dXdt.resize(stateDim());
    dXdt.head(aug_.nx) = dx;
    // Filter state: x_f' = A x_f + B w with w = nu (inverse) or u (output pattern).
    dXdt.tail(aug_.nu) =
        aug_.filter.A.cwiseProduct(X.tail(aug_.nu)) + aug_.filter.B.cwiseProduct(V);
  }
  void flowMapLinearization(const StageInfo& info, const vector_t& X, const vector_t& V,
                            VectorFunctionLinearApproximation& out) const override {
    thread_local vector_t x, u;
    thread_local VectorFunctionLinearApproximation lin;
    aug_.original(X, V, x, u);
    dyn_->flowMapLinearization(info, x, u, lin);
    const int nx = aug_.nx;
    const int nu = aug_.nu;
    // Sized once (no resize between the original and the augmented shape: no allocation).
    out.f.resize(nx + nu);
    out.dfdx.resize(nx + nu, nx + nu);
    out.dfdu.resize(nx + nu, nu);
    out.f.head(nx) = lin.f;
    out.dfdx.topLeftCorner(nx, nx) = lin.dfdx;
    if (aug_.pattern == LoopshapingPattern::Inverse) {
      out.dfdx.topRightCorner(nx, nu) = lin.dfdu * aug_.filter.C.asDiagonal();
      out.dfdu.topRows(nx) = lin.dfdu * aug_.filter.D.asDiagonal();
    } else {
      out.dfdx.topRightCorner(nx, nu).setZero();
      out.dfdu.topRows(nx) = lin.dfdu;
    }
    out.f.tail(nu) = aug_.filter.A.cwiseProduct(X.tail(nu)) + aug_.filter.B.cwiseProduct(V);
    out.dfdx.bottomRows(nu).setZero();
    out.dfdx.bottomRightCorner(nu, nu) = aug_.filter.A.asDiagonal();
    out.dfdu.bottomRows(nu) = aug_.filter.B.asDiagonal();
  }
  void jumpMap(scalar_t t, int pre, int post, const vector_t& X, vector_t& XPost) const override {
    thread_local vector_t x, xPost;
    x = X.head(aug_.nx);
    dyn_->jumpMap(t, pre, post, x, xPost);
    XPost.resize(X.size());
    XPost.head(aug_.nx) = xPost;
    XPost.tail(aug_.nu) = X.tail(aug_.nu);  // the filter state is continuous
  }
  void jumpMapLinearization(scalar_t t, int pre, int post, const vector_t& X,
                            VectorFunctionLinearApproximation& out) const override {
    thread_local VectorFunctionLinearApproximation lin;
    thread_local vector_t x;
    x = X.head(aug_.nx);
    dyn_->jumpMapLinearization(t, pre, post, x, lin);
    const int n = static_cast<int>(X.size());
    out.f.resize(n);
    out.f.head(aug_.nx) = lin.f;
    out.f.tail(aug_.nu) = X.tail(aug_.nu);
    out.dfdx.setIdentity(n, n);
    out.dfdx.topLeftCorner(aug_.nx, aug_.nx) = lin.dfdx;
    out.dfdu.resize(n, 0);
  }

 private:
  std::shared_ptr<const SystemDynamics> dyn_;
  Augmentation aug_;
};

class LoopshapingStageCost : public StageCost {
 public:
  LoopshapingStageCost(std::shared_ptr<const StageCost> c, Augmentation a)
      : cost_(std::move(c)), aug_(std::move(a)) {}
  scalar_t value(const StageInfo& info, const vector_t& X, const vector_t& V) const override {
    thread_local vector_t x, u;
    aug_.original(X, V, x, u);
    return cost_->value(info, x, u);
  }
  void addQuadraticApproximation(const StageInfo& info, const vector_t& X, const vector_t& V,
                                 ScalarFunctionQuadraticApproximation& acc) const override {
    thread_local vector_t x, u;
    thread_local ScalarFunctionQuadraticApproximation q;
    aug_.original(X, V, x, u);
    const int nx = aug_.nx;
    const int nu = aug_.nu;
    q.setZero(nx, nu);
    cost_->addQuadraticApproximation(info, x, u, q);
    acc.f += q.f;
    acc.dfdx.head(nx) += q.dfdx;
    acc.dfdxx.topLeftCorner(nx, nx) += q.dfdxx;
    if (aug_.pattern == LoopshapingPattern::Inverse) {
      // Chain rule through u = C x_s + D nu (C, D diagonal).
      const auto& C = aug_.filter.C;
      const auto& D = aug_.filter.D;
      acc.dfdx.tail(nu) += C.cwiseProduct(q.dfdu);
      acc.dfdu += D.cwiseProduct(q.dfdu);
      acc.dfdxx.bottomLeftCorner(nu, nx) += C.asDiagonal() * q.dfdux;
      acc.dfdxx.topRightCorner(nx, nu) += q.dfdux.transpose() * C.asDiagonal();
      acc.dfdxx.bottomRightCorner(nu, nu) += C.asDiagonal() * q.dfduu * C.asDiagonal();
      acc.dfdux.leftCols(nx) += D.asDiagonal() * q.dfdux;
      acc.dfdux.rightCols(nu) += D.asDiagonal() * q.dfduu * C.asDiagonal();
      acc.dfduu += D.asDiagonal() * q.dfduu * D.asDiagonal();
    } else {
      acc.dfdu += q.dfdu;
      acc.dfdux.leftCols(nx) += q.dfdux;
      acc.dfduu += q.dfduu;
    }
  }

 private:
  std::shared_ptr<const StageCost> cost_;
  Augmentation aug_;
};

/// 1/2 w'R w on the filtered input: w = nu (inverse) or w = C_r x_r + D_r u (output).
class FilteredInputCost : public StageCost {
 public:
  FilteredInputCost(matrix_t R, Augmentation a) : R_(std::move(R)), aug_(std::move(a)) {}
  scalar_t value(const StageInfo&, const vector_t& X, const vector_t& V) const override {
    thread_local vector_t w;
    filtered(X, V, w);
    return 0.5 * w.dot(R_ * w);
  }
  void addQuadraticApproximation(const StageInfo&, const vector_t& X, const vector_t& V,
                                 ScalarFunctionQuadraticApproximation& acc) const override {
    thread_local vector_t w, Rw;
    filtered(X, V, w);
    Rw.noalias() = R_ * w;
    acc.f += 0.5 * w.dot(Rw);
    const int nx = aug_.nx;
    const int nu = aug_.nu;
    if (aug_.pattern == LoopshapingPattern::Inverse) {
      acc.dfdu += Rw;
      acc.dfduu += R_;
    } else {
      const auto& C = aug_.filter.C;
      const auto& D = aug_.filter.D;
      acc.dfdx.tail(nu) += C.cwiseProduct(Rw);
      acc.dfdu += D.cwiseProduct(Rw);
      acc.dfdxx.bottomRightCorner(nu, nu) += C.asDiagonal() * R_ * C.asDiagonal();
      acc.dfdux.rightCols(nu) += D.asDiagonal() * R_ * C.asDiagonal();
      acc.dfduu += D.asDiagonal() * R_ * D.asDiagonal();
    }
    (void)nx;
  }

 private:
  void filtered(const vector_t& X, const vector_t& V, vector_t& w) const {
    if (aug_.pattern == LoopshapingPattern::Inverse) {
      w = V;
    } else {
      w = aug_.filter.C.cwiseProduct(X.tail(aug_.nu)) + aug_.filter.D.cwiseProduct(V);
    }
  }
  matrix_t R_;
  Augmentation aug_;
};

class LoopshapingTerminalCost : public TerminalCost {
 public:
  LoopshapingTerminalCost(std::shared_ptr<const TerminalCost> c, int nx, int nu)
      : cost_(std::move(c)), nx_(nx), nu_(nu) {}
  scalar_t value(const StageInfo& info, const vector_t& X) const override {
    thread_local vector_t x;  // a plain vector: X.head() would bind to a temporary (allocation)
    x = X.head(nx_);
    return cost_->value(info, x);
  }
  void addQuadraticApproximation(const StageInfo& info, const vector_t& X,
                                 ScalarFunctionQuadraticApproximation& acc) const override {
    thread_local ScalarFunctionQuadraticApproximation q;
    thread_local vector_t x;
    x = X.head(nx_);
    q.setZero(nx_, 0);
    cost_->addQuadraticApproximation(info, x, q);
    acc.f += q.f;
    acc.dfdx.head(nx_) += q.dfdx;
    acc.dfdxx.topLeftCorner(nx_, nx_) += q.dfdxx;
    (void)nu_;
  }

 private:
  std::shared_ptr<const TerminalCost> cost_;
  int nx_, nu_;
};

class LoopshapingConstraint : public StateInputConstraint {
 public:
  LoopshapingConstraint(std::shared_ptr<const StateInputConstraint> c, Augmentation a)
      : c_(std::move(c)), aug_(std::move(a)) {}
  int numConstraints(const StageInfo& info) const override { return c_->numConstraints(info); }
  void value(const StageInfo& info, const vector_t& X, const vector_t& V,
             vector_t& out) const override {
    thread_local vector_t x, u;
    aug_.original(X, V, x, u);
    c_->value(info, x, u, out);
  }
  void linearization(const StageInfo& info, const vector_t& X, const vector_t& V,
                     VectorFunctionLinearApproximation& out) const override {
    thread_local vector_t x, u;  // same sizes for every wrapped term
    // Per term and row count: constraint sizes differ between terms and modes.
    VectorFunctionLinearApproximation& lin =
        threadScratch<VectorFunctionLinearApproximation, LoopshapingConstraint>(
            this, c_->numConstraints(info));
    aug_.original(X, V, x, u);
    c_->linearization(info, x, u, lin);
    aug_.mapLinearization(lin, out);
  }

 private:
  std::shared_ptr<const StateInputConstraint> c_;
  Augmentation aug_;
};

}  // namespace

FilterRealization realizeShaping(const std::vector<ShapingFilter>& filters) {
  return realize(filters, false);
}
FilterRealization realizeInverseShaping(const std::vector<ShapingFilter>& filters) {
  return realize(filters, true);
}

std::shared_ptr<OptimalControlProblem> makeLoopshapingProblem(
    const std::shared_ptr<const OptimalControlProblem>& original,
    const std::vector<ShapingFilter>& filters, LoopshapingPattern pattern, const matrix_t& Rnu) {
  if (!original) {
    throw std::invalid_argument("makeLoopshapingProblem: original problem is null");
  }
  original->validate();
  Augmentation aug;
  aug.nx = original->stateDim();
  aug.nu = original->inputDim();
  aug.pattern = pattern;
  if (static_cast<int>(filters.size()) != aug.nu) {
    throw std::invalid_argument("makeLoopshapingProblem: need one filter per input (" +
                                std::to_string(aug.nu) + ")");
  }
  if (Rnu.rows() != aug.nu || Rnu.cols() != aug.nu) {
    throw std::invalid_argument("makeLoopshapingProblem: Rnu must be nu x nu");
  }
  aug.filter = pattern == LoopshapingPattern::Inverse ? realizeInverseShaping(filters)
                                                      : realizeShaping(filters);
  auto out = std::make_shared<OptimalControlProblem>();
  out->dynamics = std::make_shared<LoopshapingDynamics>(original->dynamics, aug);
  for (const auto& c : original->stageCosts) {
    out->stageCosts.push_back(std::make_shared<LoopshapingStageCost>(c, aug));
  }
  out->stageCosts.push_back(std::make_shared<FilteredInputCost>(Rnu, aug));
  for (const auto& c : original->terminalCosts) {
    out->terminalCosts.push_back(std::make_shared<LoopshapingTerminalCost>(c, aug.nx, aug.nu));
  }
  for (const auto& s : original->softInequalities) {
    out->softInequalities.push_back(std::make_shared<RelaxedBarrierCost>(
        std::make_shared<LoopshapingConstraint>(s->constraintPtr(), aug), s->mu(), s->delta()));
  }
  for (const auto& c : original->equalityConstraints) {
    out->equalityConstraints.push_back(std::make_shared<LoopshapingConstraint>(c, aug));
  }
  for (const auto& c : original->hardInequalities) {
    out->hardInequalities.push_back(std::make_shared<LoopshapingConstraint>(c, aug));
  }
  return out;
}

vector_t loopshapingSystemInput(const FilterRealization& filter, LoopshapingPattern pattern, int nx,
                                const vector_t& X, const vector_t& V) {
  if (pattern == LoopshapingPattern::Inverse) {
    return filter.C.cwiseProduct(X.tail(X.size() - nx)) + filter.D.cwiseProduct(V);
  }
  return V;
}

}  // namespace ocs2
