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
  int maxHypothesisPoints = 800;     ///< hypotheses are scored on an evenly strided subset
};

/// Sequential RANSAC (PCL sample consensus, fixed seed: same input, same output): repeatedly finds
/// the plane with most inliers among the remaining points and removes them. Returns the inlier
/// index sets, in order of extraction. Fewer than 3 points: no planes. On large sets the plane is
/// found on an evenly strided subset of at most `maxHypothesisPoints` points and its inliers are
/// then selected among all remaining points (bounds the cost on big map regions).
std::vector<std::vector<int>> findPlanesRansac(const std::vector<Eigen::Vector3d>& points,
                                               const RansacParams& params);

}  // namespace pmpc::perception
