#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pmpc_sim/terrain_scene.h"

namespace pmpc::sim {

// Terrain scenes, all generated from parameters (and a seed where something is random), never
// hand-placed. The robot starts at `start` facing +x; courses run along +x. Every generator
// validates its parameters and throws std::invalid_argument naming the bad one.

/// Thesis section 5.5: rows of two stones, 0.5 m lateral and 0.35 m longitudinal pattern, random
/// displacements up to 10/15/5 cm (longitudinal/lateral/vertical), over a void with a floor.
struct SteppingStonesParams {
  int rows = 10;
  double lateralSpacing = 0.5;                            ///< [m] between the two stones of a row
  double longitudinalSpacing = 0.35;                      ///< [m] between rows
  double maxDisplacementX = 0.10;                         ///< [m]
  double maxDisplacementY = 0.15;                         ///< [m]
  double maxDisplacementZ = 0.05;                         ///< [m]
  Eigen::Vector2d stoneSize = Eigen::Vector2d(0.2, 0.2);  ///< top face (x, y) [m]
  double platformLength = 1.0;                            ///< start and end platforms along x [m]
  double platformWidth = 1.0;                             ///< [m]
  double floorDepth = 1.0;                                ///< floor below the stone tops [m]
};

struct StairsParams {
  int steps = 6;
  double rise = 0.185;       ///< [m]
  double run = 0.24;         ///< [m]
  double width = 2.0;        ///< [m]
  double startLength = 1.5;  ///< flat ground before the first step [m]
  double topLength = 1.5;    ///< landing at the top [m]
  bool descend = true;       ///< stairs down again after the landing
};

struct GapsParams {
  std::vector<double> widths{0.10, 0.20, 0.30};  ///< [m], one gap each
  double platformLength = 0.8;                   ///< between gaps [m]
  double startLength = 1.5;                      ///< first and last platform [m]
  double width = 1.5;                            ///< [m]
  double floorDepth = 1.0;                       ///< [m]
};

struct BoxParams {
  double height = 0.35;   ///< [m]
  double length = 1.0;    ///< along x [m]
  double width = 1.5;     ///< [m]
  double distance = 1.0;  ///< start to the box's near edge [m]
};

/// Start platform, stairs up, gaps, stepping stones and a box step, chained along x over a floor.
struct ObstacleCourseParams {
  double startLength = 1.5;
  double platformLength = 1.0;  ///< between sections [m]
  double width = 1.5;
  double floorDepth = 1.0;
  int stairSteps = 3;
  double stairRise = 0.15;
  double stairRun = 0.30;
  std::vector<double> gapWidths{0.15, 0.25};
  int stoneRows = 6;
  double boxHeight = 0.20;
};

/// Heightmap from an 8-bit grayscale PNG, grid_map image-loader convention: gray 0..255 maps to
/// 0..heightScale metres, image rows run along x (row 0 at +x), columns along y (column 0 at +y),
/// the map centred on `center`. Each image row is stored as runs of equal-height boxes.
struct HeightmapParams {
  std::string pngPath;
  double resolution = 0.04;                          ///< cell size [m]
  double heightScale = 1.0;                          ///< height of gray 255 [m]
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< map centre (x, y) [m]
  double baseThickness = 0.5;                        ///< boxes reach this far below height 0 [m]
};

TerrainScene makeFlat();
TerrainScene makeSteppingStones(const SteppingStonesParams& params, std::uint64_t seed);
TerrainScene makeStairs(const StairsParams& params);
TerrainScene makeGaps(const GapsParams& params);
TerrainScene makeBox(const BoxParams& params);
TerrainScene makeObstacleCourse(const ObstacleCourseParams& params, std::uint64_t seed);
TerrainScene makeHeightmap(const HeightmapParams& params);

/// Scene by name with default parameters: flat, stepping_stones, stairs, gaps, box,
/// obstacle_course. (heightmap needs a PNG: use makeHeightmap.) Unknown name: invalid_argument.
TerrainScene makeTerrain(const std::string& name, std::uint64_t seed);
const std::vector<std::string>& terrainNames();

}  // namespace pmpc::sim
