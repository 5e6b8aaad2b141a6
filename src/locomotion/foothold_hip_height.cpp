#include "perceptive_mpc/locomotion/foothold_hip_height.h"

#include <algorithm>

namespace pmpc::locomotion {

bool stepDownAhead(const Eigen::Vector2d& foothold, double footholdTerrain,
                   const Eigen::Vector2d& from, double fromTerrain, const Eigen::Vector2d& travel,
                   double deadBand) {
  return fromTerrain > footholdTerrain + deadBand && travel.dot(foothold - from) > 0.0;
}

double footholdHipHeight(double nominalTerrainHeight, double measuredBaseHeight,
                         double nominalHeight, bool stepDown, double maxStepDown, double deadBand) {
  const double nominalHip = nominalTerrainHeight + nominalHeight;
  const double drop = measuredBaseHeight - nominalHip;
  if (!stepDown || drop > maxStepDown)
    return std::max(nominalHip, measuredBaseHeight);  // a step up, flat, or a gap's floor
  // Continuous in the drop: the measured height up to the dead band, then down with the terrain.
  return std::max(nominalHip, measuredBaseHeight - std::max(drop - deadBand, 0.0));
}

}  // namespace pmpc::locomotion
