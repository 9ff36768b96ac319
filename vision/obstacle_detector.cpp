// Obstacle detection through the ground matching table.
#include "obstacle_detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "binary_ops.hpp"
#include "color_kernels.hpp"

namespace gd::vision {

void GroundMatchLut::build(const GroundMatchTable& t, const VehicleRayTable& rays, const GroundRect& rect) {
  const int w = rays.width_px, h = rays.height_px;
  rect_ = rect;
  win_ = clip_window(t.window(), w, h);
  n_ = 0;
  for (int r = 0; r < kWinMaxHeight; ++r)
    for (int c = 0; c < kWinMaxWidth; ++c) e_[static_cast<std::size_t>(r) * kWinMaxWidth + c] = {};
  for (int r = 0; r < win_.height(); ++r)
    for (int c = 0; c < win_.width(); ++c) {
      double bc = 0, br = 0;
      if (!t.lookup(win_.col0 + c, win_.row0 + r, bc, br)) continue;
      // Only the window's ground rectangle: its bounding box also holds the curb and what lies beyond.
      Eigen::Vector2d g;
      const int ia = rays.index(win_.col0 + c, win_.row0 + r);
      if (rays.mirror[ia] != static_cast<std::uint8_t>(Mirror::a) || !rays.ground_point(ia, g)) continue;
      // Beyond the far edge the corridor goes on as a wedge from the dog: a tall obstacle's upper part
      // lies on rays that meet the ground far behind it.
      const double half = g.x() <= rect.far_m ? rect.half_width_m : rect.half_width_m * g.x() / rect.far_m;
      if (g.x() < rect.near_m || g.x() > rect.far_ext_m || std::abs(g.y()) > half) continue;
      const int ic = static_cast<int>(std::floor(bc)), ir = static_cast<int>(std::floor(br));
      if (ic < 1 || ir < 1 || ic + 2 >= w || ir + 2 >= h) continue;  // room for the 4x4 neighbourhood
      Entry& e = e_[static_cast<std::size_t>(r) * kWinMaxWidth + c];
      e.index = ir * w + ic;
      e.fx = static_cast<std::uint8_t>(std::clamp(static_cast<int>(std::lround((bc - ic) * 255)), 0, 255));
      e.fy = static_cast<std::uint8_t>(std::clamp(static_cast<int>(std::lround((br - ir) * 255)), 0, 255));
      ++n_;
    }
}

namespace {
constexpr double kPi = 3.14159265358979323846;
int sum3(const std::uint8_t* p) { return p[0] + p[1] + p[2]; }
}  // namespace

ObstacleResult detect_obstacle(const RgbView& img, const VehicleRayTable& rays, const GroundMatchLut& lut, const ObstacleParams& p,
                               PerceptionBuffers& buf) {
  ObstacleResult res;
  const PixelWindow& w = lut.window();
  const int ww = w.width(), wh = w.height(), stride = PerceptionBuffers::kStride;
  if (ww < 8 || wh < 8 || lut.entries() == 0) { res.status = DetectionStatus::fail(Reason::not_in_window); return res; }
  // Mirror A's intensity, 3x3 box-filtered to Mirror B's coarser sampling (B's pixels cover about three
  // of A's on the ground), against B's bilinear intensity at the matching point.
  intensity(img, w, buf.gray, stride);
  const std::size_t row_b = static_cast<std::size_t>(img.stride_bytes);
  for (int r = 0; r < wh; ++r) {
    std::uint8_t* m = buf.mask.data() + static_cast<std::size_t>(r) * stride;
    for (int c = 0; c < ww; ++c) {
      m[c] = 0;
      const GroundMatchLut::Entry& e = lut.at(c, r);
      if (e.index < 0 || r == 0 || c == 0 || r + 1 == wh || c + 1 == ww) continue;
      // Sampling-insensitive difference (in the manner of Birchfield and Tomasi): the ranges of A's 3x3
      // and of B's 3x3 around the match must not overlap. A thin shadow or seam that B's coarser pixels
      // blur keeps overlapping ranges; an obstacle against the ground does not.
      int a_lo = 255, a_hi = 0;
      for (int dr = -1; dr <= 1; ++dr) {
        const std::uint8_t* g = buf.gray.data() + static_cast<std::size_t>(r + dr) * stride + c;
        for (int dc = -1; dc <= 1; ++dc) { a_lo = std::min<int>(a_lo, g[dc]); a_hi = std::max<int>(a_hi, g[dc]); }
      }
      int b_lo = 765, b_hi = 0;
      const std::uint8_t* q = img.data + static_cast<std::size_t>(e.index) * 3;
      for (int dr = -1; dr <= 2; ++dr) {
        const std::uint8_t* qr = q + static_cast<std::ptrdiff_t>(dr) * static_cast<std::ptrdiff_t>(row_b);
        for (int dc = -1; dc <= 2; ++dc) {
          const int v = sum3(qr + 3 * dc);
          b_lo = std::min(b_lo, v);
          b_hi = std::max(b_hi, v);
        }
      }
      b_lo /= 3;
      b_hi /= 3;
      const int d = std::max({0, a_lo - b_hi, b_lo - a_hi});
      const int thr = std::max(p.diff_min, static_cast<int>(p.diff_rel * static_cast<float>(std::max(a_hi, b_hi))));
      m[c] = d > thr;
    }
  }
  open3x3(buf.mask, buf.tmp1, buf.tmp2, ww, wh, stride);
  if (buf.labeler.label(buf.mask, ww, wh, stride, buf.labels) != ComponentLabeler::Status::ok) { res.status = DetectionStatus::fail(Reason::capacity); return res; }
  // Seeds: every component big enough; the learned hue comes from all of them.
  double sa = 0, sb = 0, ss = 0;
  int seeds = 0;
  for (int r = 0; r < wh; ++r) {
    std::uint16_t* l = buf.labels.data() + static_cast<std::size_t>(r) * stride;
    for (int c = 0; c < ww; ++c) {
      if (!l[c]) continue;
      if (buf.labeler.stats(l[c]).area < p.min_area) { l[c] = 0; continue; }
      l[c] = 1;
      const std::uint8_t* q = img.at(w.col0 + c, w.row0 + r);
      double h = 0, s = 0, i = 0;
      rgb_to_hsi(q[0], q[1], q[2], h, s, i);
      sa += s * std::cos(h * kPi / 180);
      sb += s * std::sin(h * kPi / 180);
      ss += s;
      ++seeds;
    }
  }
  res.seed_area = seeds;
  if (seeds == 0) { res.status = DetectionStatus::fail(Reason::too_few_points); return res; }
  res.hue_deg = std::atan2(sb, sa) * 180 / kPi;
  if (res.hue_deg < 0) res.hue_deg += 360;
  res.sat = ss / seeds;
  // Hue growth from the seeds through 4-connected pixels of the obstacle's colour.
  int area = seeds;
  if (res.sat >= p.min_growth_s) {
    HueSatRange hr;
    hr.any_hue = false;
    hr.h_min_deg = static_cast<float>(std::fmod(res.hue_deg - p.hue_tol_deg + 360, 360));
    hr.h_max_deg = static_cast<float>(std::fmod(res.hue_deg + p.hue_tol_deg + 360, 360));
    hr.s_min = static_cast<float>(0.5 * res.sat);
    hr.s_max = 1.0f;
    const HueSatTest test(hr);
    hue_sat_threshold(img, w, test, buf.tmp1, stride);
    std::size_t top = 0;
    for (int r = 0; r < wh; ++r)
      for (int c = 0; c < ww; ++c)
        if (buf.labels[static_cast<std::size_t>(r) * stride + c]) buf.stack[top++] = static_cast<std::uint32_t>(r * stride + c);
    while (top > 0) {
      const std::uint32_t k = buf.stack[--top];
      const int r = static_cast<int>(k) / stride, c = static_cast<int>(k) % stride;
      const int nb[4][2] = {{r - 1, c}, {r + 1, c}, {r, c - 1}, {r, c + 1}};
      for (const auto& n : nb) {
        if (n[0] < 0 || n[1] < 0 || n[0] >= wh || n[1] >= ww) continue;
        const std::size_t j = static_cast<std::size_t>(n[0]) * stride + n[1];
        if (buf.labels[j] || !buf.tmp1[j]) continue;
        buf.labels[j] = 1;
        buf.stack[top++] = static_cast<std::uint32_t>(j);
        ++area;
      }
    }
  }
  res.area = area;
  // Bottom boundary: along each radial line the obstacle's lowest pixel; over all of them the nearest
  // ground point (the steepest ray down that still sees the obstacle).
  int best_i = -1, best_eps = 1 << 30;
  for (int r = 0; r < wh; ++r)
    for (int c = 0; c < ww; ++c) {
      if (!buf.labels[static_cast<std::size_t>(r) * stride + c]) continue;
      const int i = rays.index(w.col0 + c, w.row0 + r);
      if (rays.mirror[i] != static_cast<std::uint8_t>(Mirror::a) || rays.eps_q[i] >= best_eps) continue;
      // The bottom must stand in the corridor itself (near..far, +-half width), not in its wedge beyond.
      Eigen::Vector2d q;
      const GroundRect& gr = lut.rect();
      if (!rays.ground_point(i, q) || q.x() < gr.near_m || q.x() > gr.far_m || std::abs(q.y()) > gr.half_width_m) continue;
      best_eps = rays.eps_q[i];
      best_i = i;
    }
  Eigen::Vector2d g;
  if (best_i < 0) { res.status = DetectionStatus::fail(Reason::not_in_window); return res; }  // only beyond the corridor
  if (!rays.ground_point(best_i, g)) { res.status = DetectionStatus::fail(Reason::geometry); return res; }
  res.nearest_v = g;
  res.range_m = g.norm();
  if (res.range_m < p.min_range_m) { res.status = DetectionStatus::fail(Reason::geometry); return res; }
  res.status = DetectionStatus::success(static_cast<float>(std::clamp(seeds / (4.0 * p.min_area), 0.2, 1.0)));
  return res;
}

}  // namespace gd::vision
