#pragma once
// perception_node's start-up fill under the standing robot (perception::fillUnobservedFootprint,
// elevation mapping's map initialization under the robot): the feet come from tf2 (the foot
// frames robot_state_publisher publishes below the sim's odom -> base), at the stamp of the first
// depth scan, as `pmpc scenario` does with the simulator's feet
// (src/tools/scenario/perception_loop.h, PerceptionLoop::initializeUnderFeet).

#include <deque>
#include <string>
#include <vector>

#include <ros/time.h>
#include <tf2/buffer_core.h>
#include <Eigen/Core>

#include "perceptive_mpc/FootContacts.h"
#include "pmpc_perception/elevation_map.h"

namespace pmpc::ros_layer {

/// Defaults are PerceptionLoop::Settings' (the scenario harness), so both fill the same cells.
struct FootprintFillSettings {
  /// FOOT frames of the URDF (config/robot.yaml foot_frames), LF, RF, LH, RH.
  std::vector<std::string> footFrames;
  /// Margin around the polygon of the feet [m]: covers the cameras' near blind zone (0.86 m
  /// ahead of the base; the feet stand at +-0.37 m).
  double margin = 0.5;
  double variance = 1e-4;  ///< of the filled cells [m^2] (1 cm sigma)
  /// FOOT frame origin above the sole at contact [m] (URDF foot sphere r 0.03 m centred 0.0225 m
  /// above the frame; config/locomotion.yaml references.foot_contact_offset).
  double soleOffset = 0.0075;
};

enum class FeetAtStamp {
  kReady,    ///< every foot frame is known at the stamp (tf2 holds a sample after it)
  kWaiting,  ///< some foot frame is not known yet at the stamp (tf may still arrive)
  kMissed,   ///< tf2 holds samples after the stamp but none at or before it: never known
};

/// Soles (world) of the feet at `stamp`: each foot frame's origin in `worldFrame`, lowered by
/// `soleOffset`. Looked up only once tf2 holds a sample after the stamp (the interpolation path,
/// as perception_node's cloud lookups, so a replayed bag gives the same bits); `soles` is filled
/// only for kReady.
FeetAtStamp solesAtStamp(const tf2::BufferCore& tf, const std::string& worldFrame,
                         const FootprintFillSettings& settings, const ros::Time& stamp,
                         std::vector<Eigen::Vector3d>* soles);

/// The sim's foot contacts (perceptive_mpc/FootContacts: every control tick, foot frame origins in
/// the world frame, contact flags), kept by stamp, as the start-up fill's source of the feet:
/// robot_state_publisher's foot frames in tf2 are a wall-time dependent subset of the ticks (it
/// subscribes joint_states with a queue of 1 and publishes at most every 20 ms), so the feet
/// interpolated at the first scan's stamp, the filled plane and with it every lockstep run
/// differed between runs (seed 4 of the stepping stones: across the course once, fell at 16.5 s
/// the next time).
class ContactHistory {
 public:
  explicit ContactHistory(std::size_t capacity = 4000) : capacity_(capacity) {}
  void add(const perceptive_mpc::FootContacts& contacts);
  /// Soles (the foot positions lowered by `soleOffset`) at exactly `stamp`: kReady if that tick's
  /// contacts are in with all four feet in contact (as the scenario, which fills only then);
  /// kMissed if they are not (or not every foot is in contact) but newer ones are; else kWaiting.
  FeetAtStamp solesAtStamp(const ros::Time& stamp, double soleOffset,
                           std::vector<Eigen::Vector3d>* soles) const;

 private:
  std::size_t capacity_;
  std::deque<perceptive_mpc::FootContacts::ConstPtr> history_;
};

/// Fills the empty cells under and around the soles with the plane through them; returns the
/// number of cells filled (perception::fillUnobservedFootprint).
int fillUnderFeet(perception::ElevationMap& map, const std::vector<Eigen::Vector3d>& soles,
                  const FootprintFillSettings& settings);

}  // namespace pmpc::ros_layer
