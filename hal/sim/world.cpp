// Builds the traceable world from a scene: primitives, sidewalk geometry, sun, clouds and the shadow grid.
#include "world.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>

#include "noise.hpp"

namespace gd::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr float kInf = 1e30f;
}  // namespace

const char* to_string(ObjectClass c) {
  switch (c) {
    case ObjectClass::sky: return "sky";
    case ObjectClass::sidewalk: return "sidewalk";
    case ObjectClass::road: return "road";
    case ObjectClass::verge: return "verge";
    case ObjectClass::curb: return "curb";
    case ObjectClass::hydrant: return "hydrant";
    case ObjectClass::light_pole: return "light_pole";
    case ObjectClass::sewer_cover: return "sewer_cover";
    case ObjectClass::box: return "box";
    case ObjectClass::bin: return "bin";
    case ObjectClass::pedestrian: return "pedestrian";
    case ObjectClass::tree: return "tree";
    case ObjectClass::wall: return "wall";
    case ObjectClass::marking: return "marking";
    case ObjectClass::marker: return "marker";
    case ObjectClass::robot: return "robot";
    case ObjectClass::camera_body: return "camera_body";
  }
  return "?";
}

void update_bounds(Prim& p) {
  if (p.kind == PrimKind::sphere) {
    p.bx = p.cx; p.by = p.cy; p.bz = p.cz; p.br = p.r;
    return;
  }
  const float half_h = 0.5f * (p.z1 - p.z0);
  const float rxy = (p.kind == PrimKind::cylinder) ? p.r : std::sqrt(p.hx * p.hx + p.hy * p.hy);
  p.bx = p.cx; p.by = p.cy; p.bz = 0.5f * (p.z0 + p.z1);
  p.br = std::sqrt(rxy * rxy + half_h * half_h);
}

bool intersect(const Prim& p, const Vec3f& o, const Vec3f& d, float t_min, Hit& hit, int index) {
  switch (p.kind) {
    case PrimKind::sphere: {
      const Vec3f oc{o.x - p.cx, o.y - p.cy, o.z - p.cz};
      const float b = oc.dot(d), c = oc.dot(oc) - p.r * p.r;
      const float disc = b * b - c;
      if (disc < 0) return false;
      const float sq = std::sqrt(disc);
      float t = -b - sq;
      if (t <= t_min) t = -b + sq;
      if (t <= t_min || t >= hit.t) return false;
      hit.t = t;
      hit.n = Vec3f{oc.x + d.x * t, oc.y + d.y * t, oc.z + d.z * t} * (1.0f / p.r);
      hit.prim = index;
      return true;
    }
    case PrimKind::cylinder: {
      const float ox = o.x - p.cx, oy = o.y - p.cy;
      float best = hit.t;
      Vec3f n{};
      const float a = d.x * d.x + d.y * d.y;
      if (a > 1e-12f) {
        const float b = ox * d.x + oy * d.y, c = ox * ox + oy * oy - p.r * p.r;
        const float disc = b * b - a * c;
        if (disc >= 0) {
          const float t = (-b - std::sqrt(disc)) / a;
          if (t > t_min && t < best) {
            const float z = o.z + d.z * t;
            if (z >= p.z0 && z <= p.z1) {
              best = t;
              n = {(ox + d.x * t) / p.r, (oy + d.y * t) / p.r, 0};
            }
          }
        }
      }
      if (std::abs(d.z) > 1e-12f) {
        const float zc = d.z < 0 ? p.z1 : p.z0;  // the cap facing the ray
        const float t = (zc - o.z) / d.z;
        if (t > t_min && t < best) {
          const float x = ox + d.x * t, y = oy + d.y * t;
          if (x * x + y * y <= p.r * p.r) {
            best = t;
            n = {0, 0, d.z < 0 ? 1.0f : -1.0f};
          }
        }
      }
      if (best >= hit.t) return false;
      hit.t = best;
      hit.n = n;
      hit.prim = index;
      return true;
    }
    case PrimKind::box: {
      const float ox = o.x - p.cx, oy = o.y - p.cy;
      const float lox = p.cos_yaw * ox + p.sin_yaw * oy, loy = -p.sin_yaw * ox + p.cos_yaw * oy;
      const float ldx = p.cos_yaw * d.x + p.sin_yaw * d.y, ldy = -p.sin_yaw * d.x + p.cos_yaw * d.y;
      const float lo[3] = {lox, loy, o.z}, ld[3] = {ldx, ldy, d.z};
      const float mn[3] = {-p.hx, -p.hy, p.z0}, mx[3] = {p.hx, p.hy, p.z1};
      float t0 = t_min, t1 = hit.t;
      int axis = -1;
      float sign = 0;
      for (int k = 0; k < 3; ++k) {
        if (std::abs(ld[k]) < 1e-12f) {
          if (lo[k] < mn[k] || lo[k] > mx[k]) return false;
          continue;
        }
        const float inv = 1.0f / ld[k];
        float ta = (mn[k] - lo[k]) * inv, tb = (mx[k] - lo[k]) * inv;
        float s = -1;
        if (ta > tb) { std::swap(ta, tb); s = 1; }
        if (ta > t0) { t0 = ta; axis = k; sign = s; }
        if (tb < t1) t1 = tb;
        if (t0 > t1) return false;
      }
      if (axis < 0 || t0 <= t_min || t0 >= hit.t) return false;  // origin inside or behind
      Vec3f ln{0, 0, 0};
      (axis == 0 ? ln.x : axis == 1 ? ln.y : ln.z) = sign;
      hit.t = t0;
      hit.n = {p.cos_yaw * ln.x - p.sin_yaw * ln.y, p.sin_yaw * ln.x + p.cos_yaw * ln.y, ln.z};
      hit.prim = index;
      return true;
    }
  }
  return false;
}

