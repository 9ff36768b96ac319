// Obstacle detection through the ground matching table.
#include "obstacle_detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "binary_ops.hpp"
#include "color_kernels.hpp"
#include "obstacle_edges.hpp"
#include "obstacle_parallax.hpp"
#include "obstacle_standing.hpp"
#include "obstacle_triangulate.hpp"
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
  static_assert(kWinMaxWidth <= std::numeric_limits<std::int16_t>::max(), "a span's columns fit its int16");
  for (int r = 0; r < kWinMaxHeight; ++r) {
    Span s;
    const std::uint8_t* f = flags_row(r);
    for (int c = 0; c < kWinMaxWidth; ++c)
      if (f[c] & kMatched) s.add(c);
    matched_span_[static_cast<std::size_t>(r)] = s;
  }
  build_parallax(rays);
  build_edge_cells(rays);
}

namespace {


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
                const std::uint8_t* __restrict flags, const std::uint16_t* __restrict b_rng4,
                const std::uint8_t* __restrict thr_of, std::uint8_t* __restrict m, int w) {
  for (int c = 0; c < w; ++c) {
    const int b_rng = b_rng4[b_off[c]], b_lo = b_rng & 0xFF, b_hi = b_rng >> 8, lo = a_lo[c], hi = a_hi[c];
    const int d = std::max({0, lo - b_hi, b_lo - hi});
    m[c] = static_cast<std::uint8_t>((flags[c] & GroundMatchLut::kMatched) & (d > thr_of[std::max(hi, b_hi)]));
  }
}
// Per bearing cell, the lowest ray (least elevation) of the pixels added and what the caller tags it
// with (an image or a window index): the bottom boundary's radial scan (Alg 6.5), for the obstacle's
// pixels and for its stereo seeds alone.
struct LowestByBearing {
  std::array<int, kBearingCells> eps, at;
  LowestByBearing() { eps.fill(1 << 30), at.fill(-1); }
  void add(int psi_q, int eps_q, int tag) {
    const auto b = static_cast<std::size_t>(bearing_cell(psi_q));
    if (eps_q < eps[b]) eps[b] = eps_q, at[b] = tag;
  }
};

