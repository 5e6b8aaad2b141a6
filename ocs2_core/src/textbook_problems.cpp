#include "ocs2_core/examples/textbook_problems.h"

#include <cmath>
#include <stdexcept>

#include "ocs2_core/cost/lqr_terminal_weight.h"
#include "ocs2_core/cost/quadratic_cost.h"

namespace ocs2::examples {

LinearDynamics::LinearDynamics(matrix_t A, matrix_t B) : A_(std::move(A)), B_(std::move(B)) {
  if (A_.rows() != A_.cols() || B_.rows() != A_.rows()) {
    throw std::invalid_argument("LinearDynamics: A must be n x n and B n x m");
  }
}
void LinearDynamics::flowMap(const StageInfo&, const vector_t& x, const vector_t& u,
                             vector_t& dxdt) const {
  dxdt.noalias() = A_ * x;
  dxdt.noalias() += B_ * u;
}
void LinearDynamics::flowMapLinearization(const StageInfo& info, const vector_t& x,
                                          const vector_t& u,
                                          VectorFunctionLinearApproximation& out) const {
  flowMap(info, x, u, out.f);
  out.dfdx = A_;
  out.dfdu = B_;
}

SwitchedLinearDynamics::SwitchedLinearDynamics(std::vector<matrix_t> A, std::vector<matrix_t> B,
                                               matrix_t J)
    : A_(std::move(A)), B_(std::move(B)), J_(std::move(J)) {
  if (A_.empty() || A_.size() != B_.size()) {
    throw std::invalid_argument("SwitchedLinearDynamics: need one (A, B) per mode");
  }
}
void SwitchedLinearDynamics::flowMap(const StageInfo& info, const vector_t& x, const vector_t& u,
                                     vector_t& dxdt) const {
  dxdt.noalias() = A(info.mode) * x;
  dxdt.noalias() += B(info.mode) * u;
}
void SwitchedLinearDynamics::flowMapLinearization(const StageInfo& info, const vector_t& x,
                                                  const vector_t& u,
                                                  VectorFunctionLinearApproximation& out) const {
  flowMap(info, x, u, out.f);
  out.dfdx = A(info.mode);
  out.dfdu = B(info.mode);
}
void SwitchedLinearDynamics::jumpMap(scalar_t, int, int, const vector_t& x, vector_t& xPost) const {
  xPost.noalias() = J_ * x;
}
void SwitchedLinearDynamics::jumpMapLinearization(scalar_t t, int pre, int post, const vector_t& x,
                                                  VectorFunctionLinearApproximation& out) const {
  jumpMap(t, pre, post, x, out.f);
  out.dfdx = J_;
  out.dfdu.resize(x.size(), 0);
}

namespace {
/// Forward-mode dual number a + b eps (eps^2 = 0) for exact first derivatives.
struct Dual {
  scalar_t v = 0.0;
  scalar_t d = 0.0;
};
Dual operator+(Dual a, Dual b) {
  return {a.v + b.v, a.d + b.d};
}
Dual operator-(Dual a, Dual b) {
  return {a.v - b.v, a.d - b.d};
}
Dual operator*(Dual a, Dual b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d};
}
Dual operator/(Dual a, Dual b) {
  return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)};
}
Dual operator*(scalar_t s, Dual a) {
  return {s * a.v, s * a.d};
}
Dual sin(Dual a) {
  return {std::sin(a.v), std::cos(a.v) * a.d};
}
Dual cos(Dual a) {
  return {std::cos(a.v), -std::sin(a.v) * a.d};
}
Dual constant(scalar_t v) {
  return {v, 0.0};
}

/// Cart-pole equations of motion (pole angle 0 = hanging down).
template <typename T>
void cartPoleFlow(const CartPoleDynamics::Parameters& p, const T* x, const T& f, T* dxdt) {
  const T s = sin(x[1]);
  const T c = cos(x[1]);
  const T den = constant(p.cartMass) + p.poleMass * s * s;
  dxdt[0] = x[2];
  dxdt[1] = x[3];
  dxdt[2] = (f + p.poleMass * s * (p.poleLength * x[3] * x[3] + p.gravity * c)) / den;
  dxdt[3] = (constant(0.0) - f * c - p.poleMass * p.poleLength * x[3] * x[3] * c * s -
             (p.cartMass + p.poleMass) * p.gravity * s) /
            (p.poleLength * den);
}
}  // namespace

