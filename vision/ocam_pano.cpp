// Samples the OCamCalib model's elevation along rho and fits the radial model the pano tables use.
#include "ocam_pano.hpp"

#include <cmath>
#include <vector>

namespace gd::vision {

double ocam_elevation_rad(const OcamModel& m, double rho) {
  const double s = m.a[0] < 0 ? -1.0 : 1.0;
  return std::atan2(s * m.f(rho), rho);
}

PanoCalibration pano_from_ocam(const OcamModel& m, double rho_max, int degree) {
  PanoCalibration c;
  c.width_px = m.width_px;
  c.height_px = m.height_px;
  // Pano tables use (col, row) image axes; the OCam centre is (row, col).
  c.center_col_px = m.center_col_px;
  c.center_row_px = m.center_row_px;
  c.rim_a_px = rho_max;
  c.rim_b_px = 0;
  std::vector<RadialPoint> pts;
  for (int k = 0; k <= 200; ++k) {
    const double rho = 2.0 + (rho_max - 2.0) * k / 200.0;
    pts.push_back({rho, ocam_elevation_rad(m, rho), k});
  }
  RadialFitOptions o;
  o.degree = degree;
  o.outlier_floor_px = 1e9;  // exact samples: nothing to reject
  const RadialFit f = fit_radial(pts, o);
  if (f.ok) {
    c.model_a = f.model;
    c.rms_a_px = f.rms_px;
  }
  return c;
}

}  // namespace gd::vision