int World::add_object(ObjectClass c, int index) {
  objects_.push_back({c, index});
  return static_cast<int>(objects_.size()) - 1;
}

void World::add_prim(Prim p) {
  update_bounds(p);
  prims_.push_back(p);
}

namespace {
Prim cylinder(int obj, Rgb col, double x, double y, double r, double z0, double z1) {
  Prim p;
  p.kind = PrimKind::cylinder;
  p.object_id = static_cast<std::uint16_t>(obj);
  p.albedo = col;
  p.cx = static_cast<float>(x); p.cy = static_cast<float>(y);
  p.r = static_cast<float>(r); p.z0 = static_cast<float>(z0); p.z1 = static_cast<float>(z1);
  return p;
}
Prim box(int obj, Rgb col, double x, double y, double yaw, double hx, double hy, double z0, double z1) {
  Prim p;
  p.kind = PrimKind::box;
  p.object_id = static_cast<std::uint16_t>(obj);
  p.albedo = col;
  p.cx = static_cast<float>(x); p.cy = static_cast<float>(y);
  p.cos_yaw = static_cast<float>(std::cos(yaw)); p.sin_yaw = static_cast<float>(std::sin(yaw));
  p.hx = static_cast<float>(hx); p.hy = static_cast<float>(hy);
  p.z0 = static_cast<float>(z0); p.z1 = static_cast<float>(z1);
  return p;
}
Prim sphere(int obj, Rgb col, double x, double y, double z, double r) {
  Prim p;
  p.kind = PrimKind::sphere;
  p.object_id = static_cast<std::uint16_t>(obj);
  p.albedo = col;
  p.cx = static_cast<float>(x); p.cy = static_cast<float>(y); p.cz = static_cast<float>(z);
  p.r = static_cast<float>(r);
  return p;
}
}  // namespace

