#pragma once

#include "pmpc_perception/grid_geometry.h"

namespace pmpc::perception {

struct TorsoLayerParams {
  double smoothingStdDev = 0.1;  ///< Gaussian smoothing sigma [m]
};

/// Torso reference layer (section 6.3.4): a smooth interpolation of the steppable terrain.
/// Choice made here: keep the filtered height on steppable cells, give every other cell (obstacle,
/// riser, gap, no data) the height of its nearest steppable cell (Euclidean distance transform
/// with labels), then Gaussian-smooth (replicated border). Obstacle tops thus never lift the torso
/// and gaps take the height of the ground one can step on next to them. Without any steppable
/// cell the (inpainted) filtered height itself is smoothed.
void computeTorsoLayer(const GridGeometry& grid, const Layer& height, const Layer& steppability,
                       const TorsoLayerParams& params, Layer& torso);

}  // namespace pmpc::perception
