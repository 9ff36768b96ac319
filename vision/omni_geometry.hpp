// 3D geometry of the two-mirror camera from calibrated (elevation, azimuth) pairs: stereo range (thesis
// eqs 2.1-2.6), ground points (eq 6.1), vertical lines from two planes (eqs 5.9-5.16), frame transforms
// (eqs 3.5, 3.6). The derivations, with the thesis's typos corrected, are in docs/geometry.md.
#pragma once
#include <Eigen/Core>
#include <span>

namespace gd::vision {

// Where the camera sits on the dog. From the dog's configuration, not from the images.
struct MountConfig {
  double height_m = 0.90;       // Mirror A's focus above the ground (thesis H)
  double forward_m = -0.05;     // Mirror A's focus ahead of the vehicle centre (thesis S_y)
  double slant_rad = 0.6108652382;  // optical axis slanted up (thesis gamma), 35 deg
  double baseline_m = 0.20;     // F_a to F_b along the axis, from the mirror design (Table 2.1: 2c_A - 2c_B)
};

// Mirror frame (thesis CCS_local): origin F_a, z along the axis toward the lens, x to the vehicle's right.
// Elevation alpha above the plane normal to the axis (positive toward the lens), azimuth theta from +x
// toward +y, the same angle as atan2(row - cy, col - cx) in the image.
Eigen::Vector3d direction_m(double alpha_rad, double theta_rad);
// Vehicle frame (VCS): x forward, y left, z up, origin on the ground under the vehicle centre.
Eigen::Vector3d mirror_to_vehicle(const MountConfig& mount, const Eigen::Vector3d& p_m);
Eigen::Vector3d mirror_dir_to_vehicle(const MountConfig& mount, const Eigen::Vector3d& d_m);
Eigen::Vector3d vehicle_to_mirror(const MountConfig& mount, const Eigen::Vector3d& p_v);
// F_b in the mirror frame.
inline Eigen::Vector3d focus_b_m(const MountConfig& mount) { return {0, 0, mount.baseline_m}; }

// Point seen by both mirrors along the same azimuth: d = b cos(alpha_b) / sin(alpha_a - alpha_b) from F_a.
// False when the rays do not converge in front of the camera (alpha_a <= alpha_b).
bool stereo_point_m(const MountConfig& mount, double alpha_a_rad, double alpha_b_rad, double theta_rad, Eigen::Vector3d& p_m);

// Ground point (z_V = 0) on the ray from a mirror's focus. False if the ray does not go down.
bool ground_point_v(const MountConfig& mount, bool mirror_b, double alpha_rad, double theta_rad, Eigen::Vector2d& xy_v);

// A vertical line from its images in both mirrors: each mirror's directions to points of the line span a
// vertical plane through that mirror's focus; the line is where the two planes meet. Needs >= 2 directions
// per mirror. False when the planes are (nearly) parallel: a line straight ahead, in the baseline's plane.
bool vertical_line_v(const MountConfig& mount, std::span<const Eigen::Vector3d> dirs_a_m, std::span<const Eigen::Vector3d> dirs_b_m,
                     Eigen::Vector2d& xy_v);

// GCS <-> VCS for a vehicle at (x, y, heading) (thesis eq 3.5).
Eigen::Vector2d vehicle_to_global(const Eigen::Vector3d& pose_gcs, const Eigen::Vector2d& p_v);
Eigen::Vector2d global_to_vehicle(const Eigen::Vector3d& pose_gcs, const Eigen::Vector2d& p_g);

}  // namespace gd::vision
