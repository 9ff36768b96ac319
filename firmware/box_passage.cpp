// The truth's passage rule beside a box (see box_passage.hpp).
#include "box_passage.hpp"

#include <algorithm>
#include <cmath>

namespace gd::firmware {

PassageVerdict box_passage(const PassageQuery& q, const mission::RepeatConfig& rules) {
  const double pass = rules.half_width_m + rules.avoid_margin_m;
  auto clear_at = [&](double l) {
    for (const PassageKeep& k : q.keep) {
      const double ds = std::max({0.0, q.s_lo_m - 0.6 - k.s_m, k.s_m - (q.s_hi_m + 0.6)});
      if (std::hypot(ds, k.l_m - l) - k.r_m - rules.half_width_m < 0.05) return false;
    }
    return true;
  };
  PassageVerdict v;
  v.away_margin_m = (q.l_lo_m - pass) - (q.path_l_m - (q.free_m - rules.half_width_m));
  v.away = v.away_margin_m >= 0 && clear_at(q.l_lo_m - pass);
  bool curb_beside = true;
  for (const auto& [g0, g1] : q.curb_gaps_s_m) curb_beside &= g1 < q.s_lo_m - 2.5 || g0 > q.s_hi_m + 0.6;
  v.toward_margin_m = q.half_sidewalk_m - (q.l_hi_m + pass) - (q.dist1_m + rules.curb_band_margin_m);
  v.toward = curb_beside && v.toward_margin_m >= 0 && clear_at(q.l_hi_m + pass);
  return v;
}

}  // namespace gd::firmware
