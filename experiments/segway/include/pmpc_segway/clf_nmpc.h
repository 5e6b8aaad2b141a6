#pragma once

#include <string>
#include <vector>

#include "ocs2_core/qp/interior_point_solver.h"
#include "ocs2_core/qp/ocp_qp.h"
#include "pmpc_segway/clf_qp_controller.h"
#include "pmpc_segway/segway_clf.h"

namespace pmpc::segway {

/// Where the stability constraints of (4.17) sit (all but NmpcBeta have h_CLF at node 0, 4.17f).
enum class ClfNmpcFormulation {
  Clf0,     ///< h_CLF(x_hat, u_0) <= s_0 only (4.17f)
  ClfAll,   ///< + h_CLF(x_k, u_k) <= s_k, k = 1..N-1 (4.17g)
  LlsN,     ///< + h_LLS(x_N) <= s_N (4.17h)
  LlsAll,   ///< + h_LLS(x_k) <= s_k, k = 1..N (4.17i)
  NmpcBeta  ///< baseline (4.25): no CLF constraint, CLF cost
};

struct ClfNmpcSettings {
  ClfNmpcFormulation formulation = ClfNmpcFormulation::Clf0;
  int horizon = 30;          ///< N
  double dt = 0.01;          ///< forward Euler step of the transcription [s]
  double inputBound = 20.0;  ///< |u| <= inputBound [A], hard (4.17d)
  /// LLS only: keep mu_k * Hessian(h_LLS) in the QP Hessian (4.19); false = Gauss-Newton (4.18).
  bool modifiedHessian = true;
  double beta = 1.0;  ///< NmpcBeta terminal weight on V (4.25a)
  /// NmpcBeta: terminal cost beta V(x_N) / dt (true) or beta V(x_N) (false). V = eta'P eta with
  /// A'P + PA = -Q (4.22) is the integral of eta'Q eta over time along the feedback-linearized
  /// closed loop, while (4.25a) adds eta'Q eta once per node, i.e. approximates that integral
  /// divided by dt. V / dt is therefore the cost-to-go in the units of the node sum, and beta
  /// compares the terminal cost with it (beta = 1: the tail of the state cost, input cost aside).
  bool terminalCostPerNode = true;
  SlackPenalty slack;
  ocs2::InteriorPointSettings interiorPoint;
};

/// "CLF-0", "LLS-N^GN", "NMPC-10", ...
std::string formulationName(const ClfNmpcSettings& settings);

struct ClfNmpcIteration {
  bool success = false;
  std::string message;
  int qpIterations = 0;
  double stepNorm = 0.0;  ///< ||dw||_2 over states, inputs and slacks
};

/// Quality of the current iterate (Fig. 4.5): NLP cost, ||c(w)||_1 (initial condition, dynamics
/// defects, violated inequalities) and ||grad_w L||_1 with the current multipliers.
struct ClfNmpcMetrics {
  double cost = 0.0;
  double constraintViolation = 0.0;
  double lagrangianGradient = 0.0;
};

/// The CLF-NMPC problems (4.17) and the NMPC-beta baseline (4.25) on the forward Euler Segway
/// transcription, solved by full-step SQP (Algorithm 1): each iteration linearizes at the current
/// iterate and solves one OcpQp with HARD stage-wise rows by ocs2's interior-point solver.
///
/// Decision variables: x_k (4); u_k = [current, s_k] for k < N, where s_k is the slack of the
/// node's stability row; u_{N-1} carries a third entry sigma that becomes the terminal slack
/// through an augmented terminal state x_N = [x(4), s_N] (the OcpQp has no terminal input).
/// Slacks cost phi(s) = z s + 1/2 Z s^2 (exact l1-l2 penalty of 4.11) with s >= 0 as a row.
/// Rows at stage k < N: u + U >= 0, U - u >= 0, s_k >= 0, [s_k - h_CLF or s_k - h_LLS >= 0].
/// Stage N: s_N >= 0, [s_N - h_LLS(x_N) >= 0].
/// Hessian: exact for the quadratic costs, Gauss-Newton for the dynamics and h_CLF; for LLS with
/// modifiedHessian, + mu_k * 2 E'PE at the LLS nodes (4.19) with mu_k from the previous QP.
class ClfNmpcController {
 public:
  ClfNmpcController(const SegwayClf& clf, const ClfNmpcSettings& settings);

  /// Parameters p = (x_hat, theta_d) of the next iterations.
  void setProblem(const Vector4& xHat, double thetaDesired);
  /// All decision variables and multipliers zero (Fig. 4.5).
  void coldStart();
  /// States at x_hat, inputs and multipliers zero (first closed-loop step).
  void initializeAtMeasurement();
  /// Shift the solution one node (Algorithm 2 warm start) and pin x_0 = x_hat, so the QP's
  /// h_CLF row at node 0 is linearized at the measured state (exact, as in the CLF-QP).
  void shiftWarmStart();

  /// One SQP iteration (full step).
  ClfNmpcIteration iterate();
  /// Metrics of the current iterate with the current multipliers.
  ClfNmpcMetrics evaluateMetrics();

  double firstInput() const { return u_[0][0]; }
  Vector4 state(int k) const { return x_[static_cast<std::size_t>(k)].head<4>(); }
  double input(int k) const { return u_[static_cast<std::size_t>(k)][0]; }
  double slack(int k) const;
  const ClfNmpcSettings& settings() const { return settings_; }
  const SegwayClf& clf() const { return clf_; }

  /// The QP that the last iterate() solved (built at the iterate before its step) and the
  /// solver's primal-dual solution of it: for independent checks of the step.
  const ocs2::OcpQp& lastQp() const { return qp_; }
  const ocs2::OcpQpSolution& lastQpSolution() const { return solution_; }

  bool hasClfRow(int k) const;
  bool hasLlsRow(int k) const;
  /// h_LLS(x, k) = V(x) - V(x_hat) exp(-gamma k dt) (4.16).
  double levelSetConstraint(const Vector4& x, int k) const;

 private:
  /// Builds qp_ at the current iterate (needs multipliers for the modified Hessian).
  void buildQp();
  int stabilityRow(int k) const { return k < N_ ? 3 : 1; }
  /// Weight of V(x_N) in the NMPC-beta cost (see ClfNmpcSettings::terminalCostPerNode).
  double terminalWeight() const;

  SegwayClf clf_;
  ClfNmpcSettings settings_;
  int N_;
  Vector4 xHat_ = Vector4::Zero();
  double thetaDesired_ = 0.0;
  std::vector<ocs2::vector_t> x_, u_, lambda_, z_;
  ocs2::OcpQp qp_;
  ocs2::OcpQpSolution solution_;
  ocs2::InteriorPointSolver solver_;
};

}  // namespace pmpc::segway
