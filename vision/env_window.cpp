// Environment windows from the calibrated projection.
#include "env_window.hpp"

#include <algorithm>
#include <cmath>

#include "omni_geometry.hpp"

namespace gd::vision {
namespace {
struct Box {
  double c0 = 1e9, r0 = 1e9, c1 = -1e9, r1 = -1e9;
  void add(double c, double r) { c0 = std::min(c0, c); r0 = std::min(r0, r); c1 = std::max(c1, c); r1 = std::max(r1, r); }
  PixelWindow window(int w, int h) const {
    PixelWindow out;
    if (c1 < c0) return out;
    out.col0 = static_cast<int>(std::floor(c0)) - 2;
    out.row0 = static_cast<int>(std::floor(r0)) - 2;
    out.col1 = static_cast<int>(std::ceil(c1)) + 3;
    out.row1 = static_cast<int>(std::ceil(r1)) + 3;
    return clip_window(out, w, h);
  }
};
bool project(const PanoCalibration& cal, Mirror m, const Eigen::Vector3d& p_v, double& col, double& row) {
  Eigen::Vector3d q = vehicle_to_mirror(cal.mount, p_v);
  if (m == Mirror::b) q -= focus_b_m(cal.mount);
  return cal.ray_to_pixel(m, std::atan2(q.z(), std::hypot(q.x(), q.y())), std::atan2(q.y(), q.x()), col, row);
}
}  // namespace

PixelWindow clip_window(const PixelWindow& w, int width_px, int height_px) {
  PixelWindow o = w;
  // Keep the centre, shrink to the buffer capacity, then to the image.
  if (o.width() > kWinMaxWidth) {
    const int mid = (o.col0 + o.col1) / 2;
    o.col0 = mid - kWinMaxWidth / 2;
    o.col1 = o.col0 + kWinMaxWidth;
  }
  if (o.height() > kWinMaxHeight) {
    const int mid = (o.row0 + o.row1) / 2;
    o.row0 = mid - kWinMaxHeight / 2;
    o.row1 = o.row0 + kWinMaxHeight;
  }
  o.col0 = std::clamp(o.col0, 0, width_px);
  o.col1 = std::clamp(o.col1, 0, width_px);
  o.row0 = std::clamp(o.row0, 0, height_px);
  o.row1 = std::clamp(o.row1, 0, height_px);
  if (o.col1 <= o.col0 || o.row1 <= o.row0) return {};
  return o;
}

EnvWindow cylinder_window(const PanoCalibration& cal, const Eigen::Vector2d& c, double radius, double z0, double z1) {
  Box ba, bb;
  for (int k = 0; k < 36; ++k) {
    const double t = k * 2 * 3.14159265358979323846 / 36;
    for (int j = 0; j <= 8; ++j) {
      const Eigen::Vector3d p(c.x() + radius * std::cos(t), c.y() + radius * std::sin(t), z0 + (z1 - z0) * j / 8.0);
      double col = 0, row = 0;
      if (project(cal, Mirror::a, p, col, row)) ba.add(col, row);
      if (project(cal, Mirror::b, p, col, row)) bb.add(col, row);
    }
  }
  return {ba.window(cal.width_px, cal.height_px), bb.window(cal.width_px, cal.height_px)};
}

PixelWindow ground_window(const PanoCalibration& cal, double x0, double x1, double y0, double y1) {
  Box ba;
  for (int i = 0; i <= 24; ++i)
    for (int j = 0; j <= 24; ++j) {
      double col = 0, row = 0;
      if (project(cal, Mirror::a, {x0 + (x1 - x0) * i / 24.0, y0 + (y1 - y0) * j / 24.0, 0.0}, col, row)) ba.add(col, row);
    }
  return ba.window(cal.width_px, cal.height_px);
}

}  // namespace gd::vision
