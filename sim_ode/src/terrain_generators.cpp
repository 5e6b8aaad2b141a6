#include "pmpc_sim/terrain_generators.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "gray_png.h"
#include "pmpc_sim/random.h"

namespace pmpc::sim {

namespace {

[[noreturn]] void fail(const std::string& scene, const std::string& what) {
  throw std::invalid_argument(scene + " terrain: " + what);
}

void requirePositive(const std::string& scene, const std::string& name, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    fail(scene, name + " must be finite and > 0, got " + std::to_string(value));
  }
}

void requireNonNegative(const std::string& scene, const std::string& name, double value) {
  if (!std::isfinite(value) || value < 0.0) {
    fail(scene, name + " must be finite and >= 0, got " + std::to_string(value));
  }
}

void requireCount(const std::string& scene, const std::string& name, int value, int minimum) {
  if (value < minimum || value > 10000) {
    fail(scene, name + " must lie in [" + std::to_string(minimum) + ", 10000], got " +
                    std::to_string(value));
  }
}

/// Places solid columns (boxes from a floor up to a top height) along x.
class ColumnBuilder {
 public:
  ColumnBuilder(TerrainScene& scene, double floorHeight) : scene_(scene), floor_(floorHeight) {}

  void add(double minX, double maxX, double minY, double maxY, double top) {
    TerrainBox box;
    box.size = Eigen::Vector3d(maxX - minX, maxY - minY, top - floor_);
    box.center = Eigen::Vector3d(0.5 * (minX + maxX), 0.5 * (minY + maxY), 0.5 * (top + floor_));
    scene_.boxes.push_back(box);
  }

 private:
  TerrainScene& scene_;
  double floor_;
};

/// Extent of all boxes plus a margin, and of the start/goal.
void finishExtent(TerrainScene& scene, double margin) {
  Eigen::Vector4d extent(scene.start.x(), scene.start.y(), scene.start.x(), scene.start.y());
  auto grow = [&extent](double x, double y) {
    extent[0] = std::min(extent[0], x);
    extent[1] = std::min(extent[1], y);
    extent[2] = std::max(extent[2], x);
    extent[3] = std::max(extent[3], y);
  };
  grow(scene.goal.x(), scene.goal.y());
  for (const auto& box : scene.boxes) {
    grow(box.center.x() - 0.5 * box.size.x(), box.center.y() - 0.5 * box.size.y());
    grow(box.center.x() + 0.5 * box.size.x(), box.center.y() + 0.5 * box.size.y());
  }
  scene.extent = extent + Eigen::Vector4d(-margin, -margin, margin, margin);
}

struct Rectangle {
  double minX, maxX, minY, maxY;
  bool overlaps(const Rectangle& other) const {
    return minX < other.maxX && other.minX < maxX && minY < other.maxY && other.minY < maxY;
  }
};

/// Rows of two stones starting after x = `startX` at nominal height `top`. Stones whose random
/// placement overlaps an earlier stone or a platform are redrawn (deterministically from `rng`).
void addStoneRows(ColumnBuilder& columns, const SteppingStonesParams& p, double startX, double top,
                  const Rectangle& startPlatform, Rng& rng, std::vector<Rectangle>& placed) {
  placed.push_back(startPlatform);
  const double half[2] = {0.5 * p.stoneSize.x(), 0.5 * p.stoneSize.y()};
  for (int row = 0; row < p.rows; ++row) {
    const double nominalX = startX + p.longitudinalSpacing * (row + 0.5);
    for (const double side : {0.5, -0.5}) {
      const double nominalY = side * p.lateralSpacing;
      bool done = false;
      for (int attempt = 0; attempt < 200 && !done; ++attempt) {
        const double x = nominalX + rng.symmetric(p.maxDisplacementX);
        const double y = nominalY + rng.symmetric(p.maxDisplacementY);
        const double z = top + rng.symmetric(p.maxDisplacementZ);
        const Rectangle stone{x - half[0], x + half[0], y - half[1], y + half[1]};
        bool free = true;
        for (const auto& other : placed) {
          free = free && !stone.overlaps(other);
        }
        if (free) {
          placed.push_back(stone);
          columns.add(stone.minX, stone.maxX, stone.minY, stone.maxY, z);
          done = true;
        }
      }
      if (!done) {
        fail("stepping_stones", "cannot place stone " + std::to_string(row) +
                                    " without overlap: stones too large for the spacing");
      }
    }
  }
}

void validate(const SteppingStonesParams& p) {
  const std::string s = "stepping_stones";
  requireCount(s, "rows", p.rows, 1);
  requirePositive(s, "lateral_spacing", p.lateralSpacing);
  requirePositive(s, "longitudinal_spacing", p.longitudinalSpacing);
  requireNonNegative(s, "max_displacement_x", p.maxDisplacementX);
  requireNonNegative(s, "max_displacement_y", p.maxDisplacementY);
  requireNonNegative(s, "max_displacement_z", p.maxDisplacementZ);
  requirePositive(s, "stone_size.x", p.stoneSize.x());
  requirePositive(s, "stone_size.y", p.stoneSize.y());
  requirePositive(s, "platform_length", p.platformLength);
  requirePositive(s, "platform_width", p.platformWidth);
  requirePositive(s, "floor_depth", p.floorDepth);
  if (p.stoneSize.y() > p.lateralSpacing) {
    fail(s, "stone_size.y must not exceed lateral_spacing (the two stones of a row would merge)");
  }
  if (p.stoneSize.x() > p.longitudinalSpacing + 2.0 * p.maxDisplacementX) {
    fail(s, "stone_size.x must not exceed longitudinal_spacing + 2 max_displacement_x");
  }
  if (p.maxDisplacementZ >= p.floorDepth) {
    fail(s, "max_displacement_z must be smaller than floor_depth");
  }
}

}  // namespace

