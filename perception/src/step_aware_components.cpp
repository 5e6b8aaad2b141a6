// Connected components that break at height steps between neighbouring cells (section 6.3.2's
// labelling, see step_aware_components.h for why).
#include "pmpc_perception/step_aware_components.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace pmpc::perception {

namespace {

/// The link between neighbouring cells a and b (flat indices) is a step: it rises by more than
/// maxStep, and by more than maxStep beyond what the slope on either side predicts (the signed
/// rise of the link before a or after b along the same axis). A plane of any inclination has
/// the same rise on every link along an axis: never a step. At the map edge or next to a cell
/// without data only the side that exists counts.
bool isStep(const Layer& height, int a, int b, float maxStep) {
  const int rows = static_cast<int>(height.rows());
  const int cols = static_cast<int>(height.cols());
  const float* h = height.data();
  const float rise = h[b] - h[a];
  if (std::abs(rise) <= maxStep) {
    return false;
  }
  const int stride = b - a;  // +-1 along y, +-cols along x
  const int before = a - stride;
  const int after = b + stride;
  const bool alongY = stride == 1 || stride == -1;
  const auto inside = [&](int from, int k) {
    return k >= 0 && k < rows * cols && (!alongY || k / cols == from / cols);
  };
  float deviation = 0.0F;
  bool seen = false;
  if (inside(a, before) && std::isfinite(h[before])) {
    deviation = std::abs(rise - (h[a] - h[before]));
    seen = true;
  }
  if (inside(b, after) && std::isfinite(h[after])) {
    deviation = std::max(deviation, std::abs(rise - (h[after] - h[b])));
    seen = true;
  }
  return !seen || deviation > maxStep;
}

/// Flood fill from `seed` over cells marked `from` in `marker`, re-marking them `to`.
void floodFill(const Layer& height, int seed, double maxStep, std::uint8_t from, std::uint8_t to,
               std::vector<std::uint8_t>& marker, std::vector<int>& stack,
               std::vector<int>& piece) {
  const int rows = static_cast<int>(height.rows());
  const int cols = static_cast<int>(height.cols());
  const bool anyStep = !(maxStep > 0.0);
  const auto limit = static_cast<float>(maxStep);
  stack.assign(1, seed);
  marker[static_cast<std::size_t>(seed)] = to;
  while (!stack.empty()) {
    const int k = stack.back();
    stack.pop_back();
    piece.push_back(k);
    const int r = k / cols;
    const int c = k % cols;
    const int neighbours[4] = {r > 0 ? k - cols : -1, r + 1 < rows ? k + cols : -1,
                               c > 0 ? k - 1 : -1, c + 1 < cols ? k + 1 : -1};
    for (const int n : neighbours) {
      if (n < 0 || marker[static_cast<std::size_t>(n)] != from) {
        continue;
      }
      if (anyStep || !isStep(height, k, n, limit)) {
        marker[static_cast<std::size_t>(n)] = to;
        stack.push_back(n);
      }
    }
  }
}

/// A cell between two neighbours (along x or y) that differ by more than maxStep beyond the
/// slope of the cells further out (a plane with slope s rises 2 s across the cell), lying at
/// least a quarter of that rise above the lower and below the higher one: the cell mixes the
/// heights of two surfaces (a map cell straddling the edge between two stones at different
/// heights fuses points of both: -19, -6, +15 mm).
bool isMixedStepCell(const Layer& height, int r, int c, double maxStep) {
  const int rows = static_cast<int>(height.rows());
  const int cols = static_cast<int>(height.cols());
  const double h = height(r, c);
  const auto along = [&](int dr, int dc) {
    if (r - 2 * dr < 0 || r + 2 * dr >= rows || c - 2 * dc < 0 || c + 2 * dc >= cols) {
      return false;
    }
    const double before = height(r - dr, c - dc);
    const double after = height(r + dr, c + dc);
    const double outerBefore = height(r - 2 * dr, c - 2 * dc);
    const double outerAfter = height(r + 2 * dr, c + 2 * dc);
    if (!std::isfinite(before) || !std::isfinite(after) || !std::isfinite(outerBefore) ||
        !std::isfinite(outerAfter)) {
      return false;
    }
    const double low = std::min(before, after);
    const double high = std::max(before, after);
    const double slope = std::max(std::abs(before - outerBefore), std::abs(outerAfter - after));
    // Between the two by at least a quarter of the rise on each side: the edge cell of a plain
    // step keeps its own height (0, 0, h, h) and stays with its side.
    return high - low - 2.0 * slope > maxStep && std::min(h - low, high - h) >= 0.25 * (high - low);
  };
  return along(1, 0) || along(0, 1);
}

}  // namespace

