// Node names and route validation.
#include "path_map.hpp"

#include <cmath>
#include <cstring>

namespace gd::mission {
namespace {
constexpr const char* kNames[kNodeTypeCount] = {"terminal", "curb_following", "blind", "curb_calibration",
                                               "localization", "light_pole", "hydrant", "fixed_obstacle"};
}

const char* to_string(NodeType t) {
  const int i = static_cast<int>(t);
  return i >= 0 && i < kNodeTypeCount ? kNames[i] : "?";
}

bool node_type_from_string(const std::string& s, NodeType& out) {
  for (int i = 0; i < kNodeTypeCount; ++i)
    if (s == kNames[i]) {
      out = static_cast<NodeType>(i);
      return true;
    }
  return false;
}

bool Route::set_name(const std::string& n) {
  if (n.empty() || n.size() >= kMaxRouteName) return false;
  for (char c : n)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-')) return false;
  name.fill('\0');
  std::memcpy(name.data(), n.data(), n.size());
  return true;
}

namespace {
// Built with += (GCC 12 warns falsely about "literal" + std::string temporaries at -O1 with ASan).
std::string node_msg(std::size_t i, NodeType t, const char* what) {
  std::string m = "node ";
  m += std::to_string(i);
  m += " (";
  m += to_string(t);
  m += ") ";
  m += what;
  return m;
}
}  // namespace

std::string validate(const Route& r) {
  if (r.nodes.size() < 2) return "a route needs a start and a terminal node";
  if (r.nodes[0].type != NodeType::terminal) return "the first node is not the start (type 0)";
  if (r.nodes.back().type != NodeType::terminal) return "the last node is not the terminal (type 0)";
  if (!(r.dist1_m > 0 && r.dist2_m > r.dist1_m)) return "the curb band [Dist1, Dist2] is empty";
  // What a sidewalk allows (a file another tool wrote, or a hand edit under a recomputed checksum, can
  // hold any number): distances across it, and every node within kMaxRouteExtent_m of the start.
  if (!(r.dist2_m <= kMaxAcross_m) || !(r.free_m >= 0 && r.free_m <= kMaxAcross_m)) return "the curb band or the free space is wider than a sidewalk";
  bool have_pose = false;
  for (std::size_t i = 0; i < r.nodes.size(); ++i) {
    const Node& n = r.nodes[i];
    if (!(std::abs(n.pose.x_m) <= kMaxRouteExtent_m && std::abs(n.pose.y_m) <= kMaxRouteExtent_m && std::abs(n.pose.heading_rad) <= kMaxHeading_rad))
      return node_msg(i, n.type, "lies out of any route's reach (position or heading)");
    if (!(n.radius_m >= 0 && n.radius_m <= kMaxAcross_m) || !(std::abs(n.curb_distance_m) <= kMaxAcross_m) ||
        !(std::abs(n.curb_heading_rad) <= kMaxHeading_rad))
      return node_msg(i, n.type, "has a radius or curb reading out of range");
    const bool vehicle = static_cast<int>(n.type) <= 4;
    if (vehicle) have_pose = true;
    if (!vehicle && !have_pose) return node_msg(i, n.type, "comes before any vehicle pose");
    if ((n.type == NodeType::light_pole || n.type == NodeType::hydrant || n.type == NodeType::fixed_obstacle) && !(n.radius_m > 0))
      return node_msg(i, n.type, "has no radius");
    if (i > 0 && i + 1 < r.nodes.size() && n.type == NodeType::terminal) return node_msg(i, n.type, "is a terminal inside the route");
  }
  return "";
}

}  // namespace gd::mission
