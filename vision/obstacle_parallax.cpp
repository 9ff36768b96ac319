// The obstacle detector's parallax cue: geometry at start-up, seeds per frame (see obstacle_parallax.hpp).
#include "obstacle_parallax.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "binary_ops.hpp"
#include "vec_clones.hpp"

namespace gd::vision {

namespace {
// The heights tried (m); index 0 is the ground. The shift for height h is ref_px scaled by
// (h / (z_a - h)) / (h_ref / (z_a - h_ref)), the ground projection's growth along A's ray (B's own
// height changes it by a few per cent, well inside the grid's steps).
constexpr std::array<double, 8> kHeightsM = {0.0, 0.04, 0.07, 0.10, 0.14, 0.19, 0.25, 0.32};
std::array<double, kHeightsM.size()> height_scales(double za) {
  const double k_ref = GroundMatchLut::kParallaxRefM / (za - GroundMatchLut::kParallaxRefM);
  std::array<double, kHeightsM.size()> scale{};
  for (std::size_t k = 0; k < kHeightsM.size(); ++k) scale[k] = kHeightsM[k] / (za - kHeightsM[k]) / k_ref;
  return scale;
}
// Where Mirror B's view of the point kHeightsM[k] up on A's ray through window pixel (c, r) lands on A's
// grid: the one formula for the per-frame samples and for the plane's mask built from them.
// The foot of the point h_m up on Mirror A's ray whose ground point is (gx, gy) (vehicle frame): the ray
// from F_a brought down in proportion.
Eigen::Vector2d foot_of(const Eigen::Vector3d& fa, double gx, double gy, double h_m) {
  const double t = (fa.z() - h_m) / fa.z();
  return {fa.x() + (gx - fa.x()) * t, fa.y() + (gy - fa.y()) * t};
}
struct Shifted { double x, y; };
Shifted shifted(int c, int r, const GroundMatchLut::Parallax& pq, double scale_k) {
  const double sh = pq.ref_px * scale_k;
  return {c - sh * pq.nx, r - sh * pq.ny};
}
}  // namespace

void SeedSums::add(const std::uint8_t* rgb, int intensity_px, int psi_q, int col, int row) {
  r += rgb[0];
  g += rgb[1];
  b += rgb[2];
  intensity += intensity_px;
  ++n;
  psi_lo = std::min(psi_lo, psi_q);
  psi_hi = std::max(psi_hi, psi_q);
  c0 = std::min(c0, col), c1 = std::max(c1, col), r0 = std::min(r0, row), r1 = std::max(r1, row);
}

void GroundMatchLut::build_parallax(const VehicleRayTable& rays) {
  const int w = rays.width_px, h = rays.height_px;
  const Eigen::Vector3d fa = rays.focus_v[static_cast<int>(Mirror::a)], fb = rays.focus_v[static_cast<int>(Mirror::b)];
  // The ground range from Mirror A's foot of an image pixel seen by Mirror A on the ground.
  const auto rho = [&](int c, int r, double& out) {
    if (c < 0 || r < 0 || c >= w || r >= h) return false;
    const int i = rays.index(c, r);
    Eigen::Vector2d g;
    if (rays.mirror[i] != static_cast<std::uint8_t>(Mirror::a) || !rays.ground_point(i, g)) return false;
    out = std::hypot(g.x() - fa.x(), g.y() - fa.y());
    return true;
  };
  const double hr = kParallaxRefM;
  for (int r = 0; r < kWinMaxHeight; ++r)
    for (int c = 0; c < kWinMaxWidth; ++c) par_[static_cast<std::size_t>(r) * kWinMaxWidth + c] = {};
  for (int r = 0; r < win_.height(); ++r)
    for (int c = 0; c < win_.width(); ++c) {
      Parallax& pq = par_[static_cast<std::size_t>(r) * kWinMaxWidth + c];
      if (flags_[static_cast<std::size_t>(r) * kWinMaxWidth + c] == 0) continue;
      const int ca = win_.col0 + c, ra = win_.row0 + r;
      double r0 = 0, rl = 0, rr = 0, ru = 0, rd = 0;
      if (!rho(ca, ra, r0) || !rho(ca - 1, ra, rl) || !rho(ca + 1, ra, rr) || !rho(ca, ra - 1, ru) || !rho(ca, ra + 1, rd)) continue;
      const double gx = 0.5 * (rr - rl), gy = 0.5 * (rd - ru), m = std::hypot(gx, gy);  // m per px
      if (m < 1e-6) continue;
      Eigen::Vector2d g;
      (void)rays.ground_point(rays.index(ca, ra), g);
      if (g.x() < kParallaxNearM) continue;
      // The point hr up on A's ray to g, and where B's ray through it meets the ground: B's view of it
      // is the match of the A pixel whose ground point that is, d_rho nearer along the radial direction.
      const Eigen::Vector3d G{g.x(), g.y(), 0};
      const Eigen::Vector3d P = fa + (G - fa) * ((fa.z() - hr) / fa.z());
      const Eigen::Vector3d GB = fb + (P - fb) * (fb.z() / (fb.z() - hr));
      const double d_rho = r0 - std::hypot(GB.x() - fa.x(), GB.y() - fa.y());
      pq.nx = static_cast<float>(gx / m);
      pq.ny = static_cast<float>(gy / m);
      pq.ref_px = static_cast<float>(d_rho / m);
      pq.gx_m = static_cast<float>(g.x());
      pq.gy_m = static_cast<float>(g.y());
      // Near the corridor's side (the ray's ground point within 5 cm of it) counts as the border: what
      // stands there runs on beside the corridor (a curb crossing it).
      const GroundRect& gr = rect_;
      const double half = g.x() <= gr.far_m ? gr.half_width_m : gr.half_width_m * g.x() / gr.far_m;
      bool border = std::abs(g.y()) > half - 0.05;
      for (int dr = -kParallaxBorderPx; dr <= kParallaxBorderPx && !border; ++dr)
        for (int dc = -kParallaxBorderPx; dc <= kParallaxBorderPx && !border; ++dc) {
          const int qr = r + dr, qc = c + dc;
          border = qr < 0 || qc < 0 || qr >= win_.height() || qc >= win_.width() || flags_[static_cast<std::size_t>(qr) * kWinMaxWidth + qc] == 0;
        }
      pq.border = border;
    }
  // Where the cue reads Mirror B's plane: the 3x3 around each pixel it tests and, per height, the 4x4
  // block its shifted 3x3 samples (the positions exactly as parallax_seeds computes them).
  const std::array<double, kHeightsM.size()> scale = height_scales(fa.z());
  const auto mark = [&](int c, int r) {
    if (c >= 0 && r >= 0 && c < win_.width() && r < win_.height()) flags_[static_cast<std::size_t>(r) * kWinMaxWidth + c] |= kParallaxPlane;
  };
  for (int r = 0; r < win_.height(); ++r)
    for (int c = 0; c < win_.width(); ++c) {
      const Parallax& pq = par_[static_cast<std::size_t>(r) * kWinMaxWidth + c];
      if (pq.ref_px <= 0) continue;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) mark(c + dc, r + dr);
      for (std::size_t k = 1; k < kHeightsM.size(); ++k) {
        const Shifted q = shifted(c, r, pq, scale[k]);
        const int x0 = static_cast<int>(std::floor(q.x)), y0 = static_cast<int>(std::floor(q.y));
        for (int dr = -2; dr <= 3; ++dr)
          for (int dc = -2; dc <= 3; ++dc) mark(x0 + dc, y0 + dr);
      }
    }
  for (std::size_t k = 0; k < flags_.size(); ++k)
    if (!(flags_[k] & kMatched)) flags_[k] &= static_cast<std::uint8_t>(~kParallaxPlane);
  for (int r = 0; r < kWinMaxHeight; ++r) {
    std::array<Span, kPlaneSpans>& spans = plane_spans_[static_cast<std::size_t>(r)];
    spans = {};
    if (r >= win_.height()) continue;
    const std::uint8_t* f = flags_.data() + static_cast<std::size_t>(r) * kWinMaxWidth;
    int n = 0;
    for (int c = 0; c < win_.width();) {
      if (!(f[c] & kParallaxPlane)) { ++c; continue; }
      int e = c;
      while (e < win_.width() && (f[e] & kParallaxPlane)) ++e;
      if (n < kPlaneSpans) spans[static_cast<std::size_t>(n++)] = {static_cast<std::int16_t>(c), static_cast<std::int16_t>(e)};
      else spans[kPlaneSpans - 1].c1 = static_cast<std::int16_t>(e);
      c = e;
    }
  }
}

