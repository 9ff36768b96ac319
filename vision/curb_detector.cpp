// Curb detection on the ground grid.
#include "curb_detector.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <span>

#include "omni_geometry.hpp"
#include "vec_clones.hpp"

namespace gd::vision {

void CurbGrid::build(const PanoCalibration& cal, const CurbWindowSpec& s) {
  spec_ = s;
  width_ = cal.width_px;
  height_ = cal.height_px;
  rows_ = std::min(kRows, static_cast<int>(std::floor((s.x1_m - s.x0_m) / s.dx_m)) + 1);
  cols_ = std::min(kCols, static_cast<int>(std::floor((s.lat1_m - s.lat0_m) / s.dlat_m)) + 1);
  int b0c = width_, b0r = height_, b1c = 0, b1r = 0;
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c) {
      const double x = s.x0_m + r * s.dx_m, y = s.side * (s.lat0_m + c * s.dlat_m);
      const Eigen::Vector3d q = vehicle_to_mirror(cal.mount, {x, y, 0.0});
      double col = 0, row = 0;
      std::int32_t v = -1;
      if (cal.ray_to_pixel(Mirror::a, std::atan2(q.z(), std::hypot(q.x(), q.y())), std::atan2(q.y(), q.x()), col, row)) {
        const int ic = static_cast<int>(std::lround(col)), ir = static_cast<int>(std::lround(row));
        if (ic >= 1 && ir >= 1 && ic + 1 < width_ && ir + 1 < height_) v = ir * width_ + ic;
      }
      pix_[static_cast<std::size_t>(r) * kCols + c] = v;
      const Eigen::Vector3d qb = q - focus_b_m(cal.mount);
      std::int32_t vb = -1;
      if (v >= 0 && cal.ray_to_pixel(Mirror::b, std::atan2(qb.z(), std::hypot(qb.x(), qb.y())), std::atan2(qb.y(), qb.x()), col, row)) {
        const int ic = static_cast<int>(std::lround(col)), ir = static_cast<int>(std::lround(row));
        if (ic >= 1 && ir >= 1 && ic + 1 < width_ && ir + 1 < height_) {
          vb = ir * width_ + ic;
          b0c = std::min(b0c, ic - 2); b0r = std::min(b0r, ir - 2); b1c = std::max(b1c, ic + 3); b1r = std::max(b1r, ir + 3);
        }
      }
      pix_b_[static_cast<std::size_t>(r) * kCols + c] = vb;
    }
  win_b_ = b1c > b0c ? PixelWindow{std::max(0, b0c), std::max(0, b0r), std::min(width_, b1c), std::min(height_, b1r)} : PixelWindow{};
}

