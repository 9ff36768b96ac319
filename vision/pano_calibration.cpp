// Pano-mapping calibration: rings, LED matching by azimuth, per-mirror radial fits with outliers named.
#include "pano_calibration.hpp"

#include <algorithm>
#include <cmath>

#include "led_markers.hpp"

namespace gd::vision {
namespace {

double wrap_pi(double a) { return std::remainder(a, 2 * M_PI); }

// Elevation and azimuth of a vehicle-frame point as seen from mirror m's focus.
void survey_angles(const MountConfig& mount, Mirror m, const KnownPoint& k, double& alpha, double& theta) {
  Eigen::Vector3d p = vehicle_to_mirror(mount, {k.x_m, k.y_m, k.z_m});
  if (m == Mirror::b) p -= focus_b_m(mount);
  alpha = std::atan2(p.z(), std::hypot(p.x(), p.y()));
  theta = std::atan2(p.y(), p.x());
}

}  // namespace

Mirror PanoCalibration::pixel_to_ray(double col, double row, double& alpha, double& theta) const {
  const double dc = col - center_col_px, dr = row - center_row_px, r = std::hypot(dc, dr);
  theta = std::atan2(dr, dc);
  if (r > rim_b_px + 1.0 && r <= rim_a_px && model_a.elevation_rad(r, alpha)) return Mirror::a;
  if (r < rim_b_px - 1.0 && model_b.elevation_rad(r, alpha)) return Mirror::b;
  return Mirror::none;
}

bool PanoCalibration::ray_to_pixel(Mirror m, double alpha, double theta, double& col, double& row) const {
  const RadialModel& md = m == Mirror::a ? model_a : model_b;
  if (!md.valid() || alpha < md.alpha_lo_rad || alpha > md.alpha_hi_rad) return false;
  const double r = md.radius_px(alpha);
  col = center_col_px + r * std::cos(theta);
  row = center_row_px + r * std::sin(theta);
  return true;
}

CalibrationResult calibrate_from_points(const MirrorRings& rings, int w, int h, std::span<const KnownPoint> in_a,
                                        std::span<const KnownPoint> in_b, const CalibrationOptions& opt) {
  CalibrationResult out;
  if (!rings.ok) { out.reason = std::string("mirror rings: ") + rings.reason; return out; }
  PanoCalibration& cal = out.cal;
  cal.width_px = w;
  cal.height_px = h;
  cal.center_col_px = rings.center_col_px();
  cal.center_row_px = rings.center_row_px();
  cal.rim_a_px = rings.rim_a.radius_px;
  cal.rim_b_px = rings.rim_b.radius_px;
  cal.mount = opt.mount;
  for (int mi = 0; mi < 2; ++mi) {
    const Mirror m = mi == 0 ? Mirror::a : Mirror::b;
    std::vector<RadialPoint> pts;
    for (const KnownPoint& k : (mi == 0 ? in_a : in_b)) {
      double alpha = 0, theta = 0;
      survey_angles(opt.mount, m, k, alpha, theta);
      pts.push_back({std::hypot(k.col_px - cal.center_col_px, k.row_px - cal.center_row_px), alpha, k.id});
    }
    RadialFitOptions fo;
    fo.degree = mi == 0 ? opt.degree_a : opt.degree_b;
    const RadialFit fit = fit_radial(pts, fo);
    if (!fit.ok) { out.reason = std::string("Mirror ") + (mi == 0 ? "A" : "B") + ": " + fit.reason; return out; }
    (mi == 0 ? cal.model_a : cal.model_b) = fit.model;
    (mi == 0 ? cal.rms_a_px : cal.rms_b_px) = fit.rms_px;
    (mi == 0 ? cal.outliers_a : cal.outliers_b) = fit.outliers;
    (mi == 0 ? out.matched_a : out.matched_b) = static_cast<int>(pts.size());
  }
  out.ok = true;
  return out;
}

CalibrationResult calibrate_from_leds(const RgbView& img, std::span<const KnownPoint> survey, const CalibrationOptions& opt) {
  CalibrationResult out;
  const MirrorRings rings = find_mirror_rings(img);
  if (!rings.ok) { out.reason = std::string("mirror rings: ") + rings.reason; return out; }
  const std::vector<Blob> blobs = find_green_leds(img);
  const double cx = rings.center_col_px(), cy = rings.center_row_px();
  std::vector<KnownPoint> in[2];
  for (int mi = 0; mi < 2; ++mi) {
    const Mirror m = mi == 0 ? Mirror::a : Mirror::b;
    // Blobs of this mirror, by azimuth; survey points by azimuth and elevation from this mirror's focus.
    struct B { double theta, r; const Blob* b; bool used; };
    std::vector<B> bl;
    for (const Blob& b : blobs) {
      const double r = std::hypot(b.col_px - cx, b.row_px - cy);
      // Blobs cut by a rim have biased centroids: keep those clear of both rims.
      const bool in_a = r > rings.rim_b.radius_px + 4 && r < rings.rim_a.radius_px - 5;
      const bool in_b = r < rings.rim_b.radius_px - 4;
      if ((mi == 0 && in_a) || (mi == 1 && in_b)) bl.push_back({std::atan2(b.row_px - cy, b.col_px - cx), r, &b, false});
    }
    struct S { double theta, alpha; const KnownPoint* k; };
    std::vector<S> sv;
    for (const KnownPoint& k : survey) {
      double a = 0, t = 0;
      survey_angles(opt.mount, m, k, a, t);
      const double* range = mi == 0 ? opt.design_alpha_a_deg : opt.design_alpha_b_deg;
      if (a * 180 / M_PI < range[0] || a * 180 / M_PI > range[1]) continue;
      sv.push_back({t, a, &k});
    }
    // Pair: a survey point takes the blob nearest in azimuth within the tolerance; where several survey
    // points share an azimuth, higher elevation pairs with the smaller radius (both mirrors map elevation
    // to radius monotonically, decreasing).
    const double tol = 1.5 * M_PI / 180;
    std::sort(sv.begin(), sv.end(), [](const S& p, const S& q) { return p.alpha > q.alpha; });
    for (const S& s : sv) {
      B* best = nullptr;
      for (B& b : bl) {
        if (b.used || std::abs(wrap_pi(b.theta - s.theta)) > tol) continue;
        if (!best || b.r < best->r) best = &b;  // survey sorted by elevation: take the innermost free blob
      }
      if (!best) continue;
      best->used = true;
      KnownPoint k = *s.k;
      k.col_px = best->b->col_px;
      k.row_px = best->b->row_px;
      in[mi].push_back(k);
    }
  }
  out = calibrate_from_points(rings, img.width_px, img.height_px, in[0], in[1], opt);
  return out;
}

}  // namespace gd::vision
