// Mirror rings: radial scans for the dark surround (rim A) and for the strongest circular edge inside (rim B),
// each fitted as a circle with outliers rejected; the two must be concentric.
#include "mirror_rings.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace gd::vision {

Circle fit_circle(const double* x, const double* y, int n) {
  Circle c;
  if (n < 3) return c;
  // Algebraic (Kasa): x^2 + y^2 + D x + E y + F = 0.
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    A(i, 0) = x[i]; A(i, 1) = y[i]; A(i, 2) = 1;
    b(i) = -(x[i] * x[i] + y[i] * y[i]);
  }
  const Eigen::Vector3d s = A.colPivHouseholderQr().solve(b);
  double cx = -s(0) / 2, cy = -s(1) / 2, r = std::sqrt(std::max(0.0, cx * cx + cy * cy - s(2)));
  // Geometric refinement (Gauss-Newton on distance residuals).
  for (int it = 0; it < 10; ++it) {
    Eigen::MatrixXd J(n, 3);
    Eigen::VectorXd res(n);
    for (int i = 0; i < n; ++i) {
      const double dx = x[i] - cx, dy = y[i] - cy, d = std::max(1e-9, std::hypot(dx, dy));
      res(i) = d - r;
      J(i, 0) = -dx / d; J(i, 1) = -dy / d; J(i, 2) = -1;
    }
    const Eigen::Vector3d step = (J.transpose() * J).ldlt().solve(-J.transpose() * res);
    cx += step(0); cy += step(1); r += step(2);
    if (step.norm() < 1e-9) break;
  }
  double ss = 0;
  for (int i = 0; i < n; ++i) ss += std::pow(std::hypot(x[i] - cx, y[i] - cy) - r, 2);
  c = {cx, cy, r, n, std::sqrt(ss / n)};
  return c;
}

namespace {

// Fits a circle, then drops points farther than `tol` and refits, until stable.
Circle robust_fit(std::vector<double> x, std::vector<double> y, double tol) {
  Circle c = fit_circle(x.data(), y.data(), static_cast<int>(x.size()));
  for (int round = 0; round < 5; ++round) {
    std::vector<double> kx, ky;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (std::abs(std::hypot(x[i] - c.col_px, y[i] - c.row_px) - c.radius_px) < tol) { kx.push_back(x[i]); ky.push_back(y[i]); }
    if (kx.size() < 8 || kx.size() == x.size()) break;
    x = kx; y = ky;
    c = fit_circle(x.data(), y.data(), static_cast<int>(x.size()));
  }
  return c;
}

// Smoothed luma at a real-valued position (bilinear).
double luma_at(const RgbView& img, double c, double r) {
  const int c0 = static_cast<int>(std::floor(c)), r0 = static_cast<int>(std::floor(r));
  if (c0 < 0 || r0 < 0 || c0 + 1 >= img.width_px || r0 + 1 >= img.height_px) return -1;
  const double fc = c - c0, fr = r - r0;
  return (1 - fr) * ((1 - fc) * img.luma(c0, r0) + fc * img.luma(c0 + 1, r0)) + fr * ((1 - fc) * img.luma(c0, r0 + 1) + fc * img.luma(c0 + 1, r0 + 1));
}

}  // namespace

