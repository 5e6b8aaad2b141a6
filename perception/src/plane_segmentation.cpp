// Plane segmentation of section 6.3.2 with OpenCV connected components and contours.
#include "pmpc_perception/plane_segmentation.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pmpc_perception/plane_fit.h"
#include "pmpc_perception/step_aware_components.h"

namespace pmpc::perception {

namespace {

struct CellBox {
  int rowMin = 0;
  int rowMax = -1;
  int colMin = 0;
  int colMax = -1;
  void add(int r, int c) {
    if (rowMax < rowMin) {
      rowMin = rowMax = r;
      colMin = colMax = c;
      return;
    }
    rowMin = std::min(rowMin, r);
    rowMax = std::max(rowMax, r);
    colMin = std::min(colMin, c);
    colMax = std::max(colMax, c);
  }
};

/// Everything one segmentation run needs besides its inputs.
class Segmenter {
 public:
  Segmenter(const GridGeometry& grid, const Layer& height, const PlaneSegmentationParams& params,
            SegmentationResult& result)
      : grid_(grid), height_(height), params_(params), result_(result) {}

  Eigen::Vector3d cellPoint(int k) const {
    const int r = k / grid_.cols;
    const int c = k % grid_.cols;
    const Eigen::Vector2d xy = grid_.cellCenter(r, c);
    return {xy.x(), xy.y(), static_cast<double>(height_(r, c))};
  }

  PlaneFit fitCells(const std::vector<int>& cells) const {
    MomentAccumulator moments;
    for (const int k : cells) {
      moments.add(cellPoint(k));
    }
    return moments.fit();
  }

  /// Planarity criterion (6.3).
  bool isPlanar(const PlaneFit& fit) const {
    return fit.count >= std::max(3, params_.minCells) &&
           fit.normalStdDev <= params_.maxNormalStdDev && fit.normal.z() >= params_.minNormalZ;
  }

  void processComponent(const std::vector<int>& cells) {
    if (static_cast<int>(cells.size()) < params_.minCells) {
      return;
    }
    const PlaneFit fit = fitCells(cells);
    if (isPlanar(fit)) {
      accept(cells, fit);
      return;
    }
    // RANSAC finds smaller planes; each plane's inliers are split again into connected pieces.
    ++result_.ransacCalls;
    std::vector<Eigen::Vector3d> points;
    points.reserve(cells.size());
    for (const int k : cells) {
      points.push_back(cellPoint(k));
    }
    RansacParams ransac = params_.ransac;
    ransac.minInliers = std::max(ransac.minInliers, params_.minCells);
    for (const std::vector<int>& inliers : findPlanesRansac(points, ransac)) {
      std::vector<int> planeCells;
      planeCells.reserve(inliers.size());
      for (const int index : inliers) {
        planeCells.push_back(cells[static_cast<std::size_t>(index)]);
      }
      for (const std::vector<int>& piece :
           stepAwarePieces(height_, planeCells, params_.maxStep, marker_)) {
        if (static_cast<int>(piece.size()) < params_.minCells) {
          continue;
        }
        const PlaneFit pieceFit = fitCells(piece);
        if (isPlanar(pieceFit)) {
          accept(piece, pieceFit);
        }
      }
    }
  }

  void accept(const std::vector<int>& cells, const PlaneFit& fit) {
    const int index = static_cast<int>(result_.regions.size());
    PlanarRegion region;
    region.normal = fit.normal;
    region.offset = fit.normal.dot(fit.mean);
    region.normalStdDev = fit.normalStdDev;
    region.cellCount = static_cast<int>(cells.size());
    region.planeToWorld = planeFrame(fit.mean, fit.normal);
    CellBox box;
    for (const int k : cells) {
      result_.labels.data()[k] = static_cast<float>(index);
      box.add(k / grid_.cols, k % grid_.cols);
    }
    result_.regions.push_back(region);
    boxes_.push_back(box);
  }

