// Two-mirror omni-camera optics: exact reflection off both hyperboloids and the closed-form projection.
#include "omni_optics.hpp"

#include <cassert>
#include <initializer_list>

namespace gd::sim {

OmniOptics::OmniOptics(const OmniCameraSpec& spec) : spec_(spec) {
  assert(spec.width_px > 0 && spec.height_px > 0 && spec.focal_m > 0);
  f_px_ = spec.focal_m / spec.pitch_m();
  const double g = spec.slant_rad;
  origin_v_ = {spec.forward_m, 0, spec.height_m};
  ez_ = {std::cos(g), 0, std::sin(g)};   // optical axis, toward the lens: forward and up
  ey_ = {std::sin(g), 0, -std::cos(g)};  // image "down": toward the ground
  ex_ = ey_.cross(ez_);                  // = (0,-1,0): the vehicle's right
}

Vec3 OmniOptics::focus(MirrorId m) const {
  if (m == MirrorId::b) return {0, 0, 2 * spec_.mirror_a.c_m() - 2 * spec_.mirror_b.c_m()};
  return {0, 0, 0};
}

double OmniOptics::lens_ray_hit_w(const MirrorShape& m, double s) const {
  // (w - c)^2 / b^2 - (s w)^2 / a^2 = 1 on the sheet w > c that encloses the far focus.
  const double a = m.a_m, b = m.b_m, c = m.c_m();
  const double k = 1.0 - (b * b * s * s) / (a * a);
  if (k <= 0) return -1;
  const double w = (c + b * std::sqrt(1.0 + s * s)) / k;
  if (s * w > m.rim_radius_m) return -1;
  return w;
}

double OmniOptics::rim_radius_px(MirrorId id) const {
  const MirrorShape& m = (id == MirrorId::a) ? spec_.mirror_a : spec_.mirror_b;
  const double c = m.c_m();
  const double w_rim = c + m.b_m * std::sqrt(1 + m.rim_radius_m * m.rim_radius_m / (m.a_m * m.a_m));
  return f_px_ * m.rim_radius_m / w_rim;
}

bool OmniOptics::body_blocks(const Vec3& o, const Vec3& d) const {
  // Camera body: cylinder of radius R about the axis, from just in front of the lens backward.
  const double R = spec_.body_radius_m;
  const double z_lo = lens_m().z - 0.005, z_hi = lens_m().z + spec_.body_length_m;
  const double A = d.x * d.x + d.y * d.y, B = o.x * d.x + o.y * d.y, C = o.x * o.x + o.y * o.y - R * R;
  // Front face disc at z_lo.
  if (std::abs(d.z) > 1e-12) {
    const double t = (z_lo - o.z) / d.z;
    if (t > 0) {
      const Vec3 p = o + d * t;
      if (p.x * p.x + p.y * p.y <= R * R) return true;
    }
  }
  if (A < 1e-15) return false;
  const double disc = B * B - A * C;
  if (disc < 0) return false;
  const double t = (-B - std::sqrt(disc)) / A;
  if (t <= 0) return false;
  const double z = o.z + d.z * t;
  return z >= z_lo && z <= z_hi;
}

PixelRay OmniOptics::trace_pixel(double col, double row) const {
  PixelRay out;
  const double sx = (col - spec_.cx()) / f_px_, sy = (row - spec_.cy()) / f_px_;
  const double s = std::sqrt(sx * sx + sy * sy);
  const double two_ca = 2 * spec_.mirror_a.c_m();
  const MirrorShape* shape = &spec_.mirror_b;
  MirrorId id = MirrorId::b;
  double w = lens_ray_hit_w(spec_.mirror_b, s);  // Mirror B sits in front of Mirror A
  if (w < 0) {
    shape = &spec_.mirror_a;
    id = MirrorId::a;
    w = lens_ray_hit_w(spec_.mirror_a, s);
    if (w < 0) return out;
  }
  // Lens coordinates (x, y, w): hit point and normal of (w-c)^2/b^2 - (x^2+y^2)/a^2 = 1.
  const double x = sx * w, y = sy * w;
  const double a2 = shape->a_m * shape->a_m, b2 = shape->b_m * shape->b_m, c = shape->c_m();
  const Vec3 n_l = Vec3{-x / a2, -y / a2, (w - c) / b2}.normalized();
  const Vec3 d_l = Vec3{sx, sy, 1.0}.normalized();
  const Vec3 r_l = d_l - n_l * (2 * d_l.dot(n_l));
  out.mirror = id;
  out.origin_m = {x, y, two_ca - w};
  out.dir = Vec3{r_l.x, r_l.y, -r_l.z}.normalized();
  if (id == MirrorId::b && body_blocks(out.origin_m, out.dir)) out.mirror = MirrorId::body;
  return out;
}

bool OmniOptics::project(MirrorId id, const Vec3& p_m, double& col, double& row) const {
  if (id != MirrorId::a && id != MirrorId::b) return false;
  const MirrorShape& m = (id == MirrorId::a) ? spec_.mirror_a : spec_.mirror_b;
  const double two_ca = 2 * spec_.mirror_a.c_m();
  // Lens coordinates of the point and of the mirror's far focus (at w = 2c of that mirror).
  const double c = m.c_m(), a2 = m.a_m * m.a_m, b2 = m.b_m * m.b_m;
  const Vec3 p{p_m.x, p_m.y, two_ca - p_m.z};
  const Vec3 f{0, 0, 2 * c};
  const Vec3 d = p - f;
  const double dist = d.norm();
  if (dist < 1e-9) return false;
  const Vec3 u = d * (1.0 / dist);
  // Mirror point X = F + t u on the sheet: (c + t u_w)^2 / b^2 - t^2 (u_x^2 + u_y^2) / a^2 = 1.
  const double ur2 = u.x * u.x + u.y * u.y;
  const double A = u.z * u.z / b2 - ur2 / a2;
  const double B = 2 * c * u.z / b2;
  const double C = c * c / b2 - 1.0;  // = a^2 / b^2 > 0
  double t = -1;
  if (std::abs(A) < 1e-12) {
    t = -C / B;
  } else {
    const double disc = B * B - 4 * A * C;
    if (disc < 0) return false;
    const double sq = std::sqrt(disc);
    // Of the two roots, the one on the sheet enclosing F (w > c) with t > 0.
    for (double cand : {(-B - sq) / (2 * A), (-B + sq) / (2 * A)}) {
      if (cand > 0 && f.z + cand * u.z > c && (t < 0 || cand < t)) t = cand;
    }
  }
  if (!(t > 0) || t >= dist) return false;  // the point must lie beyond the mirror
  const Vec3 x = f + u * t;
  if (std::sqrt(x.x * x.x + x.y * x.y) > m.rim_radius_m) return false;
  if (x.z <= 0) return false;
  col = spec_.cx() + f_px_ * x.x / x.z;
  row = spec_.cy() + f_px_ * x.y / x.z;
  const double r_px = f_px_ * std::sqrt(x.x * x.x + x.y * x.y) / x.z;
  if (id == MirrorId::a && r_px <= rim_radius_px(MirrorId::b)) return false;  // behind Mirror B
  if (id == MirrorId::b) {
    const Vec3 xm{x.x, x.y, two_ca - x.z};
    if (body_blocks(xm, (p_m - xm).normalized())) return false;
  }
  return true;
}

}  // namespace gd::sim