MirrorRings find_mirror_rings(const RgbView& img, const RingSearch& cfg) {
  MirrorRings out;
  if (!img.data || img.width_px < 64 || img.height_px < 64) { out.reason = "image too small"; return out; }
  // 1. Rim A: walking inward from the border of the image, the first run of lit pixels. Rays whose first
  //    in-image pixel is already lit (the rim lies outside the image there) give no point.
  double cx = 0.5 * (img.width_px - 1), cy = 0.5 * (img.height_px - 1);
  Circle a;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<double> xs, ys;
    const double rmax = std::hypot(img.width_px, img.height_px);
    for (int k = 0; k < cfg.rays; ++k) {
      const double th = 2 * M_PI * k / cfg.rays, dc = std::cos(th), dr = std::sin(th);
      double r = rmax;
      while (r > 0 && !img.contains(static_cast<int>(cx + r * dc), static_cast<int>(cy + r * dr))) r -= 1;
      if (r <= 0) continue;
      const double r_start = r;
      int run = 0;
      double first = -1;
      for (; r > 0; r -= 0.5) {
        const double v = luma_at(img, cx + r * dc, cy + r * dr);
        if (v > cfg.dark_level) { if (run++ == 0) first = r; if (run >= 6) break; }
        else run = 0;
      }
      if (first < 0 || r_start - first < 2.0) continue;  // lit right at the image border: rim outside the image
      // Sub-pixel: where the luma crosses half the step between surround and inside.
      const double lo = luma_at(img, cx + (first + 3) * dc, cy + (first + 3) * dr), hi = luma_at(img, cx + (first - 3) * dc, cy + (first - 3) * dr);
      const double half = 0.5 * (lo + hi);
      double edge = first;
      for (double rr = first + 3; rr > first - 3; rr -= 0.05) {
        if (luma_at(img, cx + rr * dc, cy + rr * dr) >= half) { edge = rr; break; }
      }
      xs.push_back(cx + edge * dc);
      ys.push_back(cy + edge * dr);
    }
    if (xs.size() < 20) { out.reason = "no dark surround found: is this an omni-image of the two-mirror camera?"; return out; }
    a = robust_fit(xs, ys, 2.0);
    cx = a.col_px;
    cy = a.row_px;
  }
  out.rim_a = a;
  // 2. Rim B: along each ray from the centre, the strongest luma step between the search bounds. Scene
  //    edges also give steps, so the circle is found by RANSAC and then refined on its inliers.
  std::vector<double> bx, by;
  const double r0 = cfg.b_min_frac * a.radius_px, r1 = cfg.b_max_frac * a.radius_px;
  for (int k = 0; k < cfg.rays; ++k) {
    const double th = 2 * M_PI * k / cfg.rays, dc = std::cos(th), dr = std::sin(th);
    double best = 0, best_r = -1;
    std::vector<double> prof;
    for (double r = r0; r <= r1; r += 0.5) prof.push_back(luma_at(img, cx + r * dc, cy + r * dr));
    for (std::size_t i = 2; i + 2 < prof.size(); ++i) {
      const double g = std::abs(prof[i + 2] + prof[i + 1] - prof[i - 1] - prof[i - 2]);
      if (g > best) { best = g; best_r = r0 + 0.5 * static_cast<double>(i); }
    }
    if (best < 8 || best_r < 0) continue;
    bx.push_back(cx + best_r * dc);
    by.push_back(cy + best_r * dr);
  }
  if (bx.size() < 30) { out.reason = "Mirror B's rim not found (too few edge points)"; return out; }
  std::mt19937 rng(12345);
  std::uniform_int_distribution<std::size_t> pick(0, bx.size() - 1);
  Circle best_c;
  int best_n = 0;
  for (int it = 0; it < 400; ++it) {
    const std::size_t i = pick(rng), j = pick(rng), k = pick(rng);
    if (i == j || j == k || i == k) continue;
    const double px[3] = {bx[i], bx[j], bx[k]}, py[3] = {by[i], by[j], by[k]};
    const Circle c = fit_circle(px, py, 3);
    if (!(c.radius_px > r0 && c.radius_px < r1) || std::hypot(c.col_px - cx, c.row_px - cy) > 3 * cfg.max_offset_px) continue;
    int n = 0;
    for (std::size_t m = 0; m < bx.size(); ++m) n += std::abs(std::hypot(bx[m] - c.col_px, by[m] - c.row_px) - c.radius_px) < 1.5;
    if (n > best_n) { best_n = n; best_c = c; }
  }
  if (best_n < 30) { out.reason = "Mirror B's rim not found (no circle through enough edge points)"; return out; }
  std::vector<double> ix, iy;
  for (std::size_t m = 0; m < bx.size(); ++m)
    if (std::abs(std::hypot(bx[m] - best_c.col_px, by[m] - best_c.row_px) - best_c.radius_px) < 1.5) { ix.push_back(bx[m]); iy.push_back(by[m]); }
  out.rim_b = robust_fit(ix, iy, 1.0);
  out.concentric_offset_px = std::hypot(out.rim_b.col_px - cx, out.rim_b.row_px - cy);
  if (out.concentric_offset_px > cfg.max_offset_px) { out.reason = "mirror rings are not concentric: the mirrors or the lens are misaligned"; return out; }
  out.ok = true;
  return out;
}

}  // namespace gd::vision