  /// Contours with holes of every accepted region, plus the margin-shrunk version.
  void extractBoundaries() {
    for (std::size_t index = 0; index < result_.regions.size(); ++index) {
      const CellBox& box = boxes_[index];
      PlanarRegion& region = result_.regions[index];
      // Crop with a one-cell empty pad so contours and erosion see the region's outside.
      const int row0 = box.rowMin - 1;
      const int col0 = box.colMin - 1;
      cv::Mat crop =
          cv::Mat::zeros(box.rowMax - box.rowMin + 3, box.colMax - box.colMin + 3, CV_8U);
      for (int r = box.rowMin; r <= box.rowMax; ++r) {
        for (int c = box.colMin; c <= box.colMax; ++c) {
          if (result_.labels(r, c) == static_cast<float>(index)) {
            crop.at<std::uint8_t>(r - row0, c - col0) = 255;
          }
        }
      }
      // Finer contours for small regions, where half a cell matters; large regions (bounding
      // box over ~120 x 120 cells) use a coarser mask to bound the cost: the contour error is
      // 0.5 / k cells.
      const double boxCells = static_cast<double>(crop.rows) * crop.cols;
      const int k = std::clamp(static_cast<int>(std::sqrt(250000.0 / boxCells)), 1,
                               std::max(1, params_.contourUpsampling));
      const int marginPixels = static_cast<int>(std::lround(params_.margin / grid_.resolution * k));
      cv::Mat fine;
      if (k > 1) {
        cv::resize(crop, fine, cv::Size(), k, k, cv::INTER_NEAREST);
      } else {
        fine = crop;
      }
      region.boundary = contourOf(fine, region, row0, col0, k);
      region.shrunkBoundary = region.boundary;
      region.marginApplied = false;
      if (marginPixels > 0) {
        const cv::Mat kernel = cv::getStructuringElement(
            cv::MORPH_ELLIPSE, cv::Size(2 * marginPixels + 1, 2 * marginPixels + 1));
        cv::Mat eroded;
        cv::erode(fine, eroded, kernel);
        // Keep the margin only if at least one cell's area survives (small stones must stay).
        if (cv::countNonZero(eroded) >= k * k) {
          PolygonWithHoles shrunk = contourOf(eroded, region, row0, col0, k);
          if (!shrunk.empty()) {
            region.shrunkBoundary = std::move(shrunk);
            region.marginApplied = true;
          }
        }
      }
    }
  }

 private:
  /// Largest outer contour of `fine` and its holes, lifted onto the region's plane.
  PolygonWithHoles contourOf(const cv::Mat& fine, const PlanarRegion& region, int row0, int col0,
                             int k) const {
    std::vector<std::vector<cv::Point>> contours;
    std::vector<cv::Vec4i> hierarchy;
    cv::findContours(fine, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);
    int best = -1;
    double bestArea = -1.0;
    for (std::size_t i = 0; i < contours.size(); ++i) {
      if (hierarchy[i][3] >= 0) {
        continue;
      }
      const double area = std::abs(cv::contourArea(contours[i])) + contours[i].size();
      if (area > bestArea) {
        bestArea = area;
        best = static_cast<int>(i);
      }
    }
    PolygonWithHoles out;
    if (best < 0) {
      return out;
    }
    out.outer = toPlanePolygon(contours[static_cast<std::size_t>(best)], region, row0, col0, k);
    for (int child = hierarchy[static_cast<std::size_t>(best)][2]; child >= 0;
         child = hierarchy[static_cast<std::size_t>(child)][0]) {
      Polygon2d hole =
          toPlanePolygon(contours[static_cast<std::size_t>(child)], region, row0, col0, k);
      if (hole.size() >= 3) {
        out.holes.push_back(std::move(hole));
      }
    }
    return out;
  }

