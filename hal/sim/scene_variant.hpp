// Seeded variations of a scene's world for evaluation runs: the light and clouds, pedestrians (one
// crossing the sidewalk), a box on the path, the odometry's systematic errors (0.5 % wheel diameters,
// 1 % wheelbase, random signs, plus slip) and the landmarks moved along the route. Deterministic per variant.
#pragma once
#include <cstdint>

#include "scene.hpp"

namespace gd::sim {

void vary_scene(Scene& s, std::uint64_t variant);
// Removes what moves or was put in the way after teaching (pedestrians, boxes).
void remove_dynamic(Scene& s);
// Multiplies the systematic odometry errors and the slip (a stress test of the same world).
void scale_odometry_errors(Scene& s, double factor);

// Arc length and signed lateral offset (left +) of a point along the sidewalk's centre line, and back.
void to_route(const Scene& s, const Vec2& p, double& s_m, double& lateral_m);
Vec2 from_route(const Scene& s, double s_m, double lateral_m);
double route_length(const Scene& s);

}  // namespace gd::sim