namespace {
// The share of the grid's rows, among those with contrast beyond the line lateral = a x + b, whose
// intensity profile outward from the line Mirror B sees shifted inward against Mirror A: on a raised curb
// the mirrors see its top's edges at different distances (a ray from Mirror A's focus, 0.9 m up, passes
// over a 0.14 m top at 1.18 times the edge's distance; one from Mirror B's, 0.115 m higher, at 1.16 times:
// 2 cm nearer at 0.9 m, 3.6 cm at 1.5 m), on flat ground at the same. The profile runs from 0.05 lat to
// 0.3 + 0.3 lat beyond the line (the top's inner and outer edges); A's samples are 3x3 means, B's single
// pixels (about three times coarser on the ground). A row counts as raised when the best shift of B's
// profile is inward by at least half that (and one sample) and fits clearly better than none. Rows without contrast
// (a uniform band) say nothing about the shift (but see below); no such rows: 0. Only the line's own rows count (row_lat within tol of
// it): beside a gap's end the curb's rows are raised, but their boundary is the curb's, not the line's
// drawn along the gap's sidewalk edge, and must not vouch for it.
// A raised curb's inner line has the top's outer edge (top to road) beyond it, within the profile: a
// line along which most rows see nothing beyond is a flat edge with the road behind it (the sidewalk's
// edge in a driveway, on the curb's outer side, 0.15 m out; near a gap's start it runs on as the top's
// outer edge over the few rows where the curb still stands, and those rows are raised). So rows with a
// profile but no contrast count, and below step_min_contrast_share of the line's rows with contrast the share is
// 0 (measured with a debug print, session 21, `eval perception --only curb --verbose` seeds 1-4: true
// gray curbs 0.70-1.0 of their rows with contrast; beside a gap's start in
// component.GrayCurb.TheGapsFlatEdge... 0.02-0.14).
// A sign test besides: on flat ground the best shift is noise about zero (the boundary's texture, B's
// coarser pixels), outward about as often as inward, and a few rows still pass as raised; on a raised
// curb it is inward in nearly every row. Where more than step_max_outward_share of the rows with a shift have it
// outward, the share is 0 (measured with a debug print, session 21, `eval perception --verbose`, seed
// 1 full and --only curb seeds 1-3: true gray curbs 0-0.17 of the shifted rows outward, the two gap
// frames that passed 0.30 and 0.35, two lines 0.44 and 0.83 m off the curb 0.27 and 0.44).
constexpr int kMaxProfile = CurbGrid::kCols;
constexpr int kMinShift = -8, kMaxShift = 3;
int mean3x3(const RgbView& img, std::int32_t i) {
  const int c = i % img.width_px, r = i / img.width_px;
  int sum = 0;
  for (int dr = -1; dr <= 1; ++dr) {
    const std::uint8_t* q = img.at(c - 1, r + dr);
    for (int k = 0; k < 9; ++k) sum += q[k];
  }
  return sum / 27;
}
int intensity_at(const RgbView& img, std::int32_t i) {
  const std::uint8_t* q = img.at(i % img.width_px, i / img.width_px);
  return (q[0] + q[1] + q[2]) / 3;
}
double step_share(const RgbView& img, const CurbGrid& g, double a, double b, std::span<const float> row_lat, const CurbParams& p) {
  const double tol = p.inlier_m;
  const CurbWindowSpec& sp = g.spec();
  std::array<int, kMaxProfile> pa{}, pb{};
  int rows = 0, flat = 0, raised = 0, inward = 0, outward = 0;
  for (int r = 0; r < g.rows(); ++r) {
    const double x = sp.x0_m + r * sp.dx_m, lat = a * x + b;
    // NaN fails the comparison: a row without a boundary is not the line's either.
    if (!(std::abs(row_lat[static_cast<std::size_t>(r)] - lat) <= tol)) continue;
    const int c_line = static_cast<int>(std::lround((lat - sp.lat0_m) / sp.dlat_m));
    if (c_line < 0 || c_line >= g.cols()) continue;
    const int c0 = c_line + static_cast<int>(std::lround(0.05 * lat / sp.dlat_m));
    const int c1 = std::min(g.cols() - 1, c_line + static_cast<int>(std::lround((0.3 + 0.3 * lat) / sp.dlat_m)));
    int n = 0, lo = 255, hi = 0;
    for (int c = c0; c <= c1; ++c) {
      const std::int32_t ia = g.pixel(r, c), ib = g.pixel_b(r, c);
      if (ia < 0 || ib < 0) break;  // the profile ends where either mirror stops seeing the ground
      pa[static_cast<std::size_t>(n)] = mean3x3(img, ia);
      pb[static_cast<std::size_t>(n)] = intensity_at(img, ib);
      lo = std::min(lo, pa[static_cast<std::size_t>(n)]);
      hi = std::max(hi, pa[static_cast<std::size_t>(n)]);
      ++n;
    }
    if (n < -2 * kMinShift) continue;
    if (hi - lo < std::max(16, hi / 5)) { ++flat; continue; }
    ++rows;
    // Mean absolute difference of A's profile against B's shifted by s samples outward (B's sample k + s
    // against A's k), over the samples both have.
    double best = 1e30, at_zero = 0;
    int best_s = 0;
    for (int sh = kMinShift; sh <= kMaxShift; ++sh) {
      long sad = 0;
      int m = 0;
      for (int k = std::max(0, -sh); k < n && k + sh < n; ++k, ++m) sad += std::abs(pa[static_cast<std::size_t>(k)] - pb[static_cast<std::size_t>(k + sh)]);
      const double mean = m ? static_cast<double>(sad) / m : 1e30;
      if (sh == 0) at_zero = mean;
      if (mean < best) { best = mean; best_s = sh; }
    }
    // At least half the shift a 0.14 m curb gives (0.024 lat), and one sample.
    const int need = std::max(1, static_cast<int>(std::lround(0.012 * lat / sp.dlat_m)));
    raised += best_s <= -need && best < 0.7 * at_zero;
    inward += best_s < 0;
    outward += best_s > 0;
  }
  if (rows < p.step_min_contrast_share * (rows + flat) || outward > p.step_max_outward_share * (inward + outward)) return 0.0;
  return rows ? static_cast<double>(raised) / rows : 0.0;
}
}  // namespace

