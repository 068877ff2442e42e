// PNG images through libpng, written atomically.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace ctvdb::io {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, top row first
  void resize(int w, int h) {
    width = w;
    height = h;
    rgb.assign(static_cast<std::size_t>(w) * h * 3, 0);
  }
  std::uint8_t* pixel(int x, int y) { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
};

// Throws OutputError naming the file.
void writePng(const std::string& path, const RgbImage& image);

// Reads an 8-bit RGB or grey PNG (for tests). Throws InputError.
RgbImage readPng(const std::string& path);

}  // namespace ctvdb::io
