// Light pole and hydrant detection and localization.
#include "landmarks.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>

namespace gd::vision {
namespace {
constexpr double kPi = 3.14159265358979323846;

// Bearing range covered by a window's pixels of one mirror, relative to its centre: sampled on the border.
bool window_bearings(const VehicleRayTable& rays, Mirror m, const PixelWindow& w, double& psi0, double& psi1) {
  const std::uint8_t want = static_cast<std::uint8_t>(m);
  bool have_ref = false;
  double ref = 0, lo = 0, hi = 0;
  auto visit = [&](int c, int r) {
    const int i = rays.index(c, r);
    if (rays.mirror[i] != want) return;
    const double psi = rays.psi_rad(i);
    if (!have_ref) { ref = psi; have_ref = true; }
    const double d = std::remainder(psi - ref, 2 * kPi);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  };
  for (int c = w.col0; c < w.col1; c += 2) { visit(c, w.row0); visit(c, w.row1 - 1); }
  for (int r = w.row0; r < w.row1; r += 2) { visit(w.col0, r); visit(w.col1 - 1, r); }
  // Interior rows too: a window around the image centre has bearings its border does not show.
  for (int r = w.row0; r < w.row1; r += 8)
    for (int c = w.col0; c < w.col1; c += 8) visit(c, r);
  if (!have_ref || hi - lo < 1e-3) return false;
  psi0 = ref + lo;
  psi1 = ref + hi;
  return true;
}

struct Peak { double bin = 0; int votes = 0; int sign = 0; };

struct Boundaries {
  Reason reason = Reason::too_few_points;
  static constexpr int kMax = 16;  // the strongest pairs, best first, then their rim variants
  int n = 0;
  double psi_lo[kMax] = {}, psi_hi[kMax] = {}, score[kMax] = {};
  int votes[kMax] = {};
};

Boundaries pole_boundaries(const RgbView& img, const VehicleRayTable& rays, Mirror m, const PixelWindow& w, const PoleParams& p,
                           PerceptionBuffers& buf) {
  Boundaries out;
  if (w.width() < 8 || w.height() < 8) { out.reason = Reason::not_in_window; return out; }
  double psi0 = 0, psi1 = 0;
  if (!window_bearings(rays, m, w, psi0, psi1)) { out.reason = Reason::not_in_window; return out; }
  const int stride = PerceptionBuffers::kStride;
  // Edges of intensity, then of saturation: a gray pole in front of grass of the same brightness still
  // differs from it in saturation. Both vote into one histogram.
  BearingHistogram& h = buf.hist;
  const double bin = p.bin_deg * kPi / 180;
  intensity(img, w, buf.gray, stride);
  int edges = canny(buf.gray, w.width(), w.height(), stride, p.canny_low, p.canny_high, buf.edge_buffers());
  vote_vertical_lines(rays, m, w, buf.mask, buf.gx, buf.gy, stride, psi0, psi1, bin, h);
  const HueSatTest any_colour(HueSatRange{0, 360, 0.0f, 1.0f, true});
  hue_gated_saturation(img, w, any_colour, buf.gray, stride);
  edges += canny(buf.gray, w.width(), w.height(), stride, p.canny_low, p.canny_high, buf.edge_buffers());
  vote_vertical_lines(rays, m, w, buf.mask, buf.gx, buf.gy, stride, psi0, psi1, bin, h, 0.9, true);
  if (edges < 2 * p.min_votes) return out;
  // Peaks of the smoothed total votes, each refined by the centroid of +-3 bins.
  std::array<Peak, 48> peaks{};
  int np = 0;
  auto total = [&](int b) { return (b < 0 || b >= h.bins) ? 0 : h.pos[b] + h.neg[b]; };
  auto smooth = [&](int b) { return total(b - 1) + 2 * total(b) + total(b + 1); };
  for (int b = 0; b < h.bins && np < static_cast<int>(peaks.size()); ++b) {
    const int s = smooth(b);
    if (s == 0 || s < smooth(b - 1) || s < smooth(b - 2) || s <= smooth(b + 1) || s <= smooth(b + 2)) continue;
    double wsum = 0, csum = 0;
    int v = 0, signed_v = 0;
    for (int k = b - 3; k <= b + 3; ++k) {
      if (k < 0 || k >= h.bins) continue;
      wsum += total(k);
      csum += total(k) * (k + 0.5);
      v += total(k);
      signed_v += h.pos[k] - h.neg[k];
    }
    if (v < p.min_votes) continue;
    peaks[np++] = {csum / wsum, v, signed_v >= 0 ? 1 : -1};
  }
  const double r = 0.5 * p.diameter_m;
  const double wmin = 2 * std::asin(std::min(1.0, r / p.range_max_m)) / bin, wmax = 2 * std::asin(std::min(1.0, r / p.range_min_m)) / bin;
  for (int i = 0; i < np; ++i)
    for (int j = i + 1; j < np; ++j) {
      const double wd = peaks[j].bin - peaks[i].bin;
      if (wd < wmin || wd > wmax) continue;
      const double score = std::min(peaks[i].votes, peaks[j].votes) * (peaks[i].sign != peaks[j].sign ? 1.0 : 0.5);
      // Insert into the short list, best first.
      int at = out.n;
      while (at > 0 && out.score[at - 1] < score) --at;
      if (at >= Boundaries::kMax) continue;
      for (int k = std::min(out.n, Boundaries::kMax - 1); k > at; --k) {
        out.psi_lo[k] = out.psi_lo[k - 1]; out.psi_hi[k] = out.psi_hi[k - 1];
        out.score[k] = out.score[k - 1]; out.votes[k] = out.votes[k - 1];
      }
      out.psi_lo[at] = h.bin_center(peaks[i].bin - 0.5);
      out.psi_hi[at] = h.bin_center(peaks[j].bin - 0.5);
      out.score[at] = score;
      out.votes[at] = std::min(peaks[i].votes, peaks[j].votes);
      out.n = std::min(out.n + 1, Boundaries::kMax);
    }
  if (out.n == 0) return out;  // no pair of lines as far apart as a pole of this diameter can be
  // Pairs much weaker than the best are not candidates; keep four.
  out.n = std::min(out.n, 4);
  while (out.n > 1 && out.score[out.n - 1] < 0.4 * out.score[0]) --out.n;
  // A sunlit rim: background -> bright rim -> dark body gives two edges of opposite sign a few pixels
  // apart, and the inner one is often the stronger. Each pair also gets variants with a boundary moved to
  // such an outer partner; the diameter check decides.
  auto outer_partner = [&](double psi, int dir, double& out_psi) {
    const double b = (psi - h.psi0_rad) / bin - 0.5;
    int best_k = -1, inner_sign = 0, inner_votes = 0;
    for (int k = 0; k < np; ++k)
      if (std::abs(peaks[k].bin - b) < 0.5) { inner_sign = peaks[k].sign; inner_votes = peaks[k].votes; }
    for (int k = 0; k < np; ++k) {
      const double d = (peaks[k].bin - b) * dir;
      if (d <= 1.5 || d * bin > p.rim_reach_deg * kPi / 180 || peaks[k].sign == inner_sign || peaks[k].votes < 0.25 * inner_votes) continue;
      if (best_k < 0 || std::abs(peaks[k].bin - b) < std::abs(peaks[best_k].bin - b)) best_k = k;
    }
    if (best_k < 0) return false;
    out_psi = h.bin_center(peaks[best_k].bin - 0.5);
    return true;
  };
  const int base = out.n;
  for (int i = 0; i < base; ++i) {
    double lo = 0, hi = 0;
    const bool has_lo = outer_partner(out.psi_lo[i], -1, lo), has_hi = outer_partner(out.psi_hi[i], +1, hi);
    auto add = [&](double a, double c) {
      if (out.n >= Boundaries::kMax) return;
      out.psi_lo[out.n] = a; out.psi_hi[out.n] = c; out.score[out.n] = out.score[i]; out.votes[out.n] = out.votes[i];
      ++out.n;
    };
    if (has_lo) add(lo, out.psi_hi[i]);
    if (has_hi) add(out.psi_lo[i], hi);
    if (has_lo && has_hi) add(lo, hi);
  }
  out.reason = Reason::ok;
  return out;
}

struct TangentFit {
  Eigen::Vector2d center{0, 0};
  double diameter = 0, resid = 0;
};
// The four tangent planes: cross(u, C - F) = +r on the low-bearing side, -r on the high one. Each mirror's
// rows are weighted by its azimuth resolution there (image radius): Mirror B has a third of Mirror A's
// pixels across the same pole.
TangentFit tangent_fit(const VehicleRayTable& rays, const double psis[4], const double wts[2], double r) {
  Eigen::Matrix<double, 4, 3> A;
  Eigen::Vector4d rhs;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d& f = rays.focus_v[1 + k / 2];
    const double ux = std::cos(psis[k]), uy = std::sin(psis[k]), side = (k % 2 == 0) ? 1.0 : -1.0, wt = wts[k / 2];
    A.row(k) << -uy * wt, ux * wt, -side * wt;
    rhs(k) = (ux * f.y() - uy * f.x()) * wt;
  }
  TangentFit t;
  const Eigen::Vector3d free_fit = (A.transpose() * A).ldlt().solve(A.transpose() * rhs);
  t.diameter = 2 * free_fit.z();
  const Eigen::Matrix<double, 4, 2> A2 = A.leftCols<2>();
  const Eigen::Vector4d rhs2 = rhs - r * A.col(2);
  t.center = (A2.transpose() * A2).ldlt().solve(A2.transpose() * rhs2);
  t.resid = (A2 * t.center - rhs2).cwiseAbs().maxCoeff();
  return t;
}
}  // namespace