namespace {
constexpr std::uint32_t recip(int s) { return s > 0 ? static_cast<std::uint32_t>((255u * 65536u) / static_cast<unsigned>(s)) : 0u; }

// The points within tol of y = sa x + sb, in double lanes as the fit's (the AVX2 clone takes four at a time).
GD_VEC_CLONES int count_inliers(const float* __restrict x, const float* __restrict y, int n, double sa, double sb, double tol) {
  int cnt = 0;
  for (int k = 0; k < n; ++k) cnt += std::abs(y[k] - (sa * x[k] + sb)) < tol;
  return cnt;
}

// Deterministic robust line fit (pairs from the two ends, then least squares on the inliers). Lines
// passing nearer than min_dist to the vehicle centre are not candidates: a vertical object beside the
// curb (a hydrant, a post) hides the ground behind it in a wedge that fans out from the camera, and
// the wedge's edge is a radial line through the dog, often longer than the curb rows it leaves.
bool fit_line(const float* x, const float* y, int n, double tol, double min_dist, double& a, double& b, double& rms, int& inliers, double& span) {
  if (n < 2) return false;
  int best = -1;
  double ba = 0, bb = 0;
  // Pairs at least a quarter of the points apart, from anywhere: an occluding hydrant or a patch of
  // curb-coloured litter takes out a stretch of rows, not the ends.
  const int gap = std::max(1, n / 4), step = std::max(1, n / 24);
  for (int i = 0; i + gap < n; i += step)
    for (int j = i + gap; j < n; j += step) {
      if (x[j] - x[i] < 1e-3f) continue;
      const double sa = (y[j] - y[i]) / (x[j] - x[i]), sb = y[i] - sa * x[i];
      if (std::abs(sb) < min_dist * std::sqrt(1 + sa * sa)) continue;
      const int cnt = count_inliers(x, y, n, sa, sb, tol);
      if (cnt > best) { best = cnt; ba = sa; bb = sb; }
    }
  if (best < 2) return false;
  // Two rounds of least squares on the inliers of the current line.
  for (int round = 0; round < 2; ++round) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0, lo = 1e9, hi = -1e9;
    int m = 0;
    for (int k = 0; k < n; ++k) {
      if (std::abs(y[k] - (ba * x[k] + bb)) >= tol) continue;
      sx += x[k]; sy += y[k]; sxx += double(x[k]) * x[k]; sxy += double(x[k]) * y[k];
      lo = std::min<double>(lo, x[k]); hi = std::max<double>(hi, x[k]);
      ++m;
    }
    const double det = m * sxx - sx * sx;
    if (m < 2 || det <= 1e-12) return false;
    ba = (m * sxy - sx * sy) / det;
    bb = (sy - ba * sx) / m;
    span = hi - lo;
    inliers = m;
  }
  double e = 0;
  int m = 0;
  for (int k = 0; k < n; ++k) {
    const double r = y[k] - (ba * x[k] + bb);
    if (std::abs(r) < tol) { e += r * r; ++m; }
  }
  rms = m ? std::sqrt(e / m) : 1e9;
  if (std::abs(bb) < min_dist * std::sqrt(1 + ba * ba)) return false;
  a = ba;
  b = bb;
  return true;
}
}  // namespace