World::World(const Scene& scene) : scene_(scene) {
  for (ObjectClass c : {ObjectClass::sky, ObjectClass::sidewalk, ObjectClass::road, ObjectClass::verge}) add_object(c, 0);

  // Sidewalk segments and arc length.
  const auto& cl = scene_.sidewalk.centerline_gcs;
  seg_s_.push_back(0);
  for (std::size_t i = 1; i < cl.size(); ++i) {
    const double dx = cl[i].x - cl[i - 1].x, dy = cl[i].y - cl[i - 1].y, len = std::hypot(dx, dy);
    segs_.push_back({static_cast<float>(cl[i - 1].x), static_cast<float>(cl[i - 1].y), static_cast<float>(dx / len),
                     static_cast<float>(dy / len), static_cast<float>(len), static_cast<float>(seg_s_.back())});
    seg_s_.push_back(seg_s_.back() + len);
  }

  // Curb: boxes of at most 2 m along the road side, minus the gaps. Each piece is stretched by the curb
  // width at segment ends so that the outer corner of a bend stays closed.
  {
    const int obj = add_object(ObjectClass::curb, 0);
    const double off = scene_.sidewalk.curb_side * (0.5 * scene_.sidewalk.width_m + 0.5 * scene_.curb.width_m);
    for (const Seg& sg : segs_) {
      std::vector<std::pair<double, double>> spans{{0.0, sg.len}};
      for (auto [g0, g1] : scene_.curb.gaps_s_m) {
        std::vector<std::pair<double, double>> next;
        for (auto [a, b] : spans) {
          const double l0 = g0 - sg.s0, l1 = g1 - sg.s0;
          if (l1 <= a || l0 >= b) { next.emplace_back(a, b); continue; }
          if (l0 > a) next.emplace_back(a, l0);
          if (l1 < b) next.emplace_back(l1, b);
        }
        spans = next;
      }
      for (auto [a, b] : spans) {
        const bool at_start = a <= 1e-9, at_end = b >= sg.len - 1e-9;
        const double ea = at_start ? a - scene_.curb.width_m : a, eb = at_end ? b + scene_.curb.width_m : b;
        const int n = std::max(1, static_cast<int>(std::ceil((eb - ea) / 2.0)));
        for (int k = 0; k < n; ++k) {
          const double p0 = ea + (eb - ea) * k / n, p1 = ea + (eb - ea) * (k + 1) / n, mid = 0.5 * (p0 + p1);
          const double x = sg.ax + sg.ux * mid - sg.uy * off, y = sg.ay + sg.uy * mid + sg.ux * off;
          add_prim(box(obj, scene_.curb.color, x, y, std::atan2(sg.uy, sg.ux), 0.5 * (p1 - p0), 0.5 * scene_.curb.width_m,
                       0.0, scene_.curb.height_m));
        }
      }
    }
  }
  for (std::size_t i = 0; i < scene_.hydrants.size(); ++i) {
    const Hydrant& h = scene_.hydrants[i];
    const int obj = add_object(ObjectClass::hydrant, static_cast<int>(i));
    const double r = 0.5 * h.body_diameter_m, x = h.pos_gcs.x, y = h.pos_gcs.y, H = h.height_m;
    const double cap_r = 0.9 * r;
    add_prim(cylinder(obj, h.color, x, y, r, 0.0, H - cap_r));                     // body
    add_prim(cylinder(obj, h.color, x, y, r + 0.03, H - cap_r - 0.06, H - cap_r)); // flange under the cap
    add_prim(sphere(obj, h.color, x, y, H - cap_r, cap_r));                         // domed cap
    add_prim(box(obj, h.color, x, y, 0.0, r + 0.06, 0.045, 0.52 * H, 0.62 * H));    // side outlets
  }
  for (std::size_t i = 0; i < scene_.poles.size(); ++i) {
    const LightPole& p = scene_.poles[i];
    const int obj = add_object(ObjectClass::light_pole, static_cast<int>(i));
    add_prim(cylinder(obj, p.color, p.pos_gcs.x, p.pos_gcs.y, 0.5 * p.diameter_m, 0.0, p.height_m));
  }
  for (std::size_t i = 0; i < scene_.sewers.size(); ++i) {
    const SewerCover& s = scene_.sewers[i];
    const int obj = add_object(ObjectClass::sewer_cover, static_cast<int>(i));
    const double R = 0.5 * s.diameter_m;
    add_prim(cylinder(obj, s.color, s.pos_gcs.x, s.pos_gcs.y, R, 0.0, 0.012));
    for (double side : {-1.0, 1.0}) {  // two raised handles across the cover (thesis Fig 3.13)
      const double hx = s.pos_gcs.x - std::sin(s.yaw_rad) * side * 0.5 * R;
      const double hy = s.pos_gcs.y + std::cos(s.yaw_rad) * side * 0.5 * R;
      add_prim(box(obj, {0.3f, 0.3f, 0.32f}, hx, hy, s.yaw_rad, 0.35 * R, 0.02, 0.0, s.handle_height_m));
    }
  }
  for (std::size_t i = 0; i < scene_.boxes.size(); ++i) {
    const Box& b = scene_.boxes[i];
    const int obj = add_object(ObjectClass::box, static_cast<int>(i));
    add_prim(box(obj, b.color, b.pos_gcs.x, b.pos_gcs.y, b.yaw_rad, 0.5 * b.length_m, 0.5 * b.width_m, 0.0, b.height_m));
  }
  for (std::size_t i = 0; i < scene_.bins.size(); ++i) {
    const Bin& b = scene_.bins[i];
    const int obj = add_object(ObjectClass::bin, static_cast<int>(i));
    add_prim(cylinder(obj, b.color, b.pos_gcs.x, b.pos_gcs.y, 0.5 * b.diameter_m, 0.0, b.height_m));
  }
  for (std::size_t i = 0; i < scene_.trees.size(); ++i) {
    const Tree& t = scene_.trees[i];
    const int obj = add_object(ObjectClass::tree, static_cast<int>(i));
    add_prim(cylinder(obj, {0.25f, 0.17f, 0.10f}, t.pos_gcs.x, t.pos_gcs.y, 0.5 * t.trunk_diameter_m, 0.0, t.trunk_height_m + 0.3));
    add_prim(sphere(obj, {0.10f, 0.30f, 0.08f}, t.pos_gcs.x, t.pos_gcs.y, t.trunk_height_m + 0.8 * t.crown_radius_m, t.crown_radius_m));
  }
  for (std::size_t i = 0; i < scene_.walls.size(); ++i) {
    const Wall& w = scene_.walls[i];
    const int obj = add_object(ObjectClass::wall, static_cast<int>(i));
    const double dx = w.b_gcs.x - w.a_gcs.x, dy = w.b_gcs.y - w.a_gcs.y, len = std::hypot(dx, dy);
    add_prim(box(obj, w.color, 0.5 * (w.a_gcs.x + w.b_gcs.x), 0.5 * (w.a_gcs.y + w.b_gcs.y), std::atan2(dy, dx), 0.5 * len,
                 0.5 * w.thickness_m, 0.0, w.height_m));
  }
  for (std::size_t i = 0; i < scene_.markers.size(); ++i) {
    const Marker& m = scene_.markers[i];
    const int obj = add_object(ObjectClass::marker, static_cast<int>(i));
    Prim pr = sphere(obj, m.color, m.x_m, m.y_m, m.z_m, m.radius_m);
    pr.emission = static_cast<float>(m.emission);
    add_prim(pr);
  }
  first_marking_obj_ = static_cast<int>(objects_.size());
  for (std::size_t i = 0; i < scene_.markings.size(); ++i) add_object(ObjectClass::marking, static_cast<int>(i));
  n_static_ = static_cast<int>(prims_.size());

  // Dynamic prims: pedestrians (body + head) and the robot's own body.
  for (std::size_t i = 0; i < scene_.pedestrians.size(); ++i) {
    const Pedestrian& p = scene_.pedestrians[i];
    const int obj = add_object(ObjectClass::pedestrian, static_cast<int>(i));
    pedestrian_prims_.push_back(static_cast<int>(prims_.size()));
    add_prim(cylinder(obj, p.color, p.path_gcs[0].x, p.path_gcs[0].y, 0.5 * p.diameter_m, 0.0, p.height_m - 0.24));
    add_prim(sphere(obj, {0.55f, 0.40f, 0.32f}, p.path_gcs[0].x, p.path_gcs[0].y, p.height_m - 0.12, 0.12));
  }
  robot_obj_ = add_object(ObjectClass::robot, 0);
  robot_prim_ = static_cast<int>(prims_.size());
  add_prim(box(robot_obj_, {0.55f, 0.12f, 0.10f}, 0, 0, 0, 0.22, 0.19, 0.05, 0.27));  // Pioneer body 44 x 38 cm
  add_prim(cylinder(robot_obj_, {0.2f, 0.2f, 0.2f}, 0, 0, 0.015, 0.27, 0.9));         // camera mast
  for (int i = n_static_; i < static_cast<int>(prims_.size()); ++i) dynamic_prims_.push_back(static_cast<std::uint16_t>(i));
  assert(prims_.size() < 65535 && objects_.size() < 65535);

  const double az = scene_.light.sun_azimuth_deg * kPi / 180, el = scene_.light.sun_elevation_deg * kPi / 180;
  sun_dir_ = {static_cast<float>(std::cos(el) * std::cos(az)), static_cast<float>(std::cos(el) * std::sin(az)),
              static_cast<float>(std::sin(el))};
  build_shadow_grid();
  set_time(0);
}

