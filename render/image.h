// An 8-bit RGB raster, top row first: what the renderer produces and PNG/video consume.
#pragma once

#include <cstdint>
#include <vector>

namespace irslam::render {

struct Rgb {
  std::uint8_t r{0}, g{0}, b{0};
  constexpr bool operator==(const Rgb&) const = default;
};

struct Image {
  int width{0};
  int height{0};
  std::vector<std::uint8_t> rgb;  // width·height·3 bytes, row-major, top row first

  // Pixel (column x, row y), row 0 at the top. No bounds check beyond an assert.
  Rgb at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

}  // namespace irslam::render