PoleResult detect_pole(const RgbView& img, const VehicleRayTable& rays, const EnvWindow& win, const PoleParams& p, PerceptionBuffers& buf) {
  PoleResult res;
  const Boundaries ba = pole_boundaries(img, rays, Mirror::a, win.a, p, buf);
  if (ba.reason != Reason::ok) { res.status = DetectionStatus::fail(ba.reason); return res; }
  const Boundaries bb = pole_boundaries(img, rays, Mirror::b, win.b, p, buf);
  if (bb.reason != Reason::ok) { res.status = DetectionStatus::fail(bb.reason); return res; }
  auto radius_px = [&](const PixelWindow& w) {
    return std::max(1.0, std::hypot(0.5 * (w.col0 + w.col1) - rays.center_col_px, 0.5 * (w.row0 + w.row1) - rays.center_row_px));
  };
  const double wts[2] = {1.0, radius_px(win.b) / radius_px(win.a)};
  // The diameter check picks among the strongest pairs of each mirror: a shading edge on the pole (the
  // sun's terminator) can outvote a low-contrast true boundary, but it makes the pole too thin.
  double best_dev = 1e9;
  TangentFit best;
  int bi = -1, bj = -1;
  for (int i = 0; i < ba.n; ++i)
    for (int j = 0; j < bb.n; ++j) {
      const double psis[4] = {ba.psi_lo[i], ba.psi_hi[i], bb.psi_lo[j], bb.psi_hi[j]};
      const TangentFit t = tangent_fit(rays, psis, wts, 0.5 * p.diameter_m);
      if (!std::isfinite(t.diameter)) continue;
      const double dev = std::abs(t.diameter - p.diameter_m) + 0.001 * (std::min(i, 4) + std::min(j, 4));
      if (dev < best_dev) { best_dev = dev; best = t; bi = i; bj = j; }
    }
  if (bi < 0) { res.status = DetectionStatus::fail(Reason::geometry); return res; }
  res.bearing_a_rad[0] = ba.psi_lo[bi]; res.bearing_a_rad[1] = ba.psi_hi[bi];
  res.bearing_b_rad[0] = bb.psi_lo[bj]; res.bearing_b_rad[1] = bb.psi_hi[bj];
  res.votes = std::min(ba.votes[bi], bb.votes[bj]);
  res.center_v = best.center;
  res.diameter_m = best.diameter;
  if (std::abs(res.diameter_m - p.diameter_m) > p.diameter_tol_m) {
    res.status = DetectionStatus::fail(Reason::diameter_mismatch);
    return res;
  }
  if (best.resid > 0.05) { res.status = DetectionStatus::fail(Reason::ambiguous); return res; }
  // Confidence from the weaker boundary's votes and the tangent residual.
  const float conf = static_cast<float>(std::clamp(res.votes / (4.0 * p.min_votes), 0.0, 1.0) * std::clamp(1.0 - best.resid / 0.05, 0.0, 1.0));
  res.status = DetectionStatus::success(std::max(conf, 0.05f));
  return res;
}

