// The pano-mapping radial stretching function r = f(elevation) of one mirror (thesis Alg 3.1, eq 3.3),
// fitted by least squares over any number of known points, with outliers named and degenerate sets refused.
#pragma once
#include <array>
#include <span>
#include <string>
#include <vector>

namespace gd::vision {

constexpr int kMaxRadialDegree = 7;

struct RadialModel {
  int degree = 0;
  std::array<double, kMaxRadialDegree + 1> coef{};  // in the scaled variable t = (alpha - mid) / half
  double alpha_mid_rad = 0, alpha_half_rad = 1;
  double alpha_lo_rad = 0, alpha_hi_rad = 0;      // range the fit is valid on (the points' span)
  double r_lo_px = 0, r_hi_px = 0;                 // image radii at the ends of that range

  bool valid() const { return degree > 0; }
  double radius_px(double alpha_rad) const;
  double dradius_dalpha(double alpha_rad) const;   // px per rad
  // Inverse by Newton/bisection on the (monotonic) fit; false outside the fitted radii.
  bool elevation_rad(double r_px, double& alpha_rad) const;
};

struct RadialPoint {
  double r_px = 0;
  double alpha_rad = 0;
  int id = -1;        // the caller's name for the point (marker number, line in a points file)
};

struct RadialFit {
  bool ok = false;
  std::string reason;
  RadialModel model;
  double rms_px = 0;
  std::vector<int> outliers;        // ids of the points left out
  std::vector<double> residual_px;  // per input point, against the final model
};

struct RadialFitOptions {
  int degree = 5;                   // thesis: fifth degree
  double outlier_floor_px = 0.8;    // never call a point an outlier below this residual
  double outlier_sigmas = 5.0;      // nor below this many robust sigmas
  double min_span_deg = 5.0;
};

RadialFit fit_radial(std::span<const RadialPoint> points, const RadialFitOptions& opt = {});

}  // namespace gd::vision
