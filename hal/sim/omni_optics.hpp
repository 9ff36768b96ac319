// Exact optics of the two-mirror omni-camera (thesis Table 2.1): pixel ray tracing and analytic projection.
//
// Frames (docs/optics.md has the derivation):
//  M (mirror frame): origin at Mirror A's far focus F_a, +z along the optical axis toward the lens,
//    x to the vehicle's right, y completing a right-handed frame (image rows grow with y).
//  L (lens coordinates): w = 2*c_A - z_M is the distance from the lens toward the mirrors.
//  V (vehicle frame): x forward, y left, z up, origin on the ground under the vehicle centre.
#pragma once
#include <cstdint>

#include "vec3.hpp"

namespace gd::sim {

// A hyperboloid r^2/a^2 - z^2/b^2 = -1 (b along the optical axis), foci 2c apart, c = sqrt(a^2 + b^2).
struct MirrorShape {
  double rim_radius_m = 0;
  double a_m = 0;
  double b_m = 0;
  double c_m() const { return std::sqrt(a_m * a_m + b_m * b_m); }
};

struct OmniCameraSpec {
  MirrorShape mirror_a{0.12, 0.1146, 0.0968};
  MirrorShape mirror_b{0.02, 0.0241, 0.0438};
  int width_px = 1600;
  int height_px = 1200;
  double focal_m = 0.006;          // inside the 6-15 mm lens range; Mirror A's rim lands at ~591 px radius
  double pitch_1600_m = 4.2e-6;    // pixel pitch at 1600 px width; smaller images bin the same sensor
  double body_radius_m = 0.022;    // camera body and lens barrel, seen in Mirror B
  double body_length_m = 0.06;
  double height_m = 0.90;          // height of F_a above the ground (thesis H)
  double forward_m = -0.05;        // F_a ahead of the vehicle centre (thesis S_y)
  double slant_rad = 0.6108652382; // 35 deg: optical axis slanted up (thesis gamma, Fig 2.8b)

  double pitch_m() const { return pitch_1600_m * 1600.0 / width_px; }
  double cx() const { return 0.5 * (width_px - 1); }  // pixel centres at integer coordinates
  double cy() const { return 0.5 * (height_px - 1); }
};

enum class MirrorId : std::uint8_t { none = 0, a = 1, b = 2, body = 3 };

struct PixelRay {
  MirrorId mirror = MirrorId::none;
  Vec3 origin_m;  // on the mirror (or the camera body), frame M
  Vec3 dir;       // unit direction of the reflected ray, frame M
};

class OmniOptics {
 public:
  explicit OmniOptics(const OmniCameraSpec& spec);
  const OmniCameraSpec& spec() const { return spec_; }

  // Traces the ray through pixel (col, row) from the lens and reflects it on the first mirror it meets
  // using the surface normal (not the focal property, which tests check against).
  PixelRay trace_pixel(double col, double row) const;

  // Analytic projection of a point (frame M) through one mirror. False if that mirror cannot see it
  // (outside its rim, hidden behind Mirror B, or blocked by the camera body).
  bool project(MirrorId m, const Vec3& p_m, double& col, double& row) const;

  // The far focus (single viewpoint) of a mirror, frame M: F_a = (0,0,0), F_b = (0,0,2c_A-2c_B).
  Vec3 focus(MirrorId m) const;
  Vec3 lens_m() const { return {0, 0, 2 * spec_.mirror_a.c_m()}; }

  // Image radius (px) of the rims: Mirror B's rim hides the centre of Mirror A.
  double rim_radius_px(MirrorId m) const;

  // Mount: frame M to vehicle frame V.
  Vec3 m_to_v(const Vec3& p) const { return origin_v_ + rot_v_m(p); }
  Vec3 rot_v_m(const Vec3& d) const { return ex_ * d.x + ey_ * d.y + ez_ * d.z; }
  Vec3 v_to_m(const Vec3& p) const { const Vec3 q = p - origin_v_; return {q.dot(ex_), q.dot(ey_), q.dot(ez_)}; }

 private:
  // Intersection of the lens ray with slope s (rho = s * w) with a mirror; returns w or -1.
  double lens_ray_hit_w(const MirrorShape& m, double s) const;
  bool body_blocks(const Vec3& origin_m, const Vec3& dir) const;

  OmniCameraSpec spec_;
  double f_px_;
  Vec3 origin_v_, ex_, ey_, ez_;
};

}  // namespace gd::sim
