#include "scenario/perception_loop.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "perceptive_mpc/locomotion/terrain_from_height_field.h"
#include "pmpc_perception/footprint_initialization.h"

namespace pmpc::scenario {

PerceptionLoop::PerceptionLoop(const perception::PerceptionParams& params, const Settings& settings)
    : params_(params), settings_(settings), map_(perception::robotCentredGrid(params)) {
  if (!(settings.updatePeriod > 0.0) || !(settings.sdfHalfWidth > 0.0) ||
      !(settings.sdfBelow + settings.sdfAbove > 0.0)) {
    throw std::invalid_argument("PerceptionLoop: update period and SDF box sizes must be > 0");
  }
}

void PerceptionLoop::fuse(const std::vector<sim::PointCloud>& clouds,
                          const Eigen::Vector3d& basePosition) {
  if (clouds.empty()) {
    return;
  }
  map_.moveTo(basePosition.head<2>());
  for (const sim::PointCloud& cloud : clouds) {
    const perception::FusionStats stats =
        perception::fusePoints(map_, cloud.points, cloud.sensorInWorld, params_.fusion);
    fusedPoints_ += stats.fused + stats.replaced;
  }
}

int PerceptionLoop::initializeUnderFeet(const std::array<sim::FootContact, 4>& feet) {
  if (footprintInitialized_ || fusedPoints_ == 0 ||
      !std::all_of(feet.begin(), feet.end(),
                   [](const sim::FootContact& f) { return f.inContact; })) {
    return 0;
  }
  std::vector<Eigen::Vector3d> soles;
  for (const sim::FootContact& foot : feet) {
    soles.push_back(foot.position - Eigen::Vector3d(0.0, 0.0, settings_.footSoleOffset));
  }
  footprintInitialized_ = true;
  return perception::fillUnobservedFootprint(map_, soles, settings_.footprintMargin,
                                             settings_.footprintVariance);
}

perception::TerrainModelPtr PerceptionLoop::update(double time, const Eigen::Vector3d& basePosition,
                                                   double* wallMs) {
  // Small tolerance: control ticks land on multiples of 2.5 ms up to rounding.
  if (time + 1e-9 < nextUpdate_ * settings_.updatePeriod) {
    return nullptr;
  }
  while (time + 1e-9 >= nextUpdate_ * settings_.updatePeriod) {
    ++nextUpdate_;
  }
  if (map_.countCellsWithData() == 0) {
    return nullptr;
  }
  perception::AlignedBox box;
  const Eigen::Vector3d half(settings_.sdfHalfWidth, settings_.sdfHalfWidth, 0.0);
  box.min = basePosition - half - Eigen::Vector3d(0.0, 0.0, settings_.sdfBelow);
  box.max = basePosition + half + Eigen::Vector3d(0.0, 0.0, settings_.sdfAbove);
  perception::PipelineTimings stageTimes;
  perception::TerrainModelPtr model =
      perception::buildTerrainModel(map_, params_, box, &stageTimes);
  timings_.add(stageTimes);
  if (wallMs != nullptr) {
    *wallMs = stageTimes.totalMs;
  }
  ++updates_;
  return model;
}

perception::TerrainModelPtr perfectTerrainModel(const sim::TerrainScene& scene,
                                                const perception::PerceptionParams& params,
                                                const std::vector<Eigen::Vector2d>& alsoCover,
                                                double margin) {
  Eigen::Vector4d extent = scene.extent;
  for (const Eigen::Vector2d& p : alsoCover) {
    extent[0] = std::min(extent[0], p.x());
    extent[1] = std::min(extent[1], p.y());
    extent[2] = std::max(extent[2], p.x());
    extent[3] = std::max(extent[3], p.y());
  }
  return locomotion::terrainFromHeightField(
      [&scene](double x, double y) { return scene.heightAt(x, y); }, extent, params.resolution,
      params, margin);
}

}  // namespace pmpc::scenario
