#pragma once

#include <vector>

#include <Eigen/Core>

#include "pmpc_perception/elevation_map.h"

namespace pmpc::perception {

/// Map start-up under the robot, as elevation mapping does it ("initialize the map under the
/// robot": a plane at the robot's footprint). The depth cameras, pitched down, see the ground only
/// beyond a near range of about 0.5-1 m, so the cells under a standing robot are never observed
/// before it starts to walk. Inpainting (section 6.3.1) fills them with the minimum along their
/// border; where that border reaches past a small platform (the 1 x 1 m start of the stepping
/// stones) this is the floor 1 m below the feet, and the MPC would plan over a hole.
///
/// Every EMPTY cell whose centre lies within `margin` [m] of the convex hull of the contact
/// points (x, y) takes the height of the least-squares plane z = a + b x + c y through them and
/// the variance `variance` [m^2]; cells with data are never touched, so real measurements keep
/// priority, and the fusion's outlier rule ignores the floor seen later below the plane
/// (elevation_fusion.h). `contactPoints` are points of the contact surface (world; e.g. the
/// standing feet's soles), at least 3 and not collinear in (x, y). Returns the number of cells
/// filled. Throws std::invalid_argument on non-finite points, fewer than 3 points, points
/// collinear in (x, y), a negative or non-finite margin or a non-positive variance.
int fillUnobservedFootprint(ElevationMap& map, const std::vector<Eigen::Vector3d>& contactPoints,
                            double margin, double variance);

}  // namespace pmpc::perception