namespace {
// 1 where the ground hypothesis fails on a row (B matched there and |A - B| of the 3x3 means at least
// the stereo difference's threshold by the brighter), else 0: thr_min9 = 9 diff_min, the threshold
// 9 max(diff_min, int(diff_rel (m / 9))) for the brighter 3x3 sum m. Branch-free for the vectorizer.
GD_VEC_CLONES void ground_fails_row(const std::int16_t* __restrict a9, const std::int16_t* __restrict b9, std::uint8_t* __restrict out,
                                    int n, int thr_min9, float rel) {
  for (int c = 0; c < n; ++c) {
    const int a = a9[c], b = b9[c], m = std::max(a, b);  // m >= 0: A's sums never are negative
    const int t = std::max(thr_min9, 9 * static_cast<int>(rel * static_cast<float>(m / 9)));
    out[c] = static_cast<std::uint8_t>((b >= 0) & (std::abs(a - b) >= t));
  }
}

constexpr std::uint8_t kCand = 1, kInCorridor = 2, kBeside = 4, kBorder = 8;
constexpr int kHeightShift = 4;  // a candidate's height index in its flags' upper bits
static_assert(kHeightsM.size() <= 16, "the height index fits in the flags' upper four bits");
static_assert(kHeightsM.size() == ParallaxFeet::kHeights, "a vote per height");
constexpr int kUnmatched = -1;
}  // namespace

