#include "pmpc_perception/torso_layer.h"

#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "pmpc_perception/map_filters.h"

namespace pmpc::perception {

void computeTorsoLayer(const GridGeometry& grid, const Layer& height, const Layer& steppability,
                       const TorsoLayerParams& params, Layer& torso) {
  const int rows = static_cast<int>(height.rows());
  const int cols = static_cast<int>(height.cols());
  torso = height;
  if (rows == 0 || cols == 0) {
    return;
  }
  // Zero pixels = steppable cells with data: the sources of the nearest-cell fill.
  cv::Mat notSteppable(rows, cols, CV_8U);
  int steppableCount = 0;
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const bool source = steppability(i, j) > 0.5F && std::isfinite(height(i, j));
      notSteppable.at<std::uint8_t>(i, j) = source ? 0 : 255;
      steppableCount += source ? 1 : 0;
    }
  }
  if (steppableCount == 0) {
    inpaintWithBorderMinimum(torso);  // nothing steppable: smooth the terrain itself
  } else if (steppableCount < rows * cols) {
    cv::Mat distance;
    cv::Mat labels;
    cv::distanceTransform(notSteppable, distance, labels, cv::DIST_L2, cv::DIST_MASK_5,
                          cv::DIST_LABEL_PIXEL);
    std::vector<float> heightOfLabel(static_cast<std::size_t>(steppableCount) + 1, 0.0F);
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        if (notSteppable.at<std::uint8_t>(i, j) == 0) {
          heightOfLabel[static_cast<std::size_t>(labels.at<int>(i, j))] = height(i, j);
        }
      }
    }
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        if (notSteppable.at<std::uint8_t>(i, j) != 0) {
          torso(i, j) = heightOfLabel[static_cast<std::size_t>(labels.at<int>(i, j))];
        }
      }
    }
  }
  if (!std::isfinite(torso(0, 0))) {
    return;  // no data at all: stays NaN
  }
  const double sigmaCells = params.smoothingStdDev / grid.resolution;
  if (sigmaCells <= 0.0) {
    return;
  }
  cv::Mat view(rows, cols, CV_32F, torso.data());
  cv::Mat smoothed;
  cv::GaussianBlur(view, smoothed, cv::Size(0, 0), sigmaCells, sigmaCells, cv::BORDER_REPLICATE);
  smoothed.copyTo(view);
}

}  // namespace pmpc::perception