void World::build_shadow_grid() {
  // Each prim's shadow footprint on z = 0: its xy bounds at z0 and z1 pushed along the sun.
  const float kx = -sun_dir_.x / sun_dir_.z, ky = -sun_dir_.y / sun_dir_.z;
  struct Rect { float x0, y0, x1, y1; };
  std::vector<Rect> fp(n_static_);
  float gx0 = kInf, gy0 = kInf, gx1 = -kInf, gy1 = -kInf;
  for (int i = 0; i < n_static_; ++i) {
    const Prim& p = prims_[i];
    const float rxy = p.kind == PrimKind::box ? std::sqrt(p.hx * p.hx + p.hy * p.hy) : p.r;
    const float zlo = p.kind == PrimKind::sphere ? p.cz - p.r : p.z0, zhi = p.kind == PrimKind::sphere ? p.cz + p.r : p.z1;
    Rect r{kInf, kInf, -kInf, -kInf};
    for (float z : {zlo, zhi}) {
      const float x = p.cx + kx * z, y = p.cy + ky * z;
      r = {std::min(r.x0, x - rxy), std::min(r.y0, y - rxy), std::max(r.x1, x + rxy), std::max(r.y1, y + rxy)};
    }
    fp[i] = r;
    gx0 = std::min(gx0, r.x0); gy0 = std::min(gy0, r.y0); gx1 = std::max(gx1, r.x1); gy1 = std::max(gy1, r.y1);
  }
  if (n_static_ == 0) return;
  grid_x0_ = gx0; grid_y0_ = gy0;
  grid_nx_ = static_cast<int>((gx1 - gx0) / grid_cell_) + 1;
  grid_ny_ = static_cast<int>((gy1 - gy0) / grid_cell_) + 1;
  std::vector<std::vector<std::uint16_t>> cells(static_cast<std::size_t>(grid_nx_) * grid_ny_);
  for (int i = 0; i < n_static_; ++i) {
    const int ix0 = static_cast<int>((fp[i].x0 - gx0) / grid_cell_), ix1 = static_cast<int>((fp[i].x1 - gx0) / grid_cell_);
    const int iy0 = static_cast<int>((fp[i].y0 - gy0) / grid_cell_), iy1 = static_cast<int>((fp[i].y1 - gy0) / grid_cell_);
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) cells[static_cast<std::size_t>(iy) * grid_nx_ + ix].push_back(static_cast<std::uint16_t>(i));
  }
  grid_start_.assign(cells.size() + 1, 0);
  for (std::size_t c = 0; c < cells.size(); ++c) grid_start_[c + 1] = grid_start_[c] + static_cast<std::uint32_t>(cells[c].size());
  grid_items_.reserve(grid_start_.back());
  for (const auto& c : cells) grid_items_.insert(grid_items_.end(), c.begin(), c.end());
}

