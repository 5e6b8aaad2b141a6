#include "pmpc_sim/terrain_scene.h"

#include <cmath>
#include <limits>

namespace pmpc::sim {

bool SteppableFace::containsXY(double x, double y, double margin) const {
  double minX = corners[0].x();
  double maxX = minX;
  double minY = corners[0].y();
  double maxY = minY;
  for (const auto& corner : corners) {
    minX = std::min(minX, corner.x());
    maxX = std::max(maxX, corner.x());
    minY = std::min(minY, corner.y());
    maxY = std::max(maxY, corner.y());
  }
  return x >= minX + margin && x <= maxX - margin && y >= minY + margin && y <= maxY - margin;
}

namespace {

bool boxCoversXY(const TerrainBox& box, double x, double y) {
  return std::abs(x - box.center.x()) <= 0.5 * box.size.x() &&
         std::abs(y - box.center.y()) <= 0.5 * box.size.y();
}

SteppableFace rectangleFace(double minX, double minY, double maxX, double maxY, double z,
                            int boxIndex) {
  SteppableFace face;
  face.corners = {Eigen::Vector3d(minX, minY, z), Eigen::Vector3d(maxX, minY, z),
                  Eigen::Vector3d(maxX, maxY, z), Eigen::Vector3d(minX, maxY, z)};
  face.boxIndex = boxIndex;
  return face;
}

}  // namespace

double TerrainScene::heightAt(double x, double y) const {
  double height = groundPlaneHeight ? *groundPlaneHeight : -std::numeric_limits<double>::infinity();
  for (const auto& box : boxes) {
    if (boxCoversXY(box, x, y)) {
      height = std::max(height, box.topHeight());
    }
  }
  return height;
}

std::vector<SteppableFace> TerrainScene::steppableFaces() const {
  std::vector<SteppableFace> faces;
  if (groundPlaneHeight) {
    faces.push_back(
        rectangleFace(extent[0], extent[1], extent[2], extent[3], *groundPlaneHeight, -1));
  }
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const auto& box = boxes[i];
    if (!box.steppableTop) {
      continue;
    }
    const Eigen::Vector3d half = 0.5 * box.size;
    faces.push_back(rectangleFace(box.center.x() - half.x(), box.center.y() - half.y(),
                                  box.center.x() + half.x(), box.center.y() + half.y(),
                                  box.topHeight(), static_cast<int>(i)));
  }
  return faces;
}

std::optional<SteppableFace> TerrainScene::faceUnder(const Eigen::Vector3d& point,
                                                     double tolerance) const {
  for (const auto& face : steppableFaces()) {
    if (std::abs(point.z() - face.height()) <= tolerance && face.containsXY(point.x(), point.y())) {
      return face;
    }
  }
  return std::nullopt;
}

}  // namespace pmpc::sim
