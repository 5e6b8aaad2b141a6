#include "pmpc_segway/segway_experiments.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

namespace pmpc::segway {

ControllerSpec nmpcSpec(ClfNmpcFormulation formulation, int horizon, bool modifiedHessian,
                        double beta, const SlackPenalty& slack) {
  ControllerSpec spec;
  spec.nmpc.formulation = formulation;
  spec.nmpc.horizon = horizon;
  spec.nmpc.modifiedHessian = modifiedHessian;
  spec.nmpc.beta = beta;
  spec.nmpc.slack = slack;
  spec.name = formulationName(spec.nmpc);
  return spec;
}

std::vector<ControllerSpec> table41Controllers(int horizon, const SlackPenalty& slack) {
  std::vector<ControllerSpec> specs;
  ControllerSpec clfQp;
  clfQp.name = "CLF-QP";
  clfQp.isClfQp = true;
  clfQp.nmpc.slack = slack;
  specs.push_back(clfQp);
  for (auto f : {ClfNmpcFormulation::Clf0, ClfNmpcFormulation::ClfAll, ClfNmpcFormulation::LlsN,
                 ClfNmpcFormulation::LlsAll}) {
    specs.push_back(nmpcSpec(f, horizon, true, 1.0, slack));
  }
  for (double beta : {0.1, 1.0, 10.0}) {
    specs.push_back(nmpcSpec(ClfNmpcFormulation::NmpcBeta, horizon, true, beta, slack));
  }
  return specs;
}

ClosedLoopResult runClosedLoop(const SegwayClf& clf, const ControllerSpec& controller,
                               const ClosedLoopSettings& settings) {
  ClosedLoopResult result;
  const int steps = static_cast<int>(std::lround(settings.duration / settings.controlPeriod));
  const double uMax = controller.nmpc.inputBound;
  ClfQpController clfQp(clf, uMax, controller.nmpc.slack);
  std::unique_ptr<ClfNmpcController> nmpc;
  if (!controller.isClfQp) {
    nmpc = std::make_unique<ClfNmpcController>(clf, controller.nmpc);
  }
  Vector4 x = settings.initialState;
  result.time.push_back(0.0);
  result.state.push_back(x);
  for (int step = 0; step < steps; ++step) {
    const auto start = std::chrono::steady_clock::now();
    double u = 0.0, s = 0.0;
    if (controller.isClfQp) {
      const ClfQpResult r = clfQp.compute(x, settings.thetaDesired);
      u = r.input;
      s = r.slack;
    } else {
      nmpc->setProblem(x, settings.thetaDesired);
      if (step == 0) {
        nmpc->initializeAtMeasurement();
      } else {
        nmpc->shiftWarmStart();
      }
      for (int it = 0; it < settings.sqpIterationsPerStep; ++it) {
        const ClfNmpcIteration info = nmpc->iterate();
        if (!info.success) {
          result.solverFailed = true;
          std::ostringstream msg;
          msg << "QP failed at t = " << step * settings.controlPeriod << " s: " << info.message;
          result.failure = msg.str();
          break;
        }
      }
      if (result.solverFailed) {
        break;
      }
      u = std::clamp(nmpc->firstInput(), -uMax, uMax);
      s = nmpc->slack(0);
    }
    result.stepMs.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
    result.input.push_back(u);
    result.slack.push_back(s);
    result.clfCondition.push_back(clf.clfConstraint(x, u, settings.thetaDesired));
    x = simulateInterval(clf.model(), x, u, settings.controlPeriod, settings.substeps);
    result.time.push_back((step + 1) * settings.controlPeriod);
    result.state.push_back(x);
    if (!x.allFinite() || std::abs(x[1]) > 1.5) {
      result.failure = "fell over (|theta| > 1.5 rad) or non-finite state";
      break;
    }
  }
  double sum = 0.0;
  for (double u : result.input) {
    sum += std::abs(u);
  }
  result.averageInputNorm =
      result.input.empty() ? 0.0 : sum / static_cast<double>(result.input.size());
  if (result.failure.empty()) {
    // Stabilized = V decayed at least at the CLF's guaranteed exponential rate gamma over the run
    // (the CLF-QP's certificate, up to the zero-order hold).
    const double v0 = clf.value(settings.initialState, settings.thetaDesired);
    const double vEnd = clf.value(result.state.back(), settings.thetaDesired);
    const double bound = v0 * std::exp(-clf.gamma() * settings.duration) * settings.rateMargin;
    if (vEnd > bound) {
      std::ostringstream msg;
      msg << "not stabilized at the CLF rate: V(T) = " << vEnd << " > " << bound
          << " (theta(T) - theta_d = " << result.state.back()[1] - settings.thetaDesired << " rad)";
      result.failure = msg.str();
    }
  }
  result.stabilized = result.failure.empty();
  return result;
}

std::vector<ConvergenceSample> runConvergenceStudy(const SegwayClf& clf,
                                                   const ClfNmpcSettings& settings,
                                                   const Vector4& xHat, double thetaDesired,
                                                   int maxIterations, double tolerance) {
  ClfNmpcController nmpc(clf, settings);
  nmpc.setProblem(xHat, thetaDesired);
  nmpc.coldStart();
  std::vector<ConvergenceSample> samples;
  double previousCost = nmpc.evaluateMetrics().cost;
  for (int i = 1; i <= maxIterations; ++i) {
    ConvergenceSample sample;
    sample.iteration = i;
    const ClfNmpcIteration info = nmpc.iterate();
    sample.qpSuccess = info.success;
    sample.stepNorm = info.stepNorm;
    sample.metrics = nmpc.evaluateMetrics();
    samples.push_back(sample);
    if (!info.success) {
      break;
    }
    if (sample.metrics.constraintViolation <= tolerance &&
        std::abs(sample.metrics.cost - previousCost) <= tolerance) {
      break;
    }
    previousCost = sample.metrics.cost;
  }
  return samples;
}

PredictedSolution solvePredictedSolution(const SegwayClf& clf, const ClfNmpcSettings& settings,
                                         const Vector4& xHat, double thetaDesired,
                                         int maxIterations, double tolerance) {
  ClfNmpcController nmpc(clf, settings);
  nmpc.setProblem(xHat, thetaDesired);
  nmpc.initializeAtMeasurement();
  PredictedSolution result;
  double previousCost = nmpc.evaluateMetrics().cost;
  for (int i = 1; i <= maxIterations && !result.converged; ++i) {
    const ClfNmpcIteration info = nmpc.iterate();
    result.iterations = i;
    if (!info.success) {
      result.failure = "QP failed at iteration " + std::to_string(i) + ": " + info.message;
      break;
    }
    const ClfNmpcMetrics m = nmpc.evaluateMetrics();
    result.converged =
        m.constraintViolation <= tolerance && std::abs(m.cost - previousCost) <= tolerance;
    previousCost = m.cost;
  }
  if (!result.converged && result.failure.empty()) {
    result.failure = "iteration limit";
  }
  const int N = settings.horizon;
  for (int k = 0; k <= N; ++k) {
    const Vector4 xk = nmpc.state(k);
    if (k < N) {
      result.input.push_back(nmpc.input(k));
      result.clfCondition.push_back(clf.clfConstraint(xk, nmpc.input(k), thetaDesired));
    }
    result.levelSet.push_back(nmpc.levelSetConstraint(xk, k));
    result.lyapunovValue.push_back(clf.value(xk, thetaDesired));
  }
  return result;
}

}  // namespace pmpc::segway
