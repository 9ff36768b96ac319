// Ground matching: geometric construction and the calibration-line learning of Alg 6.4.
#include "ground_matching.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <vector>
#include <cassert>
#include <cmath>

namespace gd::vision {

PixelWindow obstacle_window(const PanoCalibration& cal, double near_m, double far_m, double half_m) {
  double c0 = 1e9, r0 = 1e9, c1 = -1e9, r1 = -1e9;
  for (int i = 0; i <= 20; ++i) {
    for (int j = 0; j <= 20; ++j) {
      const double x = near_m + (far_m - near_m) * i / 20.0, y = -half_m + 2 * half_m * j / 20.0;
      const Eigen::Vector3d pm = vehicle_to_mirror(cal.mount, {x, y, 0});
      double col = 0, row = 0;
      if (!cal.ray_to_pixel(Mirror::a, std::atan2(pm.z(), std::hypot(pm.x(), pm.y())), std::atan2(pm.y(), pm.x()), col, row)) continue;
      c0 = std::min(c0, col); r0 = std::min(r0, row); c1 = std::max(c1, col); r1 = std::max(r1, row);
    }
  }
  PixelWindow w;
  if (c1 < c0) return w;
  w.col0 = std::max(0, static_cast<int>(std::floor(c0)));
  w.row0 = std::max(0, static_cast<int>(std::floor(r0)));
  w.col1 = std::min(cal.width_px, static_cast<int>(std::ceil(c1)) + 1);
  w.row1 = std::min(cal.height_px, static_cast<int>(std::ceil(r1)) + 1);
  w.col1 = std::min(w.col1, w.col0 + GroundMatchTable::kMaxWidth);
  w.row1 = std::min(w.row1, w.row0 + GroundMatchTable::kMaxHeight);
  return w;
}

void GroundMatchTable::reset(const PixelWindow& win) {
  assert(win.width() <= kMaxWidth && win.height() <= kMaxHeight);
  win_ = win;
  sum_col_.fill(0);
  sum_row_.fill(0);
  count_.fill(0);
}

bool GroundMatchTable::lookup(int col, int row, double& bc, double& br) const {
  if (col < win_.col0 || col >= win_.col1 || row < win_.row0 || row >= win_.row1) return false;
  const int i = (row - win_.row0) * kMaxWidth + (col - win_.col0);
  if (count_[i] == 0) return false;
  bc = sum_col_[i] / count_[i];
  br = sum_row_[i] / count_[i];
  return true;
}

void GroundMatchTable::add(int col, int row, double bc, double br) {
  if (col < win_.col0 || col >= win_.col1 || row < win_.row0 || row >= win_.row1) return;
  const int i = (row - win_.row0) * kMaxWidth + (col - win_.col0);
  if (count_[i] == 0xFFFF) return;
  sum_col_[i] += static_cast<float>(bc);
  sum_row_[i] += static_cast<float>(br);
  ++count_[i];
}

int GroundMatchTable::entries() const {
  int n = 0;
  for (int r = 0; r < win_.height(); ++r)
    for (int c = 0; c < win_.width(); ++c) n += count_[r * kMaxWidth + c] > 0;
  return n;
}

void build_geometric(const PanoCalibration& cal, GroundMatchTable& t) {
  const PixelWindow& w = t.window();
  for (int r = w.row0; r < w.row1; ++r) {
    for (int c = w.col0; c < w.col1; ++c) {
      double alpha = 0, theta = 0;
      if (cal.pixel_to_ray(c, r, alpha, theta) != Mirror::a) continue;
      Eigen::Vector2d g;
      if (!ground_point_v(cal.mount, false, alpha, theta, g)) continue;
      const Eigen::Vector3d pb = vehicle_to_mirror(cal.mount, {g.x(), g.y(), 0}) - focus_b_m(cal.mount);
      double bc = 0, br = 0;
      if (!cal.ray_to_pixel(Mirror::b, std::atan2(pb.z(), std::hypot(pb.x(), pb.y())), std::atan2(pb.y(), pb.x()), bc, br)) continue;
      t.add(c, r, bc, br);
    }
  }
}

namespace {

// How blue a pixel is: its blue chromaticity above 0.45, x 255. Chromaticity, not a difference, so that the
// line reads the same in sun and in shadow (the dog's own shadow lies across it when it is close).
double chroma(const RgbView& img, int c, int r) {
  const std::uint8_t* p = img.at(c, r);
  const int sum = p[0] + p[1] + p[2];
  if (sum < 40) return -100;  // too dark to tell a colour
  return (static_cast<double>(p[2]) / sum - 0.45) * 255.0;
}
double strength(const RgbView& img, double col, double row) {
  const int c0 = static_cast<int>(std::floor(col)), r0 = static_cast<int>(std::floor(row));
  if (c0 < 0 || r0 < 0 || c0 + 1 >= img.width_px || r0 + 1 >= img.height_px) return -100;
  const double fc = col - c0, fr = row - r0;
  return (1 - fr) * ((1 - fc) * chroma(img, c0, r0) + fc * chroma(img, c0 + 1, r0)) +
         fr * ((1 - fc) * chroma(img, c0, r0 + 1) + fc * chroma(img, c0 + 1, r0 + 1));
}

// The run of line pixels along azimuth theta that contains radius r_seed (or, with r_seed < 0, the first
// run scanning inward from r_hi), as sub-pixel radii [lo, hi] at half the run's peak. False if none, or if
// the run is longer than max_len (the line lies along the azimuth: no single crossing).
bool radial_run(const RgbView& img, double cx, double cy, double theta, double r_lo, double r_hi, double r_seed, double margin,
                double max_len, double& lo, double& hi) {
  const double dc = std::cos(theta), dr = std::sin(theta), step = 0.25;
  auto at = [&](double r) { return strength(img, cx + r * dc, cy + r * dr); };
  double start = r_seed;
  if (start < 0) {
    for (double r = r_hi; r >= r_lo; r -= step)
      if (at(r) > margin) { start = r; break; }
    if (start < 0) return false;
  } else if (at(start) <= margin) {
    return false;
  }
  double a = start, b = start, peak = at(start);
  while (a - step >= r_lo && at(a - step) > margin) { a -= step; peak = std::max(peak, at(a)); if (start - a > max_len) return false; }
  while (b + step <= r_hi && at(b + step) > margin) { b += step; peak = std::max(peak, at(b)); if (b - start > max_len) return false; }
  // A run that reaches within 3 px of the scan's ends (the mirror rims) may be cut there: its centre would be biased.
  if (a - step < r_lo + 3 || b + step > r_hi - 3) return false;
  // Half-peak crossings just outside the run, by linear interpolation.
  const double half = 0.5 * peak;
  for (lo = a; lo - step >= r_lo && at(lo - step) > half; lo -= step) {}
  {
    const double s0 = at(lo - step), s1 = at(lo);
    lo = s1 > s0 ? lo - step + step * (half - s0) / (s1 - s0) : lo;
  }
  for (hi = b; hi + step <= r_hi && at(hi + step) > half; hi += step) {}
  {
    const double s0 = at(hi), s1 = at(hi + step);
    hi = s0 > s1 ? hi + step * (s0 - half) / (s0 - s1) : hi;
  }
  return hi - lo <= max_len && hi > lo;
}

}  // namespace

int LineCorrespondences::record(const RgbView& img, const PanoCalibration& cal, const PixelWindow& w, int margin) {
  const double cx = cal.center_col_px, cy = cal.center_row_px;
  // Radii and azimuths the window spans in Mirror A.
  double r_min = 1e9, r_max = 0;
  double th_lo = 1e9, th_hi = -1e9;
  for (int r = w.row0; r < w.row1; r += 2)
    for (int c = w.col0; c < w.col1; c += 2) {
      const double rr = std::hypot(c - cx, r - cy), th = std::atan2(r - cy, c - cx);
      r_min = std::min(r_min, rr); r_max = std::max(r_max, rr);
      th_lo = std::min(th_lo, th); th_hi = std::max(th_hi, th);
    }
  // Scan all of Mirror A along each azimuth (a crossing at the window's edge must not look cut), keep the
  // crossings within the window's radii.
  int added = 0;
  const int b0 = static_cast<int>(std::floor((th_lo + M_PI) / (2 * M_PI) * kBins)), b1 = static_cast<int>(std::ceil((th_hi + M_PI) / (2 * M_PI) * kBins));
  for (int b = b0; b <= b1; ++b) {
    const int bin = ((b % kBins) + kBins) % kBins;
    const double theta = -M_PI + (bin + 0.5) * 2 * M_PI / kBins;
    double a_lo = 0, a_hi = 0, c_lo = 0, c_hi = 0;
    // Short runs only: a crossing at a shallow angle spreads over many pixels and has no sharp centre.
    if (!radial_run(img, cx, cy, theta, cal.rim_b_px + 2, cal.rim_a_px - 2, -1, margin, 40, a_lo, a_hi)) continue;
    if (0.5 * (a_lo + a_hi) < r_min - 30 || 0.5 * (a_lo + a_hi) > r_max + 30) continue;
    if (!radial_run(img, cx, cy, theta, 3, cal.rim_b_px - 2, -1, margin, 14, c_lo, c_hi)) continue;
    if (n_[bin] >= kPerBin) continue;
    pairs_[bin][n_[bin]++] = {static_cast<float>(0.5 * (a_lo + a_hi)), static_cast<float>(0.5 * (c_lo + c_hi))};
    ++added;
  }
  return added;
}

int LineCorrespondences::observations() const {
  int n = 0;
  for (std::uint8_t k : n_) n += k;
  return n;
}

namespace {

// A bin's crossings, cleaned: a cubic r_B(r_A) fitted by least squares, the worst pair dropped while it is
// off by more than 0.4 px (a crossing cut by an occlusion or a rim). Valid only between the kept r_A's.
struct BinFit {
  bool ok = false;
  double lo = 0, hi = 0, mid = 0, half = 1;
  Eigen::Vector4d c = Eigen::Vector4d::Zero();
  std::vector<double> kept_ra;  // sorted
  double eval(double ra) const {
    const double t = (ra - mid) / half;
    return c(0) + t * (c(1) + t * (c(2) + t * c(3)));
  }
};

BinFit fit_bin(std::vector<std::pair<double, double>> pts) {
  BinFit f;
  while (pts.size() >= 6) {
    double lo = 1e9, hi = -1e9;
    for (const auto& p : pts) { lo = std::min(lo, p.first); hi = std::max(hi, p.first); }
    if (hi - lo < 1e-6) return f;
    f.mid = 0.5 * (lo + hi);
    f.half = 0.5 * (hi - lo);
    Eigen::MatrixXd A(pts.size(), 4);
    Eigen::VectorXd b(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double t = (pts[i].first - f.mid) / f.half;
      A.row(i) << 1, t, t * t, t * t * t;
      b(i) = pts[i].second;
    }
    f.c = A.colPivHouseholderQr().solve(b);
    std::size_t worst = 0;
    double wr = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double r = std::abs(f.eval(pts[i].first) - pts[i].second);
      if (r > wr) { wr = r; worst = i; }
    }
    if (wr <= 0.4) {
      f.ok = true;
      f.lo = lo;
      f.hi = hi;
      for (const auto& p : pts) f.kept_ra.push_back(p.first);
      std::sort(f.kept_ra.begin(), f.kept_ra.end());
      return f;
    }
    pts.erase(pts.begin() + static_cast<std::ptrdiff_t>(worst));
  }
  return f;
}

bool bin_value(const BinFit& f, double ra, double max_gap, double& rb) {
  if (!f.ok || ra < f.lo || ra > f.hi) return false;
  const auto it = std::lower_bound(f.kept_ra.begin(), f.kept_ra.end(), ra);
  if (it != f.kept_ra.begin() && it != f.kept_ra.end() && *it - *(it - 1) > max_gap) return false;  // no crossing near
  rb = f.eval(ra);
  return true;
}

}  // namespace