void CartPoleDynamics::flowMap(const StageInfo&, const vector_t& x, const vector_t& u,
                               vector_t& dxdt) const {
  Dual xd[4], out[4];
  for (int i = 0; i < 4; ++i)
    xd[i] = constant(x[i]);
  cartPoleFlow(p_, xd, constant(u[0]), out);
  dxdt.resize(4);
  for (int i = 0; i < 4; ++i)
    dxdt[i] = out[i].v;
}

void CartPoleDynamics::flowMapLinearization(const StageInfo&, const vector_t& x, const vector_t& u,
                                            VectorFunctionLinearApproximation& lin) const {
  lin.f.resize(4);
  lin.dfdx.resize(4, 4);
  lin.dfdu.resize(4, 1);
  for (int seed = 0; seed < 5; ++seed) {
    Dual xd[4], out[4];
    for (int i = 0; i < 4; ++i)
      xd[i] = {x[i], i == seed ? 1.0 : 0.0};
    cartPoleFlow(p_, xd, Dual{u[0], seed == 4 ? 1.0 : 0.0}, out);
    for (int i = 0; i < 4; ++i) {
      lin.f[i] = out[i].v;
      if (seed < 4) {
        lin.dfdx(i, seed) = out[i].d;
      } else {
        lin.dfdu(i, 0) = out[i].d;
      }
    }
  }
}

void UnicycleDynamics::flowMap(const StageInfo&, const vector_t& x, const vector_t& u,
                               vector_t& dxdt) const {
  dxdt.resize(3);
  dxdt << u[0] * std::cos(x[2]), u[0] * std::sin(x[2]), u[1];
}
void UnicycleDynamics::flowMapLinearization(const StageInfo& info, const vector_t& x,
                                            const vector_t& u,
                                            VectorFunctionLinearApproximation& out) const {
  flowMap(info, x, u, out.f);
  out.dfdx.setZero(3, 3);
  out.dfdu.setZero(3, 2);
  out.dfdx(0, 2) = -u[0] * std::sin(x[2]);
  out.dfdx(1, 2) = u[0] * std::cos(x[2]);
  out.dfdu(0, 0) = std::cos(x[2]);
  out.dfdu(1, 0) = std::sin(x[2]);
  out.dfdu(2, 1) = 1.0;
}

CircularObstacleConstraint::CircularObstacleConstraint(std::vector<vector_t> centres,
                                                       std::vector<scalar_t> radii)
    : centres_(std::move(centres)), radii_(std::move(radii)) {
  if (centres_.size() != radii_.size()) {
    throw std::invalid_argument("CircularObstacleConstraint: one radius per centre");
  }
}
void CircularObstacleConstraint::value(const StageInfo&, const vector_t& x, const vector_t&,
                                       vector_t& c) const {
  c.resize(static_cast<int>(radii_.size()));
  for (std::size_t i = 0; i < radii_.size(); ++i) {
    c[static_cast<int>(i)] = (x.head(2) - centres_[i]).squaredNorm() - radii_[i] * radii_[i];
  }
}
void CircularObstacleConstraint::linearization(const StageInfo& info, const vector_t& x,
                                               const vector_t& u,
                                               VectorFunctionLinearApproximation& out) const {
  value(info, x, u, out.f);
  const int m = static_cast<int>(radii_.size());
  out.dfdx.setZero(m, x.size());
  out.dfdu.setZero(m, u.size());
  for (int i = 0; i < m; ++i) {
    out.dfdx.row(i).head(2) = 2.0 * (x.head(2) - centres_[static_cast<std::size_t>(i)]).transpose();
  }
}

