// Obstacle detection through the ground matching table.
#include "obstacle_detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "binary_ops.hpp"
#include "color_kernels.hpp"
#include "obstacle_edges.hpp"
#include "obstacle_parallax.hpp"
#include "vec_clones.hpp"

namespace gd::vision {

void GroundMatchLut::build(const GroundMatchTable& t, const VehicleRayTable& rays, const GroundRect& rect) {
  const int w = rays.width_px, h = rays.height_px;
  rect_ = rect;
  int b0c = w, b0r = h, b1c = 0, b1r = 0;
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
      b0c = std::min(b0c, ic - 1); b0r = std::min(b0r, ir - 1); b1c = std::max(b1c, ic + 3); b1r = std::max(b1r, ir + 3);
      e.fx = static_cast<std::uint8_t>(std::clamp(static_cast<int>(std::lround((bc - ic) * 255)), 0, 255));
      e.fy = static_cast<std::uint8_t>(std::clamp(static_cast<int>(std::lround((br - ir) * 255)), 0, 255));
      // The top of Mirror A's ground view: a neighbour within 3 px that Mirror A does not see on the
      // ground up to far_ext (Mirror B's rim covers it, or it looks beyond). Only far out: Mirror A's
      // outer rim borders the near ground.
      if (g.x() > 0.5 * (rect.near_m + rect.far_m)) {
        const int ca = win_.col0 + c, ra = win_.row0 + r;
        for (int dr = -3; dr <= 3 && !e.top_edge; ++dr)
          for (int dc = -3; dc <= 3 && !e.top_edge; ++dc) {
            const int qc = ca + dc, qr = ra + dr;
            if (qc < 0 || qr < 0 || qc >= w || qr >= h) continue;
            const int iq = rays.index(qc, qr);
            Eigen::Vector2d gq;
            e.top_edge = rays.mirror[iq] != static_cast<std::uint8_t>(Mirror::a) || !rays.ground_point(iq, gq) || gq.x() > rect.far_ext_m;
          }
      }
      ++n_;
    }
  win_b_ = n_ ? clip_window(PixelWindow{b0c, b0r, b1c, b1r}, w, h) : PixelWindow{};
  for (std::size_t k = 0; k < e_.size(); ++k) {
    Entry& e = e_[k];
    flags_[k] = 0;
    b_off_[k] = 0;
    if (e.index < 0) continue;
    const int bc = e.index % w - 1 - win_b_.col0, br = e.index / w - 1 - win_b_.row0;
    if (bc < 0 || br < 0 || bc + 4 > win_b_.width() || br + 4 > win_b_.height()) { e = {}; --n_; continue; }
    e.b_offset = br * kWinMaxWidth + bc;
    b_off_[k] = e.b_offset;
    flags_[k] = static_cast<std::uint8_t>(kMatched | (e.top_edge ? kTopEdge : 0));
  }
  build_parallax(rays);
  build_edge_cells(rays);
}

