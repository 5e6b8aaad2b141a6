#include "perceptive_mpc/locomotion/foothold_hip_height.h"

#include <algorithm>

namespace pmpc::locomotion {

double footholdHipHeight(double nominalTerrainHeight, double measuredBaseHeight,
                         double nominalHeight, double maxStepDown, double deadBand) {
  const double nominalHip = nominalTerrainHeight + nominalHeight;
  const double drop = measuredBaseHeight - nominalHip;
  if (drop > maxStepDown)
    return measuredBaseHeight;  // out of reach below (a gap's floor)
  // Continuous in the drop: the measured height up to the dead band, then down with the terrain.
  return std::max(nominalHip, measuredBaseHeight - std::max(drop - deadBand, 0.0));
}

}  // namespace pmpc::locomotion