InputBoxConstraint::InputBoxConstraint(vector_t lower, vector_t upper)
    : lower_(std::move(lower)), upper_(std::move(upper)) {
  if (lower_.size() != upper_.size() || (lower_.array() > upper_.array()).any()) {
    throw std::invalid_argument("InputBoxConstraint: need lower <= upper of equal sizes");
  }
}
void InputBoxConstraint::value(const StageInfo&, const vector_t&, const vector_t& u,
                               vector_t& c) const {
  const int n = static_cast<int>(lower_.size());
  c.resize(2 * n);
  for (int i = 0; i < n; ++i) {
    c[2 * i] = u[i] - lower_[i];
    c[2 * i + 1] = upper_[i] - u[i];
  }
}
void InputBoxConstraint::linearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                                       VectorFunctionLinearApproximation& out) const {
  value(info, x, u, out.f);
  const int n = static_cast<int>(lower_.size());
  out.dfdx.setZero(2 * n, x.size());
  out.dfdu.setZero(2 * n, u.size());
  for (int i = 0; i < n; ++i) {
    out.dfdu(2 * i, i) = 1.0;
    out.dfdu(2 * i + 1, i) = -1.0;
  }
}

namespace {
matrix_t doubleIntegratorA() {
  matrix_t A = matrix_t::Zero(2, 2);
  A(0, 1) = 1.0;
  return A;
}
matrix_t doubleIntegratorB() {
  matrix_t B = matrix_t::Zero(2, 1);
  B(1, 0) = 1.0;
  return B;
}
}  // namespace

std::vector<std::string> textbookProblemNames() {
  return {"linear_quadratic", "cart_pole", "switched", "unicycle", "input_bounds"};
}

