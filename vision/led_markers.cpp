// LED marker finder: threshold on green dominance, 8-connected components, weighted centroids.
#include "led_markers.hpp"

#include <algorithm>
#include <cstdint>

namespace gd::vision {

std::vector<Blob> find_green_leds(const RgbView& img, int margin, int min_green) {
  const int w = img.width_px, h = img.height_px;
  std::vector<float> weight(static_cast<std::size_t>(w) * h, 0.0f);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const std::uint8_t* p = img.at(c, r);
      const int d = p[1] - std::max(p[0], p[2]);
      if (p[1] >= min_green && d >= margin) weight[static_cast<std::size_t>(r) * w + c] = static_cast<float>(d);
    }
  std::vector<Blob> out;
  std::vector<int> stack;
  for (int start = 0; start < w * h; ++start) {
    if (weight[start] <= 0) continue;
    double sw = 0, sc = 0, sr = 0;
    int n = 0;
    stack.assign(1, start);
    const float w0 = weight[start];
    weight[start] = -w0;
    while (!stack.empty()) {
      const int k = stack.back();
      stack.pop_back();
      const int c = k % w, r = k / w;
      const double wt = -weight[k];
      sw += wt; sc += wt * c; sr += wt * r; ++n;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const int cc = c + dc, rr = r + dr;
          if (cc < 0 || rr < 0 || cc >= w || rr >= h) continue;
          const int kk = rr * w + cc;
          if (weight[kk] > 0) { weight[kk] = -weight[kk]; stack.push_back(kk); }
        }
    }
    out.push_back({sc / sw, sr / sw, n});
  }
  return out;
}

}  // namespace gd::vision