// The stereo seeds' top edge triangulated (obstacle_triangulate.hpp) in each bearing cell that has
// seeds: where that stands nearer than the cell's bottom (the ground point of its lowest pixel), the
// bottom moves in along its bearing to it; with at least top_edge_min_bins such cells, the cells
// without one are kept within top_edge_tol_m beyond the farthest (one thing, seen by its top). Only
// ever nearer. True when a bottom moved.
bool place_by_top_edge(const RgbView& img, const VehicleRayTable& rays, const GroundMatchLut& lut, const ObstacleParams& p,
                       const std::array<int, kBearingCells>& seed_px, const std::array<int, kBearingCells>& bin_i,
                       std::array<Eigen::Vector2d, kBearingCells>& bottom, std::array<bool, kBearingCells>& has_bottom,
                       std::array<bool, kBearingCells>& moved_bin) {
  const PixelWindow& w = lut.window();
  const int stride = PerceptionBuffers::kStride;
  const Eigen::Vector3d& fa = rays.focus_v[static_cast<int>(Mirror::a)];
  std::array<float, kBearingCells> tri{};
  std::array<Eigen::Vector2d, kBearingCells> at;
  tri.fill(-1.0f);
  int n = 0;
  double d_max = 0;
  for (std::size_t b = 0; b < seed_px.size(); ++b) {
    if (seed_px[b] < 0) continue;
    const int c = seed_px[b] % stride, r = seed_px[b] / stride;
    const GroundMatchLut::Entry& e = lut.at(c, r);
    Eigen::Vector2d g;
    if (e.index < 0 || !rays.ground_point(rays.index(w.col0 + c, w.row0 + r), g)) continue;
    const double rho = std::hypot(g.x() - fa.x(), g.y() - fa.y());
    TriangulatedStep t;
    if (!triangulate_step(img, rays, w.col0 + c, w.row0 + r, e.index % rays.width_px, e.index / rays.width_px, p.top_edge_min_h_m, p.top_edge_max_h_m,
                          rho + 0.05, t))
      continue;
    tri[b] = static_cast<float>(t.range_m);
    at[b] = t.point_v.head<2>();
  }
  // An edge runs on across bearings: a cell's step counts with two more within top_edge_support_m of
  // its range in the cells within top_edge_support_cells (a weak step on the face paired with the
  // wrong one in B stands alone: 0.47 m nearer than the box's edge in the component test's sun).
  std::array<bool, kBearingCells> supported{};
  const int span = p.top_edge_support_cells;
  for (int b = 0; b < kBearingCells; ++b) {
    if (tri[static_cast<std::size_t>(b)] < 0) continue;
    int k = 0;
    for (int o = std::max(0, b - span); o <= std::min(kBearingCells - 1, b + span); ++o)
      k += o != b && tri[static_cast<std::size_t>(o)] >= 0 &&
           std::abs(tri[static_cast<std::size_t>(o)] - tri[static_cast<std::size_t>(b)]) <= p.top_edge_support_m;
    supported[static_cast<std::size_t>(b)] = k >= 2;
  }
  for (std::size_t b = 0; b < tri.size(); ++b) {
    if (!supported[b]) { tri[b] = -1.0f; continue; }
    d_max = std::max(d_max, static_cast<double>(tri[b]));
    ++n;
  }
  if (n < p.top_edge_min_bins) return false;
  bool moved = false;
  for (std::size_t b = 0; b < bin_i.size(); ++b) {
    if (!has_bottom[b]) continue;
    const double psi = rays.psi_rad(bin_i[b]);
    const double rho = std::hypot(bottom[b].x() - fa.x(), bottom[b].y() - fa.y());
    if (tri[b] >= 0) {
      // Where it was seen: its place, straight below the step.
      if (rho <= tri[b] + p.top_edge_min_move_m) continue;
      bottom[b] = at[b];
      moved_bin[b] = true;
    } else {
      // Elsewhere along its own bearing from F_a's foot, no farther than the farthest step and the tolerance.
      const double to = d_max + p.top_edge_tol_m;
      if (rho <= to) continue;
      bottom[b] = {fa.x() + to * std::cos(psi), fa.y() + to * std::sin(psi)};
    }
    moved = true;
  }
  return moved;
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
    // Packed lo | hi << 8 (in buf.gx, free until the parallax cue): one load per pixel in the pass below.
    std::uint16_t* rng = reinterpret_cast<std::uint16_t*>(buf.gx.data()) + o;
    for (int c = 0; c + 3 < bw; ++c) {
      const std::uint8_t lo = std::min(std::min(l0[c], l0[c + stride]), std::min(l0[c + 2 * stride], l0[c + 3 * stride]));
      const std::uint8_t hi = std::max(std::max(h0[c], h0[c + stride]), std::max(h0[c + 2 * stride], h0[c + 3 * stride]));
      rng[c] = static_cast<std::uint16_t>(lo | hi << 8);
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
    // Only from the row's first matched pixel to its last (the rest would be masked to 0 anyway), never
    // the row's first or last pixel (their 3x3 range reaches outside the window).
    const GroundMatchLut::Span sp = lut.matched_span(r, 1, ww - 1);
    const int c0 = sp.c0, c1 = sp.c1;
    std::fill(m, m + c0, std::uint8_t{0});
    std::fill(m + c1, m + ww, std::uint8_t{0});
    const std::size_t o = static_cast<std::size_t>(r - 1) * stride + static_cast<std::size_t>(c0);
    std::array<std::uint8_t, kWinMaxWidth> a_lo, a_hi;
    col3_range(buf.row_min.data() + o, buf.row_max.data() + o, stride, a_lo.data(), a_hi.data(), c1 - c0);
    // Sampling-insensitive difference (in the manner of Birchfield and Tomasi): the ranges of A's 3x3
    // and of B's 4x4 around the match must not overlap. A thin shadow or seam that B's coarser pixels
    // blur keeps overlapping ranges; an obstacle against the ground does not.
    stereo_row(a_lo.data(), a_hi.data(), lut.b_offset_row(r) + c0, lut.flags_row(r) + c0,
               reinterpret_cast<const std::uint16_t*>(buf.gx.data()), thr_of.data(), m + c0, c1 - c0);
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
  // Per bearing cell the lowest stereo seed (window pixel, r * stride + c): where the top edge is
  // triangulated (obstacle_triangulate.hpp).
  LowestByBearing seed_low;
  for (int r = std::max(all.r0, 0); r <= all.r1; ++r) {
    std::uint16_t* l = buf.labels.data() + static_cast<std::size_t>(r) * stride;
    const std::uint8_t* q = img.at(w.col0, w.row0 + r);
    for (int c = all.c0; c <= all.c1; ++c) {
      if (!l[c]) continue;
      if (buf.labeler.stats(l[c]).area < p.min_area) { l[c] = 0; continue; }
      l[c] = 1;
      const int i = rays.index(w.col0 + c, w.row0 + r);
      seed.add(q + 3 * c, buf.gray[static_cast<std::size_t>(r) * stride + c], rays.psi_q[i], c, r);
      seed_low.add(rays.psi_q[i], rays.eps_q[i], r * stride + c);
    }
  }
  // The parallax cue's seeds join the stereo difference's (a low thing's top edge).
  ParallaxFeet feet;
  if (p.parallax_cue && parallax_seeds(img, rays, lut, p, buf, seed, feet) > 0) box.add(seed.c0, seed.r0), box.add(seed.c1, seed.r1);
  const int seeds = seed.n;
  res.seed_area = seeds;
  long sr = seed.r, sg = seed.g, sb = seed.b;
  const long seed_r = sr, seed_g = sg, seed_b = sb;
  bool mixed = false;
  if (p.standing_cue) res.standing_area = standing_regions(img, rays, lut, p, buf, sr, sg, sb, box, mixed);
  bool edge_paired = false;
  if (p.edge_cue) {
    SeedSums face;
    res.edge_area = vertical_edge_regions(img, rays, lut, p, buf, PixelWindow{box.c0, box.r0, box.c1 + 1, box.r1 + 1},
                                          seeds > 0 && res.standing_area == 0, face, edge_paired);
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
  // Found without stereo seeds, by standing regions of different colours: each region is already a
  // whole outline of its colour, and their mean colour is neither's, whose growth ran over the grass to
  // 0.8 m ahead beside a brown box and a green bin (default variant 1007's repeat): no growth.
  if (seeds == 0 && mixed) {
  } else if (res.sat >= p.min_growth_s) {
    grow = true;
    HueSatRange hr;
    hr.any_hue = false;
    hr.h_min_deg = static_cast<float>(std::fmod(res.hue_deg - p.hue_tol_deg + 360, 360));
    hr.h_max_deg = static_cast<float>(std::fmod(res.hue_deg + p.hue_tol_deg + 360, 360));
    hr.s_min = static_cast<float>(0.5 * res.sat);
    hr.s_max = 1.0f;
    const HueSatTest test(hr);
    hue_sat_threshold(img, w, test, buf.tmp1, stride);
  } else if (seeds > 0 && p.gray_growth_tol > 0 && !edge_paired) {
    // Gray, no hue to grow by: the stereo seeds lie on the upper part of the face (its top edge), whose
    // rays meet the ground far behind it, so the bottom would be placed there. Grown down the face by
    // brightness within the seeds' bearings (a face keeps its bearings from top to bottom), the bottom
    // is the face's; where the ground is as bright the growth runs on toward the dog and puts the
    // obstacle nearer than it is. Growth only adds pixels, so the nearest point never moves farther.
    grow = true;
    const int i_s = static_cast<int>(seed.intensity / seeds);
    const int tol_i = std::max(p.diff_min, static_cast<int>(std::lround(p.gray_growth_tol * i_s)));
    const int margin = static_cast<int>(100 * p.gray_growth_margin_deg);
    int c_lo = ww, c_hi = -1, r_lo = wh, r_hi = -1;  // what the mask holds, for the opening below
    for (int r = 0; r < wh; ++r) {
      const std::uint8_t* g = buf.gray.data() + static_cast<std::size_t>(r) * stride;
      const std::uint8_t* f = lut.flags_row(r);
      std::uint8_t* m = buf.tmp1.data() + static_cast<std::size_t>(r) * stride;
      for (int c = 0; c < ww; ++c) {
        const int psi = rays.psi_q[rays.index(w.col0 + c, w.row0 + r)];
        bool ok = (f[c] & GroundMatchLut::kMatched) && std::abs(g[c] - i_s) <= tol_i && psi >= seed.psi_lo - margin && psi <= seed.psi_hi + margin;
        if (ok && p.gray_growth_local) {
          if (r == 0 || c == 0 || r + 1 == wh || c + 1 == ww) ok = false;
          else {
            int s9 = 0;
            for (int dr = -1; dr <= 1; ++dr)
              for (int dc = -1; dc <= 1; ++dc) s9 += g[dr * stride + c + dc];
            ok = std::abs(s9 - 9 * i_s) <= 9 * tol_i;
          }
        }
        m[c] = static_cast<std::uint8_t>(ok);
        if (ok) c_lo = std::min(c_lo, c), c_hi = std::max(c_hi, c), r_lo = std::min(r_lo, r), r_hi = std::max(r_hi, r);
      }
    }
    // A slab seam as dark as a shaded face, 4-connected to its foot, is a line 2-3 px wide that the
    // growth followed toward the dog (seed 2's frame 246 of `--only obstacle`: placed at the seam's end,
    // 0.48 m nearer than the face): with gray_growth_local its pixels' 3x3 means, which take in the
    // ground beside the line, must be within the tolerance too, and the mask is opened. A face is wider.
    // Over what the mask holds and a ring of one pixel (clear, or the window's border): the same as over
    // the window, whose border the erosion takes as set.
    if (p.gray_growth_local && c_hi >= 0) {
      const int c0 = std::max(c_lo - 1, 0), r0 = std::max(r_lo - 1, 0), c1 = std::min(c_hi + 1, ww - 1), r1 = std::min(r_hi + 1, wh - 1);
      const std::size_t o = static_cast<std::size_t>(r0) * stride + static_cast<std::size_t>(c0);
      const auto part = [&](auto& a) { return std::span<std::uint8_t>(a).subspan(o); };
      open3x3(part(buf.tmp1), part(buf.row_min), part(buf.row_max), c1 - c0 + 1, r1 - r0 + 1, stride);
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
  LowestByBearing low;  // tagged with the image index
  for (int r = std::max(box.r0, 0); r <= box.r1; ++r)
    for (int c = box.c0; c <= box.c1; ++c) {
      // Only pixels whose ray meets the ground in the corridor or its wedge (those the table matches):
      // the hue growth may reach the window's corners, nearer than the corridor's start.
      if (!buf.labels[static_cast<std::size_t>(r) * stride + c] || !(lut.flags_row(r)[c] & GroundMatchLut::kMatched)) continue;
      const int i = rays.index(w.col0 + c, w.row0 + r);
      if (rays.mirror[i] != static_cast<std::uint8_t>(Mirror::a)) continue;
      low.add(rays.psi_q[i], rays.eps_q[i], i);
    }
  const std::array<int, kBearingCells>& bin_i = low.at;
  const GroundRect& gr = lut.rect();
  int best_key = 1 << 30, bins = 0;
  std::array<Eigen::Vector2d, kBearingCells> bottom;
  std::array<bool, kBearingCells> has_bottom{}, in_corridor{}, moved_bin{};
  for (std::size_t b = 0; b < bin_i.size(); ++b)
    if (bin_i[b] >= 0) has_bottom[b] = rays.ground_point(bin_i[b], bottom[b]);
  // Only for what the stereo seeds alone found on a gray thing: a coloured or dark region, a standing
  // outline or a face by its sides has its own bottom, the face's foot; a gray thing's seeds lie on its
  // top, and the growth by brightness stops at a face darker than the top.
  const bool seeds_alone = seeds > 0 && res.standing_area == 0 && res.edge_area == 0 && res.sat < p.min_growth_s;
  bool moved = p.top_edge_fix && seeds_alone && place_by_top_edge(img, rays, lut, p, seed_low.at, bin_i, bottom, has_bottom, moved_bin);
  // Where the parallax cue measured a seed's height, its foot, for the same gray thing found by its seeds
  // alone: in a cell whose bottom is the ground point of a ray over a top edge, or that has no bottom,
  // nearer than that. Only ever nearer. Not where a colour, an outline or a face gave the bottom: those
  // are the face's foot, and the cue's feet lie 0.1-0.17 m nearer (a green box 1.6-2.4 m ahead, the sun
  // behind it, in the component test's street).
  if (p.parallax_place && seeds_alone)
    for (std::size_t b = 0; b < bin_i.size(); ++b) {
      if (feet.range_m[b] < 0 || (has_bottom[b] && bottom[b].norm() <= feet.range_m[b])) continue;
      bottom[b] = feet.foot_v[b].cast<double>();
      has_bottom[b] = moved_bin[b] = moved = true;
    }
  for (std::size_t b = 0; b < bin_i.size(); ++b) {
    if (!has_bottom[b]) continue;
    // The bottom must stand in the corridor itself (near..far, +-half width), not in its wedge beyond:
    // a bin whose lowest pixel meets the ground beyond it sees only the obstacle's upper part.
    const Eigen::Vector2d& q = bottom[b];
    // A bottom placed by its triangulated top edge may stand nearer than the corridor's start (the
    // ground matching begins there; the thing is where it was seen).
    if (q.x() < (moved_bin[b] ? p.min_range_m : gr.near_m) || q.x() > gr.far_m || std::abs(q.y()) > gr.half_width_m) continue;
    in_corridor[b] = true;
    // The lowest ray's ground point is the nearest; once a top edge moved some, the nearest by range.
    const int key = moved ? static_cast<int>(std::lround(1e4 * q.norm())) : low.eps[b];
    if (key < best_key) {
      best_key = key;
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