TextbookProblem makeTextbookProblem(const std::string& name) {
  TextbookProblem tp;
  tp.name = name;
  tp.problem = std::make_shared<OptimalControlProblem>();
  OptimalControlProblem& ocp = *tp.problem;
  if (name == "linear_quadratic") {
    // Random-free 4-state LTI system (two coupled double integrators), quadratic cost.
    matrix_t A = matrix_t::Zero(4, 4);
    A(0, 2) = A(1, 3) = 1.0;
    A(2, 0) = -1.0;
    A(2, 1) = 0.5;
    A(3, 0) = 0.3;
    matrix_t B = matrix_t::Zero(4, 2);
    B(2, 0) = B(3, 1) = 1.0;
    B(2, 1) = 0.2;
    ocp.dynamics = std::make_shared<LinearDynamics>(A, B);
    const matrix_t Q = matrix_t::Identity(4, 4);
    const matrix_t R = 0.1 * matrix_t::Identity(2, 2);
    ocp.stageCosts.push_back(std::make_shared<QuadraticStageCost>(Q, R));
    ocp.terminalCosts.push_back(
        std::make_shared<QuadraticTerminalCost>(lqrCostToGo(A, B, Q, R, matrix_t(), 0.05).S));
    tp.description = "4-state LTI system, quadratic cost, LQR terminal cost (6.24)";
    tp.x0 = (vector_t(4) << 1.0, -0.5, 0.0, 0.3).finished();
    tp.tf = 2.0;
    tp.dt = 0.05;
  } else if (name == "cart_pole") {
    ocp.dynamics = std::make_shared<CartPoleDynamics>();
    const vector_t diag = (vector_t(4) << 1.0, 5.0, 0.1, 0.1).finished();
    ocp.stageCosts.push_back(std::make_shared<QuadraticStageCost>(matrix_t(diag.asDiagonal()),
                                                                  0.01 * matrix_t::Identity(1, 1)));
    ocp.terminalCosts.push_back(std::make_shared<QuadraticTerminalCost>(
        matrix_t((vector_t(4) << 100.0, 500.0, 50.0, 50.0).finished().asDiagonal())));
    ocp.hardInequalities.push_back(std::make_shared<InputBoxConstraint>(
        vector_t::Constant(1, -20.0), vector_t::Constant(1, 20.0)));
    tp.description = "cart-pole swing-up from hanging down to upright, |F| <= 20 N";
    tp.x0 = vector_t::Zero(4);
    tp.tf = 3.0;
    tp.dt = 0.05;
    tp.targets = TargetTrajectories::constant((vector_t(4) << 0.0, M_PI, 0.0, 0.0).finished(),
                                              vector_t::Zero(1));
    // States interpolated from hanging to upright (dynamically infeasible, as multiple shooting
    // allows), zero force.
    tp.initialGuess.times = {tp.t0, tp.tf};
    tp.initialGuess.states = {tp.x0, tp.targets.states.front()};
    tp.initialGuess.inputs = {vector_t::Zero(1), vector_t::Zero(1)};
    tp.initialGuess.gains = {matrix_t::Zero(1, 4), matrix_t::Zero(1, 4)};
  } else if (name == "switched") {
    // Double integrator whose damping and input gain depend on the mode; at every event the
    // velocity is reversed and halved (an inelastic bounce).
    matrix_t A0 = doubleIntegratorA();
    matrix_t A1 = doubleIntegratorA();
    A1(1, 1) = -1.0;
    matrix_t B0 = doubleIntegratorB();
    matrix_t B1 = 2.0 * doubleIntegratorB();
    matrix_t J = matrix_t::Identity(2, 2);
    J(1, 1) = -0.5;
    ocp.dynamics = std::make_shared<SwitchedLinearDynamics>(std::vector<matrix_t>{A0, A1},
                                                            std::vector<matrix_t>{B0, B1}, J);
    ocp.stageCosts.push_back(std::make_shared<QuadraticStageCost>(matrix_t::Identity(2, 2),
                                                                  0.1 * matrix_t::Identity(1, 1)));
    ocp.terminalCosts.push_back(
        std::make_shared<QuadraticTerminalCost>(10.0 * matrix_t::Identity(2, 2)));
    tp.description = "switched double integrator with mode-dependent dynamics and velocity jumps";
    tp.x0 = (vector_t(2) << 1.0, 0.5).finished();
    tp.tf = 2.0;
    tp.dt = 0.05;
    tp.modeSchedule = ModeSchedule({0.42, 1.13, 1.61}, {0, 1, 0, 1});
  } else if (name == "unicycle") {
    ocp.dynamics = std::make_shared<UnicycleDynamics>();
    const vector_t goal = (vector_t(3) << 4.0, 0.0, 0.0).finished();
    ocp.stageCosts.push_back(std::make_shared<QuadraticStageCost>(0.1 * matrix_t::Identity(3, 3),
                                                                  0.1 * matrix_t::Identity(2, 2)));
    ocp.terminalCosts.push_back(
        std::make_shared<QuadraticTerminalCost>(100.0 * matrix_t::Identity(3, 3)));
    auto obstacles = std::make_shared<CircularObstacleConstraint>(
        std::vector<vector_t>{(vector_t(2) << 2.0, 0.1).finished(),
                              (vector_t(2) << 3.2, -0.6).finished()},
        std::vector<scalar_t>{0.6, 0.3});
    ocp.softInequalities.push_back(std::make_shared<RelaxedBarrierCost>(
        obstacles, vector_t::Constant(1, 1.0), vector_t::Constant(1, 0.01)));
    tp.description = "unicycle to (4, 0) around two circular obstacles (relaxed barrier 6.18)";
    tp.x0 = vector_t::Zero(3);
    tp.tf = 4.0;
    tp.dt = 0.05;
    tp.targets = TargetTrajectories::constant(goal, vector_t::Zero(2));
  } else if (name == "input_bounds") {
    ocp.dynamics = std::make_shared<LinearDynamics>(doubleIntegratorA(), doubleIntegratorB());
    ocp.stageCosts.push_back(std::make_shared<QuadraticStageCost>(matrix_t::Identity(2, 2),
                                                                  0.01 * matrix_t::Identity(1, 1)));
    ocp.terminalCosts.push_back(
        std::make_shared<QuadraticTerminalCost>(10.0 * matrix_t::Identity(2, 2)));
    ocp.hardInequalities.push_back(std::make_shared<InputBoxConstraint>(
        vector_t::Constant(1, -1.0), vector_t::Constant(1, 1.0)));
    tp.description = "double integrator to the origin with hard bounds |u| <= 1";
    tp.x0 = (vector_t(2) << 2.0, 0.0).finished();
    tp.tf = 3.0;
    tp.dt = 0.05;
  } else {
    std::string known;
    for (const auto& n : textbookProblemNames())
      known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown problem '" + name + "' (known: " + known + ")");
  }
  return tp;
}

}  // namespace ocs2::examples
