// Eqs 4.1 and 4.2, derived.
#include "localization.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

namespace gd::mission {

double wrap_angle(double a) {
  constexpr double kPi = 3.14159265358979323846;
  a = std::fmod(a + kPi, 2 * kPi);
  if (a <= 0) a += 2 * kPi;
  return a - kPi;
}

double heading_from_curb(double taught_heading, double taught_curb, double measured_curb) {
  return wrap_angle(taught_heading - (measured_curb - taught_curb));
}

int agreeing_mean(std::span<const Vec2> pts, double agree_m, Vec2& mean) {
  constexpr std::size_t kMax = 256;
  assert(pts.size() <= kMax);
  const std::size_t n = std::min(pts.size(), kMax);
  if (n == 0) return 0;
  std::array<double, kMax> xs{}, ys{};
  for (std::size_t i = 0; i < n; ++i) xs[i] = pts[i].x, ys[i] = pts[i].y;
  std::nth_element(xs.begin(), xs.begin() + static_cast<long>(n / 2), xs.begin() + static_cast<long>(n));
  std::nth_element(ys.begin(), ys.begin() + static_cast<long>(n / 2), ys.begin() + static_cast<long>(n));
  const double mx = xs[n / 2], my = ys[n / 2];
  double sx = 0, sy = 0;
  int k = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (std::hypot(pts[i].x - mx, pts[i].y - my) <= agree_m) {
      sx += pts[i].x;
      sy += pts[i].y;
      ++k;
    }
  if (k > 0) mean = {sx / k, sy / k};
  return k;
}

Vec2 position_from_landmark(const Vec2& c, const Vec2& l, double h) {
  const double ch = std::cos(h), sh = std::sin(h);
  return {c.x - (ch * l.x - sh * l.y), c.y - (sh * l.x + ch * l.y)};
}

Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.heading_rad), s = std::sin(a.heading_rad);
  return {a.x_m + c * b.x_m - s * b.y_m, a.y_m + s * b.x_m + c * b.y_m, wrap_angle(a.heading_rad + b.heading_rad)};
}

Pose2 inverse(const Pose2& a) {
  const double c = std::cos(a.heading_rad), s = std::sin(a.heading_rad);
  return {-(c * a.x_m + s * a.y_m), s * a.x_m - c * a.y_m, wrap_angle(-a.heading_rad)};
}

Vec2 to_vehicle(const Pose2& v, const Vec2& p) {
  const double c = std::cos(v.heading_rad), s = std::sin(v.heading_rad), dx = p.x - v.x_m, dy = p.y - v.y_m;
  return {c * dx + s * dy, -s * dx + c * dy};
}

Vec2 to_parent(const Pose2& vehicle, const Vec2& v) {
  const double c = std::cos(vehicle.heading_rad), s = std::sin(vehicle.heading_rad);
  return {vehicle.x_m + c * v.x - s * v.y, vehicle.y_m + s * v.x + c * v.y};
}

Vec2 NearEcho::arc(double frac) const {
  const double a = frac * half_beam_rad, c = std::cos(a), s = std::sin(a), dx = at_v.x - from_v.x, dy = at_v.y - from_v.y;
  return {from_v.x + c * dx - s * dy, from_v.y + s * dx + c * dy};
}

Line2 line_from_measurement(const Pose2& p, double curb_heading, double curb_distance, int side) {
  Line2 l;
  l.dir_rad = wrap_angle(p.heading_rad + curb_heading);
  // The curb lies on `side` of the vehicle: its offset is the vehicle's plus the distance that way.
  l.offset_m = -std::sin(l.dir_rad) * p.x_m + std::cos(l.dir_rad) * p.y_m + side * curb_distance;
  return l;
}

void measure_line(const Line2& l, const Pose2& p, int side, double& curb_heading, double& curb_distance) {
  curb_heading = wrap_angle(l.dir_rad - p.heading_rad);
  curb_distance = side * (l.offset_m - (-std::sin(l.dir_rad) * p.x_m + std::cos(l.dir_rad) * p.y_m));
}

}  // namespace gd::mission