  /// Pixel contour (x = column = world y, y = row = world x) -> simplified ring in the plane frame.
  Polygon2d toPlanePolygon(const std::vector<cv::Point>& contour, const PlanarRegion& region,
                           int row0, int col0, int k) const {
    std::vector<cv::Point> simplified;
    // Quarter-cell tolerance: removes the staircase of the pixel contour, keeps its shape.
    cv::approxPolyDP(contour, simplified, 0.25 * k, true);
    if (simplified.size() < 3) {
      simplified = contour;
    }
    Polygon2d ring;
    ring.reserve(simplified.size());
    for (const cv::Point& p : simplified) {
      const double x = grid_.origin.x() + (row0 + (p.y + 0.5) / k) * grid_.resolution;
      const double y = grid_.origin.y() + (col0 + (p.x + 0.5) / k) * grid_.resolution;
      ring.push_back(region.liftToPlane(x, y));
    }
    makeCounterClockwise(ring);
    return ring;
  }

  const GridGeometry& grid_;
  const Layer& height_;
  const PlaneSegmentationParams& params_;
  SegmentationResult& result_;
  std::vector<CellBox> boxes_;
  std::vector<std::uint8_t> marker_;
};

/// The thesis' labelling (6.3.2): OpenCV 4-connected components of the steppable cells, each in
/// scan order.
std::vector<std::vector<int>> plainComponents(const GridGeometry& grid, const Layer& height,
                                              const Layer& steppability) {
  cv::Mat mask(grid.rows, grid.cols, CV_8U);
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c) {
      mask.at<std::uint8_t>(r, c) =
          (steppability(r, c) > 0.5F && std::isfinite(height(r, c))) ? 1 : 0;
    }
  }
  cv::Mat labels;
  const int count = cv::connectedComponents(mask, labels, 4, CV_32S);
  std::vector<std::vector<int>> components(static_cast<std::size_t>(std::max(0, count - 1)));
  for (int r = 0; r < grid.rows; ++r) {
    const int* row = labels.ptr<int>(r);
    for (int c = 0; c < grid.cols; ++c) {
      if (row[c] > 0) {
        components[static_cast<std::size_t>(row[c] - 1)].push_back(r * grid.cols + c);
      }
    }
  }
  return components;
}

std::vector<std::vector<int>> stepAwareComponentsOf(const Layer& height, const Layer& steppability,
                                                    double maxStep) {
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(steppability.size()));
  for (Eigen::Index k = 0; k < steppability.size(); ++k) {
    mask[static_cast<std::size_t>(k)] = steppability.data()[k] > 0.5F ? 1 : 0;
  }
  return stepAwareComponents(height, mask, maxStep);
}

}  // namespace

SegmentationResult segmentPlanes(const GridGeometry& grid, const Layer& height,
                                 const Layer& steppability, const PlaneSegmentationParams& params) {
  grid.validate();
  if (height.rows() != grid.rows || height.cols() != grid.cols ||
      steppability.rows() != grid.rows || steppability.cols() != grid.cols) {
    throw std::invalid_argument("segmentPlanes: height/steppability layers do not match the grid");
  }
  SegmentationResult result;
  result.labels = Layer::Constant(grid.rows, grid.cols, -1.0F);
  result.steppability = steppability;
  if (grid.empty()) {
    return result;
  }
  const std::vector<std::vector<int>> components =
      params.maxStep > 0.0 ? stepAwareComponentsOf(height, steppability, params.maxStep)
                           : plainComponents(grid, height, steppability);
  Segmenter segmenter(grid, height, params, result);
  for (const std::vector<int>& cells : components) {
    segmenter.processComponent(cells);
  }
  // Cells in no plane are no longer steppable (section 6.3.2).
  for (Eigen::Index k = 0; k < result.labels.size(); ++k) {
    if (result.labels.data()[k] < 0.0F) {
      result.steppability.data()[k] = 0.0F;
    }
  }
  segmenter.extractBoundaries();
  return result;
}

}  // namespace pmpc::perception
