#pragma once

#include <algorithm>
#include <random>

#include <Eigen/Core>

#include "perceptive_mpc/model/robot_description.h"
#include "perceptive_mpc/model/torso_dynamics.h"
#include "perceptive_mpc/pmpc_paths.h"

namespace pmpc::model::test {

/// The ANYmal C model of config/robot.yaml built from pmpc::paths::kAnymalUrdf.
inline const RobotDescription& anymalDescription() {
  static const RobotDescription description = loadRobotDescription();
  return description;
}
inline const Model& anymalModel() {
  static const Model model = buildRobotModel(anymalDescription(), paths::kAnymalUrdf);
  return model;
}

inline const TorsoModel& anymalTorso() {
  static const TorsoModel torso = makeTorsoModel(anymalModel(), anymalDescription().footFrames,
                                                 anymalDescription().nominalJointAngles);
  return torso;
}

/// Max-norm error of `actual` relative to max(|expected|_max, 1).
template <typename A, typename B>
double relativeError(const A& actual, const B& expected) {
  const double scale = std::max(1.0, expected.cwiseAbs().maxCoeff());
  return (actual - expected).cwiseAbs().maxCoeff() / scale;
}

/// Random state in the broad ranges the derivatives must hold on.
struct RandomState {
  explicit RandomState(unsigned seed) : engine(seed) {}
  Eigen::VectorXd configuration(int nq) {
    Eigen::VectorXd q(nq);
    for (int i = 0; i < nq; ++i) {
      q[i] = uniform(engine) * (i == 4 ? 1.2 : 2.0);
    }
    return q;
  }
  /// Fixed-size variants (avoid dynamic-to-fixed copies in the tests).
  template <int N>
  Eigen::Matrix<double, N, 1> configurationFixed() {
    Eigen::Matrix<double, N, 1> q;
    for (int i = 0; i < N; ++i) {
      q[i] = uniform(engine) * (i == 4 ? 1.2 : 2.0);
    }
    return q;
  }
  template <int N>
  Eigen::Matrix<double, N, 1> vectorFixed(double scale) {
    Eigen::Matrix<double, N, 1> x;
    for (int i = 0; i < N; ++i) {
      x[i] = scale * normal(engine);
    }
    return x;
  }
  Eigen::VectorXd vector(int n, double scale) {
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) {
      x[i] = scale * normal(engine);
    }
    return x;
  }
  std::mt19937 engine;
  std::uniform_real_distribution<double> uniform{-1.0, 1.0};
  std::normal_distribution<double> normal{0.0, 1.0};
};

/// Central finite differences of f: R^n -> R^m (m from the first call) at x.
template <typename Function>
Eigen::MatrixXd centralDifferences(Function f, const Eigen::VectorXd& x, double step = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd jacobian(f0.size(), x.size());
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd plus = x;
    Eigen::VectorXd minus = x;
    plus[i] += step;
    minus[i] -= step;
    jacobian.col(i) = (f(plus) - f(minus)) / (2.0 * step);
  }
  return jacobian;
}

}  // namespace pmpc::model::test
