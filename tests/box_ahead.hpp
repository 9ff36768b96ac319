// Tests: a box square to the dog, centred on its line, whose near face is ahead_m ahead of its pose.
#pragma once
#include <cmath>

#include "scene.hpp"

namespace gd::test {

inline sim::Box box_ahead(const sim::Pose2& pose, double ahead_m, double length_m, double width_m, double height_m, sim::Rgb colour) {
  sim::Box b;
  b.length_m = length_m;
  b.width_m = width_m;
  b.height_m = height_m;
  b.color = colour;
  b.yaw_rad = pose.heading_rad;
  const double cx = ahead_m + 0.5 * length_m;
  b.pos_gcs = {pose.x_m + std::cos(pose.heading_rad) * cx, pose.y_m + std::sin(pose.heading_rad) * cx};
  return b;
}

}  // namespace gd::test
