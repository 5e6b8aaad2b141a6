#pragma once

#include <Eigen/Core>

namespace pmpc::perception {

/// Result of a least-squares plane fit (eq. 6.1): the normal is the eigenvector of the smallest
/// eigenvalue of the point covariance, oriented with n_z >= 0; sigma_n is the standard deviation
/// of the points along it.
struct PlaneFit {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double normalStdDev = 0.0;
  int count = 0;
};

/// Accumulates first and second moments of 3D points, eq. (6.1), in one pass.
/// Points are taken relative to a reference point (the first one added) to avoid the cancellation
/// that S - mu mu^T suffers far from the origin.
class MomentAccumulator {
 public:
  void add(const Eigen::Vector3d& point);
  int count() const { return count_; }
  void clear() { count_ = 0; }
  /// Needs at least 3 points; with fewer, returns a fit with count < 3 and normal +z.
  PlaneFit fit() const;

 private:
  int count_ = 0;
  Eigen::Vector3d reference_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sumOuter_ = Eigen::Matrix3d::Zero();
};

/// Eigen decomposition of a symmetric positive semi-definite 3x3 covariance -> normal + sigma_n.
PlaneFit planeFromCovariance(const Eigen::Vector3d& mean, const Eigen::Matrix3d& covariance,
                             int count);

}  // namespace pmpc::perception
