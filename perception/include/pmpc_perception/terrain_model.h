#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "pmpc_perception/elevation_map.h"
#include "pmpc_perception/perception_params.h"
#include "pmpc_perception/planar_region.h"
#include "pmpc_perception/signed_distance_field.h"

namespace pmpc::perception {

/// Axis-aligned world box (e.g. the volume the last plan swept, plus margin) for the SDF.
struct AlignedBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
};

/// Box around `points` grown by `margin` on every side (the MPC's request for the SDF: the
/// volume its last plan swept plus sdf.box_margin, section 6.3.3). Throws std::invalid_argument
/// on an empty set, non-finite points or a negative margin.
AlignedBox boundingBoxWithMargin(const std::vector<Eigen::Vector3d>& points, double margin);

/// One processed map: everything the MPC needs about the terrain. Built once, then only read;
/// hand it to other threads as TerrainModelPtr (shared, const).
struct TerrainModel {
  GridGeometry grid;
  Layer elevation;     ///< inpainted + median filtered [m]
  Layer steppability;  ///< 0/1 after segmentation (cells of no plane are 0)
  Layer regionLabels;  ///< index into `regions` per cell, -1 for none
  Layer torsoHeight;   ///< torso reference layer [m] (6.3.4)
  Layer sdfElevation;  ///< elevation with non-steppable cells raised and dilated (6.3.3)
  std::vector<PlanarRegion> regions;
  SignedDistanceField sdf;  ///< empty unless a box was requested
};

using TerrainModelPtr = std::shared_ptr<const TerrainModel>;

/// Wall time of each stage of buildTerrainModel [ms].
struct PipelineTimings {
  double filterMs = 0.0;        ///< inpainting + median
  double steppabilityMs = 0.0;  ///< (6.1)-(6.2)
  double segmentationMs = 0.0;  ///< (6.3), RANSAC, contours
  double torsoMs = 0.0;
  double sdfMs = 0.0;  ///< inflation + SDF (0 without box)
  double totalMs = 0.0;

  /// (stage name, ms) pairs in pipeline order, for reports.
  std::vector<std::pair<const char*, double>> stages() const {
    return {{"filter", filterMs},
            {"steppability", steppabilityMs},
            {"segmentation", segmentationMs},
            {"torso", torsoMs},
            {"sdf", sdfMs},
            {"total", totalMs}};
  }
};

/// Timings of repeated pipeline runs, per stage in pipeline order (for reports).
struct PipelineTimingSeries {
  std::vector<std::pair<std::string, std::vector<double>>> stages;
  void add(const PipelineTimings& timings) {
    const auto current = timings.stages();
    if (stages.empty()) {
      for (const auto& stage : current) {
        stages.emplace_back(stage.first, std::vector<double>{});
      }
    }
    for (std::size_t i = 0; i < current.size(); ++i) {
      stages[i].second.push_back(current[i].second);
    }
  }
};

/// The whole pipeline of one map update (section 6.3): inpaint, median, steppability,
/// segmentation, torso layer, and, if `sdfBox` is given, the SDF over it.
/// A map without any data gives a valid model without regions (and throws only if an SDF box is
/// requested, since there is no terrain to measure distance to).
TerrainModelPtr buildTerrainModel(const ElevationMap& map, const PerceptionParams& params,
                                  const std::optional<AlignedBox>& sdfBox = std::nullopt,
                                  PipelineTimings* timings = nullptr);

}  // namespace pmpc::perception
