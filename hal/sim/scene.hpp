// The simulated world as loaded from a scene file: sidewalk, curb, landmarks, obstacles, clutter, light.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace gd::sim {

struct Rgb {
  float r = 0, g = 0, b = 0;  // linear albedo (0..1) or radiance
};
struct Vec2 {
  double x = 0, y = 0;
};

struct Sidewalk {
  std::vector<Vec2> centerline_gcs;  // polyline of straight segments, metres
  double width_m = 2.0;
  int curb_side = +1;                // +1: curb on the left of the walking direction, -1: on the right
  double slab_m = 0.5;               // concrete slab size (seams every slab_m)
  Rgb color{0.55f, 0.53f, 0.50f};
};

struct Curb {
  double height_m = 0.14;
  double width_m = 0.15;
  Rgb color{0.60f, 0.08f, 0.07f};        // red as in the thesis
  std::vector<std::pair<double, double>> gaps_s_m;  // [start, end] arc-length intervals without curb
};

struct Hydrant {
  Vec2 pos_gcs;
  double height_m = 0.7;
  double body_diameter_m = 0.25;
  Rgb color{0.70f, 0.06f, 0.05f};
};

struct LightPole {
  Vec2 pos_gcs;
  double diameter_m = 0.2;
  double height_m = 5.0;
  Rgb color{0.35f, 0.36f, 0.38f};
};

struct SewerCover {
  Vec2 pos_gcs;
  double diameter_m = 0.6;
  double handle_height_m = 0.05;
  double yaw_rad = 0.0;
  Rgb color{0.18f, 0.18f, 0.19f};
};

struct Box {
  Vec2 pos_gcs;
  double length_m = 0.5, width_m = 0.4, height_m = 0.5;
  double yaw_rad = 0.0;
  Rgb color{0.1f, 0.25f, 0.6f};
};

struct Bin {
  Vec2 pos_gcs;
  double diameter_m = 0.5, height_m = 0.9;
  Rgb color{0.1f, 0.4f, 0.15f};
};

struct Pedestrian {
  std::vector<Vec2> path_gcs;  // walked back and forth (ping-pong)
  double speed_m_s = 1.2;
  double start_delay_s = 0.0;
  double diameter_m = 0.45, height_m = 1.7;
  Rgb color{0.55f, 0.45f, 0.1f};
};

struct Tree {
  Vec2 pos_gcs;
  double trunk_diameter_m = 0.25, trunk_height_m = 2.5, crown_radius_m = 1.2;
};

struct Wall {
  Vec2 a_gcs, b_gcs;
  double height_m = 6.0, thickness_m = 0.3;
  Rgb color{0.62f, 0.58f, 0.52f};
};

struct Marking {  // paint flat on the ground: road lines, the calibration line of thesis Fig 6.10
  Vec2 a_gcs, b_gcs;
  double width_m = 0.1;
  Rgb color{0.85f, 0.85f, 0.80f};
};

struct Marker {  // calibration target: a small sphere at a surveyed position, optionally a glowing LED
  double x_m = 0, y_m = 0, z_m = 0;
  double radius_m = 0.04;
  Rgb color{0.1f, 0.8f, 0.2f};
  double emission = 0.0;  // > 0: self-luminous, radiance = color * emission whatever the light
};

struct Cloud {  // dims the direct sun by sun_factor, ramping in and out over ramp_s
  double start_s = 0, ramp_s = 2, hold_s = 3;
  double sun_factor = 0.4;
};

struct Light {
  double sun_azimuth_deg = 200.0;   // GCS, CCW from +x
  double sun_elevation_deg = 45.0;
  double sun_irradiance = 1.0;      // relative units; exposure 1 ms maps irradiance 1 on albedo 1 to ~kDnPerUnit
  double sky_irradiance = 0.35;
  std::vector<Cloud> clouds;
};

struct Odometry {  // UMBmark-style systematic errors plus random slip
  double wheel_diameter_ratio = 1.0;   // E_d = D_right / D_left (true)
  double wheelbase_ratio = 1.0;        // E_b = b_true / b_nominal
  double slip_sigma_per_sqrt_m = 0.0;  // std dev of each wheel's distance error after 1 m, metres
  double mean_diameter_ratio = 1.0;    // the wheels' true mean diameter over the nominal (not UMBmark's: a scale)
};

struct Pose2 {
  double x_m = 0, y_m = 0, heading_rad = 0;
};

struct Scene {
  std::string name;
  std::string source_path;
  Sidewalk sidewalk;
  Curb curb;
  Rgb road_color{0.16f, 0.16f, 0.17f};
  Rgb verge_color{0.30f, 0.36f, 0.18f};   // ground beyond the sidewalk on the non-road side
  std::vector<Hydrant> hydrants;
  std::vector<LightPole> poles;
  std::vector<SewerCover> sewers;
  std::vector<Box> boxes;
  std::vector<Bin> bins;
  std::vector<Pedestrian> pedestrians;
  std::vector<Tree> trees;
  std::vector<Wall> walls;
  std::vector<Marking> markings;
  std::vector<Marker> markers;
  Light light;
  Odometry odometry;
  Pose2 start_pose;
  std::uint64_t seed = 1;
};

constexpr int kSceneVersion = 1;

// Loads and validates a scene file. Throws SceneError("<file>:<line>: <reason>") on any problem.
Scene load_scene(const std::string& path);
// Finds a shipped scene by name ("default", "calibration", "stress") or accepts a path.
std::string resolve_scene_path(const std::string& name_or_path);

struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace gd::sim
