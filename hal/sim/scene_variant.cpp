// Seeded scene variations; see scene_variant.hpp.
#include "scene_variant.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace gd::sim {

double route_length(const Scene& s) {
  double l = 0;
  const auto& c = s.sidewalk.centerline_gcs;
  for (std::size_t i = 1; i < c.size(); ++i) l += std::hypot(c[i].x - c[i - 1].x, c[i].y - c[i - 1].y);
  return l;
}

void to_route(const Scene& s, const Vec2& p, double& s_m, double& lateral_m) {
  const auto& c = s.sidewalk.centerline_gcs;
  double best = 1e18, acc = 0;
  for (std::size_t i = 1; i < c.size(); ++i) {
    const double dx = c[i].x - c[i - 1].x, dy = c[i].y - c[i - 1].y, len = std::hypot(dx, dy);
    const double ux = dx / len, uy = dy / len;
    const double t = std::clamp((p.x - c[i - 1].x) * ux + (p.y - c[i - 1].y) * uy, 0.0, len);
    const double qx = c[i - 1].x + ux * t, qy = c[i - 1].y + uy * t, d = std::hypot(p.x - qx, p.y - qy);
    if (d < best) {
      best = d;
      s_m = acc + t;
      lateral_m = -uy * (p.x - qx) + ux * (p.y - qy);
    }
    acc += len;
  }
}

Vec2 from_route(const Scene& s, double s_m, double lateral_m) {
  const auto& c = s.sidewalk.centerline_gcs;
  double acc = 0;
  for (std::size_t i = 1; i < c.size(); ++i) {
    const double dx = c[i].x - c[i - 1].x, dy = c[i].y - c[i - 1].y, len = std::hypot(dx, dy);
    if (s_m <= acc + len || i + 1 == c.size()) {
      const double t = s_m - acc, ux = dx / len, uy = dy / len;
      return {c[i - 1].x + ux * t - uy * lateral_m, c[i - 1].y + uy * t + ux * lateral_m};
    }
    acc += len;
  }
  return c.front();
}

void vary_scene(Scene& s, std::uint64_t variant) {
  if (variant == 0) return;
  std::mt19937_64 rng(variant * 0x9E3779B97F4A7C15ull + 12345);
  std::uniform_real_distribution<double> u(0, 1);
  s.seed = rng();
  // Light: any sun, clouds now and then.
  s.light.sun_azimuth_deg = 360 * u(rng);
  s.light.sun_elevation_deg = 20 + 50 * u(rng);
  s.light.sun_irradiance = 0.8 + 0.4 * u(rng);
  s.light.sky_irradiance = 0.28 + 0.14 * u(rng);
  s.light.clouds.clear();
  const int n_clouds = 1 + static_cast<int>(3 * u(rng));
  for (int i = 0; i < n_clouds; ++i) s.light.clouds.push_back({5 + 150 * u(rng), 1 + 3 * u(rng), 3 + 8 * u(rng), 0.35 + 0.35 * u(rng)});
  // Odometry: the systematic errors with random signs, and slip.
  s.odometry.wheel_diameter_ratio = 1 + (u(rng) < 0.5 ? -0.005 : 0.005);
  s.odometry.wheelbase_ratio = 1 + (u(rng) < 0.5 ? -0.01 : 0.01);
  s.odometry.slip_sigma_per_sqrt_m = 0.002;
  // Landmarks move along the route (keeping their side and distance), away from the bends and the ends.
  const double L = route_length(s);
  std::vector<double> bends;
  {
    double acc = 0;
    const auto& c = s.sidewalk.centerline_gcs;
    for (std::size_t i = 1; i + 1 < c.size(); ++i) {
      acc += std::hypot(c[i].x - c[i - 1].x, c[i].y - c[i - 1].y);
      bends.push_back(acc);
    }
  }
  auto move = [&](Vec2& p) {
    double sm = 0, lat = 0;
    to_route(s, p, sm, lat);
    for (int tries = 0; tries < 50; ++tries) {
      const double ns = sm + (u(rng) - 0.5) * 4.0;
      bool ok = ns > 4 && ns < L - 3;
      for (double b : bends) ok = ok && std::abs(ns - b) > 4.0;
      if (ok) {
        p = from_route(s, ns, lat);
        return;
      }
    }
  };
  for (auto& h : s.hydrants) move(h.pos_gcs);
  for (auto& p : s.poles) move(p.pos_gcs);
  // Pedestrians: other delays and speeds; one more crossing the sidewalk (and the road) now and then.
  for (auto& p : s.pedestrians) {
    p.start_delay_s += 20 * u(rng);
    p.speed_m_s *= 0.8 + 0.4 * u(rng);
  }
  {
    const double sc = 10 + (L - 20) * u(rng);
    Pedestrian p;
    p.path_gcs = {from_route(s, sc, -6.0), from_route(s, sc + 1.0, 6.0)};
    p.speed_m_s = 1.0 + 0.3 * u(rng);
    p.start_delay_s = 30 * u(rng);
    p.color = {0.5f, 0.2f, 0.15f};
    s.pedestrians.push_back(p);
  }
  // A box on the path, somewhere no landmark stands.
  for (int tries = 0; tries < 50; ++tries) {
    const double sb = 8 + (L - 16) * u(rng);
    bool ok = true;
    for (double b : bends) ok = ok && std::abs(sb - b) > 3.0;
    for (const auto& h : s.hydrants) { double hs = 0, hl = 0; to_route(s, h.pos_gcs, hs, hl); ok = ok && std::abs(sb - hs) > 3.0; }
    for (const auto& p : s.poles) { double ps = 0, pl = 0; to_route(s, p.pos_gcs, ps, pl); ok = ok && std::abs(sb - ps) > 3.0; }
    for (const auto& b : s.boxes) { double bs = 0, bl = 0; to_route(s, b.pos_gcs, bs, bl); ok = ok && std::abs(sb - bs) > 4.0; }
    if (!ok) continue;
    Box b;
    b.pos_gcs = from_route(s, sb, (u(rng) - 0.5) * 0.4);
    b.length_m = 0.3 + 0.3 * u(rng);
    b.width_m = 0.3 + 0.3 * u(rng);
    b.height_m = 0.3 + 0.4 * u(rng);
    const Vec2 a = from_route(s, sb - 0.5, 0), c = from_route(s, sb + 0.5, 0);
    b.yaw_rad = std::atan2(c.y - a.y, c.x - a.x) + (u(rng) - 0.5) * 0.4;
    const Rgb palette[] = {{0.1f, 0.25f, 0.6f}, {0.6f, 0.3f, 0.1f}, {0.15f, 0.45f, 0.15f}, {0.55f, 0.1f, 0.4f}};
    b.color = palette[static_cast<int>(u(rng) * 4) % 4];
    s.boxes.push_back(b);
    break;
  }
}

void remove_dynamic(Scene& s) {
  s.pedestrians.clear();
  s.boxes.clear();
}

void scale_odometry_errors(Scene& s, double f) {
  s.odometry.wheel_diameter_ratio = 1 + (s.odometry.wheel_diameter_ratio - 1) * f;
  s.odometry.wheelbase_ratio = 1 + (s.odometry.wheelbase_ratio - 1) * f;
  s.odometry.slip_sigma_per_sqrt_m *= f;
}

}  // namespace gd::sim
