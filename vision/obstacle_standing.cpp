// The obstacle detector's standing-outline cue and its low form (see obstacle_standing.hpp): the
// ground's chroma, the candidates of another colour or far darker, their sides.
#include "obstacle_standing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

#include "binary_ops.hpp"
#include "vec_clones.hpp"

namespace gd::vision {
namespace {
// The ground's chroma (R-G, B-G)/(R+G+B): the mode over the corridor, every other pixel, in bins of
// 1/16, refined by the mean over the mode's 3x3 bins. Chroma, not intensity: a shadow or a sunlit patch
// of the ground keeps it. ok is false when no colour holds a fifth of the corridor.
struct Chroma {
  double u = 0, v = 0;
  int sum_mode = 0;  // the most common R+G+B among the ground's chroma (the sunlit ground, mostly), bins of 8;
                     // the lit ground's when the mode is a black face's (ground_chroma)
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
Chroma ground_chroma(const RgbView& img, const PixelWindow& w, const GroundMatchLut& lut, int min_sum, double lit_share, double lit_ratio) {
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
  // A black face of the ground's (neutral) chroma that fills much of the window is that mode itself
  // (seed 5 frame 342 of `eval perception --only obstacle`: a black box 0.8 m tall 1.37 m ahead, the
  // mode at R+G+B 60 against the sunlit ground's 380, so nothing was darker than 0.15 of it). The lit
  // ground is the brightest peak with at least lit_share of the largest's count (counts over three
  // bins); it is taken when the mode is below lit_ratio of it, darker than any shadow (the ground's
  // shadows here are 0.25-0.35 of its sunlit brightness: a shadow's mode stays the ground's).
  std::array<std::uint32_t, kMaxSum / 8 + 1> smooth{};
  for (std::size_t k = 0; k < by_sum.size(); ++k)
    smooth[k] = by_sum[k] + (k > 0 ? by_sum[k - 1] : 0) + (k + 1 < by_sum.size() ? by_sum[k + 1] : 0);
  const std::uint32_t peak = *std::max_element(smooth.begin(), smooth.end());
  for (std::size_t k = smooth.size(); k-- > 0;) {
    if (static_cast<double>(smooth[k]) < lit_share * peak) continue;
    std::size_t j = k;
    while (j > 0 && smooth[j - 1] > smooth[j]) --j;  // up the slope to the peak at or below k
    const int lit = 8 * static_cast<int>(j) + 4;
    if (g.sum_mode < lit_ratio * lit) g.sum_mode = lit;
    break;
  }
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

constexpr int kMaxStanding = 16;
// The low form of the standing-outline cue, for a region that does not reach the top of Mirror A's view
// (a box lower than that view, its top edge's parallax band inside one of Mirror B's coarse pixels, so that
// the stereo difference misses it), or reaches it but not by its near edges (a box about as tall as the
// camera 1 m ahead: its top's near edge is on rays that meet the ground beyond the table's far end, so
// no stereo, and the view's top cuts its top face and far edges, whose bearings are not the near
// edges' at its foot; `eval perception --only obstacle` seed 7 frame 78 so missed a black box 0.66 m
// tall 1 m ahead, session 26): a region is standing when one of its free sides keeps its bearing
// over the elevation that a thing standing at that side's foot would span over standing_low_min_h_m of
// height, where a flat side at the same bearing and range would turn by at least standing_low_min_flat_deg
// (a side parallel to the way: atan(y / R) shrinks with R): a line fitted there turns by at most
// standing_low_max_share of that and strays from its points by at most standing_low_max_residual_share.
// A flat patch's sides turn; a flush circle's widen from its near point; a vertical edge, seen from one
// focus, has one bearing at every height. Only the outer side of a box beside the dog's axis is such an
// edge from its foot: the inner side begins with the bottom of the box's side face, a line on the ground.
constexpr int kLowBins = 48, kLowBinQ = 25;  // bins of 1/4 deg of elevation (12 deg)
struct LowSide {
  std::array<int, kLowBins> psi;  // per elevation bin above the region's lowest pixel: the extreme bearing
  std::array<int, kLowBins> at;   // ... and its pixel (ray index), -1 where the region has none
};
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
    const Eigen::Vector2d& q = low[j];
    // Its foot in view: a region cut by the corridor's near edge (a box beside the dog as it comes
    // back from a detour) has there the bearing of its far top corner, not a foot, and its extent
    // would come out toward the dog (default variant 1004 so stopped beside its box for good).
    if (take[j] || !low_ok[j] || q.x() < gr.near_m + 0.05 || q.x() > gr.far_m || std::abs(q.y()) > gr.half_width_m - 0.05) continue;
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
  // A side pixel is free when the region ends there by its colour against the ground: no pixel within
  // 3 px lies outside the window or the ground table's matches (the corridor's edges, Mirror B's rim,
  // the window's own border, which a region's side would follow), nor in another region. A thing in
  // front gives what it hides a side of its own outline: a painted stripe across the way behind a brown
  // box ended at the box's vertical edge and stood (default variant 1010's repeat, session 26).
  const auto free_at = [&](int i) {
    const int c = i % rays.width_px - w.col0, r = i / rays.width_px - w.row0;
    if (c < 3 || r < 3 || c + 3 >= w.width() || r + 3 >= w.height()) return false;
    const std::uint16_t own = buf.mag[static_cast<std::size_t>(r) * stride + c];
    for (int dr = -3; dr <= 3; ++dr) {
      const std::uint8_t* f = lut.flags_row(r + dr);
      const std::uint16_t* lab = buf.mag.data() + static_cast<std::size_t>(r + dr) * stride;
      for (int dc = -3; dc <= 3; ++dc)
        if (!(f[c + dc] & GroundMatchLut::kMatched) || (lab[c + dc] != 0 && lab[c + dc] != own)) return false;
    }
    return true;
  };
  // Whether a side holds a vertical run (see above): fitted by a line over the span, whose turn and
  // largest residual (a flush circle's widest point is as straight, but over a short span only) stay
  // within the share of a flat side's turn.
  const auto vertical = [&](const LowSide& s, int low_eps) {
    if (f_z <= p.standing_low_min_h_m) return false;
    std::array<bool, kLowBins> ok{};
    for (int k = 0; k < kLowBins; ++k) ok[static_cast<std::size_t>(k)] = s.at[static_cast<std::size_t>(k)] >= 0 && free_at(s.at[static_cast<std::size_t>(k)]);
    for (int k0 = 0; k0 < kLowBins; ++k0) {
      if (!ok[static_cast<std::size_t>(k0)]) continue;
      const double eps_s = (low_eps + (k0 + 0.5) * kLowBinQ) * kRayUnitRad;
      if (eps_s > -0.02) break;
      const double range_s = f_z / std::tan(-eps_s);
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
}  // namespace

int standing_regions(const RgbView& img, const VehicleRayTable& rays, const GroundMatchLut& lut, const ObstacleParams& p, PerceptionBuffers& buf,
                     long& sr, long& sg, long& sb, Box& marked, bool& mixed) {
  const PixelWindow& w = lut.window();
  const int ww = w.width(), wh = w.height(), stride = PerceptionBuffers::kStride;
  const Chroma g = ground_chroma(img, w, lut, p.chroma_min_sum, p.dark_lit_share, p.dark_lit_ratio);
  if (!g.ok) return 0;
  const auto q15 = [](double x) { return static_cast<std::int16_t>(std::lround(std::clamp(x, -1.0, 1.0) * 32767)); };
  const int dark_sum = static_cast<int>(std::lround(std::clamp(p.dark_ratio * g.sum_mode, 0.0, 765.0)));
  // Candidates are matched pixels only: each row's from its first matched pixel to its last.
  for (int r = 0; r < wh; ++r) {
    const GroundMatchLut::Span sp = lut.matched_span(r, 0, ww);
    const int c0 = sp.c0, c1 = sp.c1;
    std::uint8_t* m = buf.mask.data() + static_cast<std::size_t>(r) * stride;
    std::fill(m, m + c0, std::uint8_t{0});
    std::fill(m + c1, m + ww, std::uint8_t{0});
    chroma_row(img.at(w.col0 + c0, w.row0 + r), lut.flags_row(r) + c0, m + c0, c1 - c0, q15(g.u), q15(g.v), q15(p.chroma_tol),
               static_cast<std::int16_t>(32 * std::min(p.chroma_min_sum, 765)), static_cast<std::int16_t>(32 * dark_sum));
  }
  open3x3(buf.mask, buf.tmp1, buf.tmp2, ww, wh, stride);
  // Things of different colours that touch in the image (a bin against the red curb in the corridor's
  // far wedge) are separate regions: a candidate pixel whose chroma differs by more than chroma_cut
  // from a candidate neighbour already passed (left, up-left, up, up-right) is cleared, a 1-px cut that
  // the 8-connected labelling does not cross. In integers: |(R-G)_p s_q - (R-G)_q s_p| + ... > cut s_p s_q.
  if (p.chroma_cut > 0) {
    const ColourCut cc{p.chroma_min_sum, dark_sum, static_cast<int>(std::lround(p.chroma_cut_dark_ratio * 8)), std::lround(p.chroma_cut * 1024)};
    for (int r = wh - 1; r >= 0; --r) {  // bottom-up so that the rows above still hold their candidates
      const std::uint8_t* q = img.at(w.col0, w.row0 + r);
      const std::uint8_t* qu = r > 0 ? img.at(w.col0, w.row0 + r - 1) : nullptr;
      std::uint8_t* m = buf.mask.data() + static_cast<std::size_t>(r) * stride;
      const std::uint8_t* mu = r > 0 ? m - stride : nullptr;
      const GroundMatchLut::Span sp = lut.matched_span(r, 0, ww);  // the opening keeps the candidates inside it
      for (int c = sp.c1 - 1; c >= sp.c0; --c) {
        if (!m[c]) continue;
        const int R = q[3 * c], G = q[3 * c + 1], B = q[3 * c + 2], sum = R + G + B;
        const auto differs = [&](const std::uint8_t* n) { return cc.differs(R, G, B, sum, n); };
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
  std::array<std::array<long, 3>, kMaxStanding> own{};  // each region's colour sums, for `mixed`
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
      auto& o = own[static_cast<std::size_t>(slot[static_cast<std::size_t>(l)])];
      o[0] += q[3 * c], o[1] += q[3 * c + 1], o[2] += q[3 * c + 2];
      buf.labels[j] = 1;
      marked.add(c, r);
      ++area;
    }
  }
  // Regions of different colours (their mean chroma apart by more than the colour cut): their mean
  // colour is neither's.
  for (int a = 0; a < n && !mixed; ++a)
    for (int b = a + 1; b < n && !mixed; ++b) {
      const auto& x = own[static_cast<std::size_t>(a)];
      const auto& y = own[static_cast<std::size_t>(b)];
      if (!take[static_cast<std::size_t>(a)] || !take[static_cast<std::size_t>(b)]) continue;
      const double sx = static_cast<double>(x[0] + x[1] + x[2]), sy = static_cast<double>(y[0] + y[1] + y[2]);
      if (sx <= 0 || sy <= 0) continue;
      const double d = std::abs(static_cast<double>(x[0] - x[1]) / sx - static_cast<double>(y[0] - y[1]) / sy) +
                       std::abs(static_cast<double>(x[2] - x[1]) / sx - static_cast<double>(y[2] - y[1]) / sy);
      mixed = d > p.chroma_cut;
    }
  return area;
}

}  // namespace gd::vision
