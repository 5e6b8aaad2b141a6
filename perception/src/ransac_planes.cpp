// Sequential plane RANSAC on top of PCL's sample consensus. PCL headers stay in this file.
#include "pmpc_perception/ransac_planes.h"

#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

namespace pmpc::perception {

std::vector<std::vector<int>> findPlanesRansac(const std::vector<Eigen::Vector3d>& points,
                                               const RansacParams& params) {
  std::vector<std::vector<int>> planes;
  if (points.size() < 3) {
    return planes;
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                   static_cast<float>(p.z())));
  }
  std::vector<int> remaining(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    remaining[i] = static_cast<int>(i);
  }
  // Degenerate (collinear) samples are expected on grid data; PCL reports each one at L_ERROR
  // ("Sample points too similar or collinear"), thousands per scan on stepping stones. Our
  // own code reports real failures, so PCL's console stays silent here.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  const int minInliers = std::max(3, params.minInliers);
  while (static_cast<int>(planes.size()) < params.maxPlanes &&
         static_cast<int>(remaining.size()) >= minInliers) {
    // Hypotheses on an evenly strided subset (deterministic), inliers from all remaining points.
    std::vector<int> subset;
    const std::size_t budget = static_cast<std::size_t>(std::max(3, params.maxHypothesisPoints));
    if (remaining.size() > budget) {
      subset.reserve(budget);
      for (std::size_t k = 0; k < budget; ++k) {
        subset.push_back(remaining[k * remaining.size() / budget]);
      }
    } else {
      subset = remaining;
    }
    // random = false: PCL seeds the model's sample generator with a fixed value (12345), so the
    // hypotheses, and hence the result, are deterministic.
    pcl::SampleConsensusModelPlane<pcl::PointXYZ>::Ptr model(
        new pcl::SampleConsensusModelPlane<pcl::PointXYZ>(cloud, subset, false));
    pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, params.distanceThreshold);
    ransac.setMaxIterations(params.maxIterations);
    ransac.setProbability(params.probability);
    if (!ransac.computeModel()) {
      break;
    }
    pcl::Indices inliers;
    if (subset.size() == remaining.size()) {
      ransac.getInliers(inliers);
    } else {
      Eigen::VectorXf coefficients;
      ransac.getModelCoefficients(coefficients);
      model->setIndices(remaining);
      model->selectWithinDistance(coefficients, params.distanceThreshold, inliers);
    }
    if (static_cast<int>(inliers.size()) < minInliers) {
      break;
    }
    std::vector<int> plane(inliers.begin(), inliers.end());
    std::sort(plane.begin(), plane.end());
    std::vector<int> rest;
    rest.reserve(remaining.size() - plane.size());
    std::set_difference(remaining.begin(), remaining.end(), plane.begin(), plane.end(),
                        std::back_inserter(rest));
    planes.push_back(std::move(plane));
    remaining.swap(rest);
  }
  return planes;
}

}  // namespace pmpc::perception