namespace {
// The gray curb's height check of the best line (res), written into res.step_share. Where the best
// fit's boundary jumps (boundary_jump_m) the rows are split into stretches. Beside a gap's end (the
// gap's sidewalk edge near, the curb's inner line 0.15 m nearer far) the best line may bridge the
// two (a line 1.26 m out at the dog and 5 deg off, beside a curb 1 m out: component.GrayCurb), and then
// neither part alone is a good line either (the curb's end distorts its short stretch: a first form of
// this check that fitted it alone found it 3.7 deg off): no curb. Otherwise
// the longest stretch's line, with every boundary row on it, replaces res and is height-checked with
// only its own rows (a real curb's boundary jumps where something stands in front of a stretch of it,
// or the boundary strays for a few rows). False: no raised line.
bool check_gray_height(const RgbView& img, const CurbGrid& g, const CurbParams& p, CurbScratch& s, CurbResult& res) {
  const CurbWindowSpec& sp = g.spec();
  const int rows = g.rows();
  // The rows that have a boundary, in order; s.px / s.py are free (the levels are done).
  std::array<std::int16_t, CurbGrid::kRows> at{};
  int n = 0;
  for (int r = 0; r < rows; ++r)
    if (!std::isnan(s.best_row_lat[static_cast<std::size_t>(r)])) at[static_cast<std::size_t>(n++)] = static_cast<std::int16_t>(r);
  constexpr int kSide = 5;
  auto median_of = [&](int from, int to) {  // boundary medians over at[from..to)
    std::array<float, kSide> v{};
    int m = 0;
    for (int k = std::max(0, from); k < std::min(n, to); ++k) v[static_cast<std::size_t>(m++)] = s.best_row_lat[static_cast<std::size_t>(at[static_cast<std::size_t>(k)])];
    for (int i = 1; i < m; ++i)  // insertion sort of at most kSide values
      for (int j = i; j > 0 && v[static_cast<std::size_t>(j)] < v[static_cast<std::size_t>(j - 1)]; --j) std::swap(v[static_cast<std::size_t>(j)], v[static_cast<std::size_t>(j - 1)]);
    return m ? v[static_cast<std::size_t>(m / 2)] : std::numeric_limits<float>::quiet_NaN();
  };
  // Stretch boundaries: indices into at[] where a new stretch begins (at most one per kSide rows).
  std::array<int, CurbGrid::kRows + 1> cut{};
  int n_cut = 0;
  cut[static_cast<std::size_t>(n_cut++)] = 0;
  for (int k = kSide; k + kSide <= n; ++k) {
    if (k - cut[static_cast<std::size_t>(n_cut - 1)] < kSide) continue;
    if (std::abs(median_of(k, k + kSide) - median_of(k - kSide, k)) > p.boundary_jump_m) cut[static_cast<std::size_t>(n_cut++)] = k;
  }
  cut[static_cast<std::size_t>(n_cut)] = n;
  if (n_cut == 1) {
    res.step_share = static_cast<float>(step_share(img, g, res.slope, res.offset_m, s.best_row_lat, p));
    return res.step_share >= p.step_min_share;
  }
  res.step_share = 0;
  int pick = 0;
  for (int c = 1; c < n_cut; ++c)
    if (cut[static_cast<std::size_t>(c + 1)] - cut[static_cast<std::size_t>(c)] > cut[static_cast<std::size_t>(pick + 1)] - cut[static_cast<std::size_t>(pick)]) pick = c;
  const int k0 = cut[static_cast<std::size_t>(pick)], k1 = cut[static_cast<std::size_t>(pick + 1)];
  if (k1 - k0 < p.min_points) return false;
  // The longest stretch's own line, then every boundary row on it (the curb on both sides of what
  // stood in front of it), fitted again: grown three times (a short stretch's slope is off enough to
  // miss the far rows of the same curb). gather() puts the rows of at[k_from..k_to) that lie within
  // inlier_m of the line (any, when all) into s.px / s.py and their boundaries into lat.
  std::array<float, CurbGrid::kRows> lat{};
  double a = 0, b = 0, rms = 0, span = 0;
  int inl = 0, m = 0;
  auto gather = [&](int k_from, int k_to, bool all) {
    lat.fill(std::numeric_limits<float>::quiet_NaN());
    m = 0;
    for (int k = k_from; k < k_to; ++k) {
      const int r = at[static_cast<std::size_t>(k)];
      const float x = static_cast<float>(sp.x0_m + r * sp.dx_m), y = s.best_row_lat[static_cast<std::size_t>(r)];
      if (!all && !(std::abs(y - (a * x + b)) < p.inlier_m)) continue;
      s.px[static_cast<std::size_t>(m)] = x;
      s.py[static_cast<std::size_t>(m)] = lat[static_cast<std::size_t>(r)] = y;
      ++m;
    }
    return fit_line(s.px.data(), s.py.data(), m, p.inlier_m, p.min_distance_m, a, b, rms, inl, span);
  };
  if (!gather(k0, k1, true)) return false;
  for (int round = 0; round < 3; ++round)
    if (!gather(0, n, false)) return false;
  // A line bridging two stretches holds more rows than either stretch's own: the window sees two
  // things (measured with a debug print while writing this, session 15: on real gray curbs of the
  // curb evaluation's seeds the grown line held as many rows as the best line, within a few; beside
  // the component test's gap end, 1.6 m ahead, 32 against the bridge's 42).
  if (10 * inl < 9 * res.inliers) return false;
  if (inl < p.min_points || span < p.min_span_m) return false;
  const double share = step_share(img, g, a, b, lat, p);
  if (share < p.step_min_share) return false;
  res.slope = a;
  res.offset_m = b;
  res.rms_m = rms;
  res.points = m;
  res.inliers = inl;
  res.step_share = static_cast<float>(share);
  return true;
}
}  // namespace

