// PNG encoding of render::Image with libpng (8-bit RGB, fixed settings, no time chunk, so the
// same image always gives the same bytes).

#include "render_image.hpp"

#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <stdexcept>
#include <string>

namespace skelgraph::render {

namespace {

struct WriteState {
  std::string bytes;
  std::string error;
};

// libpng is C: nothing may unwind through it. Errors longjmp back to encodePng's setjmp.
void appendBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* state = static_cast<WriteState*>(png_get_io_ptr(png));
  try {
    state->bytes.append(reinterpret_cast<const char*>(data), length);
  } catch (...) {
    png_error(png, "out of memory");
  }
}

void flushNothing(png_structp) {}

void onError(png_structp png, png_const_charp message) {
  auto* state = static_cast<WriteState*>(png_get_error_ptr(png));
  // The message is copied into memory reserved up front, so this cannot throw.
  state->error.assign(message, std::min<std::size_t>(std::char_traits<char>::length(message),
                                                     state->error.capacity()));
  png_longjmp(png, 1);
}

void onWarning(png_structp, png_const_charp) {}

}  // namespace

std::string encodePng(const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != std::size_t(image.width) * image.height * 3) {
    throw std::runtime_error("PNG encoding failed: the image is empty or inconsistent");
  }
  WriteState state;
  state.error.reserve(200);
  state.bytes.reserve(image.rgb.size() / 4);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, onError, onWarning);
  png_infop info = png == nullptr ? nullptr : png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("PNG encoding failed: out of memory");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("PNG encoding failed: " + state.error);
  }
  png_set_write_fn(png, &state, appendBytes, flushNothing);
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 6);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, image.rgb.data() + std::size_t(y) * image.width * 3);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return std::move(state.bytes);
}

}  // namespace skelgraph::render