int parallax_seeds(const RgbView& img, const VehicleRayTable& rays, const GroundMatchLut& lut, const ObstacleParams& p,
                   PerceptionBuffers& buf, SeedSums& sums, ParallaxFeet& feet) {
  const PixelWindow& w = lut.window();
  const int ww = w.width(), wh = w.height(), S = PerceptionBuffers::kStride;
  if (ww < 16 || wh < 16) return 0;
  std::int16_t* as9 = buf.gx.data();  // Mirror A's 3x3 sum (9x its mean)
  std::int16_t* bm9 = buf.gy.data();  // Mirror B's bilinear intensity at the match, x9; kUnmatched if none
  // A's 3x3 sums, separably (3-row column sums, then three of those).
  for (int r = 0; r < wh; ++r) {
    std::int16_t* o = as9 + static_cast<std::size_t>(r) * S;
    if (r == 0 || r + 1 == wh) {
      std::fill(o, o + ww, std::int16_t{0});
      continue;
    }
    std::array<std::int16_t, kWinMaxWidth> col;
    const std::uint8_t* g0 = buf.gray.data() + static_cast<std::size_t>(r - 1) * S;
    for (int c = 0; c < ww; ++c) col[static_cast<std::size_t>(c)] = static_cast<std::int16_t>(g0[c] + g0[c + S] + g0[c + 2 * S]);
    o[0] = o[ww - 1] = 0;
    for (int c = 1; c + 1 < ww; ++c)
      o[c] = static_cast<std::int16_t>(col[static_cast<std::size_t>(c - 1)] + col[static_cast<std::size_t>(c)] + col[static_cast<std::size_t>(c + 1)]);
  }
  // B at the match: the bilinear support is the 4x4 neighbourhood's middle 2x2; weights x255.
  for (int r = 0; r < wh; ++r) {
    std::int16_t* o = bm9 + static_cast<std::size_t>(r) * S;
    const std::uint8_t* f = lut.flags_row(r);
    std::fill(o, o + ww, static_cast<std::int16_t>(kUnmatched));
    for (const GroundMatchLut::Span& sp : lut.plane_spans(r))
      for (int c = sp.c0; c < sp.c1; ++c) {
        constexpr std::uint8_t kNeeded = GroundMatchLut::kMatched | GroundMatchLut::kParallaxPlane;
        if ((f[c] & kNeeded) != kNeeded) continue;
        const GroundMatchLut::Entry& e = lut.at(c, r);
        const std::uint8_t* q = buf.sat.data() + e.b_offset + S + 1;
        const int fx = e.fx, fy = e.fy;
        const int v = (255 - fy) * ((255 - fx) * q[0] + fx * q[1]) + fy * ((255 - fx) * q[S] + fx * q[S + 1]);
        o[c] = static_cast<std::int16_t>((9 * v + 32512) / 65025);
      }
  }
  const Eigen::Vector3d& fa = rays.focus_v[static_cast<int>(Mirror::a)];
  const double za = fa.z();
  const std::array<double, kHeightsM.size()> scale = height_scales(za);
  // B's view on A's grid at a fractional position, x9; false off the matched region.
  const auto bm_at = [&](double x, double y, int& out) {
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    if (x0 < 0 || y0 < 0 || x0 + 1 >= ww || y0 + 1 >= wh) return false;
    const std::int16_t* q = bm9 + static_cast<std::size_t>(y0) * S + x0;
    if (q[0] < 0 || q[1] < 0 || q[S] < 0 || q[S + 1] < 0) return false;
    const double fx = x - x0, fy = y - y0;
    out = static_cast<int>(std::lround((1 - fy) * ((1 - fx) * q[0] + fx * q[1]) + fy * ((1 - fx) * q[S] + fx * q[S + 1])));
    return true;
  };
  const GroundRect& gr = lut.rect();
  const int min_gn18 = 162 * p.parallax_min_grad;  // sum over 9 px of |central difference of as9| = 18 x |gradient|
  const int margin = 4;                             // room for the 3x3 gradients and the step samples
  std::uint8_t* fl = buf.mask.data();
  for (int r = 0; r < wh; ++r) std::fill(fl + static_cast<std::size_t>(r) * S, fl + static_cast<std::size_t>(r) * S + ww, std::uint8_t{0});
  int candidates = 0;
  int k_c0 = ww, k_r0 = wh, k_c1 = -1, k_r1 = -1;  // the candidates' box
  std::array<std::uint8_t, kWinMaxWidth + 8> fails{};  // + 8: the word-wise scan reads past the row's end
  for (int r = margin; r + margin < wh; ++r) {
    // Where the ground hypothesis fails (the stereo difference's thresholds, on the means): the few
    // pixels the tests below look at, found a word at a time.
    const std::size_t row = static_cast<std::size_t>(r) * S;
    const int c_end = ww - margin;
    ground_fails_row(as9 + row + margin, bm9 + row + margin, fails.data(), c_end - margin, 9 * p.diff_min, p.diff_rel);
    std::fill(fails.begin() + (c_end - margin), fails.begin() + (c_end - margin) + 8, std::uint8_t{0});
    for (int c = margin; c < c_end; ++c) {
      std::uint64_t word;
      std::memcpy(&word, fails.data() + (c - margin), sizeof word);
      if (word == 0) {
        c += 7;
        continue;
      }
      if (!fails[static_cast<std::size_t>(c - margin)]) continue;
      const std::size_t j = row + static_cast<std::size_t>(c);
      const GroundMatchLut::Parallax& pq = lut.parallax(c, r);
      if (pq.ref_px <= 0) continue;
      // An edge between two plateaus, not a thin line (the cheaper test first).
      const auto as_near = [&](double x, double y) {
        // x, y >= 0 (the margin): truncation after + 0.5 rounds as lround does.
        return as9[static_cast<std::size_t>(std::min(static_cast<int>(y + 0.5), wh - 1)) * S + static_cast<std::size_t>(std::min(static_cast<int>(x + 0.5), ww - 1))];
      };
      if (std::abs(as_near(c + 3 * pq.nx, r + 3 * pq.ny) - as_near(c - 3 * pq.nx, r - 3 * pq.ny)) < 9 * p.parallax_min_step) continue;
      // ... across the radial direction: gradient along it over the 3x3, against across it.
      double gn = 0, gt = 0;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const std::size_t k = j + static_cast<std::size_t>(dr * S + dc);
          const double gx = as9[k + 1] - as9[k - 1], gy = as9[k + S] - as9[k - S];
          gn += std::abs(gx * pq.nx + gy * pq.ny);
          gt += std::abs(-gx * pq.ny + gy * pq.nx);
        }
      if (gn < min_gn18 || gn < p.parallax_dir_ratio * gt) continue;
      // The heights: B's view of the point h up is s_h px nearer along the radial direction.
      std::array<int, kHeightsM.size()> cost{};
      // The ground's (no shift, the weights 1, 0, 0, 0): the plain sum.
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const std::size_t q = j + static_cast<std::size_t>(dr * S + dc);
          cost[0] += bm9[q] >= 0 ? std::abs(as9[q] - bm9[q]) : 9 * 255;
        }
      // A height only matters while it is the best so far and below parallax_gain of the ground's: its
      // sum stops there (the same choice as the full sums; ties keep the lower height).
      const double gain_cost0 = p.parallax_gain * cost[0];
      const int bound = gain_cost0 >= std::numeric_limits<int>::max() ? std::numeric_limits<int>::max() : static_cast<int>(std::ceil(gain_cost0));
      int best = bound;
      for (std::size_t k = 1; k < kHeightsM.size(); ++k) {
        const auto [x, y] = shifted(c, r, pq, scale[k]);
        // Truncation is the floor here (x, y >= 1); libm's floor and lround are calls on baseline x86-64.
        const int x0 = x >= 1 ? static_cast<int>(x) : 0, y0 = y >= 1 ? static_cast<int>(y) : 0;
        int sum = 0;
        if (x0 >= 1 && y0 >= 1 && x0 + 2 < ww && y0 + 2 < wh) {
          // The 3x3's samples share their weights: one 4x4 block of B's plane.
          const std::int16_t* q = bm9 + static_cast<std::size_t>(y0 - 1) * S + (x0 - 1);
          bool valid = true;
          for (int br = 0; br < 4; ++br)
            for (int bc = 0; bc < 4; ++bc) valid &= q[br * S + bc] >= 0;
          if (valid) {
            const double fx = x - x0, fy = y - y0;
            const double w00 = (1 - fy) * (1 - fx), w01 = (1 - fy) * fx, w10 = fy * (1 - fx), w11 = fy * fx;
            for (int dr = 0; dr < 3 && sum < best; ++dr)
              for (int dc = 0; dc < 3; ++dc) {
                const std::int16_t* t = q + dr * S + dc;
                const int v = static_cast<int>(w00 * t[0] + w01 * t[1] + w10 * t[S] + w11 * t[S + 1] + 0.5);  // >= 0
                sum += std::abs(as9[j + static_cast<std::size_t>((dr - 1) * S + dc - 1)] - v);
              }
            cost[k] = sum;
            best = std::min(best, sum);
            continue;
          }
        }
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            int v = 0;
            sum += bm_at(c + dc - pq.ref_px * scale[k] * pq.nx, r + dr - pq.ref_px * scale[k] * pq.ny, v) ? std::abs(as9[j + static_cast<std::size_t>(dr * S + dc)] - v) : 9 * 255;
          }
        cost[k] = sum;
        best = std::min(best, sum);
      }
      std::size_t kb = 1;
      for (std::size_t k = 2; k < kHeightsM.size(); ++k)
        if (cost[k] < cost[kb]) kb = k;
      if (kHeightsM[kb] < p.parallax_min_h_m || cost[kb] >= p.parallax_gain * cost[0]) continue;
      // Where it stands: the foot of the point kHeightsM[kb] up on A's ray.
      const Eigen::Vector2d foot = foot_of(fa, pq.gx_m, pq.gy_m, kHeightsM[kb]);
      const double px = foot.x(), py = foot.y();
      std::uint8_t f = static_cast<std::uint8_t>(kCand | kb << kHeightShift);
      if (px >= gr.near_m && px <= gr.far_m && std::abs(py) <= gr.half_width_m) f |= kInCorridor;
      if (std::abs(py) > gr.half_width_m) f |= kBeside;
      if (pq.border) f |= kBorder;
      fl[j] = f;
      ++candidates;
      k_c0 = std::min(k_c0, c), k_c1 = std::max(k_c1, c), k_r0 = std::min(k_r0, r), k_r1 = std::max(k_r1, r);
    }
  }
  if (candidates < p.parallax_min_area) return 0;
  // Over the candidates' box and a ring of one clear pixel (or the window's border, which the erosion
  // takes as set): the same as over the window.
  const int b_c0 = std::max(k_c0 - 1, 0), b_r0 = std::max(k_r0 - 1, 0), b_c1 = std::min(k_c1 + 1, ww - 1), b_r1 = std::min(k_r1 + 1, wh - 1);
  const int bw = b_c1 - b_c0 + 1, bh = b_r1 - b_r0 + 1;
  const std::size_t o = static_cast<std::size_t>(b_r0) * S + static_cast<std::size_t>(b_c0);
  const auto part = [&](auto& a) { return std::span(a).subspan(o); };
  // A component is an 8-connected run of candidates, the edge's band as found; it counts only with
  // parallax_min_core of its pixels left by a 3x3 opening (a speck or a one-pixel line is not an edge's
  // band). The opened mask alone was the components before session 30: a 10-15 cm box's top edge at
  // about 2 m is a band 1-3 px wide that the opening broke into pieces under parallax_min_area each.
  const bool core_rule = p.parallax_min_core > 0;
  for (int r = b_r0; r <= b_r1; ++r)
    for (int c = b_c0; c <= b_c1; ++c) {
      const std::size_t j = static_cast<std::size_t>(r) * S + c;
      buf.tmp2[j] = fl[j] & kCand;
      if (core_rule) buf.tmp1[j] = buf.tmp2[j];
    }
  open3x3(part(core_rule ? buf.tmp1 : buf.tmp2), part(buf.row_min), part(buf.row_max), bw, bh, S);
  ComponentLabeler& lab = buf.labeler;
  if (lab.label(part(buf.tmp2), bw, bh, S, part(buf.mag)) != ComponentLabeler::Status::ok) return 0;
  // Per component (4 counters in buf.component_counts): pixels, in the corridor, beside it, and the
  // border flag (bit 0) with the opened core's pixels above it. The opening keeps only candidates.
  constexpr std::size_t kAll = 0, kIn = 1, kBesideN = 2, kBorderCore = 3;
  std::int32_t* count = buf.component_counts.data();
  std::fill(count, count + 4 * static_cast<std::size_t>(lab.count() + 1), 0);
  int c0 = bw, r0 = bh, c1 = -1, r1 = -1;
  for (int l = 1; l <= lab.count(); ++l) {
    const ComponentStats& st = lab.stats(l);
    c0 = std::min(c0, st.col0), c1 = std::max(c1, st.col1), r0 = std::min(r0, st.row0), r1 = std::max(r1, st.row1);
  }
  // Window coordinates from here on.
  c0 += b_c0, c1 += b_c0, r0 += b_r0, r1 += b_r0;
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) {
      const std::size_t j = static_cast<std::size_t>(r) * S + c;
      const int l = buf.mag[j];
      if (!l) continue;
      std::int32_t* n = count + 4 * static_cast<std::size_t>(l);
      ++n[kAll];
      n[kIn] += (fl[j] & kInCorridor) != 0;
      n[kBesideN] += (fl[j] & kBeside) != 0;
      n[kBorderCore] |= (fl[j] & kBorder) != 0;
      n[kBorderCore] += core_rule && buf.tmp1[j] ? 2 : 0;
    }
  int added = 0;
  for (int r = r0; r <= r1; ++r) {
    const std::uint8_t* q = img.at(w.col0, w.row0 + r);
    for (int c = c0; c <= c1; ++c) {
      const std::size_t j = static_cast<std::size_t>(r) * S + c;
      const int l = buf.mag[j];
      if (!l || !(fl[j] & kInCorridor) || buf.labels[j]) continue;
      const std::int32_t* n = count + 4 * static_cast<std::size_t>(l);
      if ((n[kBorderCore] & 1) || (core_rule && (n[kBorderCore] >> 1) < p.parallax_min_core) || n[kIn] < p.parallax_min_area ||
          n[kBesideN] > p.parallax_max_lateral_share * n[kAll])
        continue;
      buf.labels[j] = 1;
      const int psi_q = rays.psi_q[rays.index(w.col0 + c, w.row0 + r)];
      sums.add(q + 3 * c, buf.gray[j], psi_q, c, r);
      ++added;
      const GroundMatchLut::Parallax& pq = lut.parallax(c, r);
      const int b = bearing_cell(psi_q);
      const auto bi = static_cast<std::size_t>(b);
      const Eigen::Vector2f g(pq.gx_m, pq.gy_m);
      // The votes are cleared as the cells' span grows (720 cells, a few dozen used).
      if (feet.cell_hi < 0) feet.votes[bi] = {}, feet.cell_lo = feet.cell_hi = b;
      for (; feet.cell_lo > b;) feet.votes[static_cast<std::size_t>(--feet.cell_lo)] = {};
      for (; feet.cell_hi < b;) feet.votes[static_cast<std::size_t>(++feet.cell_hi)] = {};
      std::array<std::uint16_t, ParallaxFeet::kHeights>& v = feet.votes[bi];
      if (std::all_of(v.begin(), v.end(), [](std::uint16_t x) { return x == 0; }) || g.squaredNorm() < feet.ground_v[bi].squaredNorm()) feet.ground_v[bi] = g;
      ++v[static_cast<std::size_t>(fl[j] >> kHeightShift)];
    }
  }
  // One height per run of cells with seeds (gaps of up to kRunGapCells: one low thing; its cells' own
  // votes are a dozen each, and a run of three or four of them a step high brought its foot 0.13 m
  // nearer), the mean of the run's votes between their quartiles.
  constexpr int kRunGapCells = 2;
  const auto votes_in = [&](int b) {
    int n = 0;
    for (const std::uint16_t x : feet.votes[static_cast<std::size_t>(b)]) n += x;
    return n;
  };
  for (int b = feet.cell_lo; b <= feet.cell_hi;) {
    if (votes_in(b) == 0) { ++b; continue; }
    int e = b, gap = 0;
    std::array<int, ParallaxFeet::kHeights> v{};
    for (int q = b; q <= feet.cell_hi && gap <= kRunGapCells; ++q) {
      if (votes_in(q) == 0) { ++gap; continue; }
      gap = 0, e = q;
      for (std::size_t k = 0; k < v.size(); ++k) v[k] += feet.votes[static_cast<std::size_t>(q)][k];
    }
    int n = 0;
    for (const int x : v) n += x;
    // The mean height of the votes ranked from the lower to the upper quartile (ranks n/4 to 3n/4).
    const int lo = n / 4, hi = std::max(lo + 1, (3 * n + 3) / 4);
    double sum_h = 0;
    for (std::size_t k = 0, below = 0; k < v.size(); below += static_cast<std::size_t>(v[k]), ++k)
      sum_h += std::max(0, std::min(static_cast<int>(below) + v[k], hi) - std::max(static_cast<int>(below), lo)) * kHeightsM[k];
    const double h_m = sum_h / (hi - lo);
    for (int q = b; q <= e; ++q) {
      if (votes_in(q) == 0) continue;
      const auto oi = static_cast<std::size_t>(q);
      const Eigen::Vector2f& g = feet.ground_v[oi];
      feet.foot_v[oi] = foot_of(fa, g.x(), g.y(), h_m).cast<float>();
      feet.range_m[oi] = feet.foot_v[oi].norm();
    }
    b = e + 1;
  }
  return added;
}

}  // namespace gd::vision
