#pragma once

#include <vector>

#include <Eigen/Core>

namespace pmpc::perception {

struct RansacParams {
  double distanceThreshold = 0.025;  ///< inlier distance to the plane [m]
  int maxIterations = 200;           ///< RANSAC hypotheses per plane
  double probability = 0.99;         ///< RANSAC success probability
  int maxPlanes = 8;                 ///< planes extracted per call
  int minInliers = 4;                ///< stop when the best plane has fewer inliers
};

/// Sequential RANSAC (PCL sample consensus, fixed seed: same input, same output): repeatedly finds
/// the plane with most inliers among the remaining points and removes them. Returns the inlier
/// index sets, in order of extraction. Fewer than 3 points: no planes.
std::vector<std::vector<int>> findPlanesRansac(const std::vector<Eigen::Vector3d>& points,
                                               const RansacParams& params);

}  // namespace pmpc::perception