TerrainScene makeFlat() {
  TerrainScene scene;
  scene.name = "flat";
  scene.groundPlaneHeight = 0.0;
  scene.goal = Eigen::Vector2d(5.0, 0.0);
  finishExtent(scene, 5.0);
  return scene;
}

TerrainScene makeSteppingStones(const SteppingStonesParams& p, std::uint64_t seed) {
  validate(p);
  TerrainScene scene;
  scene.name = "stepping_stones";
  scene.groundPlaneHeight = -p.floorDepth;
  ColumnBuilder columns(scene, -p.floorDepth);
  const double halfLength = 0.5 * p.platformLength;
  const double halfWidth = 0.5 * p.platformWidth;
  const Rectangle startPlatform{-halfLength, halfLength, -halfWidth, halfWidth};
  columns.add(startPlatform.minX, startPlatform.maxX, startPlatform.minY, startPlatform.maxY, 0.0);
  Rng rng(seed);
  std::vector<Rectangle> placed;
  // The end platform is reserved first so that no stone may overlap it either.
  const double endX = halfLength + p.longitudinalSpacing * (p.rows + 0.5);
  placed.push_back({endX, endX + p.platformLength, -halfWidth, halfWidth});
  addStoneRows(columns, p, halfLength, 0.0, startPlatform, rng, placed);
  columns.add(endX, endX + p.platformLength, -halfWidth, halfWidth, 0.0);
  scene.goal = Eigen::Vector2d(endX + halfLength, 0.0);
  finishExtent(scene, 0.5);
  return scene;
}

TerrainScene makeStairs(const StairsParams& p) {
  const std::string s = "stairs";
  requireCount(s, "steps", p.steps, 1);
  requirePositive(s, "rise", p.rise);
  requirePositive(s, "run", p.run);
  requirePositive(s, "width", p.width);
  requirePositive(s, "start_length", p.startLength);
  requirePositive(s, "top_length", p.topLength);
  TerrainScene scene;
  scene.name = "stairs";
  scene.groundPlaneHeight = 0.0;
  ColumnBuilder columns(scene, 0.0);
  const double halfWidth = 0.5 * p.width;
  double x = 0.5 * p.startLength;
  for (int i = 1; i <= p.steps; ++i, x += p.run) {
    columns.add(x, x + p.run, -halfWidth, halfWidth, i * p.rise);
  }
  columns.add(x, x + p.topLength, -halfWidth, halfWidth, p.steps * p.rise);
  x += p.topLength;
  if (p.descend) {
    for (int i = p.steps - 1; i >= 1; --i, x += p.run) {
      columns.add(x, x + p.run, -halfWidth, halfWidth, i * p.rise);
    }
    scene.goal = Eigen::Vector2d(x + p.run + 0.5 * p.startLength, 0.0);
  } else {
    scene.goal = Eigen::Vector2d(x - 0.5 * p.topLength, 0.0);
  }
  finishExtent(scene, 1.0);
  return scene;
}

