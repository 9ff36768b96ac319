// Landmark detectors: light poles (thesis Alg 5.2, 5.3) and hydrants (Alg 5.4, 5.5), each in the pair of
// environment windows of its task, on the lent buffers, returning a position in the vehicle frame.
#pragma once
#include <Eigen/Core>

#include "color_kernels.hpp"
#include "env_window.hpp"
#include "image_view.hpp"
#include "perception_types.hpp"
#include "ray_table.hpp"

namespace gd::vision {

struct PoleParams {
  double diameter_m = 0.20;          // learned (or from the map)
  double diameter_tol_m = 0.03;      // |measured - learned| allowed by the diameter check
  double range_min_m = 0.6, range_max_m = 4.0;  // from the focus: what the window's uncertainty allows
  int canny_low = 40, canny_high = 100;
  int min_votes = 25;                // per boundary line
  double bin_deg = 0.05;
  // A boundary's outer partner (a sunlit rim's or a shading edge's silhouette) is looked for this far
  // outward: 1 deg missed the silhouette 1.25 deg out in Mirror B of a pole 1.6 m away in low sun, and
  // the pole was put 0.21 m too far with a diameter the check passed (default variant 1015).
  double rim_reach_deg = 1.5;
};
struct PoleResult {
  DetectionStatus status;
  Eigen::Vector2d center_v{0, 0};    // pole axis, vehicle frame
  double diameter_m = 0;             // measured from the four tangent planes
  double bearing_a_rad[2] = {0, 0}, bearing_b_rad[2] = {0, 0};  // boundary lines from F_a and F_b
  int votes = 0;
};

// Alg 5.2 + 5.3: Canny edges in each window; the two strongest vertical boundary lines per mirror, from
// the bearing votes; the four tangent planes give the centre (least squares with the learned radius) and
// a free-radius fit that is the diameter check.
PoleResult detect_pole(const RgbView& img, const VehicleRayTable& rays, const EnvWindow& win, const PoleParams& p, PerceptionBuffers& buf);

struct HydrantParams {
  HueSatRange color{340, 25, 0.55f, 1.0f, false};  // learned
  float s0 = 0.45f, s1 = 0.90f;        // dynamic S_min range [S0, S1]
  int s_steps = 6;                     // S_min values tried from the learned one up to S1, then down to S0
  // Contour (Alg 5.4): omega is the principal axis's angle from the image's radial direction at the blob
  // (the omni-image turns a vertical object with its azimuth), eta the eigenvalue ratio. Learned ranges.
  double omega_min_deg = -25, omega_max_deg = 25, eta_min = 1.2, eta_max = 12;
  int min_area_a = 150, min_area_b = 20;
  double radius_m = 0.125;             // body radius: the axis is this far behind the nearest base point
  double height_min_m = 0.0, height_max_m = 10.0;  // learned: the blob's top above the ground
  double max_bearing_disagreement_rad = 0.1;  // Mirror B's blob bearing vs the bearing of the axis from F_b
};
struct HydrantResult {
  DetectionStatus status;
  Eigen::Vector2d center_v{0, 0};
  Eigen::Vector2d planes_center_v{0, 0};  // thesis Alg 5.5's two-plane axis (a cross-check)
  bool planes_ok = false;
  float s_min_used = 0;
  double omega_deg = 0, eta = 0;          // Mirror A's contour
  double height_m = 0;                    // top of the blob over the axis
  int area_a = 0, area_b = 0;
};

HydrantResult detect_hydrant(const RgbView& img, const VehicleRayTable& rays, const EnvWindow& win, const HydrantParams& p,
                             PerceptionBuffers& buf);

// The contour parameters of a labelled component (Alg 5.4, eq 5.21), omega from the radial direction
// through (center_col, center_row) of the image.
void contour_parameters(const ComponentStats& s, int win_col0, int win_row0, double center_col, double center_row, double& omega_deg,
                        double& eta);

}  // namespace gd::vision
