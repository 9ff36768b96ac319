// Radial model fit: scaled Vandermonde least squares (QR), iterative outlier removal on a robust sigma,
// refusal of sets that do not constrain the polynomial, monotonicity check.
#include "radial_model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace gd::vision {

double RadialModel::radius_px(double a) const {
  const double t = (a - alpha_mid_rad) / alpha_half_rad;
  double v = 0;
  for (int k = degree; k >= 0; --k) v = v * t + coef[k];
  return v;
}

double RadialModel::dradius_dalpha(double a) const {
  const double t = (a - alpha_mid_rad) / alpha_half_rad;
  double v = 0;
  for (int k = degree; k >= 1; --k) v = v * t + k * coef[k];
  return v / alpha_half_rad;
}

bool RadialModel::elevation_rad(double r, double& a) const {
  const double rmin = std::min(r_lo_px, r_hi_px), rmax = std::max(r_lo_px, r_hi_px);
  if (!valid() || r < rmin - 1e-9 || r > rmax + 1e-9) return false;
  double lo = alpha_lo_rad, hi = alpha_hi_rad;
  const bool decreasing = r_hi_px < r_lo_px;
  a = 0.5 * (lo + hi);
  for (int it = 0; it < 60; ++it) {
    const double f = radius_px(a) - r;
    if (std::abs(f) < 1e-7) break;
    if ((f > 0) != decreasing) hi = a; else lo = a;
    const double d = dradius_dalpha(a);
    double next = (d != 0) ? a - f / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    a = next;
  }
  return true;
}

namespace {

bool solve(std::span<const RadialPoint> pts, const std::vector<char>& use, int degree, RadialModel& m) {
  int n = 0;
  for (char u : use) n += u;
  Eigen::MatrixXd A(n, degree + 1);
  Eigen::VectorXd b(n);
  int row = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!use[i]) continue;
    const double t = (pts[i].alpha_rad - m.alpha_mid_rad) / m.alpha_half_rad;
    double p = 1;
    for (int k = 0; k <= degree; ++k) { A(row, k) = p; p *= t; }
    b(row++) = pts[i].r_px;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < degree + 1) return false;
  const Eigen::VectorXd c = qr.solve(b);
  m.degree = degree;
  m.coef.fill(0);
  for (int k = 0; k <= degree; ++k) m.coef[k] = c(k);
  return true;
}

}  // namespace

RadialFit fit_radial(std::span<const RadialPoint> pts, const RadialFitOptions& opt) {
  RadialFit out;
  const int deg = opt.degree;
  if (deg < 1 || deg > kMaxRadialDegree) { out.reason = "degree must be in [1, " + std::to_string(kMaxRadialDegree) + "]"; return out; }
  const std::size_t need = static_cast<std::size_t>(std::max(6, deg + 2));
  if (pts.size() < need) {
    out.reason = "too few points: " + std::to_string(pts.size()) + " given, at least " + std::to_string(need) + " needed for degree " + std::to_string(deg);
    return out;
  }
  double lo = 1e9, hi = -1e9;
  for (const auto& p : pts) { lo = std::min(lo, p.alpha_rad); hi = std::max(hi, p.alpha_rad); }
  if ((hi - lo) * 180 / M_PI < opt.min_span_deg) {
    out.reason = "the points span only " + std::to_string((hi - lo) * 180 / M_PI) + " deg of elevation: they do not constrain the fit";
    return out;
  }
  // Distinct elevations (0.2 deg apart) must be more than the degree.
  std::vector<double> el;
  for (const auto& p : pts) el.push_back(p.alpha_rad);
  std::sort(el.begin(), el.end());
  int distinct = 1;
  for (std::size_t i = 1; i < el.size(); ++i) distinct += (el[i] - el[i - 1]) * 180 / M_PI > 0.2;
  if (distinct < deg + 1) {
    out.reason = "only " + std::to_string(distinct) + " distinct elevations for a degree-" + std::to_string(deg) + " fit";
    return out;
  }
  RadialModel m;
  m.alpha_mid_rad = 0.5 * (lo + hi);
  m.alpha_half_rad = 0.5 * (hi - lo);
  m.alpha_lo_rad = lo;
  m.alpha_hi_rad = hi;
  std::vector<char> use(pts.size(), 1);
  std::vector<double> res(pts.size());
  const std::size_t max_out = pts.size() / 4;
  for (;;) {
    if (!solve(pts, use, deg, m)) { out.reason = "the points do not constrain the polynomial (rank deficient)"; return out; }
    std::vector<double> absr;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      res[i] = pts[i].r_px - m.radius_px(pts[i].alpha_rad);
      if (use[i]) absr.push_back(std::abs(res[i]));
    }
    std::sort(absr.begin(), absr.end());
    const double sigma = 1.4826 * absr[absr.size() / 2];
    const double thr = std::max(opt.outlier_floor_px, opt.outlier_sigmas * sigma);
    int worst = -1;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (use[i] && std::abs(res[i]) > thr && (worst < 0 || std::abs(res[i]) > std::abs(res[worst]))) worst = static_cast<int>(i);
    if (worst < 0) break;
    if (out.outliers.size() >= max_out) { out.reason = "more than a quarter of the points disagree with any smooth fit"; return out; }
    use[worst] = 0;
    out.outliers.push_back(pts[worst].id);
  }
  double ss = 0;
  int n = 0;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (use[i]) { ss += res[i] * res[i]; ++n; }
  out.rms_px = std::sqrt(ss / n);
  m.r_lo_px = m.radius_px(lo);
  m.r_hi_px = m.radius_px(hi);
  // The mapping must be one-to-one over the fitted range.
  const double s0 = m.dradius_dalpha(lo);
  for (int k = 0; k <= 200; ++k) {
    const double a = lo + (hi - lo) * k / 200.0;
    if (m.dradius_dalpha(a) * s0 <= 0) {
      out.reason = "the fit is not monotonic over the elevation range: add points or lower the degree";
      return out;
    }
  }
  out.model = m;
  out.residual_px = res;
  out.ok = true;
  return out;
}

}  // namespace gd::vision
