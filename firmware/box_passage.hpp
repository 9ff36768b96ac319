// The evaluation's truth about a box on the route: is there a way past it by the repeat's own rules?
// Pure geometry in route coordinates (s along the route, l across it, toward the curb positive, 0 at the
// sidewalk's centre), so that the rule that decides `blocked_without_passage` is tested on its own.
#pragma once
#include <span>
#include <utility>

#include "mission/repeat.hpp"

namespace gd::firmware {

// Something the map keeps the dog clear of (a raised sewer cover with its avoidance distance, a hydrant,
// a pole): a disc at (s_m, l_m) of radius r_m.
struct PassageKeep {
  double s_m = 0, l_m = 0, r_m = 0;
};

struct PassageQuery {
  double s_lo_m = 0, s_hi_m = 0;  // the box's footprint along the route
  double l_lo_m = 0, l_hi_m = 0;  // and across it
  double path_l_m = 0;            // where the taught path ran beside the box
  double half_sidewalk_m = 1.0;   // the curb's face is at l = +half
  double dist1_m = 0.6;           // the route's Dist1 (vehicle centre to the curb)
  double free_m = 1.0;            // the route's learned free space away from the curb, from the path
  std::span<const PassageKeep> keep;
  std::span<const std::pair<double, double>> curb_gaps_s_m;  // [s0, s1] of each gap in the curb
};

struct PassageVerdict {
  bool away = false;    // beside the box on the side away from the curb
  bool toward = false;  // between the box and the curb
  // By how much the lateral rule of each side holds (negative: fails by that much), m: a passage by a
  // few centimetres is one that the dog's estimate of the box's extent (error median about 3 cm) cannot
  // be expected to find.
  double away_margin_m = 0, toward_margin_m = 0;
  bool any() const { return away || toward; }
};

// Away: the body (half_width_m) with the passing margin (avoid_margin_m) beside the box, its centre no
// further from the taught path than the free space allows. Toward the curb: the centre no nearer the curb
// than Dist1 plus the band margin, and the curb there to be seen (no gap from 2.5 m before the box, where
// the dog stands to decide, to 0.6 m after it, where its detour ends). Either way the detour line from
// 0.6 m before to 0.6 m after the box clears every kept disc by 5 cm.
PassageVerdict box_passage(const PassageQuery& q, const mission::RepeatConfig& rules);

}  // namespace gd::firmware
