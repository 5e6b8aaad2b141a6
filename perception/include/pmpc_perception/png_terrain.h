#pragma once

#include <string>

#include <Eigen/Core>

#include "pmpc_perception/elevation_map.h"

namespace pmpc::perception {

/// Loads an elevation map from an 8- or 16-bit grey / grey+alpha / RGB(A) PNG.
/// Pixel row = x index, pixel column = y index; height = origin_z + heightScale * grey / max_grey;
/// alpha < half of full scale means "no data" (NaN). The map's lower corner is at `origin`.
/// Throws std::runtime_error naming the file if it is missing or not an image, and
/// std::invalid_argument on a non-positive resolution or non-finite height scale.
ElevationMap loadElevationMapFromPng(const std::string& path, double resolution, double heightScale,
                                     const Eigen::Vector2d& origin = Eigen::Vector2d::Zero(),
                                     double heightOffset = 0.0);

}  // namespace pmpc::perception
