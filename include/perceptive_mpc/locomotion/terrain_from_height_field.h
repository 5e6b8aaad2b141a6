#pragma once

#include <functional>

#include <Eigen/Core>

#include "pmpc_perception/perception_params.h"
#include "pmpc_perception/terrain_model.h"

namespace pmpc::locomotion {

/// Ground-truth terrain for planning without perception (`pmpc plan`, `pmpc bench mpc`): the
/// height field (e.g. a simulator scene's heightAt) sampled at the cell centres of a map over
/// `extent` (min x, min y, max x, max y) plus `margin`, then the perception pipeline (regions,
/// torso layer) and an SDF over the map from below the lowest to 1 m above the highest cell.
/// Non-finite heights (holes) become `holeHeight`.
perception::TerrainModelPtr terrainFromHeightField(
    const std::function<double(double, double)>& height, const Eigen::Vector4d& extent,
    double resolution, const perception::PerceptionParams& params, double margin = 1.0,
    double holeHeight = -2.0);

}  // namespace pmpc::locomotion
