// Omni-image renderer: cone-culled tiles of precomputed mirror rays, hard sun shadows, exposure and noise.
#include "renderer.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "noise.hpp"

namespace gd::sim {

void GroundTruth::resize(int w, int h) {
  width_px = w;
  height_px = h;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  mirror.assign(n, 0);
  object.assign(n, 0xFFFF);
  point_gcs.assign(n, Vec3f{});
}

Renderer::Renderer(const OmniOptics& optics, std::uint64_t seed, SensorModel sensor)
    : optics_(optics), seed_(seed), sensor_(sensor) {
  w_ = optics.spec().width_px;
  h_ = optics.spec().height_px;
  tiles_x_ = (w_ + kTile - 1) / kTile;
  tiles_y_ = (h_ + kTile - 1) / kTile;
  tiles_.resize(static_cast<std::size_t>(tiles_x_) * tiles_y_);
  for (int m = 0; m < 2; ++m) {
    const Vec3 f = optics.m_to_v(optics.focus(m == 0 ? MirrorId::a : MirrorId::b));
    focus_v_[m] = {static_cast<float>(f.x), static_cast<float>(f.y), static_cast<float>(f.z)};
  }
  for (int ty = 0; ty < tiles_y_; ++ty) {
    for (int tx = 0; tx < tiles_x_; ++tx) {
      Tile& t = tiles_[static_cast<std::size_t>(ty) * tiles_x_ + tx];
      t.first = static_cast<std::uint32_t>(rays_.size());
      t.col0 = tx * kTile;
      t.row0 = ty * kTile;
      Vec3 sum[2] = {};
      for (int r = t.row0; r < std::min(h_, t.row0 + kTile); ++r) {
        for (int c = t.col0; c < std::min(w_, t.col0 + kTile); ++c) {
          const PixelRay pr = optics.trace_pixel(c, r);
          if (pr.mirror == MirrorId::none) continue;
          const Vec3 o = optics.m_to_v(pr.origin_m), d = optics.rot_v_m(pr.dir);
          rays_.push_back({static_cast<float>(o.x), static_cast<float>(o.y), static_cast<float>(o.z), static_cast<float>(d.x),
                           static_cast<float>(d.y), static_cast<float>(d.z), static_cast<std::uint32_t>(r * w_ + c),
                           static_cast<std::uint8_t>(pr.mirror)});
          if (pr.mirror == MirrorId::a || pr.mirror == MirrorId::b) sum[pr.mirror == MirrorId::a ? 0 : 1] = sum[pr.mirror == MirrorId::a ? 0 : 1] + d;
        }
      }
      t.count = static_cast<std::uint32_t>(rays_.size()) - t.first;
      // Bounding cone of each mirror's rays: they all pass (within 0.1 mm) through that mirror's focus.
      for (int m = 0; m < 2; ++m) {
        if (sum[m].norm() == 0) continue;
        const Vec3 axis = sum[m].normalized();
        double min_cos = 1.0;
        for (std::uint32_t k = t.first; k < t.first + t.count; ++k) {
          const TileRay& ray = rays_[k];
          if (ray.mirror != (m == 0 ? 1 : 2)) continue;
          min_cos = std::min(min_cos, axis.dot(Vec3{ray.dx, ray.dy, ray.dz}));
        }
        const double half = std::acos(std::clamp(min_cos, -1.0, 1.0)) + 1e-3;  // margin for the apex offset
        t.cone[m] = {static_cast<float>(axis.x), static_cast<float>(axis.y), static_cast<float>(axis.z),
                     static_cast<float>(std::cos(half)), static_cast<float>(std::sin(half)), true};
      }
    }
  }
  gauss_.resize(4096);
  std::uint64_t s = seed ^ 0xC0FFEEULL;
  for (std::size_t i = 0; i < gauss_.size(); i += 2) {  // Box-Muller
    const double u1 = (static_cast<double>(splitmix64(s) >> 11) + 1.0) / 9007199254740993.0;
    const double u2 = static_cast<double>(splitmix64(s) >> 11) / 9007199254740992.0;
    const double r = std::sqrt(-2 * std::log(u1));
    gauss_[i] = static_cast<float>(r * std::cos(2 * 3.14159265358979 * u2));
    gauss_[i + 1] = static_cast<float>(r * std::sin(2 * 3.14159265358979 * u2));
  }
  sigma_by_dn_.resize(257);
  for (int v = 0; v <= 256; ++v)
    sigma_by_dn_[v] = std::sqrt(sensor_.read_noise_dn * sensor_.read_noise_dn + sensor_.shot_noise_dn2_per_dn * static_cast<float>(v));
  cand_.resize(tiles_.size() * kMaxTileCandidates);
  cand_n_.resize(tiles_.size());
  pview_[0].resize(1024);
  pview_[1].resize(1024);
}

void Renderer::render(World& world, const Pose2& pose, float exposure_ms, std::uint32_t frame_index,
                      std::span<std::uint8_t> rgb, GroundTruth* gt, Roi roi) {
  assert(rgb.size() >= static_cast<std::size_t>(w_) * h_ * 3);
  assert(world.prims().size() <= pview_[0].size());
  world.set_robot_pose(pose, optics_.m_to_v(optics_.lens_m()), optics_.m_to_v(optics_.focus(MirrorId::a)));
  if (gt && (gt->width_px != w_ || gt->height_px != h_)) gt->resize(w_, h_);  // first use only

  const float c = static_cast<float>(std::cos(pose.heading_rad)), s = static_cast<float>(std::sin(pose.heading_rad));
  const float px = static_cast<float>(pose.x_m), py = static_cast<float>(pose.y_m);
  auto rot = [&](float x, float y, float z) { return Vec3f{c * x - s * y, s * x + c * y, z}; };

  const auto& prims = world.prims();
  const int np = static_cast<int>(prims.size());
  // Per mirror: each prim's bounding sphere as seen from that mirror's focus.
  for (int m = 0; m < 2; ++m) {
    const Vec3f f = rot(focus_v_[m].x, focus_v_[m].y, focus_v_[m].z) + Vec3f{px, py, 0};
    for (int i = 0; i < np; ++i) {
      const Prim& p = prims[i];
      const Vec3f v{p.bx - f.x, p.by - f.y, p.bz - f.z};
      const float dist = v.norm();
      PrimView& pv = pview_[m][i];
      pv.inside = dist <= p.br * 1.05f + 0.01f;
      if (pv.inside) continue;
      const float sb = p.br / dist;
      pv.vx = v.x / dist; pv.vy = v.y / dist; pv.vz = v.z / dist;
      pv.sin_b = sb;
      pv.cos_b = std::sqrt(1 - sb * sb);
    }
  }

  const Vec3f sun = world.sun_dir();
  const float sun_e = static_cast<float>(world.scene().light.sun_irradiance) * world.sun_factor();
  const float sky_e = static_cast<float>(world.scene().light.sky_irradiance);
  const float gain = sensor_.dn_per_unit_ms * exposure_ms;
  const float knee = sensor_.knee_dn, span_sh = 255.0f - knee;
  const std::uint32_t frame_salt = hash_u32(static_cast<std::uint32_t>(seed_) ^ (frame_index * 0x9E3779B9U));

  const int tx0 = std::max(0, roi.col0 / kTile), ty0 = std::max(0, roi.row0 / kTile);
  const int tx1 = std::min(tiles_x_, (std::min(roi.col1, w_) + kTile - 1) / kTile);
  const int ty1 = std::min(tiles_y_, (std::min(roi.row1, h_) + kTile - 1) / kTile);
  for (int ty = ty0; ty < ty1; ++ty) {
    for (int tx = tx0; tx < tx1; ++tx) {
      const std::size_t ti = static_cast<std::size_t>(ty) * tiles_x_ + tx;
      const Tile& tile = tiles_[ti];
      if (tile.count == 0) continue;
      // Cull: prims whose bounding sphere meets this tile's ray cones.
      std::uint16_t* cand = &cand_[ti * kMaxTileCandidates];
      int nc = 0;
      bool overflow = !culling_;
      Vec3f axis_w[2];
      for (int m = 0; m < 2; ++m) axis_w[m] = rot(tile.cone[m].ax, tile.cone[m].ay, tile.cone[m].az);
      for (int i = 0; i < np && !overflow; ++i) {
        bool keep = false;
        for (int m = 0; m < 2 && !keep; ++m) {
          const Cone& cn = tile.cone[m];
          if (!cn.used) continue;
          const PrimView& pv = pview_[m][i];
          if (pv.inside) { keep = true; break; }
          const Vec3f& ax = axis_w[m];
          const float cos_a = pv.vx * ax.x + pv.vy * ax.y + pv.vz * ax.z;
          keep = cos_a >= cn.cos_half * pv.cos_b - cn.sin_half * pv.sin_b;
        }
        if (keep) {
          if (nc == kMaxTileCandidates) overflow = true;
          else cand[nc++] = static_cast<std::uint16_t>(i);
        }
      }
      for (std::uint32_t k = tile.first; k < tile.first + tile.count; ++k) {
        const TileRay& ray = rays_[k];
        const int col = static_cast<int>(ray.pixel % static_cast<std::uint32_t>(w_)), row = static_cast<int>(ray.pixel / static_cast<std::uint32_t>(w_));
        if (col < roi.col0 || col >= roi.col1 || row < roi.row0 || row >= roi.row1) continue;
        Rgb radiance{};
        std::uint16_t obj = 0;
        Vec3f point{};
        if (ray.mirror == static_cast<std::uint8_t>(MirrorId::body)) {
          radiance = {0.03f * sky_e, 0.03f * sky_e, 0.035f * sky_e};
          obj = 0xFFFE;
        } else {
          const Vec3f o = rot(ray.ox, ray.oy, ray.oz) + Vec3f{px, py, 0};
          const Vec3f d = rot(ray.dx, ray.dy, ray.dz);
          Hit hit;
          const float t_ground = d.z < 0 ? -o.z / d.z : 1e30f;
          hit.t = t_ground;
          if (overflow) {
            for (int i = 0; i < np; ++i) intersect(prims[i], o, d, 1e-4f, hit, i);
          } else {
            for (int j = 0; j < nc; ++j) intersect(prims[cand[j]], o, d, 1e-4f, hit, cand[j]);
          }
          Rgb albedo{};
          Vec3f n{0, 0, 1};
          if (hit.prim >= 0) {
            const Prim& p = prims[hit.prim];
            albedo = p.albedo;
            n = hit.n;
            obj = p.object_id;
            point = o + d * hit.t;
          } else if (t_ground < 1e29f) {
            point = o + d * t_ground;
            point.z = 0;
            albedo = world.ground_albedo(point.x, point.y, obj);
          } else {
            radiance = world.sky_radiance(d);
            obj = kObjSky;
            point = d;
          }
          if (hit.prim >= 0 && prims[hit.prim].emission > 0) {
            const float em = prims[hit.prim].emission;
            radiance = {albedo.r * em, albedo.g * em, albedo.b * em};
          } else if (obj != kObjSky || hit.prim >= 0) {
            const float ns = n.dot(sun);
            float e = sky_e * (0.5f + 0.5f * n.z);
            if (ns > 0 && sun_e > 0 && !world.in_shadow(point + n * 2e-3f)) e += sun_e * ns;
            radiance = {albedo.r * e, albedo.g * e, albedo.b * e};
          }
        }
        // Sensor: linear response up to the knee, soft shoulder to saturation, shot and read noise.
        const std::uint32_t h = hash_u32(ray.pixel ^ frame_salt);
        const float lin[3] = {radiance.r * gain, radiance.g * gain, radiance.b * gain};
        std::uint8_t* out = &rgb[static_cast<std::size_t>(ray.pixel) * 3];
        for (int ch = 0; ch < 3; ++ch) {
          // Noise is added to the collected charge before the shoulder, so a saturated pixel reads full scale.
          const float g = gauss_[(h >> (ch * 10)) & 4095u];
          float v = lin[ch] + g * sigma_by_dn_[static_cast<int>(std::min(lin[ch], 255.0f))];
          if (v > knee) v = 255.0f - span_sh * std::exp(-(v - knee) / span_sh);
          out[ch] = static_cast<std::uint8_t>(std::clamp(v + 0.5f, 0.0f, 255.0f));
        }
        if (gt) {
          gt->mirror[ray.pixel] = ray.mirror;
          gt->object[ray.pixel] = obj;
          gt->point_gcs[ray.pixel] = point;
        }
      }
    }
  }
}

}  // namespace gd::sim
