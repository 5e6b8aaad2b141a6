#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pmpc_perception/perception_params.h"
#include "pmpc_perception/region_accuracy.h"
#include "pmpc_perception/terrain_model.h"
#include "pmpc_sim/depth_sensor.h"
#include "pmpc_sim/terrain_scene.h"

namespace pmpc::perception_walk {

/// Base pose of the robot at a time (world frame).
struct BasePoseSample {
  double time = 0.0;  ///< [s]
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/// The perception oracle's walk: the robot's sensors carried along a base path, without the
/// controller (perception alone, on the closed loop's inputs).
struct WalkSettings {
  double speed = 0.25;       ///< straight walk along +x [m/s] (the stepping-stones scenario's)
  double baseHeight = 0.55;  ///< base above the start platform [m]
  double standTime = 1.5;    ///< standing before walking [s] (scenario settle + stepping in place)
  double distance = 0.0;     ///< walked distance [m]; 0 = to the scene's goal
  double evaluationPeriod = 0.25;  ///< terrain model compared every this much time [s]
  /// Stones whose centre lies within [base x - windowBehind, base x + windowAhead] are checked:
  /// the footholds of the MPC's 1 s horizon at walking speed [m].
  double windowBehind = 0.5;
  double windowAhead = 0.8;
  /// Standing feet around the base (start-up fill under the robot) [m].
  double footX = 0.37;
  double footY = 0.2;
  double footSoleOffset = 0.0075;  ///< FOOT frame above the sole (PerceptionLoop::Settings)
  double controlPeriod = 0.0025;   ///< time step of the walk (sensor scan times) [s]
};

/// The straight walk of `pmpc scenario stepping_stones`: stand at the scene's start, then +x at
/// `speed`, the base `baseHeight` above the start, level.
std::vector<BasePoseSample> straightWalk(const sim::TerrainScene& scene,
                                         const WalkSettings& settings);

/// Base poses recorded by `pmpc scenario --log FILE` (columns time_s, x_m .. yaw_rad; ZYX Euler).
/// Throws std::runtime_error naming the file if it cannot be read or lacks the columns.
std::vector<BasePoseSample> readScenarioLog(const std::string& path);

/// Ground-truth faces of a scene (its steppable box tops) and which of them are stones (top area
/// below `maxStoneArea` [m^2]; the others are platforms).
std::vector<perception::TrueFace> trueFaces(const sim::TerrainScene& scene);
std::vector<int> stoneFaces(const std::vector<perception::TrueFace>& faces,
                            double maxStoneArea = 0.1);

/// One comparison of one stone at one evaluation time.
struct StoneSample {
  double time = 0.0;
  double baseX = 0.0;
  perception::FaceAccuracy accuracy;
};

/// A bridging region seen at an evaluation time.
struct BridgeSample {
  double time = 0.0;
  perception::RegionAccuracy region;
};

struct WalkReport {
  std::vector<perception::TrueFace> faces;
  std::vector<int> stones;  ///< indices into faces
  std::vector<StoneSample> samples;
  std::vector<BridgeSample> bridges;
  int evaluations = 0;
  long fusedPoints = 0;
  perception::PipelineTimingSeries timings;  ///< buildTerrainModel per evaluation (no SDF)
};

using Progress = std::function<void(const std::string&)>;
/// Sees every evaluated terrain model (time [s], fused map, model), e.g. to write it out.
using ModelObserver =
    std::function<void(double, const perception::ElevationMap&, const perception::TerrainModel&)>;

/// Scans the scene with `sensors` from every pose of `path` at the sensors' rates, fuses the
/// clouds with the closed loop's PerceptionLoop (robot-centred map, start-up fill under the
/// standing feet), and every evaluationPeriod builds the terrain model (buildTerrainModel, the
/// pipeline of the closed loop without the SDF) and compares it with the true faces of the stones
/// in the window around the base.
WalkReport runPerceptionWalk(const sim::TerrainScene& scene,
                             const std::vector<sim::DepthSensorConfig>& sensors,
                             const perception::PerceptionParams& params,
                             const std::vector<BasePoseSample>& path, const WalkSettings& settings,
                             const perception::RegionAccuracyParams& accuracy = {},
                             const Progress& progress = {}, const ModelObserver& observer = {});

}  // namespace pmpc::perception_walk
