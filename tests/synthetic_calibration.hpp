// A calibration made from smooth synthetic radial functions, for tests and benchmarks of the tables and files.
#pragma once
#include <cmath>
#include <vector>

#include "vision/pano_calibration.hpp"

namespace gd::test {

// `scale` = image width / 400: the rims and radii scale with the image.
inline vision::PanoCalibration synthetic_calibration(double scale = 1.0) {
  vision::PanoCalibration c;
  c.width_px = static_cast<int>(400 * scale);
  c.height_px = static_cast<int>(300 * scale);
  c.center_col_px = 199.7 * scale;
  c.center_row_px = 149.2 * scale;
  c.rim_a_px = 147.7 * scale;
  c.rim_b_px = 66.8 * scale;
  std::vector<vision::RadialPoint> pa, pb;
  for (int i = 0; i <= 20; ++i) {
    const double a = (5 + 1.9 * i) * M_PI / 180;
    pa.push_back({scale * (147 - 80 * (a - 0.087) / 0.66 + 3 * std::sin(3 * a)), a, i});
    const double b = (-18 + 4.5 * i) * M_PI / 180;
    pb.push_back({scale * (66 - 65 * (b + 0.314) / 1.57 + 2 * std::cos(2 * b)), b, 100 + i});
  }
  const vision::RadialFit fa = vision::fit_radial(pa), fb = vision::fit_radial(pb);
  c.model_a = fa.model;
  c.model_b = fb.model;
  c.rms_a_px = fa.rms_px;
  c.rms_b_px = fb.rms_px;
  return c;
}

}  // namespace gd::test
