// The obstacle detector's vertical-edge cue: radial steps tallied by bearing and elevation, runs down
// from the top of Mirror A's view, pairs of them standing in the corridor (see obstacle_edges.hpp).
#include "obstacle_edges.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "vec_clones.hpp"

namespace gd::vision {
namespace {
constexpr int kN = GroundMatchLut::kEdgeCells;
constexpr int kCellQ = 50;  // a cell's side in the ray table's units (1/100 deg)
constexpr int elevation_cell(int eps_q) { return std::clamp((eps_q + 9000) / kCellQ, 0, 179); }
static_assert(kCellQ * kBearingCells == 36000, "bearing cells (ray_table.hpp) of the same size as elevation cells");
static_assert(elevation_cell(0) == 179 && elevation_cell(-9000) == 0);
static_assert(PerceptionBuffers::kCells == kN * kN, "the tallies hold the table's cells");
constexpr int kMaxSides = 64;
constexpr int kExtendRefCells = 10;  // the face's rows above its old foot that edge_extend_foot compares with (5 deg)
struct Side {
  double pos = 0;  // bearing, in cells from edge_bearing0() (cell c spans [c, c + 1))
  int start_e = 0, foot_e = 0;  // the highest and lowest elevation cells of its vertical part
  int sign = 0;
  double foot_range_m = 0;
  bool from_marked = false;  // started below what the other cues marked, not at the top of the view
  int top_e = 0;  // the cell it was looked for from (the view's top, or just below what is marked)
};
struct Tally {
  const std::uint8_t* mine;   // the counts of steps of the side's sign per cell
  const std::uint8_t* other;  // ... of the other sign
};
// Least-squares slope of y over x (cells per cell), 0 with fewer than two points.
struct Fit {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  void add(double x, double y) { n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y; }
  double slope() const {
    const double d = n * sxx - sx * sx;
    return n < 2 || d <= 0 ? 0 : (n * sxy - sx * sy) / d;
  }
};
// A side from the pair of bearing cells b, b + 1: the step held there within `reach` cells of the top t,
// followed down cell by cell by its centroid within a cell of where it was (missing at most one cell
// at a time) to where it ends or drifts away. Its vertical part: from the top while within 0.75 cell of
// its bearing there; at least edge_min_len_deg long, edge_fill of it held, ending three cells above the
// view's bottom, of slope at most edge_max_drift. A flat line through near the dog's foot point looks so,
// but goes on below with the same slight slope; what goes on below a vertical edge's foot (its shadow's
// edge) turns away at least edge_min_turn. banded_ok: a cell also holds by two of the three cells where
// the third has the other sign (a limb's dark band), and then a band beside the side must end with it;
// band_seen (when not null): set where a cell missed would so have held (worth a try with banded_ok).
bool track_side(const Tally& t_, int b, int t, int bottom, bool from_view_top, int reach, bool banded_ok, bool* band_seen,
                const ObstacleParams& p, Side& out) {
  const auto k_of = [](int e, int c) { return static_cast<std::size_t>(e) * kN + static_cast<std::size_t>(c); };
  const auto pair_holds = [&](int e) {
    const int a = t_.mine[k_of(e, b)] + t_.mine[k_of(e, b + 1)], o = t_.other[k_of(e, b)] + t_.other[k_of(e, b + 1)];
    return a >= 2 && a >= 2 * o;
  };
  int start = -1;
  for (int e = t; e >= std::max(t - reach, bottom) && start < 0; --e)
    if (pair_holds(e)) start = e;
  if (start < 0) return false;
  const int min_len = static_cast<int>(std::lround(p.edge_min_len_deg * 100 / kCellQ)), early_cells = from_view_top ? min_len : 0;
  std::array<float, kN> pos_at;  // by cells below start; NaN where missed
  double pos = b + 1.0;          // the pair's middle
  int n = 0, n_last = -1, miss = 0, banded = 0;
  for (int e = start; e >= bottom; --e, ++n) {
    const int c_mid = static_cast<int>(std::floor(pos));
    int m = 0, o = 0;
    long mc = 0;
    const auto sum = [&](int c0, int c1, int& m_, int& o_, long& mc_) {
      m_ = 0, o_ = 0, mc_ = 0;
      for (int c = std::max(c0, 0); c <= std::min(c1, kN - 1); ++c) {
        m_ += t_.mine[k_of(e, c)], o_ += t_.other[k_of(e, c)];
        mc_ += static_cast<long>(t_.mine[k_of(e, c)]) * c;
      }
      return m_ >= 2 && m_ >= 2 * o_;
    };
    bool held = sum(c_mid - 1, c_mid + 1, m, o, mc);
    if (!held && (banded_ok || band_seen)) {
      // A limb in its own shade is a dark band a cell wide between the ground and the lit face: the other
      // sign in the next cell, not mixed into the side's own two (seed 24 frame 264).
      int m2 = 0, o2 = 0;
      long mc2 = 0;
      bool held2 = false;
      const auto other_at = [&](int c) { return c >= 0 && c < kN ? t_.other[k_of(e, c)] : 0; };
      if (other_at(c_mid + 1) >= 2 && sum(c_mid - 1, c_mid, m2, o2, mc2)) held2 = true, m = m2, o = o2, mc = mc2;
      if (other_at(c_mid - 1) >= 2 && sum(c_mid, c_mid + 1, m2, o2, mc2) && (!held2 || m2 > m)) held2 = true, m = m2, o = o2, mc = mc2;
      if (band_seen) *band_seen |= held2;
      if (banded_ok) held = held2, banded += held2;
    }
    if (held) {
      pos = static_cast<double>(mc) / m + 0.5;
      pos_at[static_cast<std::size_t>(n)] = static_cast<float>(pos);
      n_last = n, miss = 0;
    } else {
      pos_at[static_cast<std::size_t>(n)] = std::numeric_limits<float>::quiet_NaN();
      // A seam or a shadow's edge crossing the side near the top of the view may take two cells; near
      // its foot (and below what is marked, which may be a foot) a gap that long would let it run on
      // along its shadow's edge.
      if (++miss > (n < early_cells ? p.edge_top_gap_cells : 1)) { ++n; break; }
    }
  }
  // Its bearing at the top: the mean of the first (up to) six held cells.
  double ref = 0;
  int m_ref = 0;
  for (int k = 0; k <= n_last && m_ref < 6; ++k)
    if (!std::isnan(pos_at[static_cast<std::size_t>(k)])) ref += pos_at[static_cast<std::size_t>(k)], ++m_ref;
  ref /= m_ref;
  int foot_k = 0, hits = 0;
  Fit up;
  for (int k = 0; k <= n_last; ++k) {
    const float v = pos_at[static_cast<std::size_t>(k)];
    if (std::isnan(v)) continue;
    if (std::abs(v - ref) > 0.75) break;
    foot_k = k, ++hits;
    up.add(k, v);
  }
  const int len = foot_k + 1, foot_e = start - foot_k;
  if (foot_e - bottom < 3 || len < min_len || hits < p.edge_fill * len || std::abs(up.slope()) > p.edge_max_drift) return false;
  Fit below;
  below.add(foot_k, pos_at[static_cast<std::size_t>(foot_k)]);
  for (int k = foot_k + 1; k <= n_last; ++k)
    if (!std::isnan(pos_at[static_cast<std::size_t>(k)])) below.add(k, pos_at[static_cast<std::size_t>(k)]);
  if (below.n >= 4 && std::abs(below.slope()) < p.edge_min_turn) return false;
  if (banded > 0) {
    // Beside a band's other edge (held in half the side's rows or more): a limb's band ends at the
    // thing's foot with the side; a seam's (a line on the ground through the dog's foot point, as radial
    // as a side) runs on below one of its edges' ends or ends above it. The other edge's lowest row near
    // the side's bearing, down to 3 cells below the foot, must then lie within 2 cells of the foot.
    const int c_foot = static_cast<int>(std::floor(ref));
    int low = kN, rows = 0;
    for (int e = start; e >= std::max(foot_e - 3, bottom); --e) {
      int o = 0;
      for (int c = std::max(c_foot - 1, 0); c <= std::min(c_foot + 1, kN - 1); ++c) o += t_.other[k_of(e, c)];
      if (o >= 2) low = e, rows += e >= foot_e;
    }
    if (2 * rows >= len && std::abs(low - foot_e) > 2) return false;
    // ... and a seam crossed by a painted line or a shadow's edge ends there with both edges, but goes on
    // beyond it: both signs again in the same rows at the side's bearing, within 10 cells below the foot.
    int again = 0;
    for (int e = foot_e - 1; e >= std::max(foot_e - 10, bottom); --e) {
      int m = 0, o = 0;
      for (int c = std::max(c_foot - 1, 0); c <= std::min(c_foot + 1, kN - 1); ++c) m += t_.mine[k_of(e, c)], o += t_.other[k_of(e, c)];
      again += m >= 2 && o >= 2;
    }
    if (again >= 3) return false;
  }
  out.pos = ref;
  out.start_e = start;
  out.foot_e = foot_e;
  return true;
}
constexpr std::uint8_t kAny = 1, kAcross = 2, kPositive = 4;

// One row's steps: kAny where the Sobel gradient is at least 4 rel of the intensity (not below min_i),
// kAcross where its part across the radial direction (image offset dx, dy from the axis's image) is, and
// at least `ratio` times its part along it, kPositive for the sign of that part. Both parts are scaled by
// the offset's length, so the threshold is too (squares: no root). In float lanes, so that it vectorizes.
GD_VEC_CLONES void step_row(const std::uint8_t* __restrict g0, const std::uint8_t* __restrict g1, const std::uint8_t* __restrict g2,
                            const std::uint16_t* __restrict cell, std::uint8_t* __restrict code, int c_begin, int c_end, float dy, float cx,
                            float rel4_sq, float ratio_sq, float min_i) {
  for (int c = c_begin; c < c_end; ++c) {
    const float gx = static_cast<float>((g0[c + 1] + 2 * g1[c + 1] + g2[c + 1]) - (g0[c - 1] + 2 * g1[c - 1] + g2[c - 1]));
    const float gy = static_cast<float>((g2[c - 1] + 2 * g2[c] + g2[c + 1]) - (g0[c - 1] + 2 * g0[c] + g0[c + 1]));
    const float dx = static_cast<float>(c) - cx;
    const float gt = gy * dx - gx * dy, gr = gx * dx + gy * dy;
    const float in = std::max(static_cast<float>(g1[c]), min_i);
    const float t2 = rel4_sq * in * in * (dx * dx + dy * dy), gt2 = gt * gt, gr2 = gr * gr;
    const bool any = gt2 + gr2 >= t2, across = (gt2 >= t2) & (gt2 >= ratio_sq * gr2);
    code[c] = static_cast<std::uint8_t>((cell[c] != GroundMatchLut::kNoCell) * (any * kAny + across * kAcross + (across & (gt > 0)) * kPositive));
  }
}
}  // namespace

void GroundMatchLut::build_edge_cells(const VehicleRayTable& rays) {
  const auto down_a = [&](int i) { return rays.mirror[i] == static_cast<std::uint8_t>(Mirror::a) && rays.eps_q[i] < 0; };
  int b_min = 720;
  for (int r = 0; r < win_.height(); ++r)
    for (int c = 0; c < win_.width(); ++c) {
      const int i = rays.index(win_.col0 + c, win_.row0 + r);
      if (down_a(i)) b_min = std::min(b_min, bearing_cell(rays.psi_q[i]));
    }
  edge_b0_ = b_min;
  edge_top_.fill(-1);
  edge_bot_.fill(kEdgeCells);
  std::fill(edge_cell_.begin(), edge_cell_.end(), kNoCell);
  edge_samples_.fill(0);
  edge_span_.fill({});
  for (int r = 0; r < win_.height(); ++r)
    for (int c = 0; c < win_.width(); ++c) {
      const int i = rays.index(win_.col0 + c, win_.row0 + r);
      if (!down_a(i)) continue;
      const int b = bearing_cell(rays.psi_q[i]) - edge_b0_, e = elevation_cell(rays.eps_q[i]);
      if (b >= kEdgeCells) continue;
      edge_cell_[static_cast<std::size_t>(r) * kWinMaxWidth + c] = static_cast<std::uint16_t>((e << 8) | b);
      edge_span_[static_cast<std::size_t>(r)].add(c);
      edge_top_[static_cast<std::size_t>(b)] = static_cast<std::int16_t>(std::max<int>(edge_top_[static_cast<std::size_t>(b)], e));
      edge_bot_[static_cast<std::size_t>(b)] = static_cast<std::int16_t>(std::min<int>(edge_bot_[static_cast<std::size_t>(b)], e));
      // The sparse pass of vertical_edge_regions: rows 2, 4, ... below the last, columns 2, 4, ... below the last.
      if (r % 2 == 0 && r >= 1 && r + 1 < win_.height() && c >= 2 && c % 2 == 0 && c + 1 < win_.width()) ++edge_samples_[static_cast<std::size_t>((e << 8) | b)];
    }
}

int vertical_edge_regions(const RgbView& img, const VehicleRayTable& rays, const GroundMatchLut& lut, const ObstacleParams& p,
                          PerceptionBuffers& buf, const PixelWindow& marked, bool marked_by_seeds, SeedSums& sums, bool& paired) {
  paired = false;
  const PixelWindow& w = lut.window();
  const int ww = w.width(), wh = w.height(), S = PerceptionBuffers::kStride;
  if (ww < 8 || wh < 8) return 0;
  const auto& top = lut.edge_top();
  const auto& bot = lut.edge_bottom();
  // The steps per pixel (buf.mask as scratch), then tallied into their cells (a sparse pass).
  const float rel4 = static_cast<float>(4 * p.edge_min_rel), ratio = static_cast<float>(p.edge_dir_ratio);
  const float cx = static_cast<float>(rays.center_col_px - w.col0), cy = static_cast<float>(rays.center_row_px - w.row0);
  // Only over each row's pixels with a cell (edge_span; columns 1 .. ww - 2, the 3x3's reach): code is
  // written and read there alone.
  for (int r = 1; r + 1 < wh; ++r) {
    const std::uint8_t* g0 = buf.gray.data() + static_cast<std::size_t>(r - 1) * S;
    std::uint8_t* code = buf.mask.data() + static_cast<std::size_t>(r) * S;
    const std::uint16_t* cell = lut.edge_cell_row(r);
    const GroundMatchLut::Span sp = lut.edge_span(r, 1, ww - 1);
    step_row(g0, g0 + S, g0 + 2 * S, cell, code, sp.c0, sp.c1, static_cast<float>(r) - cy, cx, rel4 * rel4, ratio * ratio,
             static_cast<float>(p.edge_min_intensity));
    // Steps in any direction only at every other pixel of every other row: the busy test below needs
    // texture's presence, not its count.
    if (r % 2 == 0)
      for (int c = std::max(2, (sp.c0 + 1) & ~1); c < sp.c1; c += 2) {
        const std::size_t j = cell[c];
        buf.cell_any[j] = static_cast<std::uint8_t>(buf.cell_any[j] + (code[c] & kAny));
        buf.cell_gray_sum[j] += g0[S + c];  // for edge_extend_foot's brightness (lut.edge_samples counts them)
      }
    for (int c = sp.c0; c < sp.c1; ++c) {
      const std::uint8_t k = code[c];
      if (!(k & kAcross)) continue;
      std::uint8_t& n = (k & kPositive ? buf.cell_pos : buf.cell_neg)[cell[c]];
      if (n < 255) ++n;
    }
  }
  // Per bearing cell, the lowest elevation cell of what the other cues marked (buf.labels within
  // `marked`): a gray face's stereo seeds lie along its top edge, and its sides run down from there.
  std::array<std::int16_t, kN> anchor;
  anchor.fill(kN);
  for (int r = std::max(marked.row0, 0); r < std::min(marked.row1, wh); ++r) {
    const std::uint16_t* cell = lut.edge_cell_row(r);
    const std::uint16_t* l = buf.labels.data() + static_cast<std::size_t>(r) * S;
    for (int c = std::max(marked.col0, 0); c < std::min(marked.col1, ww); ++c) {
      if (!l[c] || cell[c] == GroundMatchLut::kNoCell) continue;
      std::int16_t& a = anchor[cell[c] & 0xFF];
      a = static_cast<std::int16_t>(std::min<int>(a, cell[c] >> 8));
    }
  }
  // Sides: for each pair of neighbouring bearing cells and each sign, a step held there within two cells
  // of the top of the view (only bearings whose view in the window reaches beyond the corridor's far end:
  // a face's side is seen far above its foot) or of the bottom of what is marked, followed down
  // (track_side).
  const double f_z = rays.focus_v[static_cast<int>(Mirror::a)].z();
  const GroundRect& gr = lut.rect();
  const int far_cell = elevation_cell(static_cast<int>(std::lround(-std::atan(f_z / gr.far_m) / kRayUnitRad)));
  std::array<Side, kMaxSides> sides{};
  int ns = 0;
  for (int b = 0; b + 1 < kN && ns < kMaxSides; ++b) {
    const std::size_t sb = static_cast<std::size_t>(b);
    const int bottom = std::max(bot[sb], bot[sb + 1]);
    const int t_view = top[sb] >= far_cell && top[sb + 1] >= far_cell ? std::min(top[sb], top[sb + 1]) : -1;
    const int t_marked = std::min(anchor[sb], anchor[sb + 1]) - 1;
    for (int from = 0; from < 2; ++from) {
      const int t = from == 0 ? t_view : (t_marked < std::min(top[sb], top[sb + 1]) - 2 ? t_marked : -1);
      if (t < 0) continue;
      for (int sign = 0; sign < 2 && ns < kMaxSides; ++sign) {
        const Tally tally{sign ? buf.cell_neg.data() : buf.cell_pos.data(), sign ? buf.cell_pos.data() : buf.cell_neg.data()};
        Side side;
        // From the view's top, the side may start up to edge_top_start_cells below it (a change of the
        // step's sign near the top: a bin's limb against its shadow, then lit ground), but not where
        // something is marked: there its run from what is marked is the side (edge_seed_side).
        const int reach = from == 1 ? 2 : (t_marked < kN - 1 ? 2 : p.edge_top_start_cells);
        // A side that needs a band's cells (edge_track_pair) only where none holds without them.
        bool band_seen = false;
        if (!track_side(tally, b, t, bottom, from == 0, reach, false, p.edge_track_pair ? &band_seen : nullptr, p, side) &&
            !(band_seen && track_side(tally, b, t, bottom, from == 0, reach, true, nullptr, p, side)))
          continue;
        side.sign = sign;
        side.from_marked = from == 1;
        const double eps_rad = ((side.foot_e - 180) * kCellQ + kCellQ / 2) * kRayUnitRad;  // the foot cell's middle
        side.foot_range_m = f_z / std::tan(-eps_rad);
        // The same edge from the neighbouring pair of cells is one side: the first found, unless that one
        // started below the view's top (reach) and this one nearer to it.
        side.top_e = t;
        int seen = -1;
        for (int k = 0; k < ns && seen < 0; ++k)
          if (sides[static_cast<std::size_t>(k)].sign == sign && std::abs(sides[static_cast<std::size_t>(k)].pos - side.pos) < 1) seen = k;
        if (seen >= 0) {
          Side& o = sides[static_cast<std::size_t>(seen)];
          if (side.from_marked == o.from_marked && o.start_e < o.top_e - 2 && side.start_e > o.start_e) o = side;
          continue;
        }
        sides[static_cast<std::size_t>(ns++)] = side;
      }
    }
  }
  // For edge_trim_foot: a side can run on down a shadow's edge that lies along its own bearing (the sun
  // behind the thing, a shadow band's edge), with no turn to tell it from the side above, and the ground
  // between has its grain. row_uniform: elevation row e's cells between bearing columns c0 and c1 (each
  // below its column's end(b)) have few steps. uniform_from: a face's lowest cell, up from the side's
  // foot e_lo (at most to e_hi) past the busy rows; from below, so that the thing's own edges higher up
  // (a bin's lit top over its shaded side) end nothing.
  // row_steps: of row e's cells between bearing columns c0 and c1 that in(b) admits, how many (n) and
  // how many of them hold a step (k). e must be a row of the grid.
  struct RowSteps { int n = 0, k = 0; };
  const auto row_steps = [&](int e, int c0, int c1, auto in) {
    RowSteps s;
    for (int b = c0; b <= c1; ++b)
      if (in(b)) ++s.n, s.k += buf.cell_any[static_cast<std::size_t>(e) * kN + static_cast<std::size_t>(b)] >= 1;
    return s;
  };
  const auto row_uniform = [&](int e, int c0, int c1, auto end) {
    const RowSteps s = row_steps(e, c0, c1, [&](int b) { return e < end(b); });
    return s.k <= p.edge_max_busy * s.n;
  };
  const auto uniform_from = [&](int e_lo, int e_hi, int c0, int c1, auto end) {
    for (int e = e_lo; e <= e_hi; ++e)
      if (row_uniform(e, c0, c1, end)) return e;
    return e_lo;  // busy all the way up: the tests above passed on the whole, keep the side's foot
  };
  // For edge_extend_foot: a face goes on down below its sides' feet while its rows stay uniform. A face
  // in shade shows its sides only against the lit ground behind it: where the ground behind lies in
  // shade too (a shadow band, its own shadow), the step across a side is gone, and the side's foot is
  // mid-face; the ground in front has its grain. Rows with too few of the columns in the window end it.
  // A row of few steps need not be the face's (sunlit ground whose grain is finer than edge_min_rel, a
  // side that ran on down a shadow's edge): the rows taken must also be as bright as the face over the
  // kExtendRefCells above the old foot, within edge_extend_tol (mean intensity of the sampled pixels of
  // Mirror A in columns c0..c1: every other one of every other row, as for cell_any).
  const auto rows_mean = [&](int e_lo, int e_hi, int c0, int c1) {
    std::uint64_t sum = 0, n = 0;
    for (int e = std::max(e_lo, 0); e <= std::min(e_hi, kN - 1); ++e)
      for (int b = c0; b <= c1; ++b) {
        const std::size_t k = static_cast<std::size_t>(e) * kN + static_cast<std::size_t>(b);
        sum += buf.cell_gray_sum[k], n += lut.edge_samples(k);
      }
    return n ? static_cast<double>(sum) / static_cast<double>(n) : -1.0;
  };
  const auto extend_down = [&](int foot, int c0, int c1) {
    if (!p.edge_extend_foot || c1 < c0) return foot;
    int f = foot;
    for (;;) {
      const int e = f - 1;
      if (e < 0) break;
      // The cells of row e inside the window's view in their column.
      const RowSteps s = row_steps(e, c0, c1, [&](int b) { return e >= bot[static_cast<std::size_t>(b)] && e <= top[static_cast<std::size_t>(b)]; });
      if (2 * s.n < c1 - c0 + 1 || s.k > p.edge_max_busy * s.n) break;
      f = e;
    }
    if (f == foot) return foot;
    const double face = rows_mean(foot, foot + kExtendRefCells - 1, c0, c1);
    if (face <= 0) return foot;
    int out = foot;
    for (int e = foot - 1; e >= f; --e) {
      const double m = rows_mean(e, e, c0, c1);
      if (m < 0 || std::abs(m - face) > p.edge_extend_tol * face) break;
      out = e;
    }
    return out;
  };
  // Pairs of sides at least edge_min_width_deg apart whose feet lie within max_depth_m of each other
  // and in the corridor: the cells between them from the nearer foot up are the face.
  std::array<std::int16_t, kN> face_from;  // per bearing cell: the lowest elevation cell of a face, kN none
  face_from.fill(kN);
  bool any = false;
  const double min_w = p.edge_min_width_deg * 100 / kCellQ, min_overlap = p.edge_pair_min_overlap_deg * 100 / kCellQ;
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < ns; ++j) {
      const Side& a = sides[static_cast<std::size_t>(i)];
      const Side& s = sides[static_cast<std::size_t>(j)];
      if (s.pos - a.pos < min_w) continue;
      // Feet farther apart than a thing is deep: one side's run broke off above its foot (a seam, its
      // shadow's edge across it), unless the face between goes on down to the other's (below).
      const bool uneven = std::abs(a.foot_range_m - s.foot_range_m) > p.max_depth_m;
      if (uneven && !p.edge_pair_uneven) continue;
      if (std::min(a.start_e, s.start_e) - std::max(a.foot_e, s.foot_e) < min_overlap) continue;
      const Side& nearer = a.foot_e <= s.foot_e ? a : s;
      const double psi_mid = ((0.5 * (a.pos + s.pos) + lut.edge_bearing0()) * kCellQ - 18000) * kRayUnitRad;
      const double x = nearer.foot_range_m * std::cos(psi_mid), y = nearer.foot_range_m * std::sin(psi_mid);
      if (x < gr.near_m || x > gr.far_m || std::abs(y) > gr.half_width_m - 0.05) continue;
      // Between the sides (two cells clear of each) and above the farther foot, a uniform face: few cells
      // with a step in any direction (the ground between two lines, a shadow's inside, has its grain and
      // seams).
      const int b0 = static_cast<int>(std::floor(a.pos)), b1 = static_cast<int>(std::floor(s.pos));
      const int e0 = std::max(a.foot_e, s.foot_e) + 1;
      int cells = 0, busy = 0;
      const int e1 = std::min(a.start_e, s.start_e);
      for (int b = b0 + 2; b <= b1 - 2; ++b)
        for (int e = e0; e <= std::min<int>(e1, top[static_cast<std::size_t>(b)]); ++e) {
          ++cells;
          busy += buf.cell_any[static_cast<std::size_t>(e) * kN + static_cast<std::size_t>(b)] >= 1;
        }
      if (busy > p.edge_max_busy * cells) continue;
      // The face's foot (edge_trim_foot): where both sides hold, down to the farther foot, it is the face;
      // below, only the nearer side goes on, and the face with it while the rows between stay uniform.
      // Feet uneven: the face must so reach to within max_depth_m of the nearer foot. Then, from the
      // nearer foot, on down (edge_extend_foot).
      int trimmed = p.edge_trim_foot || uneven ? e0 - 1 : nearer.foot_e;
      while (trimmed - 1 >= nearer.foot_e && row_uniform(trimmed - 1, b0 + 2, b1 - 2, [&](int b) { return top[static_cast<std::size_t>(b)] + 1; })) --trimmed;
      if (uneven) {
        const double eps_rad = ((trimmed - 180) * kCellQ + kCellQ / 2) * kRayUnitRad;
        if (f_z / std::tan(-eps_rad) > nearer.foot_range_m + p.max_depth_m) continue;
      }
      int foot = p.edge_trim_foot ? trimmed : nearer.foot_e;
      if (foot == nearer.foot_e) foot = extend_down(foot, b0 + 2, b1 - 2);
      for (int b = b0; b <= b1; ++b)
        face_from[static_cast<std::size_t>(b)] = static_cast<std::int16_t>(std::min<int>(face_from[static_cast<std::size_t>(b)], foot));
      any = paired = true;
    }
  // The cells of bearing column b from just above side a's foot to its top (or the view's): how many, and
  // how many with a step in any direction (a face's have none; the ground has its grain, also in shade).
  const auto column_steps = [&](const Side& a, int b, int& n, int& busy) {
    for (int e = a.foot_e + 1; e <= std::min<int>(a.start_e, top[static_cast<std::size_t>(b)]); ++e, ++n)
      busy += buf.cell_any[static_cast<std::size_t>(e) * kN + static_cast<std::size_t>(b)] >= 1;
  };
  // A side that runs down from the stereo seeds (a gray face's top edge) beside them, the other side not
  // found (against ground as bright, or beyond the seeds' bearings): the seeds say that something stands
  // there, the side where its foot is. The face spans the side and the seeds' bearings next to it. Not
  // below a standing region: that reaches its thing's foot already, and a side below it is on the ground.
  if (p.edge_seed_side && marked_by_seeds)
    for (int i = 0; i < ns; ++i) {
      const Side& a = sides[static_cast<std::size_t>(i)];
      if (!a.from_marked) continue;
      const int b_side = static_cast<int>(std::floor(a.pos));
      // The marked bearings next to the side, on whichever side holds more of them.
      int run_hi = 0, run_lo = 0;
      for (int b = b_side + 1; b < kN && anchor[static_cast<std::size_t>(b)] < kN; ++b) ++run_hi;
      for (int b = b_side - 1; b >= 0 && anchor[static_cast<std::size_t>(b)] < kN; --b) ++run_lo;
      const bool hi = run_hi >= run_lo;
      const int run = hi ? run_hi : run_lo;
      if (run < min_w) continue;
      int b0 = hi ? b_side : b_side - run, b1 = hi ? b_side + run : b_side;
      // The seeds need not span the face (its top edge beyond them may lie outside the corridor's
      // matches): on the far end it goes on while the cells above the foot stay uniform (the ground
      // beside has its grain even where it is as bright as the face), at most as far again.
      const auto uniform = [&](int b) {
        int n = 0, k = 0;
        column_steps(a, b, n, k);
        return n >= 3 && k <= p.edge_max_busy * n;
      };
      for (int step = 0; step < run; ++step) {
        const int b = hi ? b1 + 1 : b0 - 1;
        if (b < 0 || b >= kN || !uniform(b)) break;
        (hi ? b1 : b0) = b;
      }
      const double psi_mid = ((0.5 * (b0 + b1 + 1) + lut.edge_bearing0()) * kCellQ - 18000) * kRayUnitRad;
      const double x = a.foot_range_m * std::cos(psi_mid), y = a.foot_range_m * std::sin(psi_mid);
      if (x < gr.near_m || x > gr.far_m || std::abs(y) > gr.half_width_m - 0.05) continue;
      int cells = 0, busy = 0;
      for (int b = b0 + 2; b <= b1 - 2; ++b)
        for (int e = a.foot_e + 1; e < std::min<int>(anchor[static_cast<std::size_t>(b)], top[static_cast<std::size_t>(b)] + 1); ++e) {
          ++cells;
          busy += buf.cell_any[static_cast<std::size_t>(e) * kN + static_cast<std::size_t>(b)] >= 1;
        }
      if (cells == 0 || busy > p.edge_max_busy * cells) continue;
      // Its foot as a pair's (edge_trim_foot), the rows below the seeds.
      int foot = a.foot_e;
      if (p.edge_trim_foot) {
        int e_hi = a.foot_e;
        for (int b = b0 + 2; b <= b1 - 2; ++b)
          e_hi = std::max(e_hi, std::min<int>(anchor[static_cast<std::size_t>(b)], top[static_cast<std::size_t>(b)] + 1) - 1);
        foot = uniform_from(a.foot_e, e_hi, b0 + 2, b1 - 2,
                            [&](int b) { return std::min<int>(anchor[static_cast<std::size_t>(b)], top[static_cast<std::size_t>(b)] + 1); });
      }
      if (foot == a.foot_e) foot = extend_down(foot, b0 + 2, b1 - 2);
      for (int b = b0; b <= b1; ++b)
        face_from[static_cast<std::size_t>(b)] = static_cast<std::int16_t>(std::min<int>(face_from[static_cast<std::size_t>(b)], foot));
      any = true;
    }
  // A side from the top of the view with a uniform face on one side of it and the ground's grain on the
  // other: the face's other side against ground as bright (no step), or in its own shadow.
  const int min_len = static_cast<int>(std::lround(p.edge_min_len_deg * 100 / kCellQ));
  if (p.edge_one_side)
    for (int i = 0; i < ns; ++i) {
      const Side& a = sides[static_cast<std::size_t>(i)];
      if (a.from_marked) continue;
      const int b_side = static_cast<int>(std::floor(a.pos));
      const auto uniform = [&](int b) {
        int n = 0, k = 0;
        column_steps(a, b, n, k);
        return 2 * n >= min_len && k <= p.edge_one_side_max_busy * n;
      };
      // At least as wide as a thing of edge_one_side_min_width_m at the foot, at most of _max_width_m.
      const double cell_rad = kCellQ * kRayUnitRad;
      const int cap = static_cast<int>(std::atan(p.edge_one_side_max_width_m / a.foot_range_m) / cell_rad);
      const double min_w1 = std::max(min_w, std::atan(p.edge_one_side_min_width_m / a.foot_range_m) / cell_rad);
      int hi_n = 0, lo_n = 0;
      for (int b = b_side + 2; b < kN && hi_n < cap && uniform(b); ++b) ++hi_n;
      for (int b = b_side - 1; b >= 0 && lo_n < cap && uniform(b); --b) ++lo_n;
      // Uniform on one side only: between two uniform regions the line is no face's outline.
      if ((hi_n >= min_w1) == (lo_n >= min_w1)) continue;
      const bool hi = hi_n >= min_w1;
      const int b0 = hi ? b_side : b_side - lo_n, b1 = hi ? b_side + 1 + hi_n : b_side + 1;
      const double psi_mid = ((0.5 * (b0 + b1 + 1) + lut.edge_bearing0()) * kCellQ - 18000) * kRayUnitRad;
      const double x = a.foot_range_m * std::cos(psi_mid), y = a.foot_range_m * std::sin(psi_mid);
      if (x < gr.near_m || x > gr.far_m || std::abs(y) > gr.half_width_m - 0.05) continue;
      const int foot = extend_down(a.foot_e, b0 + 2, b1 - 2);
      for (int b = b0; b <= b1; ++b)
        face_from[static_cast<std::size_t>(b)] = static_cast<std::int16_t>(std::min<int>(face_from[static_cast<std::size_t>(b)], foot));
      any = true;
    }
  // The tallies go back to zero for the next frame (the elevation rows this window can touch).
  const int e_lo = *std::min_element(bot.begin(), bot.end()), e_hi = *std::max_element(top.begin(), top.end());
  if (e_hi >= 0) {
    const auto n = static_cast<std::size_t>(e_hi - e_lo + 1) * kN;
    std::fill_n(buf.cell_pos.begin() + e_lo * kN, n, std::uint8_t{0});
    std::fill_n(buf.cell_neg.begin() + e_lo * kN, n, std::uint8_t{0});
    std::fill_n(buf.cell_any.begin() + e_lo * kN, n, std::uint8_t{0});
    std::fill_n(buf.cell_gray_sum.begin() + e_lo * kN, n, std::uint32_t{0});
  }
  // The pixels outside the grid (kNoCell) count into its last cell, never read.
  buf.cell_gray_sum[GroundMatchLut::kNoCell] = 0;
  if (!any) return 0;
  int area = 0;
  for (int r = 0; r < wh; ++r) {
    const std::uint8_t* q = img.at(w.col0, w.row0 + r);
    const std::uint16_t* cell = lut.edge_cell_row(r);
    const GroundMatchLut::Span sp = lut.edge_span(r, 0, ww);
    for (int c = sp.c0; c < sp.c1; ++c) {
      if (cell[c] == GroundMatchLut::kNoCell || (cell[c] >> 8) < face_from[cell[c] & 0xFF]) continue;
      const std::size_t j = static_cast<std::size_t>(r) * S + c;
      if (buf.labels[j]) continue;
      buf.labels[j] = 1;
      sums.add(q + 3 * c, buf.gray[j], rays.psi_q[rays.index(w.col0 + c, w.row0 + r)], c, r);
      ++area;
    }
  }
  return area;
}

}  // namespace gd::vision