namespace {
// A gray run darker than the learned range (c its last sample, face_i its mean intensity) is still the
// curb's face when the top shows beyond it within the face's reach on the ground: `run` samples gray
// (or clipped: a sunlit top brighter than the camera's range has lost its colour) and lit, at least
// twice the face and the middle of the learned range over the sidewalk inside. Beside the dog (0.3 m)
// the face is in shade while the sidewalk and the top are in the sun: the face alone reads 0.1-0.3 of
// the sidewalk. A top is horizontal like the sidewalk, so it keeps its ratio to it (gray concrete
// 0.8-1.2) where the road seen through a gap stays dark (asphalt about 0.3 in the same light, near the
// range's bottom: a bound at the minimum let the road's own noise pass, stress 1003's teaching at a
// driveway's start took a line 7 deg off so).
bool lit_top_beyond(const std::uint8_t* row, const std::uint8_t* irow, const CurbGrid& g, int r, int c, float side_mean, float face_i, int lo,
                    int hi, const CurbParams& p) {
  const CurbWindowSpec& sp = g.spec();
  const double lat = sp.lat0_m + c * sp.dlat_m;
  const int reach = c + static_cast<int>(std::lround((p.face_reach * lat + 0.02) / sp.dlat_m));
  const float need = std::max(2.0f * face_i, 0.5f * (p.intensity_ratio_min + p.intensity_ratio_max) * side_mean);
  int lit = 0;
  for (int q = c + 1; q <= std::min(reach + p.run, g.cols() - 1); ++q) {
    if (g.pixel(r, q) < 0) return false;
    const bool clipped = row[q] == 0;  // seen and no colour: clipped (a gray curb's test passes every hue)
    const bool top = (clipped || (row[q] >= lo && row[q] <= hi)) && static_cast<float>(irow[q]) >= need;
    lit = top ? lit + 1 : 0;
    if (lit == p.run) return q - p.run + 1 <= reach;
  }
  return false;
}
}  // namespace

