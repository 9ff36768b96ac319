// Node-based guidance (thesis §4.2.1, Alg 6.3, Fig 6.15): arrival at a node by the two principles of
// Fig 4.1, steering toward the next node, curb following inside the safe band, and the avoidance node
// beside an obstacle on the side that stays on the sidewalk.
#pragma once
#include "localization.hpp"
#include "path_map.hpp"

namespace gd::mission {

struct ArrivalParams {
  double thr1_m = 0.15;  // Fig 4.1(a): closer than this to the next node
  double thr2_m = 0.05;  // Fig 4.1(b): the projection on the segment within this of the next node (or past it)
};
// The vehicle at v, going from node a to node b.
bool arrived(const Vec2& v, const Vec2& a, const Vec2& b, const ArrivalParams& p = {});

struct Command {
  double v_m_s = 0, w_rad_s = 0;
};
struct SteerParams {
  double cruise_m_s = 0.5, slow_m_s = 0.25;
  double max_w_rad_s = 0.6;
  double k_heading = 1.5;          // rad/s per rad of heading error
  double turn_in_place_rad = 0.5;  // above this error, turn on the spot first (turn toward the next node)
};
Command steer_to(const Pose2& est, const Vec2& target, const SteerParams& p = {});

// Alg 6.3 on a detected curb (its heading relative to the vehicle and its distance) and the safe band
// [dist1, dist2] on the curb side (+1 left). Returns the heading change to ask for, rad; slow is set
// outside the band.
struct CurbFollow {
  double heading_change_rad = 0;
  bool slow = false;
};
CurbFollow follow_curb(double curb_heading_rad, double curb_distance_m, double dist1_m, double dist2_m, int curb_side);

// Fig 6.15: the node that takes the dog past an obstacle (centre o, radius r plus the avoidance
// distance) on the path a -> b, on the side away from the curb unless that leaves the sidewalk (the
// sidewalk extends `free_m` from the path on the side away from the curb, `curb_m` toward it). False
// when neither side leaves room for the dog's half width: blocked.
bool avoidance_node(const Vec2& a, const Vec2& b, const Vec2& o, double clearance_m, double half_width_m, int curb_side, double curb_m,
                    double free_m, Vec2& node);

}  // namespace gd::mission
