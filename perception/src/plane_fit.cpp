#include "pmpc_perception/plane_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace pmpc::perception {

void MomentAccumulator::add(const Eigen::Vector3d& point) {
  if (count_ == 0) {
    reference_ = point;
    sum_.setZero();
    sumOuter_.setZero();
  }
  const Eigen::Vector3d p = point - reference_;
  sum_ += p;
  sumOuter_.noalias() += p * p.transpose();
  ++count_;
}

PlaneFit MomentAccumulator::fit() const {
  if (count_ < 3) {
    PlaneFit fit;
    fit.count = count_;
    if (count_ > 0) {
      fit.mean = reference_ + sum_ / count_;
    }
    return fit;
  }
  const Eigen::Vector3d mu = sum_ / count_;
  const Eigen::Matrix3d covariance = sumOuter_ / count_ - mu * mu.transpose();
  return planeFromCovariance(reference_ + mu, covariance, count_);
}

PlaneFit planeFromCovariance(const Eigen::Vector3d& mean, const Eigen::Matrix3d& covariance,
                             int count) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance);  // eigenvalues ascending
  PlaneFit fit;
  fit.mean = mean;
  fit.count = count;
  fit.normal = solver.eigenvectors().col(0).normalized();
  if (fit.normal.z() < 0.0) {
    fit.normal = -fit.normal;
  }
  fit.normalStdDev = std::sqrt(std::max(0.0, solver.eigenvalues()(0)));
  return fit;
}

}  // namespace pmpc::perception
