#pragma once

#include <string>

#include "pmpc_perception/convex_region.h"
#include "pmpc_perception/elevation_fusion.h"
#include "pmpc_perception/grid_geometry.h"
#include "pmpc_perception/plane_segmentation.h"
#include "pmpc_perception/steppability.h"
#include "pmpc_perception/torso_layer.h"

namespace pmpc::perception {

/// Every parameter of the perception pipeline (config/perception.yaml).
struct PerceptionParams {
  double resolution = 0.04;  ///< elevation map cell size [m]
  double mapLength = 8.0;    ///< side of the robot-centred fused map [m]
  FusionParams fusion;
  /// 3x3 median after inpainting: plain (thesis) or structurePreservingMedian3x3, which keeps
  /// one-cell gaps, walls and corners.
  bool structurePreservingMedian = true;
  SteppabilityParams steppability;
  PlaneSegmentationParams segmentation;
  double sdfVerticalMargin = 0.02;  ///< added to non-steppable cells before the SDF [m] (6.3.3)
  double sdfBoxMargin = 0.25;       ///< margin around the last plan's swept volume [m] (6.3.3)
  TorsoLayerParams torso;
  ConvexGrowthParams convexRegion;
};

/// Reads a perception YAML file (schema: config/perception.yaml). Unknown / missing keys and
/// out-of-range values throw pmpc::config::ConfigError naming file, key and range.
PerceptionParams loadPerceptionParams(const std::string& filePath);

/// Same for YAML text in memory (`name` stands in for the file in messages).
PerceptionParams parsePerceptionParams(const std::string& text, const std::string& name);

/// The fused map's grid: a square of side params.mapLength at params.resolution, centred on the
/// origin (the map is then moved with the robot). Shared by perception_node and pmpc scenario.
GridGeometry robotCentredGrid(const PerceptionParams& params);

}  // namespace pmpc::perception
