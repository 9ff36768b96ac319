// Omni-image renderer: per-pixel reflected rays precomputed once, traced into the world every frame.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "omni_optics.hpp"
#include "world.hpp"

namespace gd::sim {

// Sensor model: DN = response(radiance * kDnPerUnitMs * exposure_ms) + noise.
struct SensorModel {
  float dn_per_unit_ms = 24.0f;  // radiance 1 (albedo 1 under irradiance 1) for 1 ms gives 24 DN
  float knee_dn = 200.0f;        // linear below the knee, soft shoulder up to 255 above it
  float read_noise_dn = 0.8f;
  float shot_noise_dn2_per_dn = 0.06f;
};

struct GroundTruth {
  int width_px = 0, height_px = 0;
  std::vector<std::uint8_t> mirror;    // MirrorId per pixel
  std::vector<std::uint16_t> object;   // World::objects() index, 0xFFFF outside the mirrors
  std::vector<Vec3f> point_gcs;        // 3D point the pixel's ray hit (GCS, m); sky: the unit direction
  void resize(int w, int h);
};

struct Roi {
  int col0 = 0, row0 = 0, col1 = 1 << 30, row1 = 1 << 30;  // half-open pixel rectangle
};

class Renderer {
 public:
  static constexpr int kTile = 16;
  static constexpr int kMaxTileCandidates = 48;

  Renderer(const OmniOptics& optics, std::uint64_t seed, SensorModel sensor = {});
  int width_px() const { return w_; }
  int height_px() const { return h_; }
  const OmniOptics& optics() const { return optics_; }

  // Renders the world seen from the vehicle's true pose into packed RGB24 (w*h*3 bytes). Pixels
  // outside `roi` are left untouched. Allocation-free.
  void render(World& world, const Pose2& pose_gcs, float exposure_ms, std::uint32_t frame_index,
              std::span<std::uint8_t> rgb, GroundTruth* gt = nullptr, Roi roi = {});

  std::size_t active_pixels() const { return rays_.size(); }
  // Cone culling on (default) or off: off traces every ray against every primitive (the naive reference).
  void set_culling(bool on) { culling_ = on; }

 private:
  struct TileRay {
    float ox, oy, oz, dx, dy, dz;  // vehicle frame
    std::uint32_t pixel;
    std::uint8_t mirror;
  };
  struct Cone {
    float ax, ay, az;  // axis, vehicle frame
    float cos_half, sin_half;
    bool used = false;
  };
  struct Tile {
    std::uint32_t first = 0, count = 0;  // into rays_
    int col0 = 0, row0 = 0;
    Cone cone[2];                        // Mirror A, Mirror B
  };

  const OmniOptics& optics_;
  int w_ = 0, h_ = 0, tiles_x_ = 0, tiles_y_ = 0;
  std::uint64_t seed_;
  bool culling_ = true;
  SensorModel sensor_;
  std::vector<TileRay> rays_;
  std::vector<Tile> tiles_;
  Vec3f focus_v_[2];
  std::vector<float> gauss_;       // 4096 standard normal samples
  std::vector<float> sigma_by_dn_; // noise sigma for each output level
  // Per-frame scratch, sized once.
  std::vector<std::uint16_t> cand_;
  std::vector<std::uint8_t> cand_n_;
  struct PrimView { float vx, vy, vz, cos_b, sin_b; bool inside; };
  std::vector<PrimView> pview_[2];
};

}  // namespace gd::sim