TerrainScene makeGaps(const GapsParams& p) {
  const std::string s = "gaps";
  if (p.widths.empty() || p.widths.size() > 1000) {
    fail(s, "widths must list 1..1000 gap widths");
  }
  for (std::size_t i = 0; i < p.widths.size(); ++i) {
    requirePositive(s, "widths[" + std::to_string(i) + "]", p.widths[i]);
  }
  requirePositive(s, "platform_length", p.platformLength);
  requirePositive(s, "start_length", p.startLength);
  requirePositive(s, "width", p.width);
  requirePositive(s, "floor_depth", p.floorDepth);
  TerrainScene scene;
  scene.name = "gaps";
  scene.groundPlaneHeight = -p.floorDepth;
  ColumnBuilder columns(scene, -p.floorDepth);
  const double halfWidth = 0.5 * p.width;
  double x = 0.5 * p.startLength;
  columns.add(-x, x, -halfWidth, halfWidth, 0.0);
  for (std::size_t i = 0; i < p.widths.size(); ++i) {
    x += p.widths[i];
    const double length = i + 1 == p.widths.size() ? p.startLength : p.platformLength;
    columns.add(x, x + length, -halfWidth, halfWidth, 0.0);
    x += length;
  }
  scene.goal = Eigen::Vector2d(x - 0.5 * p.startLength, 0.0);
  finishExtent(scene, 0.5);
  return scene;
}

TerrainScene makeBox(const BoxParams& p) {
  const std::string s = "box";
  requirePositive(s, "height", p.height);
  requirePositive(s, "length", p.length);
  requirePositive(s, "width", p.width);
  requirePositive(s, "distance", p.distance);
  TerrainScene scene;
  scene.name = "box";
  scene.groundPlaneHeight = 0.0;
  ColumnBuilder columns(scene, 0.0);
  columns.add(p.distance, p.distance + p.length, -0.5 * p.width, 0.5 * p.width, p.height);
  scene.goal = Eigen::Vector2d(p.distance + 0.5 * p.length, 0.0);
  finishExtent(scene, 1.0);
  return scene;
}