void LineCorrespondences::fill(const PanoCalibration& cal, GroundMatchTable& t, double max_gap) const {
  const PixelWindow& w = t.window();
  const double cx = cal.center_col_px, cy = cal.center_row_px;
  std::vector<BinFit> fits(kBins);
  for (int b = 0; b < kBins; ++b) {
    std::vector<std::pair<double, double>> pts;
    for (int k = 0; k < n_[b]; ++k) pts.emplace_back(pairs_[b][k].r_a, pairs_[b][k].r_b);
    fits[b] = fit_bin(pts);
  }
  for (int r = w.row0; r < w.row1; ++r) {
    for (int c = w.col0; c < w.col1; ++c) {
      const double ra = std::hypot(c - cx, r - cy);
      if (ra <= cal.rim_b_px + 2 || ra >= cal.rim_a_px - 2) continue;
      const double theta = std::atan2(r - cy, c - cx);
      const double u = (theta + M_PI) / (2 * M_PI) * kBins - 0.5;  // position between bin centres
      const int i0 = static_cast<int>(std::floor(u));
      const double f = u - i0;
      const int b0 = ((i0 % kBins) + kBins) % kBins, b1 = (b0 + 1) % kBins;
      double rb0 = 0, rb1 = 0;
      const bool ok0 = bin_value(fits[b0], ra, max_gap, rb0), ok1 = bin_value(fits[b1], ra, max_gap, rb1);
      double rb = 0;
      if (ok0 && ok1) rb = (1 - f) * rb0 + f * rb1;
      else if (ok0 && f < 0.5) rb = rb0;
      else if (ok1 && f >= 0.5) rb = rb1;
      else continue;
      t.add(c, r, cx + rb * std::cos(theta), cy + rb * std::sin(theta));
    }
  }
}

}  // namespace gd::vision
