// Odometry calibration (thesis §4.2.2, Alg 4.1): the heading from the curb line (eq 4.1) and then the
// position from a landmark whose map position is known (eq 4.2). Both equations are derived here in our
// frames (vehicle x forward, y left; GCS counter-clockwise); docs/mission.md shows the thesis's typos.
#pragma once
#include "path_map.hpp"

namespace gd::mission {

struct Vec2 {
  double x = 0, y = 0;
};

// The curb's direction in the GCS is fixed: taught heading + taught curb angle = true heading + measured
// curb angle. Returns the true heading (eq 4.1: P_th' = P_th - (theta' - theta)), wrapped to (-pi, pi].
double heading_from_curb(double taught_heading_rad, double taught_curb_angle_rad, double measured_curb_angle_rad);

// A landmark at map position c_gcs, measured at l_v in the vehicle frame, with the vehicle's true
// heading h: the vehicle is at c - R(h) l (eq 4.2).
Vec2 position_from_landmark(const Vec2& c_gcs, const Vec2& l_v, double heading_rad);

// Wraps an angle to (-pi, pi].
double wrap_angle(double a_rad);

}  // namespace gd::mission