TerrainScene makeObstacleCourse(const ObstacleCourseParams& p, std::uint64_t seed) {
  const std::string s = "obstacle_course";
  requirePositive(s, "start_length", p.startLength);
  requirePositive(s, "platform_length", p.platformLength);
  requirePositive(s, "width", p.width);
  requirePositive(s, "floor_depth", p.floorDepth);
  requireCount(s, "stair_steps", p.stairSteps, 0);
  requirePositive(s, "stair_rise", p.stairRise);
  requirePositive(s, "stair_run", p.stairRun);
  for (std::size_t i = 0; i < p.gapWidths.size(); ++i) {
    requirePositive(s, "gap_widths[" + std::to_string(i) + "]", p.gapWidths[i]);
  }
  requireCount(s, "stone_rows", p.stoneRows, 0);
  requireNonNegative(s, "box_height", p.boxHeight);
  TerrainScene scene;
  scene.name = "obstacle_course";
  scene.groundPlaneHeight = -p.floorDepth;
  ColumnBuilder columns(scene, -p.floorDepth);
  const double halfWidth = 0.5 * p.width;
  double x = 0.5 * p.startLength;
  double top = 0.0;
  columns.add(-x, x, -halfWidth, halfWidth, top);
  for (int i = 0; i < p.stairSteps; ++i, x += p.stairRun) {
    top += p.stairRise;
    columns.add(x, x + p.stairRun, -halfWidth, halfWidth, top);
  }
  columns.add(x, x + p.platformLength, -halfWidth, halfWidth, top);
  x += p.platformLength;
  for (const double gap : p.gapWidths) {
    x += gap;
    columns.add(x, x + p.platformLength, -halfWidth, halfWidth, top);
    x += p.platformLength;
  }
  if (p.stoneRows > 0) {
    SteppingStonesParams stones;
    stones.rows = p.stoneRows;
    Rng rng(seed);
    std::vector<Rectangle> placed;
    const double endX = x + stones.longitudinalSpacing * (p.stoneRows + 0.5);
    placed.push_back({endX, endX + p.platformLength, -halfWidth, halfWidth});
    addStoneRows(columns, stones, x, top, {x - p.platformLength, x, -halfWidth, halfWidth}, rng,
                 placed);
    x = endX;
    columns.add(x, x + p.platformLength, -halfWidth, halfWidth, top);
    x += p.platformLength;
  }
  if (p.boxHeight > 0.0) {
    columns.add(x, x + p.platformLength, -halfWidth, halfWidth, top + p.boxHeight);
    x += p.platformLength;
  }
  columns.add(x, x + p.startLength, -halfWidth, halfWidth, top);
  scene.goal = Eigen::Vector2d(x + 0.5 * p.startLength, 0.0);
  finishExtent(scene, 0.5);
  return scene;
}

TerrainScene makeHeightmap(const HeightmapParams& p) {
  const std::string s = "heightmap";
  requirePositive(s, "resolution", p.resolution);
  requirePositive(s, "height_scale", p.heightScale);
  requirePositive(s, "base_thickness", p.baseThickness);
  if (!p.center.allFinite()) {
    fail(s, "center must be finite");
  }
  const GrayImage image = readGrayPng(p.pngPath);  // throws naming the file
  TerrainScene scene;
  scene.name = "heightmap";
  // grid_map: the map is centred on `center`; row r, column c has its cell centre at
  // x = cx + Lx/2 - (r + 1/2) res, y = cy + Ly/2 - (c + 1/2) res.
  const double lengthX = image.rows * p.resolution;
  const double lengthY = image.cols * p.resolution;
  const double maxX = p.center.x() + 0.5 * lengthX;
  const double maxY = p.center.y() + 0.5 * lengthY;
  ColumnBuilder columns(scene, -p.baseThickness);
  for (int r = 0; r < image.rows; ++r) {
    int c = 0;
    while (c < image.cols) {
      const std::uint8_t gray = image.at(r, c);
      int end = c + 1;
      while (end < image.cols && image.at(r, end) == gray) {
        ++end;
      }
      const double height = p.heightScale * gray / 255.0;
      columns.add(maxX - (r + 1) * p.resolution, maxX - r * p.resolution, maxY - end * p.resolution,
                  maxY - c * p.resolution, height);
      c = end;
    }
  }
  scene.start = p.center;
  scene.goal = p.center + Eigen::Vector2d(0.5 * lengthX, 0.0);
  finishExtent(scene, 0.0);
  return scene;
}

const std::vector<std::string>& terrainNames() {
  static const std::vector<std::string> names{"flat", "stepping_stones", "stairs", "gaps",
                                              "box",  "obstacle_course"};
  return names;
}

TerrainScene makeTerrain(const std::string& name, std::uint64_t seed) {
  if (name == "flat") {
    return makeFlat();
  }
  if (name == "stepping_stones") {
    return makeSteppingStones({}, seed);
  }
  if (name == "stairs") {
    return makeStairs({});
  }
  if (name == "gaps") {
    return makeGaps({});
  }
  if (name == "box") {
    return makeBox({});
  }
  if (name == "obstacle_course") {
    return makeObstacleCourse({}, seed);
  }
  std::string known;
  for (const auto& n : terrainNames()) {
    known += (known.empty() ? "" : ", ") + n;
  }
  throw std::invalid_argument("unknown terrain scene '" + name + "' (expected one of: " + known +
                              "; heightmap scenes come from a PNG)");
}

}  // namespace pmpc::sim
