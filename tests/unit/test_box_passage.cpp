// The evaluation's passage rule beside a box (firmware/box_passage.hpp), which decides whether a run that
// ends waiting counts as a safe stop at a blocked sidewalk: a table of cases on a 2 m sidewalk.
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "box_passage.hpp"

using namespace gd;

namespace {
// A 2 m sidewalk (curb at l = +1), Dist1 0.6 m, 1 m of learned free space away from the curb, the taught
// path 0.7 m from the curb. With the default rules (body 0.19 m, passing margin 0.15 m, band margin
// 0.08 m): away is open when the box's far edge l_lo >= -0.17, toward the curb when l_hi <= -0.02.
struct Case {
  const char* name;
  double l_lo, l_hi;
  std::vector<std::pair<double, double>> gaps;
  std::vector<firmware::PassageKeep> keep;
  double free_m;
  bool away, toward;
};

TEST(BoxPassage, TableOfCases) {
  const std::vector<Case> cases = {
      {"box on the path, room away from the curb", 0.10, 0.50, {}, {}, 1.0, true, false},
      {"far edge just inside the free space", -0.16, 0.50, {}, {}, 1.0, true, false},
      {"far edge just beyond the free space", -0.18, 0.50, {}, {}, 1.0, false, false},
      {"across the path: no way on either side", -0.30, 0.50, {}, {}, 1.0, false, false},
      {"on the far side: room toward the curb", -0.80, -0.10, {}, {}, 1.0, false, true},
      {"near edge too close to Dist1 for the band", -0.80, 0.00, {}, {}, 1.0, false, false},
      {"toward the curb, but a driveway gap 1 m before the box", -0.80, -0.10, {{8.5, 9.0}}, {}, 1.0, false, false},
      {"a gap that ends 2.4 m before the box: the dog stands beside it", -0.80, -0.10, {{7.0, 7.6}}, {}, 1.0, false, false},
      {"a gap that ends 2.6 m before the box is behind the dog", -0.80, -0.10, {{6.0, 7.4}}, {}, 1.0, false, true},
      {"a gap that starts within the detour's 0.6 m after the box", -0.80, -0.10, {{10.9, 12.0}}, {}, 1.0, false, false},
      {"a gap that starts beyond the detour", -0.80, -0.10, {{11.1, 12.0}}, {}, 1.0, false, true},
      {"a hydrant on the way around", 0.10, 0.50, {}, {{10.2, -0.24, 0.15}}, 1.0, false, false},
      {"a hydrant 1.1 m before the box is passed before the detour", 0.10, 0.50, {}, {{8.9, -0.24, 0.15}}, 1.0, true, false},
      {"a pole beside the box on the curb side only blocks that side", -0.80, -0.10, {}, {{10.2, 0.24, 0.10}}, 1.0, false, false},
      {"less free space learned away from the curb", 0.10, 0.50, {}, {}, 0.5, false, false},
  };
  const mission::RepeatConfig rules;
  for (const Case& c : cases) {
    firmware::PassageQuery q;
    q.s_lo_m = 10.0, q.s_hi_m = 10.4, q.l_lo_m = c.l_lo, q.l_hi_m = c.l_hi, q.path_l_m = 0.30;
    q.half_sidewalk_m = 1.0, q.dist1_m = 0.6, q.free_m = c.free_m;
    q.keep = c.keep;
    q.curb_gaps_s_m = c.gaps;
    const firmware::PassageVerdict v = firmware::box_passage(q, rules);
    EXPECT_EQ(v.away, c.away) << c.name;
    EXPECT_EQ(v.toward, c.toward) << c.name;
    EXPECT_EQ(v.any(), c.away || c.toward) << c.name;
    // The margins: the lateral rules' slack, whatever the gaps and kept discs say.
    EXPECT_NEAR(v.away_margin_m, c.l_lo - 0.34 - (0.30 - (c.free_m - 0.19)), 1e-9) << c.name;
    EXPECT_NEAR(v.toward_margin_m, 1.0 - (c.l_hi + 0.34) - 0.68, 1e-9) << c.name;
  }
}
}  // namespace
