#pragma once

#include <Eigen/Core>

namespace pmpc::locomotion {

/// Drops up to this [m] (stones of a few cm, flat ground noise) keep the measured base height.
constexpr double kStepDownDeadBand = 0.05;
/// Drops beyond this [m] (the floor of a gap, 1 m under stepping stones) are out of reach.
constexpr double kMaxStepDown = 0.45;

/// Whether a leg's nominal foothold lies beyond a step DOWN ahead of the leg in the direction of
/// travel: some point the leg stands above (the base, the foot itself), over terrain more than
/// `deadBand` higher than the foothold's, lies behind the foothold along `travel` (a world
/// direction, any length; zero: standing, no step ahead). On a step UP the hind legs' nominal
/// footholds stay on the floor behind the base while it rises over the box: the base is over
/// higher terrain but ahead of them, not behind, so the gate stays shut (lowering those hips
/// kept the hind feet on the floor against the box face: the 2 s box plan diverged).
bool stepDownAhead(const Eigen::Vector2d& foothold, double footholdTerrain,
                   const Eigen::Vector2d& from, double fromTerrain, const Eigen::Vector2d& travel,
                   double deadBand = kStepDownDeadBand);

/// Height of a hip for the reach check f_kin of (6.13) and for the height of the distance
/// query: the hip stands `nominalHeight` above the terrain under the nominal foothold, but no
/// lower than the measured base, unless the foothold lies beyond a step down ahead of the leg
/// (`stepDown`, from stepDownAhead).
///
/// A step down (a 35 cm box, a stair) is a drop the legs can follow: the base descends with the
/// footholds. There the hip is planned over the lower terrain (with `deadBand` of the drop
/// left), or the lower side stays out of reach from the measured height (hip 0.93 m over the
/// floor on the box top: 0.31 m beyond a 0.62 m leg) and every foothold is chosen on the box
/// until the base tips over its edge. Drops up to `deadBand` and beyond `maxStepDown` (the floor
/// of a gap: planning the hip down there would make the floor the nearest reachable plane) keep
/// the measured base height.
double footholdHipHeight(double nominalTerrainHeight, double measuredBaseHeight,
                         double nominalHeight, bool stepDown, double maxStepDown = kMaxStepDown,
                         double deadBand = kStepDownDeadBand);

}  // namespace pmpc::locomotion
