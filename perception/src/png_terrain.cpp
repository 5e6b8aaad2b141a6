// PNG -> elevation map. OpenCV's imgcodecs stays in this file.
#include "pmpc_perception/png_terrain.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace pmpc::perception {

ElevationMap loadElevationMapFromPng(const std::string& path, double resolution, double heightScale,
                                     const Eigen::Vector2d& origin, double heightOffset) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("terrain PNG '" + path +
                                "': resolution must be positive [m/px], got " +
                                std::to_string(resolution));
  }
  if (!std::isfinite(heightScale) || !std::isfinite(heightOffset)) {
    throw std::invalid_argument("terrain PNG '" + path + "': height scale/offset must be finite");
  }
  if (!std::ifstream(path).good()) {
    throw std::runtime_error("terrain PNG '" + path + "' cannot be opened (missing or unreadable)");
  }
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& error) {
    throw std::runtime_error("terrain PNG '" + path + "' could not be read: " + error.what());
  }
  if (image.empty()) {
    throw std::runtime_error("terrain PNG '" + path + "' is not a readable image");
  }
  const int depth = image.depth();
  if (depth != CV_8U && depth != CV_16U) {
    throw std::runtime_error("terrain PNG '" + path + "': only 8- or 16-bit images are supported");
  }
  const double fullScale = depth == CV_8U ? 255.0 : 65535.0;
  const int channels = image.channels();
  const bool hasAlpha = channels == 2 || channels == 4;

  GridGeometry grid;
  grid.resolution = resolution;
  grid.rows = image.rows;
  grid.cols = image.cols;
  grid.origin = origin;
  ElevationMap map(grid);
  for (int i = 0; i < image.rows; ++i) {
    for (int j = 0; j < image.cols; ++j) {
      auto channel = [&](int c) -> double {
        if (depth == CV_8U) {
          return image.ptr<std::uint8_t>(i)[j * channels + c];
        }
        return image.ptr<std::uint16_t>(i)[j * channels + c];
      };
      if (hasAlpha && channel(channels - 1) < 0.5 * fullScale) {
        continue;  // no data
      }
      // Grey = first channel (grey images) or the mean of B, G, R.
      const double grey = channels >= 3 ? (channel(0) + channel(1) + channel(2)) / 3.0 : channel(0);
      map.height(i, j) = static_cast<float>(heightOffset + heightScale * grey / fullScale);
      map.variance(i, j) = 0.0F;
    }
  }
  return map;
}

}  // namespace pmpc::perception
