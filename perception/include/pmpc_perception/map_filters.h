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

/// The 3x3 median of section 6.3.1 without its damage to thin structures: it removes isolated
/// outliers but keeps a cell that continues a line of cells along x or along y. A cell the median
/// would raise (a possible hole) rises at most to the smaller of its two 1x3 medians (along x,
/// along y), a cell the median would lower (a possible spike) falls at most to the larger of them.
/// So a gap one cell wide between two stones stays a gap (the plain median fills it from the 6
/// stone cells of the window), a convex corner of a stone stays (the plain median cuts it: 4 of 9
/// cells), while a single spike or pit goes. NaN neighbours count as the cell itself in the 1x3
/// medians. `out` may not alias `in`.
void structurePreservingMedian3x3(const Layer& in, Layer& out);

}  // namespace pmpc::perception

namespace pmpc::perception {

/// Elevation handed to the SDF (section 6.3.3): non-steppable cells are raised by
/// `verticalMargin` and then dilated by one cell (each cell takes the maximum of itself and its
/// raised non-steppable 8-neighbours), which inflates non-steppable areas horizontally by one cell.
/// NaN cells stay NaN. `out` may not alias the inputs.
void inflateNonSteppable(const Layer& height, const Layer& steppability, float verticalMargin,
                         Layer& out);

}  // namespace pmpc::perception
