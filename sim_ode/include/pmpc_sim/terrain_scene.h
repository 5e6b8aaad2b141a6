#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace pmpc::sim {

/// A static axis-aligned box of the terrain (stone, step, platform, heightmap cell run).
struct TerrainBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< [m], world frame
  Eigen::Vector3d size = Eigen::Vector3d::Ones();    ///< full edge lengths [m]
  /// Whether its top face counts as a foothold (ground truth for misstep counting).
  bool steppableTop = true;

  double topHeight() const { return center.z() + 0.5 * size.z(); }
};

/// A horizontal rectangular top face that a foot may stand on.
struct SteppableFace {
  /// Corners counter-clockwise seen from above, all at the face height [m].
  std::array<Eigen::Vector3d, 4> corners;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  /// Index into TerrainScene::boxes, or -1 for the ground plane.
  int boxIndex = -1;

  /// True if (x, y) lies inside the face (inclusive), with `margin` [m] shrinking it.
  bool containsXY(double x, double y, double margin = 0.0) const;
  double height() const { return corners[0].z(); }
};

/// Everything the simulator and the ground-truth checks need to know about a terrain.
/// Built only by the generators in terrain_generators.h (from a seed and parameters).
struct TerrainScene {
  std::string name;
  /// Infinite horizontal plane at this height [m], if any.
  std::optional<double> groundPlaneHeight;
  std::vector<TerrainBox> boxes;
  /// Where a robot should start (x, y) and where the course ends [m].
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  /// Axis-aligned extent of the generated features (min x, min y, max x, max y) [m]; the ground
  /// plane's steppable face covers this rectangle.
  Eigen::Vector4d extent = Eigen::Vector4d(-1.0, -1.0, 1.0, 1.0);

  /// Highest terrain surface at (x, y) [m]; -infinity if nothing is below that point.
  double heightAt(double x, double y) const;
  /// Ground-truth footholds: every steppable box top, plus the ground plane over `extent`.
  std::vector<SteppableFace> steppableFaces() const;
  /// The steppable face that contains (x, y) at height z within `tolerance` [m], if any.
  std::optional<SteppableFace> faceUnder(const Eigen::Vector3d& point, double tolerance) const;
};

}  // namespace pmpc::sim
