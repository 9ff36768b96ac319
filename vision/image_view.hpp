// Borrowed views of packed RGB24 images: what the camera HAL lends the vision kernels.
#pragma once
#include <cstdint>

namespace gd::vision {

struct RgbView {
  const std::uint8_t* data = nullptr;
  int width_px = 0, height_px = 0, stride_bytes = 0;
  const std::uint8_t* at(int col, int row) const { return data + static_cast<long>(row) * stride_bytes + col * 3; }
  // Luma in 0..255 (integer weights 1:2:1).
  int luma(int col, int row) const {
    const std::uint8_t* p = at(col, row);
    return (p[0] + 2 * p[1] + p[2]) >> 2;
  }
  bool contains(int col, int row) const { return col >= 0 && row >= 0 && col < width_px && row < height_px; }
};

}  // namespace gd::vision
