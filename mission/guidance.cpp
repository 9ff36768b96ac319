// Arrival, steering, curb following and avoidance nodes.
#include "guidance.hpp"

#include <algorithm>
#include <cmath>

namespace gd::mission {

bool arrived(const Vec2& v, const Vec2& a, const Vec2& b, const ArrivalParams& p) {
  const double dx = v.x - b.x, dy = v.y - b.y;
  if (std::hypot(dx, dy) < p.thr1_m) return true;
  const double sx = b.x - a.x, sy = b.y - a.y, len = std::hypot(sx, sy);
  if (len < 1e-9) return true;
  // Projection of v on a->b, measured back from b: negative once past b.
  const double along = ((v.x - a.x) * sx + (v.y - a.y) * sy) / len;
  return len - along < p.thr2_m;
}

Command steer_to(const Pose2& est, const Vec2& t, const SteerParams& p) {
  const double bearing = std::atan2(t.y - est.y_m, t.x - est.x_m);
  const double err = wrap_angle(bearing - est.heading_rad);
  Command c;
  c.w_rad_s = std::clamp(p.k_heading * err, -p.max_w_rad_s, p.max_w_rad_s);
  if (std::abs(err) > p.turn_in_place_rad) return c;  // turn toward the next node first
  const double dist = std::hypot(t.x - est.x_m, t.y - est.y_m);
  c.v_m_s = std::min(p.cruise_m_s, std::max(p.slow_m_s, dist)) * std::cos(err);
  return c;
}

CurbFollow follow_curb(double curb_heading, double d, double dist1, double dist2, int side) {
  constexpr double kStep = 5.0 * 3.14159265358979323846 / 180;  // Alg 6.3's 5 deg turns
  CurbFollow f;
  // The curb heading is the line's direction from the vehicle's x axis: positive means the vehicle is
  // turned to the right of the curb. Heading toward the curb side is side * (-curb_heading) > 0.
  const double toward_curb = -side * curb_heading;
  if (d > dist2) {
    f.slow = true;
    f.heading_change_rad = toward_curb > 0 ? 0.0 : side * kStep;  // too far: turn toward the curb
  } else if (d < dist1) {
    f.slow = true;
    f.heading_change_rad = toward_curb < 0 ? 0.0 : -side * kStep;  // too close: turn away from it
  } else {
    f.heading_change_rad = curb_heading;  // in the band: parallel to the curb
  }
  return f;
}

bool avoidance_node(const Vec2& a, const Vec2& b, const Vec2& o, double clearance, double half_width, int side, double curb_m,
                    double free_m, Vec2& node) {
  const double sx = b.x - a.x, sy = b.y - a.y, len = std::hypot(sx, sy);
  if (len < 1e-9) return false;
  const double ux = sx / len, uy = sy / len, nx = -uy, ny = ux;  // n: to the left of a->b
  const double along = (o.x - a.x) * ux + (o.y - a.y) * uy, lat = (o.x - a.x) * nx + (o.y - a.y) * ny;
  // Lateral offsets that pass the obstacle with the clearance: beyond it on either side.
  const double away = -side;  // the side away from the curb, in n's sign
  const double free_lim = away * free_m - away * half_width, curb_lim = side * curb_m - side * half_width;
  for (const double dir : {away, static_cast<double>(side)}) {
    const double off = lat + dir * clearance;
    const double lim = dir == away ? free_lim : curb_lim;
    if (dir * off > dir * lim) continue;  // would leave the sidewalk (or reach the curb's band)
    node = {a.x + along * ux + off * nx, a.y + along * uy + off * ny};
    return true;
  }
  return false;
}

}  // namespace gd::mission
