#pragma once
// perception_node's start-up fill under the standing robot (perception::fillUnobservedFootprint,
// elevation mapping's map initialization under the robot): the feet come from tf2 (the foot
// frames robot_state_publisher publishes below the sim's odom -> base), at the stamp of the first
// depth scan, as `pmpc scenario` does with the simulator's feet
// (src/tools/scenario/perception_loop.h, PerceptionLoop::initializeUnderFeet).

#include <string>
#include <vector>

#include <ros/time.h>
#include <tf2/buffer_core.h>
#include <Eigen/Core>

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

/// Fills the empty cells under and around the soles with the plane through them; returns the
/// number of cells filled (perception::fillUnobservedFootprint).
int fillUnderFeet(perception::ElevationMap& map, const std::vector<Eigen::Vector3d>& soles,
                  const FootprintFillSettings& settings);

}  // namespace pmpc::ros_layer
