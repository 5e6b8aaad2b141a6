#pragma once

#include "pmpc_perception/grid_geometry.h"

namespace pmpc::perception {

/// Thresholds of eq. (6.2).
struct SteppabilityParams {
  double maxNormalStdDev = 0.02;  ///< sigma_n [m]
  double minNormalZ = 0.82;       ///< n_z (35 deg inclination)
};

/// Steppability of every cell (6.1)-(6.2): covariance of the cell centres of its 3x3
/// neighbourhood (N = 9), the normal is the eigenvector of the smallest eigenvalue. A cell is
/// steppable (1) if sigma_n and n_z pass the thresholds and all 9 cells hold data; else 0
/// (so the outermost ring of the map and cells next to NaN are never steppable).
void computeSteppability(const GridGeometry& grid, const Layer& height,
                         const SteppabilityParams& params, Layer& steppability);

}  // namespace pmpc::perception
