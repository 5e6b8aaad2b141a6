#include "footprint_startup.h"

#include <algorithm>
#include <stdexcept>

#include <boost/make_shared.hpp>

#include <tf2/exceptions.h>

#include "pmpc_perception/footprint_initialization.h"

namespace pmpc::ros_layer {

FeetAtStamp solesAtStamp(const tf2::BufferCore& tf, const std::string& worldFrame,
                         const FootprintFillSettings& settings, const ros::Time& stamp,
                         std::vector<Eigen::Vector3d>* soles) {
  if (settings.footFrames.size() < 3) {
    throw std::invalid_argument("footprint fill needs at least 3 foot frames, got " +
                                std::to_string(settings.footFrames.size()));
  }
  const ros::Time after = stamp + ros::Duration(0, 1);
  FeetAtStamp state = FeetAtStamp::kReady;
  for (const std::string& foot : settings.footFrames) {
    if (tf.canTransform(worldFrame, foot, after)) {
      continue;
    }
    // Not placeable at the stamp: missed for good if the chain's newest common sample is already
    // past the stamp (the samples at or before it never came, e.g. robot_state_publisher started
    // after the first scan).
    std::string error;
    if (tf.canTransform(worldFrame, foot, ros::Time(0), &error) &&
        tf.lookupTransform(worldFrame, foot, ros::Time(0)).header.stamp > stamp) {
      return FeetAtStamp::kMissed;
    }
    state = FeetAtStamp::kWaiting;
  }
  if (state != FeetAtStamp::kReady || soles == nullptr) {
    return state;
  }
  soles->clear();
  for (const std::string& foot : settings.footFrames) {
    const geometry_msgs::Vector3 p =
        tf.lookupTransform(worldFrame, foot, stamp).transform.translation;
    soles->emplace_back(p.x, p.y, p.z - settings.soleOffset);
  }
  return state;
}

void ContactHistory::add(const perceptive_mpc::FootContacts& contacts) {
  history_.push_back(boost::make_shared<const perceptive_mpc::FootContacts>(contacts));
  while (history_.size() > capacity_) {
    history_.pop_front();
  }
}

FeetAtStamp ContactHistory::solesAtStamp(const ros::Time& stamp, double soleOffset,
                                         std::vector<Eigen::Vector3d>* soles) const {
  bool newer = false;
  for (const auto& contacts : history_) {
    newer = newer || contacts->header.stamp > stamp;
    if (contacts->header.stamp != stamp) {
      continue;
    }
    if (contacts->feet.size() != 4 ||
        !std::all_of(contacts->feet.begin(), contacts->feet.end(),
                     [](const perceptive_mpc::FootContact& f) { return f.in_contact; })) {
      return FeetAtStamp::kMissed;  // not standing on all four: the next scan
    }
    if (soles != nullptr) {
      soles->clear();
      for (const perceptive_mpc::FootContact& foot : contacts->feet) {
        soles->emplace_back(foot.position.x, foot.position.y, foot.position.z - soleOffset);
      }
    }
    return FeetAtStamp::kReady;
  }
  return newer ? FeetAtStamp::kMissed : FeetAtStamp::kWaiting;
}

int fillUnderFeet(perception::ElevationMap& map, const std::vector<Eigen::Vector3d>& soles,
                  const FootprintFillSettings& settings) {
  return perception::fillUnobservedFootprint(map, soles, settings.margin, settings.variance);
}

}  // namespace pmpc::ros_layer
