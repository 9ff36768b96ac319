// Canny edge detection on fixed buffers.
#include "edges.hpp"

#include <cassert>
#include <cstdlib>

namespace gd::vision {

int canny(std::span<const std::uint8_t> in, int w, int h, int stride, int low, int high, const EdgeBuffers& b) {
  [[maybe_unused]] const std::size_t n = static_cast<std::size_t>(h) * stride;
  assert(in.size() >= n && b.gx.size() >= n && b.gy.size() >= n && b.mag.size() >= n && b.edges.size() >= n && b.stack.size() >= n);
  for (int r = 0; r < h; ++r) {
    std::int16_t* gx = b.gx.data() + static_cast<std::size_t>(r) * stride;
    std::int16_t* gy = b.gy.data() + static_cast<std::size_t>(r) * stride;
    std::uint16_t* mg = b.mag.data() + static_cast<std::size_t>(r) * stride;
    std::uint8_t* e = b.edges.data() + static_cast<std::size_t>(r) * stride;
    if (r == 0 || r == h - 1) {
      for (int c = 0; c < w; ++c) { gx[c] = gy[c] = 0; mg[c] = 0; e[c] = 0; }
      continue;
    }
    const std::uint8_t* u = in.data() + static_cast<std::size_t>(r - 1) * stride;
    const std::uint8_t* m = u + stride;
    const std::uint8_t* d = m + stride;
    gx[0] = gy[0] = gx[w - 1] = gy[w - 1] = 0;
    mg[0] = mg[w - 1] = 0;
    for (int c = 1; c < w - 1; ++c) {
      const int sx = (u[c + 1] + 2 * m[c + 1] + d[c + 1]) - (u[c - 1] + 2 * m[c - 1] + d[c - 1]);
      const int sy = (d[c - 1] + 2 * d[c] + d[c + 1]) - (u[c - 1] + 2 * u[c] + u[c + 1]);
      gx[c] = static_cast<std::int16_t>(sx);
      gy[c] = static_cast<std::int16_t>(sy);
      mg[c] = static_cast<std::uint16_t>(std::abs(sx) + std::abs(sy));
    }
    for (int c = 0; c < w; ++c) e[c] = 0;
  }
  // Non-maximum suppression along the gradient, quantized to 0, 45, 90, 135 deg (tan 22.5 = 0.4142 as 53/128).
  std::size_t top = 0;
  for (int r = 1; r < h - 1; ++r) {
    const std::uint16_t* mg = b.mag.data() + static_cast<std::size_t>(r) * stride;
    const std::int16_t* gx = b.gx.data() + static_cast<std::size_t>(r) * stride;
    const std::int16_t* gy = b.gy.data() + static_cast<std::size_t>(r) * stride;
    std::uint8_t* e = b.edges.data() + static_cast<std::size_t>(r) * stride;
    for (int c = 1; c < w - 1; ++c) {
      const int m = mg[c];
      if (m <= low) continue;
      const int ax = std::abs(gx[c]), ay = std::abs(gy[c]);
      int n1 = 0, n2 = 0;
      if (ay * 128 <= ax * 53) {             // gradient near horizontal: compare left and right
        n1 = mg[c - 1]; n2 = mg[c + 1];
      } else if (ax * 128 <= ay * 53) {      // near vertical: above and below
        n1 = mg[c - stride]; n2 = mg[c + stride];
      } else if ((gx[c] > 0) == (gy[c] > 0)) {  // diagonal down-right
        n1 = mg[c - stride - 1]; n2 = mg[c + stride + 1];
      } else {
        n1 = mg[c - stride + 1]; n2 = mg[c + stride - 1];
      }
      if (m > n1 && m >= n2) {
        e[c] = 2;  // candidate
        if (m > high) { e[c] = 1; b.stack[top++] = static_cast<std::uint32_t>(r * stride + c); }
      }
    }
  }
  // Hysteresis: grow strong edges through 8-connected candidates.
  int count = static_cast<int>(top);
  std::uint8_t* e = b.edges.data();
  while (top > 0) {
    const std::uint32_t i = b.stack[--top];
    const int offs[8] = {-stride - 1, -stride, -stride + 1, -1, 1, stride - 1, stride, stride + 1};
    for (int o : offs) {
      const std::uint32_t j = static_cast<std::uint32_t>(static_cast<int>(i) + o);
      if (e[j] == 2) { e[j] = 1; b.stack[top++] = j; ++count; }
    }
  }
  for (int r = 0; r < h; ++r) {
    std::uint8_t* er = e + static_cast<std::size_t>(r) * stride;
    for (int c = 0; c < w; ++c) er[c] = er[c] == 1;
  }
  return count;
}

}  // namespace gd::vision