bool World::in_shadow(const Vec3f& p) const {
  Hit h;
  for (std::uint16_t i : dynamic_prims_) {
    if (intersect(prims_[i], p, sun_dir_, 1e-4f, h, i)) return true;
  }
  if (grid_nx_ == 0) return false;
  const float gx = p.x - sun_dir_.x / sun_dir_.z * p.z, gy = p.y - sun_dir_.y / sun_dir_.z * p.z;
  const int ix = static_cast<int>((gx - grid_x0_) / grid_cell_), iy = static_cast<int>((gy - grid_y0_) / grid_cell_);
  if (gx < grid_x0_ || gy < grid_y0_ || ix >= grid_nx_ || iy >= grid_ny_) return false;
  const std::size_t c = static_cast<std::size_t>(iy) * grid_nx_ + ix;
  for (std::uint32_t k = grid_start_[c]; k < grid_start_[c + 1]; ++k) {
    const int i = grid_items_[k];
    if (intersect(prims_[i], p, sun_dir_, 1e-4f, h, i)) return true;
  }
  return false;
}

void World::set_time(double t_s) {
  t_s_ = t_s;
  // Clouds: a smooth (raised-cosine) ramp down to sun_factor, a hold, and a ramp back up.
  double f = 1.0;
  for (const Cloud& c : scene_.light.clouds) {
    const double u = t_s - c.start_s;
    double w = 0;
    if (u > 0 && u < c.ramp_s) w = 0.5 - 0.5 * std::cos(kPi * u / c.ramp_s);
    else if (u >= c.ramp_s && u <= c.ramp_s + c.hold_s) w = 1;
    else if (u > c.ramp_s + c.hold_s && u < 2 * c.ramp_s + c.hold_s) w = 0.5 + 0.5 * std::cos(kPi * (u - c.ramp_s - c.hold_s) / c.ramp_s);
    f = std::min(f, 1.0 - w * (1.0 - c.sun_factor));
  }
  sun_factor_ = static_cast<float>(f);
  // Pedestrians walk their path back and forth, and yield: one whose next step would bring it within
  // reach of the robot's body waits (people do not walk into a guide dog standing in their way).
  const double dt = t_s - ped_time_s_;
  const bool fresh = dt < 0 || dt > 5.0;  // a jump (a rendered still at some time): no yielding in between
  ped_time_s_ = t_s;
  if (ped_walked_m_.size() != scene_.pedestrians.size()) {
    const std::size_t n = scene_.pedestrians.size();
    ped_walked_m_.assign(n, 0.0);
    ped_side_m_.assign(n, 0.0);
    ped_nx_.assign(n, 0.0);
    ped_ny_.assign(n, 0.0);
    ped_wait_s_.assign(n, 0.0);
  }
  if (fresh) std::fill(ped_side_m_.begin(), ped_side_m_.end(), 0.0);
  for (std::size_t i = 0; i < scene_.pedestrians.size(); ++i) {
    const Pedestrian& p = scene_.pedestrians[i];
    double total = 0;
    for (std::size_t k = 1; k < p.path_gcs.size(); ++k)
      total += std::hypot(p.path_gcs[k].x - p.path_gcs[k - 1].x, p.path_gcs[k].y - p.path_gcs[k - 1].y);
    auto where = [&](double walked) {
      double d = walked;
      if (total > 0) {
        d = std::fmod(d, 2 * total);
        if (d > total) d = 2 * total - d;
      }
      Vec2 pos = p.path_gcs[0];
      for (std::size_t k = 1; k < p.path_gcs.size(); ++k) {
        const double len = std::hypot(p.path_gcs[k].x - p.path_gcs[k - 1].x, p.path_gcs[k].y - p.path_gcs[k - 1].y);
        if (d <= len || k + 1 == p.path_gcs.size()) {
          const double u = len > 0 ? std::min(1.0, d / len) : 0;
          pos = {p.path_gcs[k - 1].x + u * (p.path_gcs[k].x - p.path_gcs[k - 1].x), p.path_gcs[k - 1].y + u * (p.path_gcs[k].y - p.path_gcs[k - 1].y)};
          break;
        }
        d -= len;
      }
      return pos;
    };
    if (fresh) {
      ped_walked_m_[i] = std::max(0.0, t_s - p.start_delay_s) * p.speed_m_s;
    } else if (t_s > p.start_delay_s) {
      const double step = std::min(dt, t_s - p.start_delay_s) * p.speed_m_s;
      const Vec2 next = where(ped_walked_m_[i] + step + 0.3);  // a little ahead of where it would be
      const double reach = 0.5 * p.diameter_m + 0.5;           // its body, the robot's half length and a gap
      const Vec2 now_at = where(ped_walked_m_[i]);
      auto off = [&](const Vec2& q) { return Vec2{q.x + ped_side_m_[i] * ped_nx_[i], q.y + ped_side_m_[i] * ped_ny_[i]}; };
      const Vec2 nx = off(next), na = off(now_at);
      if (!robot_known_ || std::hypot(nx.x - robot_x_, nx.y - robot_y_) > reach) {
        ped_walked_m_[i] += step;
        ped_wait_s_[i] = 0;
        // Back onto its line once it has passed.
        if (std::hypot(na.x - robot_x_, na.y - robot_y_) > reach + 1.0) ped_side_m_[i] *= std::max(0.0, 1.0 - dt);
      } else {
        if (std::hypot(na.x - robot_x_, na.y - robot_y_) < reach - 0.1) ped_walked_m_[i] = std::max(0.0, ped_walked_m_[i] - step);  // backs off
        // Kept waiting by a dog that does not move on: steps aside, away from it, and passes.
        ped_wait_s_[i] += dt;
        if (ped_wait_s_[i] > 1.5 && std::abs(ped_side_m_[i]) < 0.9) {
          const double dx = next.x - now_at.x, dy = next.y - now_at.y, l = std::hypot(dx, dy);
          if (l > 1e-9 && ped_side_m_[i] == 0) {
            ped_nx_[i] = -dy / l;
            ped_ny_[i] = dx / l;
            // The side away from the robot.
            if ((robot_x_ - now_at.x) * ped_nx_[i] + (robot_y_ - now_at.y) * ped_ny_[i] > 0) { ped_nx_[i] = -ped_nx_[i]; ped_ny_[i] = -ped_ny_[i]; }
          }
          ped_side_m_[i] = std::min(0.9, ped_side_m_[i] + 0.5 * dt);
        }
        // Still kept waiting after stepping aside (the dog stands in a passage too narrow for both):
        // gives up and walks back the way it came. Its ping-pong path folds at 2 x total, so the walked
        // distance mirrored in that fold is the same place with the direction reversed.
        if (ped_wait_s_[i] > 8.0 && total > 0) {
          const double d = std::fmod(ped_walked_m_[i], 2 * total);
          ped_walked_m_[i] += 2 * total - 2 * d;
          ped_wait_s_[i] = 0;
        }
      }
    }
    Vec2 pos = where(ped_walked_m_[i]);
    pos = {pos.x + ped_side_m_[i] * ped_nx_[i], pos.y + ped_side_m_[i] * ped_ny_[i]};
    for (int k = 0; k < 2; ++k) {
      Prim& pr = prims_[pedestrian_prims_[i] + k];
      pr.cx = static_cast<float>(pos.x);
      pr.cy = static_cast<float>(pos.y);
      update_bounds(pr);
    }
  }
}

