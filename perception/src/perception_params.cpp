#include "pmpc_perception/perception_params.h"

#include <cmath>

#include "perceptive_mpc/config/config_node.h"

namespace pmpc::perception {

namespace {

PerceptionParams readParams(const config::ConfigNode& root) {
  PerceptionParams p;
  const config::ConfigNode map = root.child("map");
  p.resolution = map.getDouble("resolution", {0.005, 1.0});
  p.mapLength = map.getDouble("length", {0.1, 200.0});
  map.finish();

  const config::ConfigNode fusion = root.child("fusion");
  p.fusion.noiseStdDev = fusion.getDouble("noise_std", {1e-6, 1.0});
  p.fusion.noisePerMeter = fusion.getDouble("noise_per_meter", {0.0, 1.0});
  p.fusion.mahalanobisLimit = fusion.getDouble("mahalanobis_limit", {0.5, 100.0});
  p.fusion.processNoiseStdDev = fusion.getDouble("process_noise_std", {0.0, 1.0});
  fusion.finish();

  const config::ConfigNode steppability = root.child("steppability");
  p.steppability.maxNormalStdDev = steppability.getDouble("max_normal_std", {0.0, 1.0});
  p.steppability.minNormalZ = steppability.getDouble("min_normal_z", {0.0, 1.0});
  p.steppability.dropHeight = steppability.getDouble("drop_height", {0.0, 1.0});
  p.steppability.minWindowCells = steppability.getInt("min_window_cells", {3, 9});
  steppability.finish();

  const config::ConfigNode filter = root.child("filter");
  p.structurePreservingMedian =
      filter.getChoice("median", {"plain", "structure_preserving"}) == "structure_preserving";
  filter.finish();

  const config::ConfigNode segmentation = root.child("segmentation");
  p.segmentation.maxNormalStdDev = segmentation.getDouble("max_normal_std", {0.0, 1.0});
  p.segmentation.minNormalZ = segmentation.getDouble("min_normal_z", {0.0, 1.0});
  p.segmentation.minCells = segmentation.getInt("min_cells", {3, 1e6});
  p.segmentation.maxStep = segmentation.getDouble("max_step", {0.0, 1.0});
  p.segmentation.margin = segmentation.getDouble("margin", {0.0, 1.0});
  p.segmentation.contourUpsampling = segmentation.getInt("contour_upsampling", {1, 8});
  const config::ConfigNode ransac = segmentation.child("ransac");
  p.segmentation.ransac.distanceThreshold = ransac.getDouble("distance_threshold", {1e-4, 1.0});
  p.segmentation.ransac.maxIterations = ransac.getInt("max_iterations", {1, 1e6});
  p.segmentation.ransac.probability = ransac.getDouble("probability", {0.5, 1.0});
  p.segmentation.ransac.maxPlanes = ransac.getInt("max_planes", {1, 1000});
  p.segmentation.ransac.maxHypothesisPoints = ransac.getInt("hypothesis_points", {3, 1e7});
  ransac.finish();
  segmentation.finish();

  const config::ConfigNode sdf = root.child("sdf");
  p.sdfVerticalMargin = sdf.getDouble("vertical_margin", {0.0, 1.0});
  p.sdfBoxMargin = sdf.getDouble("box_margin", {0.0, 5.0});
  sdf.finish();

  const config::ConfigNode torso = root.child("torso");
  p.torso.smoothingStdDev = torso.getDouble("smoothing_std", {0.0, 5.0});
  torso.finish();

  const config::ConfigNode convex = root.child("convex_region");
  p.convexRegion.vertexCount = convex.getInt("vertex_count", {3, 64});
  p.convexRegion.growthFactor = convex.getDouble("growth_factor", {1.0001, 2.0});
  p.convexRegion.maxRadius = convex.getDouble("max_radius", {0.01, 10.0});
  p.convexRegion.maxIterations = convex.getInt("max_iterations", {1, 1e6});
  convex.finish();
  root.finish();
  return p;
}

}  // namespace

PerceptionParams loadPerceptionParams(const std::string& filePath) {
  return readParams(config::loadConfigFile(filePath));
}

PerceptionParams parsePerceptionParams(const std::string& text, const std::string& name) {
  return readParams(config::parseConfigString(text, name));
}

GridGeometry robotCentredGrid(const PerceptionParams& params) {
  GridGeometry grid;
  grid.resolution = params.resolution;
  grid.rows = static_cast<int>(std::lround(params.mapLength / params.resolution));
  grid.cols = grid.rows;
  grid.origin = -0.5 * Eigen::Vector2d(grid.lengthX(), grid.lengthY());
  grid.validate();
  return grid;
}

}  // namespace pmpc::perception
