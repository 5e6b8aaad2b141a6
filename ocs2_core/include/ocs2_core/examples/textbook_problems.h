#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ocs2_core/core/mode_schedule.h"
#include "ocs2_core/core/optimal_control_problem.h"
#include "ocs2_core/core/target_trajectories.h"
#include "ocs2_core/policy/policy.h"

namespace ocs2::examples {

/// x' = A x + B u, the same in every mode.
class LinearDynamics : public SystemDynamics {
 public:
  LinearDynamics(matrix_t A, matrix_t B);
  int stateDim() const override { return static_cast<int>(A_.rows()); }
  int inputDim() const override { return static_cast<int>(B_.cols()); }
  void flowMap(const StageInfo& info, const vector_t& x, const vector_t& u,
               vector_t& dxdt) const override;
  void flowMapLinearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                            VectorFunctionLinearApproximation& out) const override;

 private:
  matrix_t A_, B_;
};

/// Switched linear system: x' = A_m x + B_m u in mode m, and the jump x+ = J x at every event.
class SwitchedLinearDynamics : public SystemDynamics {
 public:
  SwitchedLinearDynamics(std::vector<matrix_t> A, std::vector<matrix_t> B, matrix_t J);
  int stateDim() const override { return static_cast<int>(J_.rows()); }
  int inputDim() const override { return static_cast<int>(B_.front().cols()); }
  void flowMap(const StageInfo& info, const vector_t& x, const vector_t& u,
               vector_t& dxdt) const override;
  void flowMapLinearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                            VectorFunctionLinearApproximation& out) const override;
  void jumpMap(scalar_t time, int preMode, int postMode, const vector_t& x,
               vector_t& xPost) const override;
  void jumpMapLinearization(scalar_t time, int preMode, int postMode, const vector_t& x,
                            VectorFunctionLinearApproximation& out) const override;
  const matrix_t& A(int mode) const { return A_.at(static_cast<std::size_t>(mode)); }
  const matrix_t& B(int mode) const { return B_.at(static_cast<std::size_t>(mode)); }
  const matrix_t& J() const { return J_; }

 private:
  std::vector<matrix_t> A_, B_;
  matrix_t J_;
};

/// Cart-pole, x = (cart position, pole angle (0 = hanging down), cart velocity, angular
/// velocity), u = horizontal force [N]. Jacobians by forward-mode dual numbers (exact).
class CartPoleDynamics : public SystemDynamics {
 public:
  struct Parameters {
    scalar_t cartMass = 1.0;
    scalar_t poleMass = 0.2;
    scalar_t poleLength = 0.5;
    scalar_t gravity = 9.81;
  };
  CartPoleDynamics() = default;
  explicit CartPoleDynamics(Parameters p) : p_(p) {}
  int stateDim() const override { return 4; }
  int inputDim() const override { return 1; }
  void flowMap(const StageInfo& info, const vector_t& x, const vector_t& u,
               vector_t& dxdt) const override;
  void flowMapLinearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                            VectorFunctionLinearApproximation& out) const override;

 private:
  Parameters p_;
};

/// Unicycle x = (px, py, heading), u = (forward speed, turn rate).
class UnicycleDynamics : public SystemDynamics {
 public:
  int stateDim() const override { return 3; }
  int inputDim() const override { return 2; }
  void flowMap(const StageInfo& info, const vector_t& x, const vector_t& u,
               vector_t& dxdt) const override;
  void flowMapLinearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                            VectorFunctionLinearApproximation& out) const override;
};

/// h_i = ||p - c_i||^2 - r_i^2 >= 0 for circular obstacles (centre c_i, radius r_i).
class CircularObstacleConstraint : public StateInputConstraint {
 public:
  CircularObstacleConstraint(std::vector<vector_t> centres, std::vector<scalar_t> radii);
  int numConstraints(const StageInfo&) const override { return static_cast<int>(radii_.size()); }
  void value(const StageInfo& info, const vector_t& x, const vector_t& u,
             vector_t& c) const override;
  void linearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                     VectorFunctionLinearApproximation& out) const override;
  const std::vector<vector_t>& centres() const { return centres_; }
  const std::vector<scalar_t>& radii() const { return radii_; }

 private:
  std::vector<vector_t> centres_;
  std::vector<scalar_t> radii_;
};

/// Linear rows lower <= u <= upper as c + Du u >= 0 (2 rows per input).
class InputBoxConstraint : public StateInputConstraint {
 public:
  InputBoxConstraint(vector_t lower, vector_t upper);
  int numConstraints(const StageInfo&) const override {
    return 2 * static_cast<int>(lower_.size());
  }
  void value(const StageInfo& info, const vector_t& x, const vector_t& u,
             vector_t& c) const override;
  void linearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                     VectorFunctionLinearApproximation& out) const override;

 private:
  vector_t lower_, upper_;
};

/// A problem instance with its initial condition and horizon.
struct TextbookProblem {
  std::string name;
  std::string description;
  std::shared_ptr<OptimalControlProblem> problem;
  vector_t x0;
  scalar_t t0 = 0.0;
  scalar_t tf = 1.0;
  scalar_t dt = 0.05;
  ModeSchedule modeSchedule;
  TargetTrajectories targets;
  /// Optional initial guess (empty: the solver starts from x0 and zero input).
  Policy initialGuess;
};

/// "linear_quadratic", "cart_pole", "switched", "unicycle", "input_bounds".
/// Throws std::invalid_argument for an unknown name (the message lists the known ones).
TextbookProblem makeTextbookProblem(const std::string& name);
std::vector<std::string> textbookProblemNames();

}  // namespace ocs2::examples