namespace {
constexpr double kPi = 3.14159265358979323846;

// The ground's chroma (R-G, B-G)/(R+G+B): the mode over the corridor, every other pixel, in bins of
// 1/16, refined by the mean over the mode's 3x3 bins. Chroma, not intensity: a shadow or a sunlit patch
// of the ground keeps it. ok is false when no colour holds a fifth of the corridor.
struct Chroma {
  double u = 0, v = 0;
  int sum_mode = 0;  // the most common R+G+B among the ground's chroma (the sunlit ground, mostly), bins of 8
  bool ok = false;
};
constexpr int kChromaBins = 32;
// (kChromaBins / 2) * 2^16 / sum rounded up, for sum = R+G+B in 0..765, so that a bin is a multiply and
// a shift (within 0.03 of a bin of the division: the numerator is at most 2 * 765).
constexpr int kMaxSum = 765;
constexpr std::array<std::uint32_t, kMaxSum + 1> kBinScale = [] {
  std::array<std::uint32_t, kMaxSum + 1> t{};
  for (int s = 1; s <= kMaxSum; ++s) t[static_cast<std::size_t>(s)] = static_cast<std::uint32_t>(((kChromaBins / 2) * 65536 + s - 1) / s);
  return t;
}();
static_assert((384 * kBinScale[384] >> 16) == kChromaBins / 2 && (765 * kBinScale[765] >> 16) == kChromaBins / 2,
              "a gray pixel (R = G) falls in the middle bin");
// Calls fn(R, G, B, sum, bu, bv) for every other matched pixel of every other row with R+G+B >= min_sum,
// (bu, bv) its chroma bin.
template <class Fn>
void for_each_chroma_sample(const RgbView& img, const PixelWindow& w, const GroundMatchLut& lut, int min_sum, Fn&& fn) {
  for (int r = 0; r < w.height(); r += 2) {
    const std::uint8_t* q = img.at(w.col0, w.row0 + r);
    const std::uint8_t* f = lut.flags_row(r);
    for (int c = 0; c < w.width(); c += 2) {
      if (!(f[c] & GroundMatchLut::kMatched)) continue;
      const int R = q[3 * c], G = q[3 * c + 1], B = q[3 * c + 2], sum = R + G + B;
      if (sum < min_sum) continue;
      const std::uint32_t k16 = kBinScale[static_cast<std::size_t>(sum)];
      const int bu = std::min(kChromaBins - 1, static_cast<int>((static_cast<std::uint32_t>(R - G + sum) * k16) >> 16));
      const int bv = std::min(kChromaBins - 1, static_cast<int>((static_cast<std::uint32_t>(B - G + sum) * k16) >> 16));
      fn(R, G, B, sum, bu, bv);
    }
  }
}
Chroma ground_chroma(const RgbView& img, const PixelWindow& w, const GroundMatchLut& lut, int min_sum) {
  std::array<std::uint32_t, kChromaBins * kChromaBins> count{};
  std::array<std::int64_t, kChromaBins * kChromaBins> sum_u{}, sum_v{}, sum_s{};
  std::uint32_t total = 0;
  for_each_chroma_sample(img, w, lut, min_sum, [&](int R, int G, int B, int sum, int bu, int bv) {
    const std::size_t k = static_cast<std::size_t>(bu) * kChromaBins + bv;
    ++count[k];
    sum_u[k] += R - G;
    sum_v[k] += B - G;
    sum_s[k] += sum;
    ++total;
  });
  const std::size_t mode = static_cast<std::size_t>(std::max_element(count.begin(), count.end()) - count.begin());
  const int mu = static_cast<int>(mode) / kChromaBins, mv = static_cast<int>(mode) % kChromaBins;
  std::int64_t n = 0, su = 0, sv = 0, ss = 0;
  for (int du = -1; du <= 1; ++du)
    for (int dv = -1; dv <= 1; ++dv) {
      const int u = mu + du, v = mv + dv;
      if (u < 0 || v < 0 || u >= kChromaBins || v >= kChromaBins) continue;
      const std::size_t k = static_cast<std::size_t>(u) * kChromaBins + v;
      n += count[k];
      su += sum_u[k];
      sv += sum_v[k];
      ss += sum_s[k];
    }
  Chroma g;
  if (ss == 0 || 5 * n < total) return g;
  g.u = static_cast<double>(su) / static_cast<double>(ss);
  g.v = static_cast<double>(sv) / static_cast<double>(ss);
  // The ground's brightness: the mode of R+G+B over the pixels in the chroma mode's 3x3 bins (a second
  // pass over the same quarter of the window).
  std::array<std::uint32_t, kMaxSum / 8 + 1> by_sum{};
  for_each_chroma_sample(img, w, lut, min_sum, [&](int, int, int, int sum, int bu, int bv) {
    if (std::abs(bu - mu) <= 1 && std::abs(bv - mv) <= 1) ++by_sum[static_cast<std::size_t>(sum / 8)];
  });
  g.sum_mode = 8 * static_cast<int>(std::max_element(by_sum.begin(), by_sum.end()) - by_sum.begin()) + 4;
  g.ok = true;
  return g;
}

// One row of candidates: matched pixels of R+G+B >= min_sum whose chroma is farther than tol (L1) from the
// ground's (u, v): |(R-G) - u s| + |(B-G) - v s| > tol s for s = R+G+B, all x16 in 16-bit lanes
// (u, v, tol as x32767 multipliers of 32 s, high halves: pmulhw), so that the compiler vectorizes it
// (see vec_clones.hpp). The sum of the two terms stays within 2 (255 + 765) 16 = 32640.
inline std::int16_t mulhs(std::int16_t a, std::int16_t b) { return static_cast<std::int16_t>((static_cast<std::int32_t>(a) * b) >> 16); }
// Also a candidate: R+G+B below dark32 / 32 (far darker than the ground even in shade: a black face has no
// trustworthy chroma).
GD_VEC_CLONES void chroma_row(const std::uint8_t* __restrict q, const std::uint8_t* __restrict flags, std::uint8_t* __restrict m, int w,
                              std::int16_t u_q, std::int16_t v_q, std::int16_t tol_q, std::int16_t min_sum32, std::int16_t dark32) {
  for (int c = 0; c < w; ++c) {
    const std::uint16_t R = q[3 * c], G = q[3 * c + 1], B = q[3 * c + 2];
    const auto s32 = static_cast<std::int16_t>((R + G + B) << 5);
    const auto du = static_cast<std::int16_t>(static_cast<std::int16_t>((R - G) * 16) - mulhs(u_q, s32));
    const auto dv = static_cast<std::int16_t>(static_cast<std::int16_t>((B - G) * 16) - mulhs(v_q, s32));
    const std::int16_t adu = du < 0 ? static_cast<std::int16_t>(-du) : du, adv = dv < 0 ? static_cast<std::int16_t>(-dv) : dv;
    const bool ok = ((s32 >= min_sum32) & (static_cast<std::int16_t>(adu + adv) > mulhs(tol_q, s32))) | (s32 < dark32);
    m[c] = static_cast<std::uint8_t>(ok);
  }
  // Apart: a byte operand among the 16-bit lanes keeps the loop above from vectorizing.
  for (int c = 0; c < w; ++c) m[c] &= flags[c] & GroundMatchLut::kMatched;
}

// The standing-outline cue: regions of a colour other than the ground's or far darker (opened, labelled into
// buf.mag) that rise from a bottom inside the corridor (not at its sides) to the top of Mirror A's view,
// whose sides keep their bearing from the bottom up to there (a vertical edge has one bearing at every
// height; the side of a flat thing at a lateral offset y is seen at atan(y/x), turning with distance).
// A side whose top lies on the corridor's edge is the corridor's, not the region's, and is not judged;
// one side must be free. Marks them 1 in buf.labels and returns their pixels; sums their colour into
// sr, sg, sb (pixels not already seeds).
constexpr int kMaxStanding = 16;
// An inclusive pixel box in window coordinates that the passes over labels visit instead of the window.
struct Box {
  int c0 = 1 << 30, r0 = 1 << 30, c1 = -1, r1 = -1;
  void add(int c, int r) { c0 = std::min(c0, c), c1 = std::max(c1, c), r0 = std::min(r0, r), r1 = std::max(r1, r); }
  void add(const Box& b) {
    if (b.c1 >= 0) add(b.c0, b.r0), add(b.c1, b.r1);
  }
};
// The low form of the standing-outline cue, for a region that does not reach the top of Mirror A's view
// (a box lower than that view, its top edge's parallax band inside one of Mirror B's coarse pixels, so that
// the stereo difference misses it): a region is standing when one of its free sides keeps its bearing
// over the elevation that a thing standing at that side's foot would span over low_min_h_m of height, where
// a flat side at the same bearing and range would turn by at least low_min_flat_deg (a side parallel to the
// way: atan(y / R) shrinks with R), by at most low_max_share of that. A flat patch's sides turn; a flush
// circle's widen from its near point; a vertical edge, seen from one focus, has one bearing at every
// height. Only the outer side of a box beside the dog's axis is such an edge from its foot: the inner side
// begins with the bottom of the box's side face, a line on the ground.
struct LowSide {
  std::array<int, 48> psi;   // per elevation bin above the region's lowest pixel: the extreme bearing
  std::array<int, 48> at;    // ... and its pixel (ray index), -1 where the region has none
};
constexpr int kLowBins = 48, kLowBinQ = 25;  // bins of 1/4 deg of elevation
template <class Cand>
bool low_standing(const VehicleRayTable& rays, const GroundMatchLut& lut, const ObstacleParams& p, const PerceptionBuffers& buf, const Cand* cand,
                  int n, const std::int8_t* slot, const Eigen::Vector2d* low, const bool* low_ok, const Box& bb, bool* take) {
  const GroundRect& gr = lut.rect();
  const PixelWindow& w = lut.window();
  const int stride = PerceptionBuffers::kStride;
  std::array<std::int8_t, kMaxStanding> low_slot;  // candidate -> its index among the low ones, -1 none
  low_slot.fill(-1);
  constexpr int kMaxLow = 8;
  std::array<int, kMaxLow> which{};
  int m = 0;
  for (int j = 0; j < n && m < kMaxLow; ++j) {
    const Cand& k = cand[j];
    const Eigen::Vector2d& q = low[j];
    // Its foot in view: a region cut by the corridor's near edge (a box beside the dog as it comes
    // back from a detour) has there the bearing of its far top corner, not a foot, and its extent
    // would come out toward the dog (default variant 1004 so stopped beside its box for good).
    if (take[j] || k.top >= 3 || !low_ok[j] || q.x() < gr.near_m + 0.05 || q.x() > gr.far_m || std::abs(q.y()) > gr.half_width_m - 0.05) continue;
    low_slot[static_cast<std::size_t>(j)] = static_cast<std::int8_t>(m);
    which[static_cast<std::size_t>(m++)] = j;
  }
  if (m == 0) return false;
  std::array<LowSide, kMaxLow> lo, hi;  // the right (smallest bearing) and left sides
  for (int t = 0; t < m; ++t) {
    lo[static_cast<std::size_t>(t)].psi.fill(1 << 30), lo[static_cast<std::size_t>(t)].at.fill(-1);
    hi[static_cast<std::size_t>(t)].psi.fill(-(1 << 30)), hi[static_cast<std::size_t>(t)].at.fill(-1);
  }
  for (int r = bb.r0; r <= bb.r1; ++r)
    for (int c = bb.c0; c <= bb.c1; ++c) {
      const int l = buf.mag[static_cast<std::size_t>(r) * stride + c];
      if (!l || slot[l] < 0) continue;
      const int t = low_slot[static_cast<std::size_t>(slot[l])];
      if (t < 0) continue;
      const int i = rays.index(w.col0 + c, w.row0 + r);
      const int bin = (rays.eps_q[i] - cand[which[static_cast<std::size_t>(t)]].low_eps) / kLowBinQ;
      if (bin < 0 || bin >= kLowBins) continue;
      const int psi = rays.psi_q[i];
      LowSide& a = lo[static_cast<std::size_t>(t)];
      LowSide& b = hi[static_cast<std::size_t>(t)];
      if (psi < a.psi[static_cast<std::size_t>(bin)]) a.psi[static_cast<std::size_t>(bin)] = psi, a.at[static_cast<std::size_t>(bin)] = i;
      if (psi > b.psi[static_cast<std::size_t>(bin)]) b.psi[static_cast<std::size_t>(bin)] = psi, b.at[static_cast<std::size_t>(bin)] = i;
    }
  const double f_z = rays.focus_v[static_cast<int>(Mirror::a)].z();
  // A side pixel is free when the region ends there by its colour: no pixel within 3 px lies outside
  // the window or the ground table's matches (the corridor's edges, Mirror B's rim, the window's own
  // border, which a region's side would follow).
  const auto free_at = [&](int i) {
    const int c = i % rays.width_px - w.col0, r = i / rays.width_px - w.row0;
    if (c < 3 || r < 3 || c + 3 >= w.width() || r + 3 >= w.height()) return false;
    for (int dr = -3; dr <= 3; ++dr) {
      const std::uint8_t* f = lut.flags_row(r + dr);
      for (int dc = -3; dc <= 3; ++dc)
        if (!(f[c + dc] & GroundMatchLut::kMatched)) return false;
    }
    return true;
  };
  // Whether a side holds a vertical run (see above): fitted by a line over the span, whose turn and
  // largest residual (a flush circle's widest point is as straight, but over a short span only) stay
  // within the share of a flat side's turn.
  const auto vertical = [&](const LowSide& s, int low_eps) {
    std::array<bool, kLowBins> ok{};
    for (int k = 0; k < kLowBins; ++k) ok[static_cast<std::size_t>(k)] = s.at[static_cast<std::size_t>(k)] >= 0 && free_at(s.at[static_cast<std::size_t>(k)]);
    for (int k0 = 0; k0 < kLowBins; ++k0) {
      if (!ok[static_cast<std::size_t>(k0)]) continue;
      const double eps_s = (low_eps + (k0 + 0.5) * kLowBinQ) * kRayUnitRad;
      if (eps_s > -0.02) break;
      const double range_s = f_z / std::tan(-eps_s);
      if (f_z <= p.standing_low_min_h_m) return false;
      const double eps_e = -std::atan((f_z - p.standing_low_min_h_m) / range_s);
      const int span = static_cast<int>(std::ceil((eps_e - eps_s) / (kLowBinQ * kRayUnitRad)));
      if (span < 3 || k0 + span >= kLowBins) break;
      double sn = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (int k = k0; k <= k0 + span; ++k) {
        if (!ok[static_cast<std::size_t>(k)]) continue;
        const double x = k - k0, y = s.psi[static_cast<std::size_t>(k)];
        sn += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
      }
      if (sn < 0.75 * (span + 1)) continue;
      const double d = sn * sxx - sx * sx;
      if (d <= 0) continue;
      const double slope = (sn * sxy - sx * sy) / d, psi0 = (sy - slope * sx) / sn;  // psi_q per bin, psi_q at k0
      const double turned_q = slope * span;
      const double psi0_rad = psi0 * kRayUnitRad, y_m = range_s * std::tan(psi0_rad);
      const double range_e = range_s * f_z / (f_z - p.standing_low_min_h_m);
      const double flat_q = (std::atan2(y_m, range_e) - psi0_rad) / kRayUnitRad;
      const double tol_q = p.standing_low_max_share * std::abs(flat_q);
      if (std::abs(flat_q) < 100 * p.standing_low_min_flat_deg || std::abs(turned_q) > tol_q) continue;
      double worst = 0;
      for (int k = k0; k <= k0 + span; ++k)
        if (ok[static_cast<std::size_t>(k)]) worst = std::max(worst, std::abs(s.psi[static_cast<std::size_t>(k)] - (psi0 + slope * (k - k0))));
      if (worst <= p.standing_low_max_residual_share * std::abs(flat_q)) return true;
    }
    return false;
  };
  bool any = false;
  for (int t = 0; t < m; ++t) {
    const int j = which[static_cast<std::size_t>(t)];
    if (vertical(lo[static_cast<std::size_t>(t)], cand[j].low_eps) || vertical(hi[static_cast<std::size_t>(t)], cand[j].low_eps)) take[j] = any = true;
  }
  return any;
}

int standing_regions(const RgbView& img, const VehicleRayTable& rays, const GroundMatchLut& lut, const ObstacleParams& p, PerceptionBuffers& buf,
                     long& sr, long& sg, long& sb, Box& marked) {
  const PixelWindow& w = lut.window();
  const int ww = w.width(), wh = w.height(), stride = PerceptionBuffers::kStride;
  const Chroma g = ground_chroma(img, w, lut, p.chroma_min_sum);
  if (!g.ok) return 0;
  const auto q15 = [](double x) { return static_cast<std::int16_t>(std::lround(std::clamp(x, -1.0, 1.0) * 32767)); };
  const int dark_sum = static_cast<int>(std::lround(std::clamp(p.dark_ratio * g.sum_mode, 0.0, 765.0)));
  for (int r = 0; r < wh; ++r)
    chroma_row(img.at(w.col0, w.row0 + r), lut.flags_row(r), buf.mask.data() + static_cast<std::size_t>(r) * stride, ww, q15(g.u), q15(g.v),
               q15(p.chroma_tol), static_cast<std::int16_t>(32 * std::min(p.chroma_min_sum, 765)),
               static_cast<std::int16_t>(32 * dark_sum));
  open3x3(buf.mask, buf.tmp1, buf.tmp2, ww, wh, stride);
  // Things of different colours that touch in the image (a bin against the red curb in the corridor's
  // far wedge) are separate regions: a candidate pixel whose chroma differs by more than chroma_cut
  // from a candidate neighbour already passed (left, up-left, up, up-right) is cleared, a 1-px cut that
  // the 8-connected labelling does not cross. In integers: |(R-G)_p s_q - (R-G)_q s_p| + ... > cut s_p s_q.
  if (p.chroma_cut > 0) {
    const std::int64_t cut_q = std::lround(p.chroma_cut * 1024);
    for (int r = wh - 1; r >= 0; --r) {  // bottom-up so that the rows above still hold their candidates
      const std::uint8_t* q = img.at(w.col0, w.row0 + r);
      const std::uint8_t* qu = r > 0 ? img.at(w.col0, w.row0 + r - 1) : nullptr;
      std::uint8_t* m = buf.mask.data() + static_cast<std::size_t>(r) * stride;
      const std::uint8_t* mu = r > 0 ? m - stride : nullptr;
      for (int c = ww - 1; c >= 0; --c) {
        if (!m[c]) continue;
        const int R = q[3 * c], G = q[3 * c + 1], B = q[3 * c + 2], sp = R + G + B;
        const auto differs = [&](const std::uint8_t* n) {
          const int sn = n[0] + n[1] + n[2];
          // A pixel too dark for any chroma (a black face in shade) joins a dark neighbour, not a lit one;
          // between dark ones (a black face in the sun, a red curb's shaded face) the chroma is noisier and
          // the cut twice as wide.
          const bool noise_p = sp < p.chroma_min_sum, noise_n = sn < p.chroma_min_sum;
          if (noise_p || noise_n) return (noise_p ? sn : sp) >= dark_sum;
          const std::int64_t scale = sp < dark_sum || sn < dark_sum ? 2 : 1;
          const std::int64_t d = std::abs(static_cast<std::int64_t>(R - G) * sn - static_cast<std::int64_t>(n[0] - n[1]) * sp) +
                                 std::abs(static_cast<std::int64_t>(B - G) * sn - static_cast<std::int64_t>(n[2] - n[1]) * sp);
          return d * 1024 > scale * cut_q * sp * sn;
        };
        bool cut = c > 0 && m[c - 1] && differs(q + 3 * (c - 1));
        if (!cut && mu) {
          for (int dc = -1; dc <= 1 && !cut; ++dc)
            if (c + dc >= 0 && c + dc < ww && mu[c + dc]) cut = differs(qu + 3 * (c + dc));
        }
        if (cut) m[c] = 0;
      }
    }
  }
  ComponentLabeler& lab = buf.labeler;
  if (lab.label(buf.mask, ww, wh, stride, buf.mag) != ComponentLabeler::Status::ok) return 0;
  struct Cand {
    int label = 0, top = 0, low_i = -1, low_eps = 1 << 30;
    int top_lo = 1 << 30, top_hi = -(1 << 30);  // bearings (hundredths of a degree) at the top of the view
    bool top_lo_edge = false, top_hi_edge = false;  // the top's extreme pixel on the corridor's side
  };
  std::array<Cand, kMaxStanding> cand{};
  std::array<std::int8_t, ComponentLabeler::kMaxComponents + 1> slot;
  slot.fill(-1);
  int n = 0;
  // The candidates' bounding box: the passes below visit only it.
  int bc0 = ww, br0 = wh, bc1 = -1, br1 = -1;
  for (int l = 1; l <= lab.count() && n < kMaxStanding; ++l) {
    const ComponentStats& st = lab.stats(l);
    if (st.area < p.standing_min_area) continue;
    slot[static_cast<std::size_t>(l)] = static_cast<std::int8_t>(n);
    cand[static_cast<std::size_t>(n++)].label = l;
    bc0 = std::min(bc0, st.col0), bc1 = std::max(bc1, st.col1), br0 = std::min(br0, st.row0), br1 = std::max(br1, st.row1);
  }
  if (n == 0) return 0;
  const GroundRect& gr = lut.rect();
  const auto on_side = [&](int i) {
    Eigen::Vector2d q;
    if (!rays.ground_point(i, q)) return true;
    const double half = q.x() <= gr.far_m ? gr.half_width_m : gr.half_width_m * q.x() / gr.far_m;
    return std::abs(q.y()) > half - 0.03;
  };
  for (int r = br0; r <= br1; ++r)
    for (int c = bc0; c <= bc1; ++c) {
      const int l = buf.mag[static_cast<std::size_t>(r) * stride + c];
      if (!l || slot[static_cast<std::size_t>(l)] < 0) continue;
      Cand& k = cand[static_cast<std::size_t>(slot[static_cast<std::size_t>(l)])];
      const int i = rays.index(w.col0 + c, w.row0 + r);
      const int psi = rays.psi_q[i];
      if (lut.flags_row(r)[c] & GroundMatchLut::kTopEdge) {
        ++k.top;
        if (psi < k.top_lo) { k.top_lo = psi; k.top_lo_edge = on_side(i); }
        if (psi > k.top_hi) { k.top_hi = psi; k.top_hi_edge = on_side(i); }
      }
      if (rays.eps_q[i] < k.low_eps) { k.low_eps = rays.eps_q[i]; k.low_i = i; }
    }
  // Each side's bearing along the bottom (where the face meets the ground: the part of the region whose
  // rays meet the ground within 0.3 m beyond its lowest point), to compare with the same side at the top.
  // Along Mirror A's ray the ground range from its focus is f_z / tan(-eps): the band is an elevation limit.
  std::array<Eigen::Vector2d, kMaxStanding> low{};
  std::array<bool, kMaxStanding> low_ok{};
  std::array<int, kMaxStanding> bot_lo, bot_hi, band_eps;
  bot_lo.fill(1 << 30);
  bot_hi.fill(-(1 << 30));
  const double f_z = rays.focus_v[static_cast<int>(Mirror::a)].z();
  for (int j = 0; j < n; ++j) {
    const std::size_t sj = static_cast<std::size_t>(j);
    const Cand& k = cand[sj];
    low_ok[sj] = k.low_i >= 0 && rays.ground_point(k.low_i, low[sj]);
    if (!low_ok[sj]) continue;
    const double range_m = f_z / std::tan(-rays.eps_rad(k.low_i));
    band_eps[sj] = static_cast<int>(std::floor(-std::atan(f_z / (range_m + 0.3)) / kRayUnitRad));
  }
  for (int r = br0; r <= br1; ++r)
    for (int c = bc0; c <= bc1; ++c) {
      const int l = buf.mag[static_cast<std::size_t>(r) * stride + c];
      if (!l || slot[static_cast<std::size_t>(l)] < 0) continue;
      const std::size_t j = static_cast<std::size_t>(slot[static_cast<std::size_t>(l)]);
      if (!low_ok[j] || cand[j].top < 3) continue;
      const int i = rays.index(w.col0 + c, w.row0 + r);
      if (rays.eps_q[i] > band_eps[j]) continue;
      bot_lo[j] = std::min(bot_lo[j], static_cast<int>(rays.psi_q[i]));
      bot_hi[j] = std::max(bot_hi[j], static_cast<int>(rays.psi_q[i]));
    }
  std::array<bool, kMaxStanding> take{};
  bool any = false;
  const int tol = static_cast<int>(100 * p.standing_side_tol_deg);
  for (int j = 0; j < n; ++j) {
    const std::size_t sj = static_cast<std::size_t>(j);
    const Cand& k = cand[sj];
    const Eigen::Vector2d& lo_v = low[sj];
    if (k.top < 3 || !low_ok[sj] || lo_v.x() < gr.near_m || lo_v.x() > gr.far_m || std::abs(lo_v.y()) > gr.half_width_m - 0.05) continue;
    if (k.top_hi - k.top_lo < 100 * p.standing_min_width_deg) continue;
    // A side cut by the corridor's edge says nothing; every other side must keep its bearing from the
    // bottom to the top, and one must be free.
    const bool lo_free = !k.top_lo_edge, hi_free = !k.top_hi_edge;
    const bool lo_vertical = std::abs(k.top_lo - bot_lo[sj]) <= tol, hi_vertical = std::abs(k.top_hi - bot_hi[sj]) <= tol;
    if (!(lo_free || hi_free) || (lo_free && !lo_vertical) || (hi_free && !hi_vertical)) continue;
    take[sj] = any = true;
  }
  if (p.standing_low) any |= low_standing(rays, lut, p, buf, cand.data(), n, slot.data(), low.data(), low_ok.data(), Box{bc0, br0, bc1, br1}, take.data());
  if (!any) return 0;
  int area = 0;
  for (int r = br0; r <= br1; ++r) {
    const std::uint8_t* q = img.at(w.col0, w.row0 + r);
    for (int c = bc0; c <= bc1; ++c) {
      const std::size_t j = static_cast<std::size_t>(r) * stride + c;
      const int l = buf.mag[j];
      if (!l || slot[static_cast<std::size_t>(l)] < 0 || !take[static_cast<std::size_t>(slot[static_cast<std::size_t>(l)])]) continue;
      if (!buf.labels[j]) {
        sr += q[3 * c];
        sg += q[3 * c + 1];
        sb += q[3 * c + 2];
      }
      buf.labels[j] = 1;
      marked.add(c, r);
      ++area;
    }
  }
  return area;
}

// The min and max over three rows (r, r + stride, r + 2 * stride) of the 3-wide row ranges: A's 3x3 range.
void col3_range(const std::uint8_t* __restrict lo, const std::uint8_t* __restrict hi, int stride, std::uint8_t* __restrict out_lo,
                std::uint8_t* __restrict out_hi, int w) {
  for (int c = 0; c < w; ++c) {
    out_lo[c] = std::min(std::min(lo[c], lo[c + stride]), lo[c + 2 * stride]);
    out_hi[c] = std::max(std::max(hi[c], hi[c + stride]), hi[c + 2 * stride]);
  }
}
// One row of the stereo difference: 1 where A's 3x3 range and B's 4x4 range at the match are apart by
// more than the threshold of the brighter. Branch-free (unmatched pixels read B's first pixel, then are
// masked out).
void stereo_row(const std::uint8_t* __restrict a_lo, const std::uint8_t* __restrict a_hi, const std::int32_t* __restrict b_off,
                const std::uint8_t* __restrict flags, const std::uint8_t* __restrict b_lo4, const std::uint8_t* __restrict b_hi4,
                const std::uint8_t* __restrict thr_of, std::uint8_t* __restrict m, int w) {
  for (int c = 0; c < w; ++c) {
    const int b_lo = b_lo4[b_off[c]], b_hi = b_hi4[b_off[c]], lo = a_lo[c], hi = a_hi[c];
    const int d = std::max({0, lo - b_hi, b_lo - hi});
    m[c] = static_cast<std::uint8_t>((flags[c] & GroundMatchLut::kMatched) & (d > thr_of[std::max(hi, b_hi)]));
  }
}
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
  // Mirror B's part: intensity, then the min and max of each 4x4 neighbourhood (the bilinear support of
  // a match and one pixel around it), once per frame instead of once per matching pixel.
  const PixelWindow& wb = lut.window_b();
  if (wb.width() < 4 || wb.height() < 4 || wb.width() > kWinMaxWidth || wb.height() > kWinMaxHeight) {
    res.status = DetectionStatus::fail(Reason::not_in_window);
    return res;
  }
  intensity(img, wb, buf.sat, stride);
  const int bw = wb.width(), bh = wb.height();
  // Separably: 4-wide row minima and maxima (row_min/row_max are free until A's pass below), then four
  // rows of those; straight loops over bytes that the compiler vectorizes.
  for (int r = 0; r < bh; ++r) {
    const std::uint8_t* q = buf.sat.data() + static_cast<std::size_t>(r) * stride;
    std::uint8_t* lo = buf.row_min.data() + static_cast<std::size_t>(r) * stride;
    std::uint8_t* hi = buf.row_max.data() + static_cast<std::size_t>(r) * stride;
    for (int c = 0; c + 3 < bw; ++c) {
      lo[c] = std::min(std::min(q[c], q[c + 1]), std::min(q[c + 2], q[c + 3]));
      hi[c] = std::max(std::max(q[c], q[c + 1]), std::max(q[c + 2], q[c + 3]));
    }
  }
  for (int r = 0; r + 3 < bh; ++r) {
    const std::size_t o = static_cast<std::size_t>(r) * stride;
    const std::uint8_t* l0 = buf.row_min.data() + o;
    const std::uint8_t* h0 = buf.row_max.data() + o;
    std::uint8_t* lo = buf.tmp1.data() + o;
    std::uint8_t* hi = buf.tmp2.data() + o;
    for (int c = 0; c + 3 < bw; ++c) {
      lo[c] = std::min(std::min(l0[c], l0[c + stride]), std::min(l0[c + 2 * stride], l0[c + 3 * stride]));
      hi[c] = std::max(std::max(h0[c], h0[c + stride]), std::max(h0[c + 2 * stride], h0[c + 3 * stride]));
    }
  }
  // Mirror A's 3x3 ranges, separably: 3-wide row minima and maxima first (straight loops the compiler
  // vectorizes), then three rows of those per pixel.
  for (int r = 0; r < wh; ++r) {
    const std::uint8_t* g = buf.gray.data() + static_cast<std::size_t>(r) * stride;
    std::uint8_t* lo = buf.row_min.data() + static_cast<std::size_t>(r) * stride;
    std::uint8_t* hi = buf.row_max.data() + static_cast<std::size_t>(r) * stride;
    lo[0] = hi[0] = g[0];
    lo[ww - 1] = hi[ww - 1] = g[ww - 1];
    for (int c = 1; c + 1 < ww; ++c) {
      lo[c] = std::min(g[c - 1], std::min(g[c], g[c + 1]));
      hi[c] = std::max(g[c - 1], std::max(g[c], g[c + 1]));
    }
  }
  // The threshold by the brighter intensity, once per frame instead of a float multiply per pixel.
  std::array<std::uint8_t, 256> thr_of;
  for (int v = 0; v < 256; ++v)
    thr_of[static_cast<std::size_t>(v)] = static_cast<std::uint8_t>(std::clamp(std::max(p.diff_min, static_cast<int>(p.diff_rel * static_cast<float>(v))), 0, 255));
  for (int r = 0; r < wh; ++r) {
    std::uint8_t* m = buf.mask.data() + static_cast<std::size_t>(r) * stride;
    if (r == 0 || r + 1 == wh) {
      for (int c = 0; c < ww; ++c) m[c] = 0;
      continue;
    }
    const std::size_t o = static_cast<std::size_t>(r - 1) * stride;
    std::array<std::uint8_t, kWinMaxWidth> a_lo, a_hi;
    col3_range(buf.row_min.data() + o, buf.row_max.data() + o, stride, a_lo.data(), a_hi.data(), ww);
    // Sampling-insensitive difference (in the manner of Birchfield and Tomasi): the ranges of A's 3x3
    // and of B's 4x4 around the match must not overlap. A thin shadow or seam that B's coarser pixels
    // blur keeps overlapping ranges; an obstacle against the ground does not.
    stereo_row(a_lo.data(), a_hi.data(), lut.b_offset_row(r), lut.flags_row(r), buf.tmp1.data(), buf.tmp2.data(), thr_of.data(), m, ww);
    m[0] = m[ww - 1] = 0;
  }
  // No opening before the labelling: a box's top edge, the only place where the two mirrors see its
  // uniform face differently, is a thin band that a 3x3 opening erases (session 16,
  // `eval perception --only obstacle`, seeds 1, 2, 3: 74.5 / 77.5 / 74.5 % -> 81 / 82 / 77.5 % found,
  // 0 false alarms before and after; the components' area limit alone removes the specks). The
  // standing-outline cue still opens its own mask.
  if (buf.labeler.label(buf.mask, ww, wh, stride, buf.labels) != ComponentLabeler::Status::ok) { res.status = DetectionStatus::fail(Reason::capacity); return res; }
  // Seeds: every component big enough; the obstacle's hue and saturation are those of the seeds' mean
  // colour (integer sums here, one conversion after).
  // From here on the passes over labels visit only the box of what is labelled: all components' box
  // (the small ones are cleared), then the seeds', the standing regions' and the hue growth's.
  Box all, box;
  for (int l = 1; l <= buf.labeler.count(); ++l) {
    const ComponentStats& st = buf.labeler.stats(l);
    all.add(st.col0, st.row0), all.add(st.col1, st.row1);
    if (st.area >= p.min_area) box.add(st.col0, st.row0), box.add(st.col1, st.row1);
  }
  SeedSums seed;
  for (int r = std::max(all.r0, 0); r <= all.r1; ++r) {
    std::uint16_t* l = buf.labels.data() + static_cast<std::size_t>(r) * stride;
    const std::uint8_t* q = img.at(w.col0, w.row0 + r);
    for (int c = all.c0; c <= all.c1; ++c) {
      if (!l[c]) continue;
      if (buf.labeler.stats(l[c]).area < p.min_area) { l[c] = 0; continue; }
      l[c] = 1;
      seed.add(q + 3 * c, buf.gray[static_cast<std::size_t>(r) * stride + c], rays.psi_q[rays.index(w.col0 + c, w.row0 + r)], c, r);
    }
  }
  // The parallax cue's seeds join the stereo difference's (a low thing's top edge).
  if (p.parallax_cue && parallax_seeds(img, rays, lut, p, buf, seed) > 0) box.add(seed.c0, seed.r0), box.add(seed.c1, seed.r1);
  const int seeds = seed.n;
  res.seed_area = seeds;
  long sr = seed.r, sg = seed.g, sb = seed.b;
  const long seed_r = sr, seed_g = sg, seed_b = sb;
  if (p.standing_cue) res.standing_area = standing_regions(img, rays, lut, p, buf, sr, sg, sb, box);
  if (p.edge_cue) {
    SeedSums face;
    res.edge_area = vertical_edge_regions(img, rays, lut, p, buf, PixelWindow{box.c0, box.r0, box.c1 + 1, box.r1 + 1}, face);
    if (res.edge_area > 0) sr += face.r, sg += face.g, sb += face.b, box.add(face.c0, face.r0), box.add(face.c1, face.r1);
  }
  if (seeds == 0 && res.standing_area == 0 && res.edge_area == 0) { res.status = DetectionStatus::fail(Reason::too_few_points); return res; }
  {
    // The obstacle's colour from the stereo seeds where there are any (they are on the obstacle by
    // geometry), else from the standing regions and faces.
    const long n = seeds ? seeds : res.standing_area + res.edge_area;
    const long r0 = seeds ? seed_r : sr, g0 = seeds ? seed_g : sg, b0 = seeds ? seed_b : sb;
    double h = 0, sat = 0, in = 0;
    rgb_to_hsi(static_cast<int>(r0 / n), static_cast<int>(g0 / n), static_cast<int>(b0 / n), h, sat, in);
    res.hue_deg = h;
    res.sat = sat;
  }
  // Hue growth from the seeds through 4-connected pixels of the obstacle's colour.
  int area = 0;
  for (int r = std::max(box.r0, 0); r <= box.r1; ++r)
    for (int c = box.c0; c <= box.c1; ++c) area += buf.labels[static_cast<std::size_t>(r) * stride + c] != 0;
  bool grow = false;
  if (res.sat >= p.min_growth_s) {
    grow = true;
    HueSatRange hr;
    hr.any_hue = false;
    hr.h_min_deg = static_cast<float>(std::fmod(res.hue_deg - p.hue_tol_deg + 360, 360));
    hr.h_max_deg = static_cast<float>(std::fmod(res.hue_deg + p.hue_tol_deg + 360, 360));
    hr.s_min = static_cast<float>(0.5 * res.sat);
    hr.s_max = 1.0f;
    const HueSatTest test(hr);
    hue_sat_threshold(img, w, test, buf.tmp1, stride);
  } else if (seeds > 0 && p.gray_growth_tol > 0 && res.edge_area == 0) {
    // Gray, no hue to grow by: the stereo seeds lie on the upper part of the face (its top edge), whose
    // rays meet the ground far behind it, so the bottom would be placed there. Grown down the face by
    // brightness within the seeds' bearings (a face keeps its bearings from top to bottom), the bottom
    // is the face's; where the ground is as bright the growth runs on toward the dog and puts the
    // obstacle nearer than it is. Growth only adds pixels, so the nearest point never moves farther.
    grow = true;
    const int i_s = static_cast<int>(seed.intensity / seeds);
    const int tol_i = std::max(p.diff_min, static_cast<int>(std::lround(p.gray_growth_tol * i_s)));
    const int margin = static_cast<int>(100 * p.gray_growth_margin_deg);
    for (int r = 0; r < wh; ++r) {
      const std::uint8_t* g = buf.gray.data() + static_cast<std::size_t>(r) * stride;
      const std::uint8_t* f = lut.flags_row(r);
      std::uint8_t* m = buf.tmp1.data() + static_cast<std::size_t>(r) * stride;
      for (int c = 0; c < ww; ++c) {
        const int psi = rays.psi_q[rays.index(w.col0 + c, w.row0 + r)];
        m[c] = static_cast<std::uint8_t>((f[c] & GroundMatchLut::kMatched) && std::abs(g[c] - i_s) <= tol_i && psi >= seed.psi_lo - margin &&
                                         psi <= seed.psi_hi + margin);
      }
    }
  }
  // The curb's pixels stay out of the hue growth (ObstacleParams::curb_colour), its saturation down to
  // half the learned lower bound (the curb detector tries bounds that far down in other light).
  HueSatRange curb = p.curb_colour;
  curb.s_min *= 0.5f;
  curb.s_max = 1.0f;
  const HueSatTest curb_test(curb);
  bool keep_off_curb = false;
  if (grow && res.sat >= p.min_growth_s && !p.curb_colour.any_hue) {
    const auto in_hue = [&](double h) {
      return curb.h_min_deg <= curb.h_max_deg ? h >= curb.h_min_deg && h <= curb.h_max_deg : h >= curb.h_min_deg || h <= curb.h_max_deg;
    };
    keep_off_curb = !(in_hue(res.hue_deg) && res.sat >= curb.s_min);
  }
  // The obstacle has the curb's colour (a red hydrant by a red curb): its colour cannot keep the growth
  // off the curb. A face found with its sides already spans the obstacle's bearings, so it grows only
  // within them (default variant 1015: turned toward the curb, the hydrant's face grew along the curb to
  // where that enters the corridor, 1.5 m nearer, and the dog stepped around it). Stereo seeds lie on a
  // top edge that may cover part of the width: those grow as before.
  bool bound_bearings = false;
  int psi_lo = 1 << 30, psi_hi = -(1 << 30);
  if (grow && res.sat >= p.min_growth_s && !p.curb_colour.any_hue && !keep_off_curb && seeds == 0) {
    for (int r = std::max(box.r0, 0); r <= box.r1; ++r)
      for (int c = box.c0; c <= box.c1; ++c) {
        if (!buf.labels[static_cast<std::size_t>(r) * stride + c]) continue;
        const int psi = rays.psi_q[rays.index(w.col0 + c, w.row0 + r)];
        psi_lo = std::min(psi_lo, psi), psi_hi = std::max(psi_hi, psi);
      }
    const int margin = static_cast<int>(std::lround(100 * p.curb_coloured_margin_deg));
    psi_lo -= margin, psi_hi += margin;
    bound_bearings = psi_lo <= psi_hi;
  }
  if (grow) {
    std::size_t top = 0;
    for (int r = std::max(box.r0, 0); r <= box.r1; ++r)
      for (int c = box.c0; c <= box.c1; ++c)
        if (buf.labels[static_cast<std::size_t>(r) * stride + c]) buf.stack[top++] = static_cast<std::uint32_t>(r * stride + c);
    while (top > 0) {
      const std::uint32_t k = buf.stack[--top];
      const int r = static_cast<int>(k) / stride, c = static_cast<int>(k) % stride;
      const int nb[4][2] = {{r - 1, c}, {r + 1, c}, {r, c - 1}, {r, c + 1}};
      for (const auto& n : nb) {
        if (n[0] < 0 || n[1] < 0 || n[0] >= wh || n[1] >= ww) continue;
        const std::size_t j = static_cast<std::size_t>(n[0]) * stride + n[1];
        if (buf.labels[j] || !buf.tmp1[j]) continue;
        if (keep_off_curb) {
          const std::uint8_t* q = img.at(w.col0 + n[1], w.row0 + n[0]);
          if (curb_test.hue_ok(q[0], q[1], q[2]) && curb_test.sat_ok(q[0], q[1], q[2])) continue;
        }
        if (bound_bearings) {
          const int psi = rays.psi_q[rays.index(w.col0 + n[1], w.row0 + n[0])];
          if (psi < psi_lo || psi > psi_hi) continue;
        }
        buf.labels[j] = 1;
        buf.stack[top++] = static_cast<std::uint32_t>(j);
        box.add(n[1], n[0]);
        ++area;
      }
    }
  }
  res.area = area;
  // Bottom boundary by radial scan (Alg 6.5): for each bearing bin the obstacle's lowest pixel (the
  // steepest ray down that still sees it). Over the bins: the nearest ground point, and the bottom points
  // farthest left and right, which say how far the obstacle reaches across the way (a detour needs its
  // edges, not only its nearest point).
  std::array<int, kBearingCells> bin_eps, bin_i;
  bin_eps.fill(1 << 30);
  bin_i.fill(-1);
  for (int r = std::max(box.r0, 0); r <= box.r1; ++r)
    for (int c = box.c0; c <= box.c1; ++c) {
      // Only pixels whose ray meets the ground in the corridor or its wedge (those the table matches):
      // the hue growth may reach the window's corners, nearer than the corridor's start.
      if (!buf.labels[static_cast<std::size_t>(r) * stride + c] || !(lut.flags_row(r)[c] & GroundMatchLut::kMatched)) continue;
      const int i = rays.index(w.col0 + c, w.row0 + r);
      if (rays.mirror[i] != static_cast<std::uint8_t>(Mirror::a)) continue;
      const int b = bearing_cell(rays.psi_q[i]);
      if (rays.eps_q[i] < bin_eps[static_cast<std::size_t>(b)]) {
        bin_eps[static_cast<std::size_t>(b)] = rays.eps_q[i];
        bin_i[static_cast<std::size_t>(b)] = i;
      }
    }
  const GroundRect& gr = lut.rect();
  int best_eps = 1 << 30, bins = 0;
  std::array<Eigen::Vector2d, kBearingCells> bottom;
  std::array<bool, kBearingCells> in_corridor{};
  for (std::size_t b = 0; b < bin_i.size(); ++b) {
    if (bin_i[b] < 0) continue;
    // The bottom must stand in the corridor itself (near..far, +-half width), not in its wedge beyond:
    // a bin whose lowest pixel meets the ground beyond it sees only the obstacle's upper part.
    Eigen::Vector2d& q = bottom[b];
    if (!rays.ground_point(bin_i[b], q) || q.x() < gr.near_m || q.x() > gr.far_m || std::abs(q.y()) > gr.half_width_m) continue;
    in_corridor[b] = true;
    if (bin_eps[b] < best_eps) {
      best_eps = bin_eps[b];
      res.nearest_v = q;
    }
    ++bins;
  }
  if (bins == 0) { res.status = DetectionStatus::fail(Reason::not_in_window); return res; }  // only beyond the corridor
  // The extent across the way from the bins' bottom points, each no farther than max_depth_m beyond the
  // nearest: a bin that sees only the thing's top face or upper corner has its lowest pixel on a ray that
  // meets the ground far behind it, and proportionally wider (stress variant 1018's box, 0.3 m wide, was
  // reported 0.5 m wider on one side and left no way around it). The bearing is right at any height, so
  // such a point is pulled in along it: of a thing no deeper than max_depth_m that bounds it from outside.
  const double reach_m = res.nearest_v.norm() + p.max_depth_m;
  bool first = true;
  for (std::size_t b = 0; b < bin_i.size(); ++b) {
    if (!in_corridor[b]) continue;
    Eigen::Vector2d q = bottom[b];
    if (q.norm() > reach_m) q *= reach_m / q.norm();
    if (first || q.y() > res.left_v.y()) res.left_v = q;
    if (first || q.y() < res.right_v.y()) res.right_v = q;
    first = false;
  }
  res.range_m = res.nearest_v.norm();
  if (res.range_m < p.min_range_m) { res.status = DetectionStatus::fail(Reason::geometry); return res; }
  res.status = DetectionStatus::success(static_cast<float>(
      std::clamp(std::max(seeds / (4.0 * p.min_area), (res.standing_area + res.edge_area) / (4.0 * p.standing_min_area)), 0.2, 1.0)));
  return res;
}

}  // namespace gd::vision
