#pragma once

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "pmpc_perception/elevation_map.h"
#include "pmpc_perception/perception_params.h"
#include "pmpc_perception/terrain_model.h"
#include "pmpc_sim/depth_sensor.h"
#include "pmpc_sim/observation.h"
#include "pmpc_sim/terrain_scene.h"

namespace pmpc::scenario {

/// The perception pipeline of the ROS perception_node, in process and on simulated time: every
/// depth cloud is fused (in arrival order) into a robot-centred elevation map that follows the
/// base; every `updatePeriod` of simulated time the whole pipeline (filters, steppability,
/// segmentation, convex-region inputs, torso layer, SDF) turns the map into a TerrainModel.
class PerceptionLoop {
 public:
  struct Settings {
    double updatePeriod = 0.05;  ///< 20 Hz [s]
    /// SDF box around the base: +-sdfHalfWidth in x and y, from sdfBelow below to sdfAbove above
    /// the base [m] (covers the knees and feet of a 1 s plan at walking speed).
    double sdfHalfWidth = 1.2;
    double sdfBelow = 1.0;
    double sdfAbove = 0.4;
    /// Start-up under the robot (fillUnobservedFootprint): margin around the polygon of the four
    /// standing feet [m]. It covers the cameras' near blind zone: the front and rear cameras
    /// (30 deg down, 1 rad vertical field of view, config/sim.yaml) see the ground only from
    /// 0.86 m ahead of / behind the base, and the feet stand at +-0.37 m: cells between 0.47 and
    /// 0.86 m are never observed by a robot that walks forward from there (they leave the blind
    /// zone behind the robot). The robot must start on ground that is flat that far (as with
    /// elevation mapping's initialization box); the stepping stones' start platform is 2 m long.
    double footprintMargin = 0.5;
    /// Height variance of the filled cells [m^2] (1 cm sigma, as a near-range measurement).
    double footprintVariance = 1e-4;
    /// FOOT frame origin above the sole at contact [m]: URDF foot sphere r 0.03 m centred
    /// 0.0225 m above the frame (config/locomotion.yaml references.foot_contact_offset).
    double footSoleOffset = 0.0075;
  };

  PerceptionLoop(const perception::PerceptionParams& params, const Settings& settings);

  /// Fuses the clouds of one control period; the map first moves to the base (x, y).
  void fuse(const std::vector<sim::PointCloud>& clouds, const Eigen::Vector3d& basePosition);

  /// Once, the first time all four feet are in contact after clouds were fused: the empty cells
  /// under and around the robot take the plane through the soles of the feet
  /// (fillUnobservedFootprint, elevation mapping's map initialization under the robot). Call
  /// after fuse(): cells the cameras saw keep their measurements (the floor beside a platform is
  /// not overwritten). Returns the number of cells filled (0 on every later call).
  int initializeUnderFeet(const std::array<sim::FootContact, 4>& feet);

  /// If `time` reached the next update time and the map holds data: runs the pipeline and returns
  /// the snapshot (its wall time in *wallMs); otherwise nullptr. Update times are multiples of
  /// updatePeriod, independent of how long the pipeline takes.
  perception::TerrainModelPtr update(double time, const Eigen::Vector3d& basePosition,
                                     double* wallMs = nullptr);

  const perception::ElevationMap& map() const { return map_; }
  int updates() const { return updates_; }
  long fusedPoints() const { return fusedPoints_; }
  const perception::PipelineTimingSeries& timings() const { return timings_; }

 private:
  perception::PerceptionParams params_;
  Settings settings_;
  perception::ElevationMap map_;
  int nextUpdate_ = 1;  ///< index k of the next update time k * updatePeriod
  int updates_ = 0;
  long fusedPoints_ = 0;
  bool footprintInitialized_ = false;
  perception::PipelineTimingSeries timings_;
};

/// `--perfect-terrain`: the TerrainModel built from the scene's exact heights (not from the
/// sensors), over the scene's extent grown to include `alsoCover` plus `margin` [m], with an SDF
/// over the whole map.
perception::TerrainModelPtr perfectTerrainModel(const sim::TerrainScene& scene,
                                                const perception::PerceptionParams& params,
                                                const std::vector<Eigen::Vector2d>& alsoCover,
                                                double margin = 1.5);

}  // namespace pmpc::scenario
