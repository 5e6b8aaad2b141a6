#include "run_summary.h"

#include <algorithm>
#include <cmath>

namespace pmpc::ros_layer {

void RunSummary::addTick(double t, const Eigen::Vector3d& basePosition,
                         const Eigen::Matrix3d& baseRotation, const std::array<bool, 4>& contacts,
                         const std::array<Eigen::Vector3d, 4>& feetPositions,
                         const locomotion::FootReferences* plannedFeet) {
  if (!started_) {
    started_ = true;
    startTime_ = t;
    start_ = basePosition;
    previousContacts_ = contacts;  // feet already down are no steps
  }
  figures_.duration = t - startTime_;
  figures_.distance = basePosition.x() - start_.x();
  figures_.planarDistance = (basePosition - start_).head<2>().norm();
  for (int leg = 0; leg < 4; ++leg) {
    const auto l = static_cast<std::size_t>(leg);
    if (contacts[l] && !previousContacts_[l]) {
      ++figures_.steps;
      if (plannedFeet != nullptr) {
        checkTouchdown(leg, t, feetPositions[l], *plannedFeet);
      }
    }
  }
  previousContacts_ = contacts;
  if (!figures_.fell) {
    double meanFootHeight = 0.0;
    for (const Eigen::Vector3d& foot : feetPositions) {
      meanFootHeight += 0.25 * foot.z();
    }
    const double tilt = std::acos(std::clamp(baseRotation(2, 2), -1.0, 1.0));
    if (basePosition.z() - meanFootHeight < settings_.minBaseHeight || tilt > settings_.maxTilt) {
      figures_.fell = true;
      figures_.fallTime = figures_.duration;
    }
  }
}

void RunSummary::checkTouchdown(int leg, double t, const Eigen::Vector3d& foot,
                                const locomotion::FootReferences& plannedFeet) {
  // The stance phase this touch-down starts: the one in progress, else the next one (an early
  // touch-down lands before its planned start).
  const locomotion::FootPhase* stance = nullptr;
  for (const locomotion::FootPhase& phase : plannedFeet.legs[static_cast<std::size_t>(leg)]) {
    if (phase.contact && phase.end >= t) {
      stance = &phase;
      break;
    }
  }
  if (stance == nullptr || stance->halfSpaceA.rows() == 0) {
    return;  // no segmented terrain planned for this foot: nothing to check against
  }
  ++figures_.checkedSteps;
  const double outside = -(stance->halfSpaceA * foot + stance->halfSpaceB).minCoeff();
  figures_.worstMisstep = std::max(figures_.worstMisstep, outside);
  if (outside > settings_.misstepTolerance) {
    ++figures_.missteps;
  }
}

}  // namespace pmpc::ros_layer
