// Canny edge detection on fixed buffers.
#include "edges.hpp"

#include <cassert>
#include <cstdlib>

#include "vec_clones.hpp"

namespace gd::vision {

namespace {
// One row's 3x3 Sobel gradients and their L1 magnitude (columns 1..w-2). A function of its own so that
// __restrict holds (GCC ignores it on block-scope pointers): the byte rows may otherwise alias the
// outputs, and the loop needs more run-time overlap checks than the vectorizer makes.
GD_VEC_CLONES void sobel_row(const std::uint8_t* __restrict u, const std::uint8_t* __restrict m, const std::uint8_t* __restrict d, std::int16_t* __restrict gx,
               std::int16_t* __restrict gy, std::uint16_t* __restrict mg, int w) {
  for (int c = 1; c < w - 1; ++c) {
    const int sx = (u[c + 1] + 2 * m[c + 1] + d[c + 1]) - (u[c - 1] + 2 * m[c - 1] + d[c - 1]);
    const int sy = (d[c - 1] + 2 * d[c] + d[c + 1]) - (u[c - 1] + 2 * u[c] + u[c + 1]);
    gx[c] = static_cast<std::int16_t>(sx);
    gy[c] = static_cast<std::int16_t>(sy);
    mg[c] = static_cast<std::uint16_t>((sx < 0 ? -sx : sx) + (sy < 0 ? -sy : sy));
  }
}
// One row's non-maximum suppression along the gradient, quantized to 0, 45, 90, 135 deg (tan 22.5 =
// 0.4142 as 53/128), columns 1..w-2: 1 strong, 2 weak, 0 none. Branch-free per pixel (every neighbour
// pair loaded, one selected) so that the compiler vectorizes it: on textured ground a branch per pixel
// on the gradient's direction mispredicts.
GD_VEC_CLONES void nms_row(const std::uint16_t* __restrict up, const std::uint16_t* __restrict mg, const std::uint16_t* __restrict dn,
                           const std::int16_t* __restrict gx, const std::int16_t* __restrict gy, std::uint8_t* __restrict e, int w, int low, int high) {
  for (int c = 1; c < w - 1; ++c) {
    const int m = mg[c], x = gx[c], y = gy[c];
    const int ax = x < 0 ? -x : x, ay = y < 0 ? -y : y;
    const bool horizontal = ay * 128 <= ax * 53;  // gradient near horizontal: left and right
    const bool vertical = ax * 128 <= ay * 53;    // near vertical: above and below
    const bool down_right = (x > 0) == (y > 0);
    const int ul = up[c - 1], uc = up[c], ur = up[c + 1], l = mg[c - 1], rt = mg[c + 1];
    const int dl = dn[c - 1], dc = dn[c], dr = dn[c + 1];
    const int d1 = down_right ? ul : ur, d2 = down_right ? dr : dl;
    const int n1 = horizontal ? l : (vertical ? uc : d1);
    const int n2 = horizontal ? rt : (vertical ? dc : d2);
    const bool keep = m > low && m > n1 && m >= n2;
    e[c] = static_cast<std::uint8_t>(keep ? (m > high ? 1 : 2) : 0);
  }
}
}  // namespace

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
    sobel_row(u, m, d, gx, gy, mg, w);
    for (int c = 0; c < w; ++c) e[c] = 0;
  }
  // Non-maximum suppression row by row; then the strong edges are stacked by a second, sparse scan.
  for (int r = 1; r < h - 1; ++r) {
    const std::size_t at = static_cast<std::size_t>(r) * stride;
    nms_row(b.mag.data() + at - stride, b.mag.data() + at, b.mag.data() + at + stride, b.gx.data() + at, b.gy.data() + at, b.edges.data() + at, w, low, high);
  }
  std::size_t top = 0;
  for (int r = 1; r < h - 1; ++r) {
    const std::uint8_t* e = b.edges.data() + static_cast<std::size_t>(r) * stride;
    for (int c = 1; c < w - 1; ++c)
      if (e[c] == 1) b.stack[top++] = static_cast<std::uint32_t>(r * stride + c);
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