void World::set_robot_pose(const Pose2& pose, const Vec3& lens_v, const Vec3& focus_v) {
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  robot_known_ = true;
  robot_x_ = pose.x_m;
  robot_y_ = pose.y_m;
  Prim& body = prims_[robot_prim_];
  body.cx = static_cast<float>(pose.x_m); body.cy = static_cast<float>(pose.y_m);
  body.cos_yaw = static_cast<float>(c); body.sin_yaw = static_cast<float>(s);
  update_bounds(body);
  // The mast stands behind the camera so that it does not cut through the mirrors' view.
  Prim& mast = prims_[robot_prim_ + 1];
  const double mx = std::min(focus_v.x, lens_v.x) - 0.06;
  mast.cx = static_cast<float>(pose.x_m + c * mx);
  mast.cy = static_cast<float>(pose.y_m + s * mx);
  mast.z1 = static_cast<float>(std::min(focus_v.z, lens_v.z) - 0.02);
  update_bounds(mast);
}

void World::route_coords(double x, double y, double& s_m, double& lateral_m) const {
  double best = 1e30;
  for (const Seg& sg : segs_) {
    const double px = x - sg.ax, py = y - sg.ay;
    const double along = std::clamp(px * sg.ux + py * sg.uy, 0.0, static_cast<double>(sg.len));
    const double qx = px - along * sg.ux, qy = py - along * sg.uy, d2 = qx * qx + qy * qy;
    if (d2 < best) {
      best = d2;
      s_m = sg.s0 + along;
      lateral_m = sg.ux * py - sg.uy * px;
    }
  }
}

