#pragma once

#include <cstdint>
#include <vector>

#include "pmpc_perception/grid_geometry.h"

namespace pmpc::perception {

/// Connected components of the cells of `mask` (4-connectivity) that do not connect across
/// height steps (maxStep <= 0: plain connected components, the thesis' labelling of 6.3.2).
///
/// Why: a 3x3 window straddling a 3.4 cm step has sigma_n = 0.74 cm and n_z = 0.91, so both sides
/// of the step pass (6.2), and two stones joined by it pass (6.3) (sigma_n ~ step / 2): plain
/// labelling makes one plane of two stones at different heights.
///
/// A link between neighbours is a step if it rises by more than maxStep, and by more than
/// maxStep beyond the rise of the link before or after it along the same axis: a plane of any
/// inclination never has a step, a flat-to-flat edge has one when it is higher than maxStep, a
/// kink when the slope changes by more than maxStep per cell.
/// Cells whose two neighbours along x or y differ by more than maxStep + twice the slope beyond
/// them, and which lie at least a quarter of that rise from either, are left out: a map cell
/// straddling the edge between two stones mixes both heights (-19, -6, +15 mm).
///
/// Returns the components, each a list of cell indices k = row * cols + col in scan order.
std::vector<std::vector<int>> stepAwareComponents(const Layer& height,
                                                  const std::vector<std::uint8_t>& mask,
                                                  double maxStep);

/// The same rule on an arbitrary subset of cells (e.g. the inliers of one RANSAC plane): its
/// connected pieces. `scratch` is a marker array of cellCount() zeros, left zeroed on return.
std::vector<std::vector<int>> stepAwarePieces(const Layer& height, const std::vector<int>& cells,
                                              double maxStep, std::vector<std::uint8_t>& scratch);

}  // namespace pmpc::perception