CurbResult detect_curb(const RgbView& img, const CurbGrid& g, const CurbParams& p, CurbScratch& s) {
  CurbResult res;
  if (g.rows() == 0 || img.width_px != g.width_px() || img.height_px != g.height_px()) { res.status = DetectionStatus::fail(Reason::not_in_window); return res; }
  const HueSatTest test(p.color);
  const int rows = g.rows(), cols = g.cols();
  // Per sample: the saturation of the 3x3 mean colour where the hue passes (1..255), else 0.
  int seen = 0;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const std::int32_t i = g.pixel(r, c);
      std::uint8_t v = 0, iv = 0;
      if (i >= 0) {
        ++seen;
        const int col = i % img.width_px, row = i / img.width_px;
        // 3x3 mean colour; 5x5 for a gray curb, whose saturation differs from the sidewalk's by little more
        // than the noise of one pixel.
        int R = 0, G = 0, B = 0;
        const int rad = (p.color.any_hue && col >= 2 && row >= 2 && col + 2 < img.width_px && row + 2 < img.height_px) ? 2 : 1;
        for (int dr = -rad; dr <= rad; ++dr) {
          const std::uint8_t* q = img.at(col - rad, row + dr);
          for (int dc = 0; dc <= 2 * rad; ++dc) { R += q[3 * dc]; G += q[3 * dc + 1]; B += q[3 * dc + 2]; }
        }
        if (rad == 2) { R = R * 9 / 25; G = G * 9 / 25; B = B * 9 / 25; }
        const int sum = R + G + B, m = std::min(R, std::min(G, B)), mx = std::max(R, std::max(G, B));
        iv = static_cast<std::uint8_t>(std::min(255, sum / 27));
        // A clipped sample has lost its colour (an overexposed sidewalk reads as gray): no evidence. A
        // colourful curb's sunlit top often clips in its strongest channel alone (a red curb at R = 255,
        // G and B low): its hue stands and its saturation reads low, never high, so it still tells a
        // colourful curb from the sidewalk. For a gray curb, whose test is S below a bound, it would not.
        const int mid = sum - m - mx;
        const bool clipped = p.color.any_hue ? mx >= 9 * 245 : mid >= 9 * 245;
        if (sum > 0 && !clipped && test.hue_ok(R, G, B)) {
          const int s8 = 255 - static_cast<int>((static_cast<std::uint64_t>(3 * m) * recip(sum)) >> 16);
          v = static_cast<std::uint8_t>(std::clamp(s8, 1, 255));
        }
      }
      s.s8[static_cast<std::size_t>(r) * CurbGrid::kCols + c] = v;
      s.i8[static_cast<std::size_t>(r) * CurbGrid::kCols + c] = iv;
    }
  if (seen < p.min_points * p.run) { res.status = DetectionStatus::fail(Reason::not_in_window); return res; }
  // The separating bound: a colourful curb is more saturated than the sidewalk (vary S_min, Alg 6.2); a
  // gray one is less (vary S_max).
  const bool vary_max = p.color.any_hue;
  const float learned = vary_max ? p.color.s_max : p.color.s_min;
  Reason why = Reason::too_few_points;
  const int steps = std::max(1, p.steps);
  // A colourful curb is looked for below its learned S_max first, then, while no line holds most of the
  // rows, below S_max raised in steps and at last with no upper bound; the best fit of all wins. Its
  // face in shade or a low sun often reads more saturated than the spot it was learned from (a curb
  // learned at 0.60-0.70 reads 0.70-0.80), but a red hydrant in front of it reads more still: with no
  // upper bound the hydrant's near boundary, stretched outward by the ground projection, can make a
  // longer line than the curb rows it hides. Below the learned S_max alone such a curb leaves only
  // scattered edge samples, which can line up along the grid's far edge (default variant 1003 taught
  // a line 1.86 m out beside the true one at 1.43 m).
  constexpr int kUpperLevels = 4;
  constexpr float kUpperStep = 0.1f;
  const int levels = vary_max ? 1 : kUpperLevels;
  // Each look runs the levels over the rows from their start column; a gray line the height check
  // refuses is looked past (at its end), at most looks_beyond_flat times.
  s.start_col.fill(0);
  for (int look = 0;; ++look) {
    bool any = false;
    double best_rms = 1e9;
    int best_inliers = 0;
    for (int k = 0; k < levels * steps; ++k) {
      const int ks = k % steps, level = k / steps;
      if (ks == 0 && level > 0 && 2 * best_inliers >= rows) break;
      const float f = steps == 1 ? 1.0f : (1.0f - p.s_spread) + 2.0f * p.s_spread * static_cast<float>(ks) / static_cast<float>(steps - 1);
      const float bound = std::clamp(learned * f, 0.0f, 1.0f);
      const int lo = vary_max ? 1 : std::max(1, static_cast<int>(std::lround(bound * 255)));
      const float upper = level + 1 < kUpperLevels ? std::min(1.0f, p.color.s_max + kUpperStep * static_cast<float>(level)) : 1.0f;
      const int hi = vary_max ? std::max(1, static_cast<int>(std::lround(bound * 255))) : static_cast<int>(std::lround(upper * 255));
      if (hi < lo) continue;
      int n = 0, n_face = 0;
      s.row_lat.fill(std::numeric_limits<float>::quiet_NaN());
      for (int r = 0; r < rows; ++r) {
        const std::uint8_t* row = s.s8.data() + static_cast<std::size_t>(r) * CurbGrid::kCols;
        const std::uint8_t* irow = s.i8.data() + static_cast<std::size_t>(r) * CurbGrid::kCols;
        int runlen = 0;
        bool face = false;
        for (int c = s.start_col[static_cast<std::size_t>(r)]; c < cols; ++c) {
          if (g.pixel(r, c) < 0) { runlen = 0; continue; }
          const bool in = row[c] >= lo && row[c] <= hi;
          runlen = in ? runlen + 1 : 0;
          if (runlen == p.run) {
            const int c0 = c - p.run + 1;
            if (c0 == 0) break;  // curb colour from the first sample on: the dog's side is not sidewalk here
            if (p.intensity_ratio_max < 1e8f) {
              // Brightness over the sidewalk just inside; not a curb (the road through a gap): scan on.
              int side = 0, curb = 0, ns = 0;
              for (int q = std::max(0, c0 - 4); q < c0 - 1; ++q) { side += irow[q]; ++ns; }
              for (int q = c0; q <= c; ++q) curb += irow[q];
              const float side_mean = ns ? static_cast<float>(side) / static_cast<float>(ns) : 0.0f;
              const float curb_mean = static_cast<float>(curb) / static_cast<float>(p.run);
              const float ratio = side_mean > 0 ? curb_mean / side_mean : 0.0f;
              if (ratio < p.intensity_ratio_min && p.face_reach > 0 && lit_top_beyond(row, irow, g, r, c, side_mean, curb_mean, lo, hi, p))
                face = true;
              else if (ratio < p.intensity_ratio_min || ratio > p.intensity_ratio_max) {
                runlen = 0;
                continue;
              }
            }
            s.px[n] = static_cast<float>(g.spec().x0_m + r * g.spec().dx_m);
            s.py[n] = static_cast<float>(g.spec().lat0_m + (c0 - 0.5) * g.spec().dlat_m);
            s.row_lat[static_cast<std::size_t>(r)] = s.py[n];
            s.pt_row[static_cast<std::size_t>(n)] = static_cast<std::int16_t>(r);
            s.pt_face[static_cast<std::size_t>(n)] = face;
            n_face += face;
            ++n;
            break;
          }
        }
      }
      // Face rows (a face in shade, found by its lit top) must make a curb line of their own where they
      // are a minority: a face runs along the curb, while the curb's end at a gap's start (the road, then
      // the end face and top) gives a few rows along a radial line from the curb to the gap's edge,
      // which bridge the two for the fit (stress 1003's teaching: 11 such rows between 37 of the curb
      // and 33 of the gap's edge, a line 7 deg off). A radial line passes through the dog: no line.
      if (n_face > 0 && 2 * n_face < n) {
        std::array<float, CurbGrid::kRows> fx{}, fy{};
        int m = 0;
        for (int k2 = 0; k2 < n; ++k2) {
          const auto sk = static_cast<std::size_t>(k2);
          if (!s.pt_face[sk]) continue;
          fx[static_cast<std::size_t>(m)] = s.px[sk];
          fy[static_cast<std::size_t>(m)] = s.py[sk];
          ++m;
        }
        double fa = 0, fb = 0, frms = 0, fspan = 0;
        int finl = 0;
        // Half the points and span of a curb line: the curb's start beside a gap's end, in the window's
        // last 0.5 m, gives fewer (component.GrayCurb.AGapEndingInTheWindow..., the gap ending 1.6 m
        // ahead: 13 face rows over 0.46 m, all on the curb; dropped, the rest bridged to the gap's edge).
        const bool own_line = fit_line(fx.data(), fy.data(), m, p.inlier_m, p.min_distance_m, fa, fb, frms, finl, fspan) && finl >= p.min_points / 2 &&
                              fspan >= p.min_span_m / 2;
        if (!own_line) {
          m = 0;
          for (int k2 = 0; k2 < n; ++k2) {
            const auto sk = static_cast<std::size_t>(k2);
            if (s.pt_face[sk]) {
              s.row_lat[static_cast<std::size_t>(s.pt_row[sk])] = std::numeric_limits<float>::quiet_NaN();
              continue;
            }
            const auto sm = static_cast<std::size_t>(m);
            s.px[sm] = s.px[sk], s.py[sm] = s.py[sk], s.pt_row[sm] = s.pt_row[sk], s.pt_face[sm] = false;
            ++m;
          }
          n = m;
        }
      }
      if (n < p.min_points) continue;
      double a = 0, b = 0, rms = 0, span = 0;
      int inl = 0;
      if (!fit_line(s.px.data(), s.py.data(), n, p.inlier_m, p.min_distance_m, a, b, rms, inl, span)) continue;
      if (inl < p.min_points || span < p.min_span_m || inl < n / 3) { why = Reason::ambiguous; continue; }
      // Rank by fitting error, penalized by the share of rows that are not inliers.
      const double score = rms + 0.02 * (1.0 - static_cast<double>(inl) / rows);
      if (score < best_rms) {
        best_rms = score;
        any = true;
        res.slope = a;
        res.offset_m = b;
        res.rms_m = rms;
        res.points = n;
        res.inliers = inl;
        res.s_bound = bound;
        best_inliers = inl;
        s.best_row_lat = s.row_lat;
      }
    }
    // Beyond a refused flat line nothing fits: still no curb (a gap), not a bad line.
    if (!any) { res.status = DetectionStatus::fail(look > 0 ? Reason::too_few_points : why); return res; }
    if (!p.color.any_hue || p.step_min_share <= 0 || check_gray_height(img, g, p, s, res)) {
      if (look == 0 || res.inliers >= p.beyond_min_row_share * rows) break;
      res.status = DetectionStatus::fail(Reason::too_few_points);
      return res;
    }
    // Refused as flat. Its rows are scanned again from where their gray run ends (the far side of a
    // shadow band, the sidewalk again): a curb beyond is found there; through a gap the run reaches the
    // window's end and the row has nothing more.
    if (look >= p.looks_beyond_flat) { res.status = DetectionStatus::fail(Reason::too_few_points); return res; }
    const int gray_hi = std::max(1, static_cast<int>(std::lround(res.s_bound * 255)));
    int moved = 0;
    for (int r = 0; r < rows; ++r) {
      const float lat = s.best_row_lat[static_cast<std::size_t>(r)];
      const double x = g.spec().x0_m + r * g.spec().dx_m;
      // Only beyond the refused line: a row off it is not looked at again (what it held was no better).
      if (!(std::abs(lat - (res.slope * x + res.offset_m)) <= p.inlier_m)) { s.start_col[static_cast<std::size_t>(r)] = static_cast<std::int16_t>(cols); continue; }
      int c = static_cast<int>(std::lround((lat - g.spec().lat0_m) / g.spec().dlat_m + 0.5));
      const std::uint8_t* row = s.s8.data() + static_cast<std::size_t>(r) * CurbGrid::kCols;
      const std::uint8_t* irow = s.i8.data() + static_cast<std::size_t>(r) * CurbGrid::kCols;
      // The same surface in the same light: gray, and from 5 samples in (past a shadow's penumbra, which
      // the sample means blur over a few cm) within a fifth of the brightness there. A shadowed sidewalk
      // ends at the curb's face (darker, or its sunlit top brighter) even when both read gray.
      const int c_ref = c + 5;
      int i_ref = -1;
      for (; c < cols && g.pixel(r, c) >= 0 && row[c] >= 1 && row[c] <= gray_hi; ++c) {
        if (c == c_ref) i_ref = irow[c];
        if (i_ref >= 0 && 5 * std::abs(irow[c] - i_ref) > i_ref) break;
      }
      s.start_col[static_cast<std::size_t>(r)] = static_cast<std::int16_t>(std::min(c, cols));
      ++moved;
    }
    if (moved < p.min_points) { res.status = DetectionStatus::fail(Reason::too_few_points); return res; }
    ++res.flat_refused;
    res.step_share = -1;
  }
  // Back to the vehicle frame: y = side * (a x + b).
  res.heading_rad = std::atan(g.spec().side * res.slope);
  res.distance_m = std::abs(res.offset_m) / std::sqrt(1 + res.slope * res.slope);
  const float conf = static_cast<float>(std::clamp(static_cast<double>(res.inliers) / rows, 0.0, 1.0) * std::clamp(1.0 - res.rms_m / p.inlier_m, 0.1, 1.0));
  res.status = DetectionStatus::success(conf);
  return res;
}

}  // namespace gd::vision
