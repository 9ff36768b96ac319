// Table construction: one pass over the pixels (inverse) or over the (azimuth, elevation) grid (forward).
#include "pano_tables.hpp"

#include <cassert>
#include <cmath>

namespace gd::vision {

void InversePanoTable::build(const PanoCalibration& cal) {
  assert(cal.width_px <= kMaxImageWidth && cal.height_px <= kMaxImageHeight);
  width_px = cal.width_px;
  height_px = cal.height_px;
  for (int r = 0; r < height_px; ++r) {
    for (int c = 0; c < width_px; ++c) {
      const int i = r * width_px + c;
      double a = 0, t = 0;
      const Mirror m = cal.pixel_to_ray(c, r, a, t);
      mirror[i] = static_cast<std::uint8_t>(m);
      elev_q[i] = m == Mirror::none ? 0 : static_cast<std::int16_t>(std::lround(a / kElevUnitRad));
      const double tt = t < 0 ? t + 2 * M_PI : t;
      azim_q[i] = static_cast<std::uint16_t>(static_cast<long>(std::lround(tt / kAzimUnitRad)) & 0xFFFF);
    }
  }
}

void PanoMappingTable::build(const PanoCalibration& cal, Mirror m) {
  const RadialModel& md = m == Mirror::a ? cal.model_a : cal.model_b;
  assert(md.valid());
  alpha0_rad = md.alpha_lo_rad;
  dalpha_rad = (md.alpha_hi_rad - md.alpha_lo_rad) / (kElevSteps - 1);
  for (int i = 0; i < kAzimSteps; ++i) {
    const double th = 2 * M_PI * i / kAzimSteps;
    for (int j = 0; j < kElevSteps; ++j) {
      const double r = md.radius_px(alpha0_rad + dalpha_rad * j);
      auto& e = uv_8[static_cast<std::size_t>(i) * kElevSteps + j];
      e[0] = static_cast<std::int16_t>(std::lround((cal.center_col_px + r * std::cos(th)) * 8));
      e[1] = static_cast<std::int16_t>(std::lround((cal.center_row_px + r * std::sin(th)) * 8));
    }
  }
}

bool PanoMappingTable::lookup(double alpha, double theta, double& col, double& row) const {
  const long j = std::lround((alpha - alpha0_rad) / dalpha_rad);
  if (j < 0 || j >= kElevSteps) return false;
  double t = std::fmod(theta, 2 * M_PI);
  if (t < 0) t += 2 * M_PI;
  const long i = std::lround(t / (2 * M_PI) * kAzimSteps) % kAzimSteps;
  const auto& e = uv_8[static_cast<std::size_t>(i) * kElevSteps + static_cast<std::size_t>(j)];
  col = e[0] / 8.0;
  row = e[1] / 8.0;
  return true;
}

}  // namespace gd::vision
