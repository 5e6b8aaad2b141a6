#pragma once

namespace pmpc::locomotion {

/// Height of a hip for the reach check f_kin of (6.13) and for the height of the distance
/// query: the hip stands `nominalHeight` above the terrain under the nominal foothold, but no
/// lower than the measured base where that terrain lies out of reach below (the floor of a gap,
/// 1 m under stepping stones: planning the hip down there would make the floor the nearest
/// reachable plane).
///
/// A step down (a 35 cm box, a stair) is a drop the legs can follow: the base descends with the
/// footholds. There the hip is planned over the lower terrain (with `deadBand` of the drop
/// left), or the lower side stays out of reach from the measured height (hip 0.93 m over the
/// floor on the box top: 0.31 m beyond a 0.62 m leg) and every foothold is chosen on the box
/// until the base tips over its edge. Drops up to `deadBand` and beyond `maxStepDown` keep the
/// measured base height (flat ground, stones, gaps unchanged).
double footholdHipHeight(double nominalTerrainHeight, double measuredBaseHeight,
                         double nominalHeight, double maxStepDown = 0.45, double deadBand = 0.05);

}  // namespace pmpc::locomotion
