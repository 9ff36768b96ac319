// OCamCalib projection: the smallest positive root of f(rho) - m rho, found by a scan and bisection.
#include "ocam_model.hpp"

#include <cmath>

namespace gd::vision {

double OcamModel::f(double rho) const {
  double v = 0;
  for (int k = degree; k >= 0; --k) v = v * rho + a[k];
  return v;
}

bool OcamModel::world_to_cam(const Eigen::Vector3d& p, double& row, double& col) const {
  const double n = std::hypot(p.x(), p.y());
  double x = 0, y = 0;
  if (n > 1e-12) {
    const double m = p.z() / n;
    auto g = [&](double r) { return f(r) - m * r; };
    // The toolbox takes the smallest positive real root; scan in 2 px steps up to twice the diagonal.
    const double rmax = 2.0 * std::hypot(width_px, height_px) + 10;
    double lo = 1e-9, glo = g(lo), hi = -1;
    for (double r = 2.0; r <= rmax; r += 2.0) {
      const double gr = g(r);
      if ((gr > 0) != (glo > 0)) { hi = r; break; }
      lo = r;
      glo = gr;
    }
    if (hi < 0) return false;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi), gm = g(mid);
      if ((gm > 0) == (glo > 0)) { lo = mid; glo = gm; } else { hi = mid; }
    }
    const double rho = 0.5 * (lo + hi);
    x = p.x() / n * rho;
    y = p.y() / n * rho;
  }
  row = c * x + d * y + center_row_px;
  col = e * x + y + center_col_px;
  return true;
}

Eigen::Vector3d OcamModel::cam_to_world(double row, double col) const {
  // Invert [c d; e 1] (x, y) = (row - xc, col - yc).
  const double u = row - center_row_px, v = col - center_col_px;
  const double det = c - d * e;
  const double x = (u - d * v) / det, y = (-e * u + c * v) / det;
  return {x, y, f(std::hypot(x, y))};
}

}  // namespace gd::vision
