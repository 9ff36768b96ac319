// Tests: a box square to the dog, whose near face is ahead_m ahead of its pose, its centre left_m to the
// left of the dog's line (0: on it).
#pragma once
#include <cmath>

#include "scene.hpp"

namespace gd::test {

inline sim::Box box_ahead(const sim::Pose2& pose, double ahead_m, double length_m, double width_m, double height_m, sim::Rgb colour,
                          double left_m = 0) {
  sim::Box b;
  b.length_m = length_m;
  b.width_m = width_m;
  b.height_m = height_m;
  b.color = colour;
  b.yaw_rad = pose.heading_rad;
  const double cx = ahead_m + 0.5 * length_m;
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  b.pos_gcs = {pose.x_m + c * cx - s * left_m, pose.y_m + s * cx + c * left_m};
  return b;
}

}  // namespace gd::test