Rgb World::ground_albedo(float x, float y, std::uint16_t& object_id) const {
  for (std::size_t i = 0; i < scene_.markings.size(); ++i) {
    const Marking& m = scene_.markings[i];
    const float ax = static_cast<float>(m.a_gcs.x), ay = static_cast<float>(m.a_gcs.y);
    const float dx = static_cast<float>(m.b_gcs.x) - ax, dy = static_cast<float>(m.b_gcs.y) - ay;
    const float len2 = dx * dx + dy * dy;
    const float u = ((x - ax) * dx + (y - ay) * dy) / len2;
    if (u < 0 || u > 1) continue;
    const float qx = x - ax - u * dx, qy = y - ay - u * dy;
    if (qx * qx + qy * qy <= 0.25f * static_cast<float>(m.width_m * m.width_m)) {
      object_id = static_cast<std::uint16_t>(first_marking_obj_ + static_cast<int>(i));
      const float n = 1.0f + 0.04f * hash_signed(hash2(static_cast<int>(x * 50), static_cast<int>(y * 50), 7));
      return {m.color.r * n, m.color.g * n, m.color.b * n};
    }
  }
  // Nearest sidewalk segment gives the local frame (along, lateral) for the slab texture.
  float best = kInf, along = 0, lat = 0;
  for (const Seg& sg : segs_) {
    const float px = x - sg.ax, py = y - sg.ay;
    const float a = std::clamp(px * sg.ux + py * sg.uy, 0.0f, sg.len);
    const float qx = px - a * sg.ux, qy = py - a * sg.uy, d2 = qx * qx + qy * qy;
    if (d2 < best) { best = d2; along = px * sg.ux + py * sg.uy; lat = sg.ux * py - sg.uy * px; }
  }
  const float half_w = static_cast<float>(0.5 * scene_.sidewalk.width_m);
  const float side_lat = lat * static_cast<float>(scene_.sidewalk.curb_side);
  const float fine = hash_signed(hash2(static_cast<int>(std::floor(x * 40)), static_cast<int>(std::floor(y * 40)), 3));
  if (std::abs(lat) <= half_w || (side_lat > half_w && side_lat < half_w + static_cast<float>(scene_.curb.width_m))) {
    // Concrete slabs: per-slab tone, dark seams, fine grain.
    object_id = kObjSidewalk;
    const float slab = static_cast<float>(scene_.sidewalk.slab_m);
    const float us = along / slab, ul = (lat + half_w) / slab;
    const float fs = us - std::floor(us), fl = ul - std::floor(ul);
    const float seam_w = 0.012f / slab;
    float k = 1.0f + 0.07f * hash_signed(hash2(static_cast<int>(std::floor(us)), static_cast<int>(std::floor(ul)), 11)) + 0.06f * fine;
    if (fs < seam_w || fl < seam_w) k *= 0.55f;
    const Rgb c = scene_.sidewalk.color;
    return {c.r * k, c.g * k, c.b * k};
  }
  if (side_lat > half_w) {
    object_id = kObjRoad;
    const float k = 1.0f + 0.12f * fine;
    return {scene_.road_color.r * k, scene_.road_color.g * k, scene_.road_color.b * k};
  }
  object_id = kObjVerge;
  const float coarse = hash_signed(hash2(static_cast<int>(std::floor(x * 4)), static_cast<int>(std::floor(y * 4)), 5));
  const float k = 1.0f + 0.15f * fine + 0.1f * coarse;
  return {scene_.verge_color.r * k, scene_.verge_color.g * k, scene_.verge_color.b * k};
}

