#include "pmpc_perception/terrain_model.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "pmpc_perception/map_filters.h"
#include "pmpc_perception/plane_segmentation.h"
#include "pmpc_perception/steppability.h"
#include "pmpc_perception/torso_layer.h"

namespace pmpc::perception {

namespace {
double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}
}  // namespace

AlignedBox boundingBoxWithMargin(const std::vector<Eigen::Vector3d>& points, double margin) {
  if (points.empty() || !(margin >= 0.0) || !std::isfinite(margin)) {
    throw std::invalid_argument("bounding box: need at least one point and a finite margin >= 0");
  }
  AlignedBox box{points.front(), points.front()};
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) {
      throw std::invalid_argument("bounding box: non-finite point");
    }
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  box.min.array() -= margin;
  box.max.array() += margin;
  return box;
}

TerrainModelPtr buildTerrainModel(const ElevationMap& map, const PerceptionParams& params,
                                  const std::optional<AlignedBox>& sdfBox,
                                  PipelineTimings* timings) {
  map.geometry.validate();
  PipelineTimings local;
  PipelineTimings& t = timings != nullptr ? *timings : local;
  const auto start = std::chrono::steady_clock::now();
  auto model = std::make_shared<TerrainModel>();
  model->grid = map.geometry;

  auto stage = std::chrono::steady_clock::now();
  Layer inpainted = map.height;
  inpaintWithBorderMinimum(inpainted);
  if (params.structurePreservingMedian) {
    structurePreservingMedian3x3(inpainted, model->elevation);
  } else {
    medianFilter3x3(inpainted, model->elevation);
  }
  t.filterMs = millisecondsSince(stage);

  stage = std::chrono::steady_clock::now();
  Layer steppable;
  computeSteppability(map.geometry, model->elevation, params.steppability, steppable);
  t.steppabilityMs = millisecondsSince(stage);

  stage = std::chrono::steady_clock::now();
  SegmentationResult segmentation =
      segmentPlanes(map.geometry, model->elevation, steppable, params.segmentation);
  model->regions = std::move(segmentation.regions);
  model->regionLabels = std::move(segmentation.labels);
  model->steppability = std::move(segmentation.steppability);
  t.segmentationMs = millisecondsSince(stage);

  stage = std::chrono::steady_clock::now();
  computeTorsoLayer(map.geometry, model->elevation, model->steppability, params.torso,
                    model->torsoHeight);
  t.torsoMs = millisecondsSince(stage);

  stage = std::chrono::steady_clock::now();
  inflateNonSteppable(model->elevation, model->steppability,
                      static_cast<float>(params.sdfVerticalMargin), model->sdfElevation);
  if (sdfBox) {
    model->sdf.build(map.geometry, model->sdfElevation, sdfBox->min, sdfBox->max);
  }
  t.sdfMs = millisecondsSince(stage);
  t.totalMs = millisecondsSince(start);
  return model;
}

}  // namespace pmpc::perception
