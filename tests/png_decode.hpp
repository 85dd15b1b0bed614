#pragma once
// Decodes a PNG (in memory) to 8-bit RGB for the picture tests; the pixel type is the
// caller's colour struct, built from {r, g, b}.

#include <gtest/gtest.h>
#include <png.h>

#include <cstdint>
#include <string>
#include <vector>

namespace skelgraph::testing {

template <class Pixel>
struct DecodedPng {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
  Pixel at(int x, int y) const {
    const std::size_t i = (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

/// Adds a test failure and returns an empty image when the bytes are not a valid PNG.
template <class Pixel>
DecodedPng<Pixel> decodePng(const std::string& bytes) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  DecodedPng<Pixel> out;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) {
    ADD_FAILURE() << "not a PNG: " << image.message;
    return out;
  }
  image.format = PNG_FORMAT_RGB;
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr)) {
    ADD_FAILURE() << "PNG decoding failed: " << image.message;
    out.rgb.clear();
    return out;
  }
  out.width = int(image.width);
  out.height = int(image.height);
  return out;
}

}  // namespace skelgraph::testing
