#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pmpc::sim {

/// An 8-bit grayscale image, row-major.
struct GrayImage {
  int rows = 0;
  int cols = 0;
  std::vector<std::uint8_t> pixels;
  std::uint8_t at(int row, int col) const {
    return pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(cols) +
                  static_cast<std::size_t>(col)];
  }
};

/// Reads an 8-bit grayscale PNG (libpng). Missing/unreadable file, not a PNG, a colour image or a
/// bit depth other than 8: std::runtime_error naming the file and the problem.
GrayImage readGrayPng(const std::string& path);

/// Writes an 8-bit grayscale PNG (used by tests and tools to make heightmaps).
void writeGrayPng(const std::string& path, const GrayImage& image);

}  // namespace pmpc::sim
