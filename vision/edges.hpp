// Canny edges (Sobel 3x3, L1 magnitude, non-maximum suppression, hysteresis) over a window of an
// intensity buffer, into caller-owned buffers. The gradients are kept: the line votes use their direction.
#pragma once
#include <cstdint>
#include <span>

namespace gd::vision {

struct EdgeBuffers {
  std::span<std::int16_t> gx, gy;   // Sobel, width x height at `stride`
  std::span<std::uint16_t> mag;     // |gx| + |gy|
  std::span<std::uint8_t> edges;    // 1 on an edge pixel
  std::span<std::uint32_t> stack;   // hysteresis work list, width x height entries
};

// in: intensity, width x height at `stride`. Thresholds on the L1 Sobel magnitude (as cv::Canny with
// L2gradient = false). Returns the number of edge pixels. The one-pixel border is never an edge.
int canny(std::span<const std::uint8_t> in, int width, int height, int stride, int low, int high, const EdgeBuffers& b);

}  // namespace gd::vision
