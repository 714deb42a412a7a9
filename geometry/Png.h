#pragma once
// 8-bit RGB PNG images in memory, through libpng: encode for clamber's outputs, decode for
// the tests that look at screenshots and slices.

#include <cstdint>
#include <string>
#include <vector>

namespace clamber {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // RGB, rows top to bottom, 3 * width * height bytes
  const std::uint8_t* at(int x, int y) const { return &pixels[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3]; }
};

// The PNG file's bytes. Throws std::invalid_argument for an empty image or a pixel buffer of
// the wrong size.
std::string encodePng(const RgbImage& image);

// Reads any PNG (alpha is dropped, grey is widened, 16-bit is narrowed). Throws InputError
// naming `name` when the bytes are not a PNG libpng can read.
RgbImage decodePng(const std::string& bytes, const std::string& name);

}  // namespace clamber
