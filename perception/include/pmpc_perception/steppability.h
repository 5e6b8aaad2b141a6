#pragma once

#include "pmpc_perception/grid_geometry.h"

namespace pmpc::perception {

/// Thresholds of eq. (6.2).
struct SteppabilityParams {
  double maxNormalStdDev = 0.02;  ///< sigma_n [m]
  double minNormalZ = 0.82;       ///< n_z (35 deg inclination)
  /// Window cells lower than the cell by more than this are a drop-off beside it, not part of its
  /// surface, and are left out of (6.1) [m]; 0 keeps the full window (thesis). With 4 cm cells a
  /// 20 cm stepping stone is 5-6 cells wide: the full window makes its whole edge ring
  /// non-steppable (the floor 1 m below is in every edge window), leaving 3-4 cells, a third of
  /// the stone; the margin shrink (segmentation.margin) keeps footholds off the edge instead.
  double dropHeight = 0.0;
  /// Cells the window must keep (itself included) after the drop-offs are left out: 4 is the
  /// 2x2 block at a stone corner; a one-cell wall top (3) stays non-steppable.
  int minWindowCells = 4;
};

/// Steppability of every cell (6.1)-(6.2): covariance of the cell centres of its 3x3
/// neighbourhood (N = 9), the normal is the eigenvector of the smallest eigenvalue. A cell is
/// steppable (1) if sigma_n and n_z pass the thresholds and all 9 cells hold data; else 0
/// (so the outermost ring of the map and cells next to NaN are never steppable). With
/// dropHeight > 0, window cells more than dropHeight below the cell are left out of the fit, which
/// then needs at least minWindowCells cells.
void computeSteppability(const GridGeometry& grid, const Layer& height,
                         const SteppabilityParams& params, Layer& steppability);

}  // namespace pmpc::perception