void contour_parameters(const ComponentStats& s, int col0, int row0, double cx, double cy, double& omega_deg, double& eta) {
  double cc = 0, rr = 0, cr = 0;
  s.covariance(cc, rr, cr);
  const double tr = cc + rr, det = cc * rr - cr * cr, disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
  const double l1 = 0.5 * tr + disc, l2 = 0.5 * tr - disc;
  // Eigenvector of l1: (cr, l1 - cc) or (l1 - rr, cr).
  double ec = cr, er = l1 - cc;
  if (std::abs(ec) + std::abs(er) < 1e-12) { ec = l1 - rr; er = cr; }
  if (std::abs(ec) + std::abs(er) < 1e-12) { ec = 1; er = 0; }
  const double axis = std::atan2(er, ec);
  const double radial_angle = std::atan2(row0 + s.mean_row() - cy, col0 + s.mean_col() - cx);
  omega_deg = std::remainder(axis - radial_angle, kPi) * 180 / kPi;
  eta = l2 > 1e-9 ? l1 / l2 : 1e9;
}

namespace {
struct Blob {
  bool ok = false;
  Reason reason = Reason::too_few_points;
  int area = 0;
  double omega_deg = 0, eta = 0;
  double psi_mean = 0;     // mean bearing of the blob's pixels
  int min_eps_index = -1;  // image index of the steepest-down pixel (the nearest base point)
  int max_eps_index = -1;  // ... and of the highest one (the top of the cap)
};

// One mirror: hue-gated saturation once, then S_min from `s_list` until the largest component's contour fits.
Blob hydrant_blob(const RgbView& img, const VehicleRayTable& rays, Mirror m, const PixelWindow& w, const HydrantParams& p,
                  PerceptionBuffers& buf, std::span<const float> s_list, bool check_contour, int min_area, float& s_used) {
  Blob out;
  if (w.width() < 4 || w.height() < 4) { out.reason = Reason::not_in_window; return out; }
  const int stride = PerceptionBuffers::kStride, ww = w.width(), wh = w.height();
  const HueSatTest test(p.color);
  hue_gated_saturation(img, w, test, buf.sat, stride);
  const std::uint8_t want = static_cast<std::uint8_t>(m);
  const std::uint8_t s_hi = static_cast<std::uint8_t>(std::lround(std::clamp(p.color.s_max, 0.0f, 1.0f) * 255));
  for (float s_min : s_list) {
    const std::uint8_t s_lo = static_cast<std::uint8_t>(std::max(1L, std::lround(s_min * 255)));
    threshold_bytes(buf.sat, ww, wh, stride, s_lo, s_hi, buf.mask);
    // Only pixels of this mirror count.
    for (int r = 0; r < wh; ++r)
      for (int c = 0; c < ww; ++c)
        if (rays.mirror[rays.index(w.col0 + c, w.row0 + r)] != want) buf.mask[static_cast<std::size_t>(r) * stride + c] = 0;
    open3x3(buf.mask, buf.tmp1, buf.tmp2, ww, wh, stride);
    if (buf.labeler.label(buf.mask, ww, wh, stride, buf.labels) != ComponentLabeler::Status::ok) { out.reason = Reason::capacity; return out; }
    const int best = buf.labeler.largest();
    if (!best || buf.labeler.stats(best).area < min_area) { out.reason = Reason::too_few_points; continue; }
    const ComponentStats& st = buf.labeler.stats(best);
    contour_parameters(st, w.col0, w.row0, rays.center_col_px, rays.center_row_px, out.omega_deg, out.eta);
    if (check_contour && (out.omega_deg < p.omega_min_deg || out.omega_deg > p.omega_max_deg || out.eta < p.eta_min || out.eta > p.eta_max)) {
      out.reason = Reason::contour_out_of_range;
      continue;
    }
    // Accepted: mean bearing and the steepest-down pixel over the component.
    double ref = 0, sum = 0;
    int n = 0, min_eps = 1 << 30, max_eps = -(1 << 30);
    for (int r = st.row0; r <= st.row1; ++r)
      for (int c = st.col0; c <= st.col1; ++c) {
        if (buf.labels[static_cast<std::size_t>(r) * stride + c] != best) continue;
        const int i = rays.index(w.col0 + c, w.row0 + r);
        const double psi = rays.psi_rad(i);
        if (n == 0) ref = psi;
        sum += std::remainder(psi - ref, 2 * kPi);
        ++n;
        if (rays.eps_q[i] < min_eps) { min_eps = rays.eps_q[i]; out.min_eps_index = i; }
        if (rays.eps_q[i] > max_eps) { max_eps = rays.eps_q[i]; out.max_eps_index = i; }
      }
    out.psi_mean = ref + sum / n;
    // The top of the blob is the hydrant alone (a red curb beside it lies lower in the image at these
    // bearings): its bearings give the axis's bearing, and the base is searched only within them, so
    // that a same-coloured curb joined to the blob moves neither.
    if (max_eps > min_eps) {
      const int thr = max_eps - static_cast<int>(0.35 * (max_eps - min_eps));
      double lo = 1e9, hi = -1e9, usum = 0;
      int un = 0;
      for (int r = st.row0; r <= st.row1; ++r)
        for (int c = st.col0; c <= st.col1; ++c) {
          if (buf.labels[static_cast<std::size_t>(r) * stride + c] != best) continue;
          const int i = rays.index(w.col0 + c, w.row0 + r);
          if (rays.eps_q[i] < thr) continue;
          const double d = std::remainder(rays.psi_rad(i) - ref, 2 * kPi);
          lo = std::min(lo, d);
          hi = std::max(hi, d);
          usum += d;
          ++un;
        }
      if (un >= 3) {
        out.psi_mean = ref + usum / un;
        const double margin = 0.1 * (hi - lo);
        int best_eps = 1 << 30;
        for (int r = st.row0; r <= st.row1; ++r)
          for (int c = st.col0; c <= st.col1; ++c) {
            if (buf.labels[static_cast<std::size_t>(r) * stride + c] != best) continue;
            const int i = rays.index(w.col0 + c, w.row0 + r);
            const double d = std::remainder(rays.psi_rad(i) - ref, 2 * kPi);
            if (d < lo - margin || d > hi + margin) continue;
            if (rays.eps_q[i] < best_eps) { best_eps = rays.eps_q[i]; out.min_eps_index = i; }
          }
      }
    }
    out.area = st.area;
    out.ok = true;
    out.reason = Reason::ok;
    s_used = s_min;
    return out;
  }
  return out;
}
}  // namespace

