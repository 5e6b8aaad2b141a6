#pragma once

#include <vector>

#include "pmpc_perception/grid_geometry.h"
#include "pmpc_perception/planar_region.h"
#include "pmpc_perception/ransac_planes.h"

namespace pmpc::perception {

/// Parameters of section 6.3.2.
struct PlaneSegmentationParams {
  double maxNormalStdDev = 0.025;  ///< planarity sigma_n [m], eq. (6.3)
  double minNormalZ = 0.87;        ///< planarity n_z (30 deg), eq. (6.3)
  int minCells = 4;                ///< planarity N, eq. (6.3)
  /// Neighbouring cells whose heights differ by more than this are not connected [m]
  /// (stepAwareComponents); 0 = plain connected components (thesis).
  double maxStep = 0.0;
  double margin = 0.04;       ///< boundary shrink [m] where the region allows it
  int contourUpsampling = 4;  ///< contour traced on a k-times finer mask (k >= 1)
  RansacParams ransac;
};

struct SegmentationResult {
  std::vector<PlanarRegion> regions;
  Layer labels;        ///< region index per cell, -1 if the cell belongs to no plane
  Layer steppability;  ///< input steppability with cells of no plane set to 0
  int ransacCalls = 0;
};

/// Plane segmentation (6.3): connected components of steppable cells, planarity check (6.3),
/// RANSAC for failing components, contours with holes, margin shrink.
/// `height` is the filtered (inpainted, median) map, `steppability` 0/1 per cell.
SegmentationResult segmentPlanes(const GridGeometry& grid, const Layer& height,
                                 const Layer& steppability, const PlaneSegmentationParams& params);

}  // namespace pmpc::perception
