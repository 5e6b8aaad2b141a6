#pragma once
// Bookkeeping of a walking run for the demo summary (controller_node): distance, steps (measured
// touch-downs), missteps (touch-downs outside the planned convex foothold region, 6.21), falls.
// Plain C++ (no ROS): fed once per control tick.

#include <array>

#include <Eigen/Core>

#include "perceptive_mpc/locomotion/locomotion_reference.h"

namespace pmpc::ros_layer {

struct RunSummarySettings {
  double misstepTolerance = 0.02;  ///< a touch-down this far outside its region is a misstep [m]
  double minBaseHeight = 0.2;      ///< base above the mean foot height below this: fall [m]
  double maxTilt = 1.0;            ///< angle of the base z axis to the vertical beyond this: fall
};

struct RunFigures {
  double duration = 0.0;        ///< [s] since the first tick
  double distance = 0.0;        ///< forward (x) displacement of the base [m]
  double planarDistance = 0.0;  ///< horizontal displacement of the base [m]
  long steps = 0;               ///< measured touch-downs (contact rising edges) of all feet
  long checkedSteps = 0;        ///< touch-downs with a planned region to check against
  long missteps = 0;
  double worstMisstep = 0.0;  ///< largest distance outside the region at a touch-down [m]
  bool fell = false;
  double fallTime = 0.0;  ///< [s] since the first tick, when `fell`
};

class RunSummary {
 public:
  explicit RunSummary(RunSummarySettings settings = {}) : settings_(settings) {}

  /// One tick at time t: base pose, measured contacts and foot positions (world), and the latest
  /// plan's foot references (null before the first plan).
  void addTick(double t, const Eigen::Vector3d& basePosition, const Eigen::Matrix3d& baseRotation,
               const std::array<bool, 4>& contacts,
               const std::array<Eigen::Vector3d, 4>& feetPositions,
               const locomotion::FootReferences* plannedFeet);

  const RunFigures& figures() const { return figures_; }

 private:
  void checkTouchdown(int leg, double t, const Eigen::Vector3d& foot,
                      const locomotion::FootReferences& plannedFeet);

  RunSummarySettings settings_;
  RunFigures figures_;
  bool started_ = false;
  double startTime_ = 0.0;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  std::array<bool, 4> previousContacts_{};
};

}  // namespace pmpc::ros_layer