HydrantResult detect_hydrant(const RgbView& img, const VehicleRayTable& rays, const EnvWindow& win, const HydrantParams& p,
                             PerceptionBuffers& buf) {
  HydrantResult res;
  // S_min schedule: the learned value, then up toward S1 (brighter sun washes less, shade and a red curb
  // nearby need more), then down toward S0.
  std::array<float, 32> s_list{};
  int ns = 0;
  const int steps = std::clamp(p.s_steps, 1, 15);
  s_list[ns++] = p.color.s_min;
  for (int k = 1; k <= steps; ++k) s_list[ns++] = p.color.s_min + (p.s1 - p.color.s_min) * static_cast<float>(k) / static_cast<float>(steps);
  for (int k = 1; k <= steps; ++k) s_list[ns++] = p.color.s_min - (p.color.s_min - p.s0) * static_cast<float>(k) / static_cast<float>(steps);
  float s_used = 0;
  const Blob a = hydrant_blob(img, rays, Mirror::a, win.a, p, buf, std::span<const float>(s_list.data(), static_cast<std::size_t>(ns)), true,
                              p.min_area_a, s_used);
  if (!a.ok) { res.status = DetectionStatus::fail(a.reason); return res; }
  res.omega_deg = a.omega_deg;
  res.eta = a.eta;
  res.area_a = a.area;
  res.s_min_used = s_used;
  // Mirror B at the S_min that made Mirror A's contour fit (its blob is too small for a contour test).
  float s_b = 0;
  const float one[1] = {s_used};
  const Blob b = hydrant_blob(img, rays, Mirror::b, win.b, p, buf, one, false, p.min_area_b, s_b);
  if (!b.ok) { res.status = DetectionStatus::fail(b.reason); return res; }
  res.area_b = b.area;
  // Axis from the nearest base point seen by Mirror A (eq 6.1) and the blob's mean bearing.
  Eigen::Vector2d g;
  if (a.min_eps_index < 0 || !rays.ground_point(a.min_eps_index, g)) { res.status = DetectionStatus::fail(Reason::geometry); return res; }
  const Eigen::Vector2d fa = rays.focus_v[1].head<2>(), fb = rays.focus_v[2].head<2>();
  const double range = (g - fa).norm() + p.radius_m;
  res.center_v = fa + range * Eigen::Vector2d(std::cos(a.psi_mean), std::sin(a.psi_mean));
  // Its height: the top pixel's ray over the axis. A red patch on the ground (a red curb, paint) that
  // passes the colour and contour tests is flat: its "top" is its far end, well below a hydrant's cap.
  res.height_m = rays.focus_v[1].z() + range * std::tan(rays.eps_rad(a.max_eps_index));
  if (res.height_m < p.height_min_m || res.height_m > p.height_max_m) {
    res.status = DetectionStatus::fail(Reason::contour_out_of_range);
    return res;
  }
  // Alg 5.5: the planes through each focus and its blob's centre bearing.
  const Eigen::Vector2d na(-std::sin(a.psi_mean), std::cos(a.psi_mean)), nb(-std::sin(b.psi_mean), std::cos(b.psi_mean));
  Eigen::Matrix2d M;
  M << na.transpose(), nb.transpose();
  const double det = M.determinant();
  if (std::abs(det) > std::sin(1.0 * kPi / 180)) {
    res.planes_center_v = M.inverse() * Eigen::Vector2d(na.dot(fa), nb.dot(fb));
    res.planes_ok = true;
  }
  // Mirror B must see the same axis: its blob's bearing against the bearing of the axis from F_b. (The
  // foci are only a few centimetres apart across the line of sight, so the planes' intersection itself
  // moves by metres for a degree; the bearing is the well-conditioned test.)
  const Eigen::Vector2d to_b = res.center_v - fb;
  if (std::abs(std::remainder(std::atan2(to_b.y(), to_b.x()) - b.psi_mean, 2 * kPi)) > p.max_bearing_disagreement_rad) {
    res.status = DetectionStatus::fail(Reason::ambiguous);
    return res;
  }
  const float conf = static_cast<float>(std::clamp(a.area / (4.0 * p.min_area_a), 0.2, 1.0) * (res.planes_ok ? 1.0 : 0.7));
  res.status = DetectionStatus::success(conf);
  return res;
}

}  // namespace gd::vision
