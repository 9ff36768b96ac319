// The simulated world built from a Scene: ray-traceable primitives, ground shading, sunlight and shadows.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "scene.hpp"
#include "vec3.hpp"

namespace gd::sim {

enum class ObjectClass : std::uint8_t {
  sky, sidewalk, road, verge, curb, hydrant, light_pole, sewer_cover, box, bin, pedestrian, tree, wall,
  marking, marker, robot, camera_body,
};
const char* to_string(ObjectClass c);

struct ObjectInfo {
  ObjectClass cls = ObjectClass::sky;
  int index = -1;  // index in the scene's list of that class
};

enum class PrimKind : std::uint8_t { cylinder, box, sphere };

// A vertical cylinder, an upright box rotated about z, or a sphere; GCS metres.
struct Prim {
  PrimKind kind = PrimKind::cylinder;
  std::uint16_t object_id = 0;
  Rgb albedo;
  float emission = 0;            // > 0: self-luminous (radiance = albedo * emission)
  float cx = 0, cy = 0, cz = 0;  // centre (sphere: centre; cylinder/box: axis at (cx, cy))
  float r = 0;                   // cylinder/sphere radius
  float z0 = 0, z1 = 0;          // cylinder/box vertical extent
  float hx = 0, hy = 0;          // box half extents along its own axes
  float cos_yaw = 1, sin_yaw = 0;
  // Bounding sphere for culling.
  float bx = 0, by = 0, bz = 0, br = 0;
};

struct Hit {
  float t = 1e30f;
  Vec3f n;             // unit outward normal
  int prim = -1;
};

// Ray-primitive intersection: nearest t in (t_min, hit.t); updates hit and returns true if closer.
bool intersect(const Prim& p, const Vec3f& o, const Vec3f& d, float t_min, Hit& hit, int index);
void update_bounds(Prim& p);

constexpr int kObjSky = 0, kObjSidewalk = 1, kObjRoad = 2, kObjVerge = 3;

class World {
 public:
  explicit World(const Scene& scene);

  const Scene& scene() const { return scene_; }
  const std::vector<Prim>& prims() const { return prims_; }
  const std::vector<ObjectInfo>& objects() const { return objects_; }
  int static_prim_count() const { return n_static_; }

  // Moves pedestrians to time t_s and the robot's body to its true pose (allocation-free).
  void set_time(double t_s);
  void set_robot_pose(const Pose2& pose_gcs, const Vec3& camera_lens_v, const Vec3& camera_focus_v);
  double time_s() const { return t_s_; }

  // Ground albedo at a ground point and the object id it belongs to (sidewalk, road, verge, marking).
  Rgb ground_albedo(float x, float y, std::uint16_t& object_id) const;
  // Direct-sun factor in [0,1] (clouds) at the current time.
  float sun_factor() const { return sun_factor_; }
  const Vec3f& sun_dir() const { return sun_dir_; }  // unit vector toward the sun
  // True if a shadow ray from p (already offset along the normal) toward the sun is blocked.
  bool in_shadow(const Vec3f& p) const;
  Rgb sky_radiance(const Vec3f& d) const;

  // Route helpers for tests and drawing: arc length of the sidewalk and nearest-centreline queries.
  double route_length_m() const { return seg_s_.back(); }
  // Signed lateral offset (positive to the left of the walking direction) and arc length of a point.
  void route_coords(double x, double y, double& s_m, double& lateral_m) const;
  // Robot-body collision test: true if the rotated rectangle (vehicle footprint) touches any
  // obstacle taller than the ground clearance. Writes the object id hit.
  bool footprint_collides(const Pose2& pose, double half_len_m, double half_wid_m, double clearance_m,
                          int& object_id) const;
  int robot_object_id() const { return robot_obj_; }
  // A sonar transducer at (x, y, z) pointing along heading_rad (GCS): the range to the nearest surface
  // in its cone (rays over the half beam, across and up and down), max_m if none. The ground, painted
  // markings and the robot's own body do not echo; every other surface echoes (no specular misses).
  double sonar_range_m(double x_m, double y_m, double z_m, double heading_rad, double half_beam_rad, double max_m) const;
  ObjectInfo object_info(int id) const { return id >= 0 && id < static_cast<int>(objects_.size()) ? objects_[static_cast<std::size_t>(id)] : ObjectInfo{}; }

 private:
  int add_object(ObjectClass c, int index);
  void add_prim(Prim p);
  void build_shadow_grid();

  Scene scene_;
  std::vector<Prim> prims_;
  std::vector<ObjectInfo> objects_;
  int n_static_ = 0;
  std::vector<int> pedestrian_prims_;  // first prim of each pedestrian (body, head)
  int robot_prim_ = -1, robot_obj_ = -1;
  int first_marking_obj_ = 0;
  double t_s_ = 0;
  // Pedestrians: how far each has walked (they wait for the robot), at ped_time_s_; the robot's last pose.
  std::vector<double> ped_walked_m_, ped_side_m_, ped_nx_, ped_ny_, ped_wait_s_;  // and a sidestep, its direction, the wait
  double ped_time_s_ = 0;
  bool robot_known_ = false;
  double robot_x_ = 0, robot_y_ = 0;
  float sun_factor_ = 1;
  Vec3f sun_dir_;
  // Sidewalk geometry.
  std::vector<double> seg_s_;  // cumulative arc length at each vertex
  struct Seg { float ax, ay, ux, uy, len, s0; };
  std::vector<Seg> segs_;
  // Shadow grid over the ground: cells list the static prims whose shadow may cover them (CSR).
  float grid_x0_ = 0, grid_y0_ = 0, grid_cell_ = 0.5f;
  int grid_nx_ = 0, grid_ny_ = 0;
  std::vector<std::uint32_t> grid_start_;
  std::vector<std::uint16_t> grid_items_;
  std::vector<std::uint16_t> dynamic_prims_;
};

}  // namespace gd::sim
