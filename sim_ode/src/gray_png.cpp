#include "gray_png.h"

#include <png.h>

#include <cstring>
#include <stdexcept>

namespace pmpc::sim {

GrayImage readGrayPng(const std::string& path) {
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&image, path.c_str()) == 0) {
    const std::string reason = image.message;
    png_image_free(&image);
    throw std::runtime_error("heightmap PNG '" + path + "' is unreadable: " + reason);
  }
  // Heights are gray levels: a colour image has no single obvious height, so it is rejected
  // rather than silently converted with some luminance formula.
  if ((image.format & PNG_FORMAT_FLAG_COLOR) != 0U) {
    png_image_free(&image);
    throw std::runtime_error("heightmap PNG '" + path +
                             "' is a colour image; expected 8-bit grayscale");
  }
  if (image.width == 0 || image.height == 0 || image.width > 20000 || image.height > 20000) {
    png_image_free(&image);
    throw std::runtime_error("heightmap PNG '" + path + "' has unsupported size " +
                             std::to_string(image.width) + "x" + std::to_string(image.height));
  }
  image.format = PNG_FORMAT_GRAY;
  GrayImage result;
  result.rows = static_cast<int>(image.height);
  result.cols = static_cast<int>(image.width);
  result.pixels.resize(static_cast<std::size_t>(image.width) * image.height);
  if (png_image_finish_read(&image, nullptr, result.pixels.data(), 0, nullptr) == 0) {
    const std::string reason = image.message;
    png_image_free(&image);
    throw std::runtime_error("heightmap PNG '" + path + "' could not be decoded: " + reason);
  }
  return result;
}

void writeGrayPng(const std::string& path, const GrayImage& image) {
  png_image header;
  std::memset(&header, 0, sizeof(header));
  header.version = PNG_IMAGE_VERSION;
  header.width = static_cast<png_uint_32>(image.cols);
  header.height = static_cast<png_uint_32>(image.rows);
  header.format = PNG_FORMAT_GRAY;
  if (png_image_write_to_file(&header, path.c_str(), 0, image.pixels.data(), 0, nullptr) == 0) {
    const std::string reason = header.message;
    png_image_free(&header);
    throw std::runtime_error("cannot write PNG '" + path + "': " + reason);
  }
}

}  // namespace pmpc::sim