Rgb World::sky_radiance(const Vec3f& d) const {
  const float el = std::max(0.0f, d.z);
  const float cos_sun = d.dot(sun_dir_);
  const float sky = static_cast<float>(scene_.light.sky_irradiance) * (1.3f - 0.6f * el);
  Rgb c{0.55f * sky, 0.70f * sky, 1.0f * sky};
  if (cos_sun > 0.99996f) {  // the sun's disc (about 0.5 deg across)
    const float s = 2000.0f * static_cast<float>(scene_.light.sun_irradiance) * sun_factor_;
    c = {c.r + s, c.g + s, c.b + s};
  } else if (cos_sun > 0.99f) {  // glow within 8 deg of the sun
    const float u = (cos_sun - 0.99f) / 0.01f;
    const float g = static_cast<float>(scene_.light.sun_irradiance) * sun_factor_ * 1.5f * u * u;
    c = {c.r + g, c.g + g, c.b + 0.8f * g};
  }
  return c;
}

bool World::footprint_collides(const Pose2& pose, double hl, double hw, double clearance, int& object_id) const {
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  for (int i = 0; i < static_cast<int>(prims_.size()); ++i) {
    if (i == robot_prim_ || i == robot_prim_ + 1) continue;
    const Prim& p = prims_[i];
    const double top = p.kind == PrimKind::sphere ? p.cz + p.r : p.z1;
    const double bottom = p.kind == PrimKind::sphere ? p.cz - p.r : p.z0;
    if (top <= clearance || bottom > 0.27) continue;  // under the chassis or above the body
    // Prim centre in the vehicle frame.
    const double dx = p.cx - pose.x_m, dy = p.cy - pose.y_m;
    const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
    bool hit = false;
    if (p.kind == PrimKind::box) {
      // Separating axis test between two rectangles.
      const double rc = p.cos_yaw * c + p.sin_yaw * s, rs = p.sin_yaw * c - p.cos_yaw * s;  // relative yaw
      const double ax[2][2] = {{1, 0}, {0, 1}};
      const double bx[2][2] = {{rc, rs}, {-rs, rc}};  // the box axes in the vehicle frame
      hit = true;
      auto sep = [&](double nx, double ny) {
        const double ra = hl * std::abs(nx) + hw * std::abs(ny);
        const double rb = p.hx * std::abs(nx * bx[0][0] + ny * bx[0][1]) + p.hy * std::abs(nx * bx[1][0] + ny * bx[1][1]);
        return std::abs(lx * nx + ly * ny) > ra + rb;
      };
      for (int k = 0; k < 2 && hit; ++k) hit = !sep(ax[k][0], ax[k][1]) && !sep(bx[k][0], bx[k][1]);
    } else {
      const double qx = std::clamp(lx, -hl, hl), qy = std::clamp(ly, -hw, hw);
      hit = (lx - qx) * (lx - qx) + (ly - qy) * (ly - qy) <= static_cast<double>(p.r) * p.r;
    }
    if (hit) {
      object_id = p.object_id;
      return true;
    }
  }
  return false;
}

double World::sonar_range_m(double x_m, double y_m, double z_m, double heading_rad, double half_beam_rad, double max_m) const {
  // 7 directions across the cone and 3 up and down; a prim's bounding circle outside the cone or beyond
  // the range is skipped before any ray.
  constexpr int kAcross = 7, kUp = 3;
  const Vec3f o{static_cast<float>(x_m), static_cast<float>(y_m), static_cast<float>(z_m)};
  double best = max_m;
  for (int i = 0; i < static_cast<int>(prims_.size()); ++i) {
    if (i == robot_prim_ || i == robot_prim_ + 1) continue;
    const Prim& p = prims_[i];
    const double top = p.kind == PrimKind::sphere ? p.cz + p.r : p.z1;
    if (top <= 0.02) continue;  // the ground and what is painted or flush on it
    const double dx = p.bx - x_m, dy = p.by - y_m, d = std::hypot(dx, dy);
    if (d - p.br > best) continue;
    if (d > p.br) {
      const double off = std::abs(std::remainder(std::atan2(dy, dx) - heading_rad, 2 * kPi));
      if (off - std::asin(std::min(1.0, p.br / d)) > half_beam_rad) continue;
    }
    for (int a = 0; a < kAcross; ++a) {
      const double az = heading_rad + half_beam_rad * (2.0 * a / (kAcross - 1) - 1.0);
      for (int e = 0; e < kUp; ++e) {
        const double el = half_beam_rad * (e - 1);
        const Vec3f dir{static_cast<float>(std::cos(el) * std::cos(az)), static_cast<float>(std::cos(el) * std::sin(az)), static_cast<float>(std::sin(el))};
        Hit h;
        h.t = static_cast<float>(best);
        if (intersect(p, o, dir, 1e-3f, h, i)) best = std::min(best, static_cast<double>(h.t));
      }
    }
  }
  return best;
}

}  // namespace gd::sim
