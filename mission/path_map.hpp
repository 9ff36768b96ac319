// The path map (thesis §3.6, Table 3.1): a taught route as a series of navigation nodes with their
// guidance parameters. Poses are in the route's GCS (the start node is (0, 0, 0), Alg 3.4 step 1).
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "fixed_vector.hpp"

namespace gd::mission {

enum class NodeType : std::uint8_t {
  terminal = 0,          // Type 0: start / terminal
  curb_following = 1,    // Type 1: reached by following the curb
  blind = 2,             // Type 2: reached by odometry alone
  curb_calibration = 3,  // Type 3: a complete curb segment is in view; heading calibration (§4.2.2)
  localization = 4,      // Type 4: the pose from which a landmark was learned (Alg 3.2)
  light_pole = 5,        // Type 5: a light pole's position
  hydrant = 6,           // Type 6: a hydrant's position
  fixed_obstacle = 7,    // Type 7: a fixed obstacle (Alg 3.3) and its avoidance distance
};
constexpr int kNodeTypeCount = 8;
const char* to_string(NodeType t);
bool node_type_from_string(const std::string& s, NodeType& out);

struct Pose2 {
  double x_m = 0, y_m = 0, heading_rad = 0;
};

// H/S thresholds of one task (§3.5) with the dynamic range [S0, S1].
struct ColourParams {
  float h_min_deg = 0, h_max_deg = 360, s_min = 0, s_max = 1;
  bool any_hue = true;
  float s0 = 0, s1 = 1;
};

// What a task learned about the light and the image: environment intensity (Alg 3.2 of §3.4.2) and the
// exposure that gave it, the segmentation parameters, and the window as a region in the vehicle frame.
struct TaskParams {
  float env_intensity = 0;     // learned window intensity, 0..255 (eq 3.8)
  float thr_y = 8;             // tolerance of the dynamic exposure
  float exposure_ms = 0;       // exposure at learning time (the first guess when navigating)
  ColourParams colour;
  float omega_min_deg = -90, omega_max_deg = 90, eta_min = 0, eta_max = 1e9f;  // hydrant contour ranges
  float height_min_m = 0, height_max_m = 10;                                    // hydrant height
  float diameter_m = 0;                                                         // light pole
  float curb_intensity_ratio_min = 0, curb_intensity_ratio_max = 1e9f;         // gray curb
};

struct Node {
  NodeType type = NodeType::terminal;
  Pose2 pose;                 // types 0-4: the vehicle pose; types 5-7: position (heading unused)
  float radius_m = 0;         // 5, 6: landmark radius; 7: avoidance distance around the obstacle
  float curb_heading_rad = 0; // 1, 3: learned curb line direction relative to the vehicle
  float curb_distance_m = 0;  // 0, 1, 3: learned distance to the curb (the safe band's centre); 0: no curb seen
  TaskParams params;
};

constexpr std::size_t kMaxNodes = 512;
constexpr std::size_t kMaxRouteName = 32;

struct Route {
  std::array<char, kMaxRouteName> name{};  // NUL-terminated
  int curb_side = +1;                      // +1: the curb on the left
  float dist1_m = 0.35f, dist2_m = 0.65f;  // the safe band to the curb (Alg 6.3), vehicle centre to curb
  float free_m = 1.0f;                     // sidewalk beyond the taught path on the side away from the curb
  FixedVector<Node, kMaxNodes> nodes;
  std::string name_str() const { return std::string(name.data()); }
  bool set_name(const std::string& n);     // false if too long or not [A-Za-z0-9_-]
};

// Bounds of what validate accepts: a route spans at most 100 km from its start; distances across the
// sidewalk (the band, the free space, a node's radius or curb distance) are at most 20 m; angles are
// at most 1000 rad (a heading that wound round many turns, never a number from nowhere).
constexpr double kMaxRouteExtent_m = 1e5, kMaxAcross_m = 20, kMaxHeading_rad = 1000;
// A route that a repeat can run: starts and ends with a terminal node, every landmark or obstacle node
// follows the vehicle-pose node it was learned from, and its numbers are within the bounds above.
// Returns "" or the reason.
std::string validate(const Route& r);

}  // namespace gd::mission