std::vector<std::vector<int>> stepAwareComponents(const Layer& height,
                                                  const std::vector<std::uint8_t>& mask,
                                                  double maxStep) {
  if (static_cast<Eigen::Index>(mask.size()) != height.size()) {
    throw std::invalid_argument("stepAwareComponents: mask and height layer differ in size");
  }
  std::vector<std::uint8_t> marker(mask.size());
  for (std::size_t k = 0; k < mask.size(); ++k) {
    marker[k] = mask[k] != 0 && std::isfinite(height.data()[k]) ? 1 : 0;
  }
  if (maxStep > 0.0) {
    const int cols = static_cast<int>(height.cols());
    std::vector<int> mixed;
    for (int k = 0; k < static_cast<int>(marker.size()); ++k) {
      if (marker[static_cast<std::size_t>(k)] == 1 &&
          isMixedStepCell(height, k / cols, k % cols, maxStep)) {
        mixed.push_back(k);
      }
    }
    for (const int k : mixed) {
      marker[static_cast<std::size_t>(k)] = 0;
    }
  }
  // Flood fill labels the components; a second pass collects their cells in scan order (the
  // order a plain labelling gives, which the RANSAC subset sampling sees).
  std::vector<int> label(marker.size(), -1);
  std::vector<std::size_t> sizes;
  std::vector<int> stack;
  std::vector<int> piece;
  for (int k = 0; k < static_cast<int>(marker.size()); ++k) {
    if (marker[static_cast<std::size_t>(k)] != 1) {
      continue;
    }
    piece.clear();
    floodFill(height, k, maxStep, 1, 2, marker, stack, piece);
    for (const int cell : piece) {
      label[static_cast<std::size_t>(cell)] = static_cast<int>(sizes.size());
    }
    sizes.push_back(piece.size());
  }
  std::vector<std::vector<int>> components(sizes.size());
  for (std::size_t c = 0; c < sizes.size(); ++c) {
    components[c].reserve(sizes[c]);
  }
  for (int k = 0; k < static_cast<int>(label.size()); ++k) {
    if (label[static_cast<std::size_t>(k)] >= 0) {
      components[static_cast<std::size_t>(label[static_cast<std::size_t>(k)])].push_back(k);
    }
  }
  return components;
}

std::vector<std::vector<int>> stepAwarePieces(const Layer& height, const std::vector<int>& cells,
                                              double maxStep, std::vector<std::uint8_t>& scratch) {
  scratch.resize(static_cast<std::size_t>(height.size()), 0);
  for (const int k : cells) {
    scratch[static_cast<std::size_t>(k)] = 1;
  }
  std::vector<std::vector<int>> pieces;
  std::vector<int> stack;
  for (const int seed : cells) {
    if (scratch[static_cast<std::size_t>(seed)] != 1) {
      continue;
    }
    std::vector<int> piece;
    floodFill(height, seed, maxStep, 1, 2, scratch, stack, piece);
    pieces.push_back(std::move(piece));
  }
  for (const int k : cells) {
    scratch[static_cast<std::size_t>(k)] = 0;
  }
  return pieces;
}

}  // namespace pmpc::perception
