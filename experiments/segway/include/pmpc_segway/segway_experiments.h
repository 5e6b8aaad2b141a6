#pragma once

#include <string>
#include <vector>

#include "pmpc_segway/clf_nmpc.h"
#include "pmpc_segway/clf_qp_controller.h"

namespace pmpc::segway {

/// One controller of the comparison: the CLF-QP (4.24) or an NMPC formulation.
struct ControllerSpec {
  std::string name;
  bool isClfQp = false;
  ClfNmpcSettings nmpc;  ///< unused for the CLF-QP
};

/// The eight rows of Table 4.1 at horizon N: CLF-QP, CLF-0, CLF-All, LLS-N, LLS-All,
/// NMPC-0.1, NMPC-1, NMPC-10 (modified Hessian for LLS).
std::vector<ControllerSpec> table41Controllers(int horizon, const SlackPenalty& slack = {});
ControllerSpec nmpcSpec(ClfNmpcFormulation formulation, int horizon, bool modifiedHessian = true,
                        double beta = 1.0, const SlackPenalty& slack = {});

struct ClosedLoopSettings {
  Vector4 initialState = Vector4::Zero();
  double thetaDesired = 0.0;
  double duration = 2.0;        ///< [s]
  double controlPeriod = 0.01;  ///< zero-order hold [s]
  int substeps = 10;            ///< RK4 steps per control period (simulation)
  int sqpIterationsPerStep = 1;
  /// Stabilized: V(x(T)) <= rateMargin * V(x(0)) exp(-gamma T), the decay the CLF guarantees
  /// (Table 4.1's "failure to stabilize" otherwise, or a fall / QP failure).
  double rateMargin = 1.05;
};

struct ClosedLoopResult {
  std::vector<double> time;    ///< sample instants t_k
  std::vector<Vector4> state;  ///< x(t_k), k = 0..K (K + 1 samples)
  std::vector<double> input;   ///< u_k, k = 0..K-1
  std::vector<double> slack;   ///< s_0 of the first node, k = 0..K-1
  /// h_CLF(x(t_k), u_k) = V_dot + gamma V (<= 0: the CLF condition 4.15 holds at the sample).
  std::vector<double> clfCondition;
  std::vector<double> stepMs;  ///< controller computation per control step
  bool solverFailed = false;
  bool stabilized = false;
  std::string failure;            ///< why not stabilized (empty if stabilized)
  double averageInputNorm = 0.0;  ///< mean |u_k| (Table 4.1)
};

ClosedLoopResult runClosedLoop(const SegwayClf& clf, const ControllerSpec& controller,
                               const ClosedLoopSettings& settings);

/// One row of the convergence study (Fig. 4.5), after iteration `iteration` (1-based).
struct ConvergenceSample {
  int iteration = 0;
  double stepNorm = 0.0;
  ClfNmpcMetrics metrics;
  bool qpSuccess = true;
};

/// Cold-started full-step SQP on one problem instance (Fig. 4.5) until ||c||_1 <= tolerance and
/// |F_i - F_{i-1}| <= tolerance, or maxIterations.
std::vector<ConvergenceSample> runConvergenceStudy(const SegwayClf& clf,
                                                   const ClfNmpcSettings& settings,
                                                   const Vector4& xHat, double thetaDesired,
                                                   int maxIterations, double tolerance = 1e-6);

/// The open-loop solution of one formulation at x_hat (Fig. 4.2): full-step SQP from the
/// measurement (states at x_hat, inputs zero) until converged, then the predicted inputs and the
/// stability conditions along the horizon.
struct PredictedSolution {
  bool converged = false;
  int iterations = 0;
  std::string failure;                ///< QP failure or iteration limit (empty if converged)
  std::vector<double> input;          ///< u_k, k = 0..N-1
  std::vector<double> clfCondition;   ///< h_CLF(x_k, u_k) = V_dot + alpha_3, k = 0..N-1 (4.15)
  std::vector<double> levelSet;       ///< h_LLS(x_k) = V(x_k) - V(x_hat) e^{-gamma k dt}, k = 0..N
  std::vector<double> lyapunovValue;  ///< V(x_k), k = 0..N
};

PredictedSolution solvePredictedSolution(const SegwayClf& clf, const ClfNmpcSettings& settings,
                                         const Vector4& xHat, double thetaDesired,
                                         int maxIterations = 200, double tolerance = 1e-8);

}  // namespace pmpc::segway
