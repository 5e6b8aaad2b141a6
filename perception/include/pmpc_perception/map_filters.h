#pragma once

#include "pmpc_perception/grid_geometry.h"

namespace pmpc::perception {

/// Inpainting of section 6.3.1: every connected hole of NaN cells (4-connected) is filled with the
/// minimum height found on its border (the valid cells 8-adjacent to the hole). A map without any
/// valid cell is left unchanged (all NaN). Returns the number of cells filled.
int inpaintWithBorderMinimum(Layer& height);

/// 3x3 median filter (section 6.3.1). The border is replicated (a window reaching outside the map
/// repeats the edge cells); NaN cells of the window are ignored, a window without valid cells
/// gives NaN.
/// `out` may not alias `in`.
void medianFilter3x3(const Layer& in, Layer& out);

}  // namespace pmpc::perception

namespace pmpc::perception {

/// Elevation handed to the SDF (section 6.3.3): non-steppable cells are raised by
/// `verticalMargin` and then dilated by one cell (each cell takes the maximum of itself and its
/// raised non-steppable 8-neighbours), which inflates non-steppable areas horizontally by one cell.
/// NaN cells stay NaN. `out` may not alias the inputs.
void inflateNonSteppable(const Layer& height, const Layer& steppability, float verticalMargin,
                         Layer& out);

}  // namespace pmpc::perception
