// The obstacle detector's standing-outline cue on rendered frames, against the scene's truth: a tall
// box beyond about 1.5 m shows the same uniform face to both mirrors (the stereo difference of Alg 6.5
// sees nothing) and is found because its region rises to the top of Mirror A's view with vertical
// sides; a flat stripe of the same colour along the way, which also reaches that far, is not. A black box,
// whose chroma is noise, by its darkness; a black stripe and a deep shadow are not obstacles. Then the
// parallax cue (low boxes) and the vertical-edge cue (tall faces of the ground's colour) on the same street.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "obstacle_street.hpp"

namespace gd {
namespace {

TEST_F(ObstacleStanding, ATallBoxBeyondWhatTheStereoSeesIsFoundByItsOutline) {
  sim::Scene s = street();
  sim::Box b;
  b.length_m = 0.4;
  b.width_m = 0.4;
  b.height_m = 0.75;  // above Mirror A's view at 2.1 m (about 0.9 - 0.2 * 2.1 = 0.48 m straight ahead)
  b.pos_gcs = {2.1 + 0.2, 0.05};
  s.boxes.push_back(b);
  // The stereo difference alone does not see it: this is the case the cue is for (the vertical-edge cue,
  // off here, finds it by its sides since session 27).
  {
    sim::World world(s);
    renderer_->render(world, {0, 0, 0}, 8.0f, 2, rgb_);
    vision::ObstacleParams p;
    p.standing_cue = p.standing_low = p.edge_cue = false;
    const vision::ObstacleResult stereo = run({rgb_.data(), 1600, 1200, 4800}, p);
    EXPECT_FALSE(stereo.status.found) << "seeds " << stereo.seed_area;
  }
  long allocations = -1;
  const vision::ObstacleResult r = detect(s, true, &allocations);
  ASSERT_TRUE(r.status.found) << vision::to_string(r.status.reason);
  EXPECT_GT(r.standing_area, 0);
  EXPECT_EQ(allocations, 0);
  // Its near face is 2.1 m ahead, from 0.15 m right to 0.25 m left.
  EXPECT_NEAR(r.nearest_v.x(), 2.1, 0.1);
  EXPECT_NEAR(r.left_v.y(), 0.25, 0.08);
  EXPECT_NEAR(r.right_v.y(), -0.15, 0.08);
}

TEST_F(ObstacleStanding, ABlackTallBoxIsFoundByItsDarkness) {
  // A black box has no trustworthy chroma (R+G+B below chroma_min_sum in shade), so the colour test
  // does not see it; it is far darker than the ground even in the ground's shade, and that is its cue.
  // Beyond the stereo's reach as in the first test. Without the darkness test (dark_ratio 0) it is not
  // found (seed 1 of `eval perception --only obstacle` lost 10 black boxes so before session 17), unless
  // by the vertical-edge cue, which is off here.
  for (const double near_m : {1.6, 2.2}) {
    const vision::RgbView img = render_box(near_m, 0.75, {0.08f, 0.08f, 0.09f});
    vision::ObstacleParams p;
    p.dark_ratio = 0;
    p.edge_cue = false;  // it finds the box by its sides
    const vision::ObstacleResult without = run(img, p);
    EXPECT_FALSE(without.status.found) << near_m << " m: at " << without.nearest_v.transpose();
    p = {};
    const vision::ObstacleResult r = run(img, p);
    ASSERT_TRUE(r.status.found) << near_m << " m: " << vision::to_string(r.status.reason);
    EXPECT_GT(r.standing_area, 0);
    // Its near face from 0.15 m right to 0.25 m left.
    EXPECT_NEAR(r.nearest_v.x(), near_m, 0.1);
    EXPECT_NEAR(r.left_v.y(), 0.25, 0.08);
    EXPECT_NEAR(r.right_v.y(), -0.15, 0.08);
  }
}

TEST_F(ObstacleStanding, ABlackBoxThatFillsTheWindowIsDarkAgainstTheLitGroundNotItself) {
  // A black box 0.8 m tall and 1 m wide 1.37 m ahead fills so much of the window that its face, of the
  // ground's neutral chroma, is the mode of the ground's brightness: nothing is far darker than itself,
  // and it is not found at all (seed 5 frame 342 of `eval perception --only obstacle`, a box 0.47 m
  // wide, in that frame's light). Its darkness is measured against the lit ground (dark_lit_ratio). The
  // vertical-edge cue is off (it may find such a box by its sides). With the sun at 30 deg it is found
  // either way (the lit ground's share is larger).
  int shown = 0;
  for (const double sun_az_deg : {30.0, 150.0, 210.0}) {
    SCOPED_TRACE(testing::Message() << "sun at " << sun_az_deg << " deg");
    const sim::Box b = test::box_ahead({0, 0, 0}, 1.37, 0.4, 1.0, 0.8, {0.08f, 0.08f, 0.09f}, 0.145);
    const vision::RgbView img = render_street_box(b, 40, sun_az_deg);
    vision::ObstacleParams p;
    p.edge_cue = false;
    p.dark_lit_ratio = 0;  // the mode as it is
    const vision::ObstacleResult without = run(img, p);
    p.dark_lit_ratio = vision::ObstacleParams{}.dark_lit_ratio;
    long allocations = -1;
    const vision::ObstacleResult r = run(img, p, &allocations);
    std::printf("sun %.0f deg: without found %d standing %d near %.2f; with found %d standing %d near (%.2f, %.2f) left %.2f right %.2f\n", sun_az_deg,
                without.status.found, without.standing_area, without.nearest_v.x(), r.status.found, r.standing_area, r.nearest_v.x(), r.nearest_v.y(),
                r.left_v.y(), r.right_v.y());
    EXPECT_EQ(allocations, 0);
    ASSERT_TRUE(r.status.found) << vision::to_string(r.status.reason);
    EXPECT_GT(r.standing_area, 0);
    // Its near face 1.37 m ahead, from 0.355 m right to 0.645 m left.
    EXPECT_NEAR(r.nearest_v.x(), 1.37, 0.1);
    EXPECT_NEAR(r.left_v.y(), 0.645, 0.08);
    EXPECT_NEAR(r.right_v.y(), -0.355, 0.08);
    shown += !without.status.found;
  }
  EXPECT_GT(shown, 0) << "found in every sun with the mode as it is: the test does not show what the lit ground is for";
}

TEST_F(ObstacleStanding, ABlackStripeAlongTheWayAndADeepShadowAreNotObstacles) {
  // Flat black paint along the way is as dark as the black box, and its region reaches the top of
  // Mirror A's view, but its sides turn with distance. A wall's shadow across the way with little sky
  // light is darker than a cloud's, but not black: not a candidate at all.
  for (const double lat : {0.3, -0.35}) {
    sim::Scene s = street();
    s.markings.push_back({{1.6, lat}, {7.0, lat}, 0.2, {0.06f, 0.06f, 0.06f}});
    const vision::ObstacleResult r = detect(s, true);
    EXPECT_FALSE(r.status.found) << "lat " << lat << ": standing " << r.standing_area << " at " << r.nearest_v.transpose();
  }
  sim::Scene s = street();
  s.light.sky_irradiance = 0.2;
  // The sun at azimuth 150 deg, 40 deg up: an 8 m wall 2.5 m to the left throws its shadow across the
  // way about 1.4 to 2.4 m ahead.
  s.walls.push_back({{-3.0, 2.5}, {-2.0, 2.5}, 8.0, 0.2, {0.5f, 0.5f, 0.5f}});
  const vision::ObstacleResult r = detect(s, true);
  EXPECT_FALSE(r.status.found) << "standing " << r.standing_area << " at " << r.nearest_v.transpose();
}

TEST_F(ObstacleStanding, AGrayBoxIsNotPlacedWhereItsTopEdgesRaysMeetTheGround) {
  // A light gray box has the ground's chroma and too little saturation for the hue growth: its stereo
  // seeds lie on the top of its face, whose rays meet the ground far behind it. Without the growth by
  // brightness (gray_growth_tol 0) it is placed there, more than 0.3 m behind its face. Here its sunlit
  // face is about as bright as the ground, so the growth runs on over the ground toward the dog: placed
  // nearer than the face, never behind it. (With the face in shade and its shadow toward the dog, the
  // growth did not help at 1.0 and 1.3 m: placed 0.6 and 1.5 m behind; session 17, not analysed.)
  for (const double near_m : {1.0, 1.3}) {
    const vision::RgbView img = render_box(near_m, 0.55, {0.7f, 0.7f, 0.65f});
    vision::ObstacleParams p;
    p.gray_growth_tol = 0;
    p.edge_cue = false;  // it places the box by its sides (component.ObstacleEdges.AGrayBoxWhoseTop...)
    p.top_edge_fix = false;  // ... and this by its top edge (component.ObstacleTopEdge.*)
    const vision::ObstacleResult without = run(img, p);
    ASSERT_TRUE(without.status.found) << near_m << " m";
    EXPECT_GT(without.nearest_v.x(), near_m + 0.4 + 0.3) << near_m << " m";
    p = {};
    const vision::ObstacleResult r = run(img, p);
    ASSERT_TRUE(r.status.found) << near_m << " m: " << vision::to_string(r.status.reason);
    EXPECT_GT(r.seed_area, 0);
    EXPECT_LT(r.nearest_v.x(), near_m + 0.1) << near_m << " m";
    EXPECT_GT(r.left_v.y(), 0.25 - 0.08) << near_m << " m";
    EXPECT_LT(r.right_v.y(), -0.15 + 0.08) << near_m << " m";
  }
}

TEST_F(ObstacleStanding, ShortBoxesAreFoundByTheirThinTopEdges) {
  // Short green boxes: both mirrors see the same uniform face and top, and differ only along the top
  // edges, a thin band. Stereo alone (no cue). With a 3x3 opening of the difference mask before the
  // labelling (before session 16) neither was found: 0 seed pixels.
  struct Case { double near_m, height_m; };
  for (const Case& c : {Case{1.2, 0.2}, Case{2.1, 0.3}}) {
    sim::Scene s = street();
    s.boxes.push_back(test::box_ahead({0, 0, 0}, c.near_m, 0.4, 0.5, c.height_m, {0.15f, 0.45f, 0.15f}, 0.05));
    const vision::ObstacleResult r = detect(s, false);
    ASSERT_TRUE(r.status.found) << c.near_m << " m: " << vision::to_string(r.status.reason) << ", seeds " << r.seed_area;
    // Its near face from 0.2 m right to 0.3 m left: the reported point lies on or behind it.
    EXPECT_GT(r.nearest_v.x(), c.near_m - 0.1) << c.near_m << " m";
    EXPECT_LT(r.nearest_v.x(), c.near_m + 0.45) << c.near_m << " m";
  }
}

TEST_F(ObstacleStanding, AFlatStripeOfTheSameColourAlongTheWayIsNotAnObstacle) {
  // Painted flat, from 1.6 m to 7 m ahead, 0.2 m wide, 0.3 m to the left: its region also runs from
  // inside the corridor to the top of Mirror A's view, but its sides turn toward the dog's heading
  // with distance, as a vertical edge's do not.
  for (const double lat : {0.3, -0.35}) {
    sim::Scene s = street();
    s.markings.push_back({{1.6, lat}, {7.0, lat}, 0.2, {0.1f, 0.25f, 0.6f}});
    const vision::ObstacleResult r = detect(s, true);
    EXPECT_FALSE(r.status.found) << "lat " << lat << ": standing " << r.standing_area << " at " << r.nearest_v.transpose();
  }
}

TEST_F(ObstacleStanding, WithoutTheSideTestTheStripeWouldBeTakenForAnObstacle) {
  // The stripe's region does reach the top of the view (the case the side test is for): with a
  // tolerance so wide that any side passes, the same frame reports an obstacle.
  sim::Scene s = street();
  s.markings.push_back({{1.6, 0.3}, {7.0, 0.3}, 0.2, {0.1f, 0.25f, 0.6f}});
  sim::World world(s);
  renderer_->render(world, {0, 0, 0}, 8.0f, 2, rgb_);
  vision::ObstacleParams p;
  p.standing_side_tol_deg = 90;
  const vision::ObstacleResult r = run({rgb_.data(), 1600, 1200, 4800}, p);
  EXPECT_TRUE(r.status.found);
  EXPECT_GT(r.standing_area, 0);
}

TEST_F(ObstacleStanding, ABoxAgainstAStripeOfAnotherColourIsCutFromIt) {
  // A blue box 2 m ahead whose left edge, at the top of Mirror A's view, touches a red stripe on the
  // ground farther away (as a bin touches the red curb in the corridor's far wedge): one region, whose
  // left side turns with distance, unless the colour boundary cuts them apart.
  sim::Scene s = street();
  sim::Box b;
  b.length_m = 0.4;
  b.width_m = 0.4;
  b.height_m = 0.75;
  b.pos_gcs = {2.0 + 0.2, 0.1};
  s.boxes.push_back(b);
  s.markings.push_back({{2.3, 0.62}, {7.0, 0.62}, 0.25, {0.8f, 0.1f, 0.1f}});
  sim::World world(s);
  renderer_->render(world, {0, 0, 0}, 8.0f, 2, rgb_);
  vision::ObstacleParams p;
  p.standing_cue = true;
  const vision::RgbView img{rgb_.data(), 1600, 1200, 4800};
  const vision::ObstacleResult cut = run(img, p);
  ASSERT_TRUE(cut.status.found) << vision::to_string(cut.status.reason);
  EXPECT_GT(cut.standing_area, 0);
  EXPECT_NEAR(cut.nearest_v.x(), 2.0, 0.1);
  // Merged, the region's left side fails the side test (the low form, which asks for one vertical side
  // at the foot, would take it by its right one: off here).
  p.chroma_cut = 0;
  p.standing_low = false;
  const vision::ObstacleResult merged = run(img, p);
  EXPECT_EQ(merged.standing_area, 0);
}

TEST_F(ObstacleStanding, ABlackBoxBesideGrassIsCutFromItByBrightness) {
  // A black box 1.3 m ahead, 0.15 m right to 0.25 m left, beside grass-green ground on its right out to
  // beyond the corridor's side (seed 11 frame 22 of `eval perception --only obstacle`: a black bin against
  // the grass at the sidewalk's edge, placed 0.51 m off). The box's near-black pixels (R+G+B 30-55) have a
  // chroma that is only noise, some of it as green as the grass; joined by it, the region ran to the
  // corridor's side. A dark pixel beside a lit one twice as bright is cut from it. With the sun at 225 deg
  // (behind the dog on its right) the box and the grass touch; with it at 90-135 deg the box's shadow on
  // the grass, as dark as the box, still joins them (the box's right side is then reported at the
  // corridor's side; its nearest point stays right): not handled.
  sim::Scene s = street();
  s.light.sun_azimuth_deg = 225;
  s.boxes.push_back(test::box_ahead({0, 0, 0}, 1.3, 0.4, 0.4, 0.75, {0.08f, 0.08f, 0.09f}, 0.05));
  s.markings.push_back({{1.3, -0.5}, {6.0, -0.5}, 0.7, {0.28f, 0.36f, 0.14f}});
  const vision::RgbView img = render_scene(s);
  vision::ObstacleParams without;
  without.chroma_cut_dark_ratio = 0;
  const WithAndWithout r = run_with_and_without(img, without);
  std::printf("without: right side at %.2f m; with: %.2f m\n", r.without.right_v.y(), r.with.right_v.y());
  ASSERT_TRUE(r.without.status.found);
  EXPECT_LT(r.without.right_v.y(), -0.5);  // the grass's edge at the corridor's side
  ASSERT_TRUE(r.with.status.found) << vision::to_string(r.with.status.reason);
  EXPECT_NEAR(r.with.nearest_v.x(), 1.3, 0.1);
  EXPECT_NEAR(r.with.right_v.y(), -0.15, 0.1);
  EXPECT_NEAR(r.with.left_v.y(), 0.25, 0.1);
  EXPECT_EQ(r.allocations, 0);
}

// The parallax cue (obstacle_parallax.hpp) on the same rendered street: a box 10-12 cm tall shifts its top
// edge by a few of Mirror A's pixels between the mirrors, too thin a band for the stereo difference's
// range test; a flat mat of the same colour and footprint does not; nor does the curb where the corridor
// crosses it (the dog turned toward the road).
using ObstacleParallax = ObstacleStanding;

TEST_F(ObstacleParallax, ALowBoxIsFoundByTheParallaxOfItsTopEdge) {
  // Green boxes 0.12 and 0.15 m tall, near face from 0.15 m right to 0.25 m left, which the other cues do
  // not find (a grid of them: the next test; the evaluation's figures are in docs/perception.md).
  struct Case { double near_m, height_m; };
  for (const Case k : {Case{1.6, 0.12}, Case{1.6, 0.15}, Case{2.2, 0.15}}) {
    SCOPED_TRACE(k.near_m);
    const vision::RgbView img = render_box(k.near_m, k.height_m, {0.15f, 0.45f, 0.15f});
    const vision::ObstacleResult without = run(img, with_parallax(false));
    EXPECT_FALSE(without.status.found) << "seeds " << without.seed_area << " standing " << without.standing_area << " edge " << without.edge_area << " at " << without.nearest_v.transpose();
    long allocations = -1;
    const vision::ObstacleResult r = run(img, with_parallax(true), &allocations);
    EXPECT_TRUE(r.status.found) << vision::to_string(r.status.reason);
    if (!r.status.found) continue;
    EXPECT_EQ(allocations, 0);
    EXPECT_NEAR(r.nearest_v.x(), k.near_m, 0.1);
    EXPECT_NEAR(r.left_v.y(), 0.25, 0.08);
    EXPECT_NEAR(r.right_v.y(), -0.15, 0.08);
  }
}

// A low box's top edge is a band 1-3 of Mirror A's pixels wide at 1.6-2.4 m, which a 3x3 opening
// breaks into pieces where the slab seams cross it, each below parallax_min_area: a component is the
// band as found, counted when parallax_min_core of it survives the opening (session 30). Over a grid of
// green boxes (1.6-2.4 m, 0.10-0.15 m tall, the sun in front and behind), the rule loses none that the
// opened mask found, finds more, and places every one at its face.
TEST_F(ObstacleParallax, ATopEdgesBandCountsWholeWhereTheOpeningBreaksIt) {
  int found_opened = 0, found_core = 0, lost = 0;
  for (const double sun_az_deg : {150.0, 330.0})
    for (const double near_m : {1.6, 1.8, 2.0, 2.2, 2.4})
      for (const double height_m : {0.10, 0.12, 0.15}) {
        SCOPED_TRACE(testing::Message() << "sun " << sun_az_deg << " near " << near_m << " height " << height_m);
        const vision::RgbView img = render_box(near_m, height_m, {0.15f, 0.45f, 0.15f}, sun_az_deg);
        vision::ObstacleParams opened = with_parallax(true);
        opened.parallax_min_core = 0;
        const vision::ObstacleResult a = run(img, opened);
        const vision::ObstacleResult r = run(img, with_parallax(true));
        found_opened += a.status.found;
        found_core += r.status.found;
        lost += a.status.found && !r.status.found;
        if (r.status.found) {
          EXPECT_NEAR(r.nearest_v.x(), near_m, 0.1);
        }
      }
  // Measured: 19 of 30 with the opened mask, 28 with the rule.
  EXPECT_EQ(lost, 0);
  EXPECT_GE(found_core, found_opened + 6) << found_opened << " -> " << found_core;
}

// A light gray box 10-15 cm tall with the sun behind it is found by its seeds alone, on its top, and
// the rays of the top's edges meet the ground behind it: placed up to 0.42 m too far (the dangerous
// way). The parallax cue measured how high those seeds are; with parallax_place each bearing cell stands
// no farther than the seeds' foot (the run's height, the mean of its votes between their quartiles).
TEST_F(ObstacleParallax, AGrayBoxFoundByItsTopAloneStandsWhereTheCueMeasuredItsFoot) {
  double worst_far_without = -1, worst_far = -1, worst_near = -1;
  int found = 0;
  for (const double near_m : {1.6, 1.8, 2.0, 2.2, 2.4})
    for (const double height_m : {0.10, 0.12, 0.15}) {
      SCOPED_TRACE(testing::Message() << "near " << near_m << " height " << height_m);
      const vision::RgbView img = render_box(near_m, height_m, {0.7f, 0.7f, 0.65f}, 330);
      vision::ObstacleParams off = with_parallax(true);
      off.parallax_place = false;
      const vision::ObstacleResult a = run(img, off);
      long allocations = -1;
      const vision::ObstacleResult r = run(img, with_parallax(true), &allocations);
      if (a.status.found) worst_far_without = std::max(worst_far_without, a.nearest_v.x() - near_m);
      if (!r.status.found) continue;
      ++found;
      EXPECT_EQ(allocations, 0);
      worst_far = std::max(worst_far, r.nearest_v.x() - near_m);
      worst_near = std::max(worst_near, near_m - r.nearest_v.x());
      // Across the way: the face's extent, 0.15 m right to 0.25 m left.
      EXPECT_NEAR(r.left_v.y(), 0.25, 0.08);
      EXPECT_NEAR(r.right_v.y(), -0.15, 0.08);
    }
  // Measured: 15 of 15 found; without the rule up to 0.42 m too far, with it at most 0.01 m farther and
  // 0.19 m nearer.
  EXPECT_EQ(found, 15);
  EXPECT_GT(worst_far_without, 0.3);
  EXPECT_LE(worst_far, 0.05);
  EXPECT_LE(worst_near, 0.25);
}

// The cue's geometry against the renderer: the far top edge of a box 0.10 m tall, 1.8 m ahead, lies in
// Mirror B's view (through the ground match, on Mirror A's grid) ref_px nearer along the radial
// direction than in Mirror A's, as the table derived from the two foci says (session 18: 3.93 px measured
// against 3.49 in the table, the edges found as halfway crossings of the 3x3 sums; the heights' grid is
// 30-40 % apart, so 20 % is the tolerance that matters).
TEST_F(ObstacleParallax, ARaisedEdgeIsShiftedBetweenTheMirrorsAsTheTableSays) {
  const vision::RgbView img = render_box(1.4, vision::GroundMatchLut::kParallaxRefM, {0.15f, 0.45f, 0.15f});
  (void)run(img, with_parallax(true));  // fills buf.gx (A's 3x3 sums) and buf.gy (B at the match, x9)
  // The window pixel whose ray meets the ground where Mirror A's ray over the far top edge does.
  const Eigen::Vector3d fa = rays_->focus_v[static_cast<int>(vision::Mirror::a)];
  const double h = vision::GroundMatchLut::kParallaxRefM;
  const Eigen::Vector3d edge{1.8, 0.05, h};
  const Eigen::Vector3d g = fa + (edge - fa) * (fa.z() / (fa.z() - h));
  const vision::PixelWindow& w = lut_->window();
  int bc = -1, br = -1;
  double best = 1e9;
  for (int r = 0; r < w.height(); ++r)
    for (int c = 0; c < w.width(); ++c) {
      const auto& pq = lut_->parallax(c, r);
      if (pq.ref_px <= 0) continue;
      const double d = std::hypot(pq.gx_m - g.x(), pq.gy_m - g.y());
      if (d < best) { best = d; bc = c; br = r; }
    }
  ASSERT_GE(bc, 0);
  ASSERT_LT(best, 0.03);
  const auto& pq = lut_->parallax(bc, br);
  // Each profile along n through it: where it crosses halfway between its two plateaus.
  constexpr int kS = vision::PerceptionBuffers::kStride;
  const auto crossing = [&](const std::int16_t* plane) {
    std::vector<double> v;
    for (double t = -12; t <= 12.001; t += 0.25) {
      const int c = static_cast<int>(std::lround(bc + t * pq.nx)), r = static_cast<int>(std::lround(br + t * pq.ny));
      v.push_back(plane[static_cast<std::size_t>(r) * kS + c]);
    }
    const double lo = (v[0] + v[1] + v[2] + v[3]) / 4, hi = (v[v.size() - 1] + v[v.size() - 2] + v[v.size() - 3] + v[v.size() - 4]) / 4;
    const double mid = 0.5 * (lo + hi);
    for (std::size_t k = 1; k < v.size(); ++k)
      if ((v[k - 1] - mid) * (v[k] - mid) <= 0 && v[k] != v[k - 1]) return -12 + 0.25 * (static_cast<double>(k - 1) + (mid - v[k - 1]) / (v[k] - v[k - 1]));
    return 1e9;
  };
  const double t_a = crossing(buf_->gx.data()), t_b = crossing(buf_->gy.data());
  ASSERT_LT(std::abs(t_a), 2.0) << "A's edge " << t_a << " px from the pixel the geometry puts it at";
  EXPECT_NEAR(t_a - t_b, pq.ref_px, 0.2 * pq.ref_px) << "A " << t_a << " B " << t_b << " ref " << pq.ref_px;
}

TEST_F(ObstacleParallax, AFlatMatOfTheSameColourAndTheCurbAcrossTheWayAreNot) {
  // The same footprint 1 cm tall: flat to both mirrors.
  for (const double near_m : {1.05, 1.6, 2.2}) {
    SCOPED_TRACE(near_m);
    const vision::RgbView img = render_box(near_m, 0.01, {0.15f, 0.45f, 0.15f});
    const vision::ObstacleResult r = run(img, with_parallax(true));
    EXPECT_FALSE(r.status.found) << "seeds " << r.seed_area << " at " << r.nearest_v.transpose();
  }
  // The dog turned 20 and 30 deg toward the road: the curb (1 m to the left, 14 cm high) crosses the
  // corridor 2.9 and 2.0 m ahead, raised along its whole length. The parallax cue adds nothing (it runs
  // on beside the corridor and to its edge). At 30 deg the stereo difference already reports the curb's
  // near end at the corridor's corner (0.8 m ahead, 0.69 m left), with or without this cue.
  for (const double turn_deg : {20.0, 30.0}) {
    SCOPED_TRACE(turn_deg);
    sim::Scene s = street();
    sim::World world(s);
    renderer_->render(world, {0, 0, turn_deg * 3.14159265358979323846 / 180}, 8.0f, 2, rgb_);
    const vision::RgbView img{rgb_.data(), 1600, 1200, 4800};
    const vision::ObstacleResult without = run(img, with_parallax(false));
    const vision::ObstacleResult r = run(img, with_parallax(true));
    EXPECT_EQ(r.seed_area, without.seed_area);
    EXPECT_EQ(r.status.found, without.status.found);
    if (turn_deg < 25) {
      EXPECT_FALSE(r.status.found) << "seeds " << r.seed_area << " at " << r.nearest_v.transpose();
    }
  }
}

// The standing-outline cue's low form: a coloured box lower than Mirror A's view, whose top edge's
// parallax band lies inside one of Mirror B's coarse pixels (no stereo seeds), stands on an outer side
// that keeps its bearing over 8 cm of height; a flat thing of the same colour and footprint, a flush
// disc (a sewer cover, painted blue so that its chroma is not the ground's) and a painted square do not.
using ObstacleLowStanding = ObstacleStanding;

TEST_F(ObstacleLowStanding, ALowColouredBoxWithoutStereoSeedsIsFoundByItsSide) {
  struct Case { double near_m, height_m; sim::Rgb colour; };
  for (const Case k : {Case{1.05, 0.10, {0.15f, 0.45f, 0.15f}}, Case{1.6, 0.12, {0.15f, 0.45f, 0.15f}}, Case{2.2, 0.15, {0.1f, 0.25f, 0.6f}},
                       Case{2.4, 0.17, {0.55f, 0.1f, 0.4f}}}) {
    SCOPED_TRACE(k.near_m);
    const vision::RgbView img = render_box(k.near_m, k.height_m, k.colour);
    // The parallax cue off in both halves: it finds the 12 cm box at 1.6 m by its top edge too; and the
    // vertical-edge cue's start below the view's top (edge_top_start_cells) off without the rule: it finds
    // the 17 cm box at 2.4 m by its side from there (placed 2.40 m ahead).
    vision::ObstacleParams off;
    off.standing_low = false;
    off.parallax_cue = false;
    off.edge_top_start_cells = 2;
    const vision::ObstacleResult without = run(img, off);
    EXPECT_FALSE(without.status.found) << "seeds " << without.seed_area << " standing " << without.standing_area << " edge " << without.edge_area << " at " << without.nearest_v.transpose();
    long allocations = -1;
    vision::ObstacleParams on;
    on.standing_low = true;
    on.parallax_cue = false;
    const vision::ObstacleResult r = run(img, on, &allocations);
    ASSERT_TRUE(r.status.found) << vision::to_string(r.status.reason);
    EXPECT_EQ(allocations, 0);
    EXPECT_GT(r.standing_area, 0);
    // The near face: near_m ahead, from 0.15 m right to 0.25 m left.
    EXPECT_NEAR(r.nearest_v.x(), k.near_m, 0.1);
    EXPECT_NEAR(r.left_v.y(), 0.25, 0.08);
    EXPECT_NEAR(r.right_v.y(), -0.15, 0.08);
  }
}

TEST_F(ObstacleLowStanding, FlatThingsOfAColourAreNot) {
  vision::ObstacleParams on;
  on.standing_low = true;
  // The same footprints 1 cm tall (a mat), at the distances above and beside the way.
  for (const double near_m : {1.05, 1.6, 2.2}) {
    SCOPED_TRACE(near_m);
    const vision::ObstacleResult r = run(render_box(near_m, 0.01, {0.15f, 0.45f, 0.15f}), on);
    EXPECT_FALSE(r.status.found) << "standing " << r.standing_area << " at " << r.nearest_v.transpose();
  }
  // Flush sewer covers (blue discs 0.6 m across) and painted squares 0.4 m wide, at 1.2 to 2.4 m ahead,
  // centred and 0.3 m to either side: a disc's widest bearing is stationary, a square's sides turn.
  for (const double ahead_m : {1.2, 1.6, 2.0, 2.4})
    for (const double lat_m : {-0.3, 0.0, 0.3}) {
      SCOPED_TRACE(::testing::Message() << ahead_m << " m ahead, " << lat_m << " m left");
      const vision::ObstacleResult r1 = run(render_disc(ahead_m, lat_m), on);
      EXPECT_FALSE(r1.status.found) << "disc: standing " << r1.standing_area << " at " << r1.nearest_v.transpose();
      sim::Scene square = street();
      square.markings.push_back({{ahead_m, lat_m}, {ahead_m + 0.4, lat_m}, 0.4, {0.55f, 0.1f, 0.4f}});
      sim::World w2(square);
      renderer_->render(w2, {0, 0, 0}, 8.0f, 2, rgb_);
      const vision::ObstacleResult r2 = run({rgb_.data(), 1600, 1200, 4800}, on);
      EXPECT_FALSE(r2.status.found) << "square: standing " << r2.standing_area << " at " << r2.nearest_v.transpose();
    }
}

TEST_F(ObstacleLowStanding, WithoutTheResidualTestAFlushDiscWouldStand) {
  // The disc's widest bearing is stationary, so that a line fits it with little turn: only the fit's
  // residual (its curvature over 8 cm of height) tells it from a vertical edge. With a residual share so
  // wide that any passes, some of the poses above report an obstacle.
  vision::ObstacleParams loose;
  loose.standing_low = true;
  loose.standing_low_max_residual_share = 10;
  int found = 0;
  for (const double ahead_m : {1.2, 1.6, 2.0, 2.4})
    for (const double lat_m : {-0.3, 0.0, 0.3}) {
      found += run(render_disc(ahead_m, lat_m), loose).status.found;
    }
  EXPECT_GT(found, 0);
}

TEST_F(ObstacleLowStanding, RegionsOfTwoColoursWithoutSeedsAreNotGrownByTheirMeanColour) {
  // Default variant 1007 as its repeat saw it (the pose and time from its truth.csv, session 25): a
  // brown box 1.4 m ahead on the left, which the low form finds, and a green bin on the grass 2.6 m ahead
  // on the right, which the standing cue finds; no stereo seeds. Grown by their mean colour, the growth
  // ran over the grass to 0.8 m ahead across the corridor (the repeat stopped there for good); each
  // region is already the whole outline of its colour.
  sim::Scene s = sim::load_scene(sim::resolve_scene_path("default"));
  sim::vary_scene(s, 1007);
  sim::World world(s);
  world.set_time(881);
  renderer_->render(world, {52.214, 5.4652, 9.87 * std::numbers::pi / 180}, 10.97f, 2, rgb_);
  const vision::RgbView img{rgb_.data(), 1600, 1200, 4800};
  vision::ObstacleParams on;
  on.standing_low = true;
  const vision::ObstacleResult r = run(img, on);
  ASSERT_TRUE(r.status.found) << vision::to_string(r.status.reason);
  EXPECT_EQ(r.seed_area, 0);
  EXPECT_GT(r.standing_area, 0);
  // The box's nearest corner, about 1.4 m ahead and 0.47 m left (its footprint by the scene: 0.40 x 0.48 m
  // about (53.66, 6.46), yawed 0.31 rad).
  EXPECT_NEAR(r.nearest_v.x(), 1.43, 0.1);
  EXPECT_NEAR(r.nearest_v.y(), 0.47, 0.1);
}

TEST_F(ObstacleLowStanding, AStripeBehindABoxDoesNotStandByTheBoxsEdge) {
  // A painted stripe across the way behind a box ends, in the image, at the box's vertical edge: a side
  // that keeps its bearing, but it is the box's. Default variant 1010's repeat (the pose and time from
  // its truth.csv, session 26): a yellow stripe across the sidewalk 2.6 m ahead behind a brown box on
  // the left; the stripe stood, and the box's extent went on across the whole corridor, so that the dog
  // waited before it for good.
  vision::ObstacleParams on;
  on.standing_low = true;
  sim::Scene s = sim::load_scene(sim::resolve_scene_path("default"));
  sim::vary_scene(s, 1010);
  sim::World world(s);
  world.set_time(899);
  renderer_->render(world, {13.2442, -0.485744, -0.0197797}, 11.8567f, 2, rgb_);
  long allocations = -1;
  const vision::ObstacleResult r = run({rgb_.data(), 1600, 1200, 4800}, on, &allocations);
  EXPECT_EQ(allocations, 0);
  ASSERT_TRUE(r.status.found) << vision::to_string(r.status.reason);
  // The box's near face by the scene: 1.59 to 1.62 m ahead, from 0.35 m left to beyond the corridor
  // (the vertical-edge cue's face reaches 8 cm nearer the axis). Without the rule: -0.39 to 0.78 m.
  EXPECT_NEAR(r.nearest_v.x(), 1.6, 0.1);
  EXPECT_GT(r.right_v.y(), 0.2) << "the stripe behind the box is in the obstacle";
}

TEST_F(ObstacleLowStanding, ABlackBoxAsTallAsTheViewsTopIsFoundByItsFootNotItsTop) {
  // A black box 0.66 m tall, 0.2 m wide, its near face 1.0 m ahead from 0.1 to 0.3 m left, in a wall's
  // shadow: the near edge of its top is on rays that meet the ground beyond the table's far end (no
  // stereo there), and the top of Mirror A's view cuts its top face, whose bearings there are not its
  // near edges'; the stereo seeds on its far top edge placed it 1.3-1.5 m ahead and 5 cm wide
  // (`eval perception --only obstacle` seed 7 frame 78 missed such a box, session 26). Its outer side
  // is vertical at its foot, as the low form asks.
  for (const double sun_deg : {30.0, 150.0, 210.0, 330.0}) {
    SCOPED_TRACE(sun_deg);
    sim::Scene s = street();
    s.light.sun_azimuth_deg = sun_deg;
    s.light.sun_elevation_deg = 40;
    s.boxes.push_back(test::box_ahead({0, 0, 0}, 1.0, 0.3, 0.2, 0.66, {0.08f, 0.08f, 0.09f}, 0.2));
    // A wall 3 m toward the sun, 1.2 m wide, 8 m tall.
    const double az = sun_deg * std::numbers::pi / 180, cx = 1.15 + 3.0 * std::cos(az), cy = 0.2 + 3.0 * std::sin(az);
    s.walls.push_back({{cx + 0.6 * std::sin(az), cy - 0.6 * std::cos(az)}, {cx - 0.6 * std::sin(az), cy + 0.6 * std::cos(az)}, 8.0, 0.2, {0.5f, 0.5f, 0.5f}});
    sim::World world(s);
    renderer_->render(world, {0, 0, 0}, 8.0f, 2, rgb_);
    vision::ObstacleParams on;
    on.standing_low = true;
    long allocations = -1;
    const vision::ObstacleResult r = run({rgb_.data(), 1600, 1200, 4800}, on, &allocations);
    EXPECT_EQ(allocations, 0);
    ASSERT_TRUE(r.status.found) << vision::to_string(r.status.reason);
    // Never farther than its near face; nearer by at most the corridor's start (its own shadow, as dark,
    // joins it toward the dog in two of the four lights); across, at least its width.
    EXPECT_LT(r.nearest_v.x(), 1.1);
    EXPECT_GT(r.nearest_v.x(), 0.75);
    EXPECT_LT(r.right_v.y(), 0.1 + 0.05);
    EXPECT_GT(r.left_v.y(), 0.3 - 0.05);
  }
}

// The vertical-edge cue (obstacle_edges.hpp) on the same street: a light gray box 0.75 m tall, of the
// ground's chroma and about its brightness, its top above Mirror A's view: with the sun at azimuth 0 or
// 330 deg neither the stereo difference nor the standing-outline cue sees it (seed 1 of `eval perception
// --only obstacle` missed 14 light gray ones in session 18). Its two sides keep their bearing from its
// foot to the top of the view. A painted stripe along the way through the dog's foot point also has
// near-radial sides that end in the corridor (its near end), but they turn with distance.
using ObstacleEdges = ObstacleStanding;

TEST_F(ObstacleEdges, ALightGrayTallBoxIsFoundByItsSides) {
  for (const double near_m : {1.7, 2.2})
    for (const double sun_az_deg : {0.0, 330.0}) {
      SCOPED_TRACE(testing::Message() << near_m << " m, sun at " << sun_az_deg << " deg");
      const vision::RgbView img = render_box(near_m, 0.75, {0.7f, 0.7f, 0.65f}, sun_az_deg);
      vision::ObstacleParams p;
      p.edge_cue = false;
      const vision::ObstacleResult without = run(img, p);
      EXPECT_FALSE(without.status.found) << "seeds " << without.seed_area << " standing " << without.standing_area << " edge " << without.edge_area << " at " << without.nearest_v.transpose();
      p.edge_cue = true;
      long allocations = -1;
      const vision::ObstacleResult r = run(img, p, &allocations);
      ASSERT_TRUE(r.status.found) << vision::to_string(r.status.reason);
      EXPECT_GT(r.edge_area, 0);
      EXPECT_EQ(allocations, 0);
      // Its near face from 0.15 m right to 0.25 m left; the foot is taken from the nearer side, so it may
      // be placed a little nearer, never farther.
      EXPECT_GT(r.nearest_v.x(), near_m - 0.15);
      EXPECT_LT(r.nearest_v.x(), near_m + 0.05);
      EXPECT_NEAR(r.left_v.y(), 0.25, 0.06);
      EXPECT_NEAR(r.right_v.y(), -0.15, 0.06);
    }
}

TEST_F(ObstacleEdges, AStripeAlongTheWayThroughTheDogsFootPointIsNotAFace) {
  // Dark paint from 1.6 to 7 m ahead, 6 to 25 cm wide, centred on the dog's line or 10 cm beside it.
  // Without the tests that a side keeps its bearing down to its foot (edge_max_drift) and that what goes
  // on below turns away (edge_min_turn), the stripes on the dog's line are taken for faces.
  for (const double width_m : {0.06, 0.1, 0.15, 0.25})
    for (const double lat_m : {0.0, 0.1}) {
      SCOPED_TRACE(testing::Message() << width_m << " m wide at " << lat_m << " m");
      sim::Scene s = street();
      s.markings.push_back({{1.6, lat_m}, {7.0, lat_m}, width_m, {0.3f, 0.3f, 0.3f}});
      sim::World world(s);
      renderer_->render(world, {0, 0, 0}, 8.0f, 2, rgb_);
      const vision::RgbView img{rgb_.data(), 1600, 1200, 4800};
      vision::ObstacleParams p;
      const vision::ObstacleResult r = run(img, p);
      EXPECT_FALSE(r.status.found) << "edge " << r.edge_area << " at " << r.nearest_v.transpose();
      if (lat_m == 0.0 && width_m >= 0.1) {
        p.edge_max_drift = 1;
        p.edge_min_turn = 0;
        EXPECT_TRUE(run(img, p).status.found);
      }
    }
}

// A dark box standing on the slab seam that runs along the dog's line: the standing cue marks the box
// down to its foot, and below what it marked the seam runs on toward the dog, radial, one-signed, so it
// is tracked as a side from there (`--only obstacle` seed 1 frame 6: placed 0.36 m nearer than its
// face). Paired with the box's real sides, whose vertical parts end above where it starts, it made the
// face reach down to the seam's foot. A face's two sides share their heights (edge_pair_min_overlap_deg).
TEST_F(ObstacleEdges, ASeamRunningOnBelowABoxsFootIsNoSideOfItsFace) {
  // A dark brown box 0.35 m wide on the seam along the dog's line, the sun ahead (its face toward the dog
  // in shade, as in seed 1 frame 6). The foot is taken from the nearer side (the shadow it casts toward
  // the dog may put it a little nearer), never farther.
  for (const double near_m : {1.25, 1.5}) {
    SCOPED_TRACE(testing::Message() << near_m << " m");
    const vision::RgbView img = render_street_box(test::box_ahead({0, 0, 0}, near_m, 0.4, 0.35, 0.67, {0.25f, 0.12f, 0.05f}), 40, 0);
    vision::ObstacleParams p;
    const vision::ObstacleResult r = run(img, p);
    ASSERT_TRUE(r.status.found) << vision::to_string(r.status.reason);
    EXPECT_GT(r.nearest_v.x(), near_m - 0.15) << "standing " << r.standing_area << " edge " << r.edge_area;
    EXPECT_LT(r.nearest_v.x(), near_m + 0.05);
    // Without the rule, and without session 30's edge_trim_foot, which also ends the face there (the
    // ground between the seam and the box's other side has its grain).
    p.edge_pair_min_overlap_deg = 0;
    p.edge_trim_foot = false;
    const vision::ObstacleResult without = run(img, p);
    ASSERT_TRUE(without.status.found);
    EXPECT_LT(without.nearest_v.x(), near_m - 0.2) << "the seam is not taken for a side here without the rule";
    p.edge_trim_foot = true;
    const vision::ObstacleResult trimmed = run(img, p);
    ASSERT_TRUE(trimmed.status.found);
    EXPECT_GT(trimmed.nearest_v.x(), near_m - 0.15);
  }
}

// A light gray box found by its stereo seeds alone (on its top edge), grown down its face by brightness;
// the slab seam along the dog's line runs from its foot toward the dog, a dark line as dark as the face
// in shade, and the growth ran along it to the window's near end (seed 2 frame 246 of `--only obstacle`:
// 0.48 m nearer). With gray_growth_local a pixel's 3x3 mean must be within the tolerance too and the
// mask is opened: the line's means take in the sunlit ground beside it.
TEST_F(ObstacleStanding, AGrayFacesGrowthDoesNotRunAlongASlabSeam) {
  for (const double near_m : {1.37, 1.6}) {
    SCOPED_TRACE(testing::Message() << near_m << " m");
    const vision::RgbView img = render_street_box(test::box_ahead({0, 0, 0}, near_m, 0.4, 0.31, 0.58, {0.7f, 0.7f, 0.65f}, 0.085), 65, 150);
    vision::ObstacleParams p;
    long allocations = -1;
    const vision::ObstacleResult r = run(img, p, &allocations);
    ASSERT_TRUE(r.status.found) << vision::to_string(r.status.reason);
    EXPECT_EQ(allocations, 0);
    EXPECT_GT(r.seed_area, 0);
    EXPECT_GT(r.nearest_v.x(), near_m - 0.1);
    EXPECT_LT(r.nearest_v.x(), near_m + 0.05);
    p.gray_growth_local = false;
    p.edge_pair_uneven = false;  // without the rule, and without the uneven pairs, which place the box by its sides too
    const vision::ObstacleResult without = run(img, p);
    ASSERT_TRUE(without.status.found);
    EXPECT_LT(without.nearest_v.x(), near_m - 0.3) << "the growth does not reach the seam here without the rule";
  }
}

TEST_F(ObstacleEdges, AGrayBoxWhoseTopEdgeIsInViewIsPlacedAtItsFootBySides) {
  // A light gray box 0.55 m tall, its face in its own shade (the sun at azimuth 0 or 330 deg): the stereo
  // seeds lie along its top edge, whose rays meet the ground far behind it, and the growth by brightness
  // does not reach down its face. Without the cue it is placed 0.6 m (1.0 m away) and 1.5 m (1.3 m away)
  // behind its face, or not found (2.0 m away); with it, its sides run down from the seeds to its foot.
  for (const double near_m : {1.0, 1.3, 2.0})
    for (const double sun_az_deg : {0.0, 330.0}) {
      SCOPED_TRACE(testing::Message() << near_m << " m, sun at " << sun_az_deg << " deg");
      const vision::RgbView img = render_box(near_m, 0.55, {0.7f, 0.7f, 0.65f}, sun_az_deg);
      vision::ObstacleParams p;
      p.edge_cue = false;
      p.top_edge_fix = false;  // it places some by their top edge (component.ObstacleTopEdge.*)
      const vision::ObstacleResult without = run(img, p);
      EXPECT_TRUE(!without.status.found || without.nearest_v.x() > near_m + 0.3) << without.nearest_v.transpose();
      p.edge_cue = true;
      const vision::ObstacleResult r = run(img, p);
      ASSERT_TRUE(r.status.found) << vision::to_string(r.status.reason);
      EXPECT_GT(r.edge_area, 0);
      EXPECT_GT(r.nearest_v.x(), near_m - 0.25);
      EXPECT_LT(r.nearest_v.x(), near_m + 0.05);
      // From 0.15 m right to 0.25 m left: not narrower by more than 5 cm on a side, nor much wider.
      EXPECT_GT(r.left_v.y(), 0.25 - 0.05);
      EXPECT_LT(r.left_v.y(), 0.25 + 0.15);
      EXPECT_LT(r.right_v.y(), -0.15 + 0.05);
      EXPECT_GT(r.right_v.y(), -0.15 - 0.15);
    }
}

TEST_F(ObstacleEdges, AGrayBoxWithOneSideFoundIsPlacedByThatSideAndItsSeeds) {
  // A light gray box 0.52 m tall to the left of the way (near face 1.35 m ahead, 0.22-0.49 m left), its
  // sunlit top bright, its face in shade (seed 1 frame 28 of `eval perception --only obstacle`): the
  // stereo seeds cover the top only as far as the corridor's matches reach, so its outer side does not
  // start below them, and the face alone is not taken. Without the rule it is placed where the seeds'
  // rays meet the ground, 1.4 m behind it; with it by its inner side, across the seeds' bearings and on
  // while the face stays uniform.
  for (const auto& [el_deg, az_deg] : {std::pair{25.0, 330.0}, std::pair{40.0, 300.0}}) {
    SCOPED_TRACE(testing::Message() << "sun " << el_deg << " deg up at " << az_deg << " deg");
    const sim::Box b = test::box_ahead({0, 0, 0}, 1.35, 0.3, 0.27, 0.52, {0.7f, 0.7f, 0.65f}, 0.355);
    const vision::RgbView img = render_street_box(b, el_deg, az_deg);
    vision::ObstacleParams p;
    p.edge_seed_side = false;
    p.top_edge_fix = false;  // it places the box by its top edge (component.ObstacleTopEdge.*)
    const vision::ObstacleResult without = run(img, p);
    ASSERT_TRUE(without.status.found);
    EXPECT_GT(without.nearest_v.x(), 1.35 + 0.3 + 0.3);
    long allocations = -1;
    p.edge_seed_side = true;
    const vision::ObstacleResult r = run(img, p, &allocations);
    ASSERT_TRUE(r.status.found) << vision::to_string(r.status.reason);
    EXPECT_EQ(allocations, 0);
    EXPECT_GT(r.seed_area, 0);
    EXPECT_GT(r.edge_area, 0);
    EXPECT_NEAR(r.nearest_v.x(), 1.35, 0.1);
    EXPECT_GT(r.left_v.y(), 0.49 - 0.05);
    EXPECT_LT(r.left_v.y(), 0.49 + 0.15);
    EXPECT_LT(r.right_v.y(), 0.22 + 0.05);
    EXPECT_GT(r.right_v.y(), 0.22 - 0.15);
  }
}

TEST_F(ObstacleEdges, ATallGrayBoxWithOneSideSeenIsFoundByItAndItsUniformFace) {
  // A light gray box 0.75 m tall, 2 m ahead, taller than Mirror A's view there: no stereo seeds, the
  // ground's chroma, and one of its sides against ground as bright or its own shadow (no step). Not found
  // without the rule; with it, by the side it shows and the uniform face beside it (the ground beyond
  // the face has its grain).
  struct Case { double sun_az_deg, lat_m; };
  for (const Case k : {Case{180.0, -0.3}, Case{210.0, 0.35}}) {
    SCOPED_TRACE(testing::Message() << "sun at " << k.sun_az_deg << " deg, box centre " << k.lat_m << " m left");
    const sim::Box b = test::box_ahead({0, 0, 0}, 2.0, 0.4, 0.35, 0.75, {0.7f, 0.7f, 0.65f}, k.lat_m);
    const vision::RgbView img = render_street_box(b, 40, k.sun_az_deg);
    vision::ObstacleParams p;
    p.edge_one_side = false;
    p.edge_track_pair = false;  // with it, the side at 210 deg is found as a limb's band, and the two pair
    EXPECT_FALSE(run(img, p).status.found);
    p.edge_track_pair = true;
    long allocations = -1;
    p.edge_one_side = true;
    const vision::ObstacleResult r = run(img, p, &allocations);
    ASSERT_TRUE(r.status.found) << vision::to_string(r.status.reason);
    EXPECT_EQ(allocations, 0);
    EXPECT_EQ(r.seed_area, 0);
    EXPECT_GT(r.edge_area, 0);
    EXPECT_NEAR(r.nearest_v.x(), 2.0, 0.1);
    EXPECT_NEAR(r.left_v.y(), k.lat_m + 0.175, 0.08);
    EXPECT_NEAR(r.right_v.y(), k.lat_m - 0.175, 0.08);
  }
}

// A gray box with the sun nearly behind it: its shadow runs toward the dog, and the shadow's sides run
// down from the box's sides along their own bearings, with no turn to end them (edge_min_turn), so the
// face between them reached down over the shadow (placed up to 0.52 m nearer). With edge_trim_foot the
// face ends where the rows between its sides stop being uniform (the shadowed ground has its grain):
// for a pair, down from the farther side's foot; for a side beside the seeds, the busy rows at the bottom
// taken off. Light gray boxes 0.45 and 0.8 m tall, 1.4 and 1.8 m ahead, the sun 40 deg up within 16 deg
// of straight behind them.
TEST_F(ObstacleEdges, AFaceEndsWhereItsSidesRunOnDownTheirShadowsEdges) {
  double worst_near_without = -1, worst_near = -1, worst_far = -1;
  int found_without = 0, found = 0;
  for (const double sun_az_deg : {0.0, 8.0, 352.0, 16.0, 344.0})
    for (const double near_m : {1.4, 1.8})
      for (const double height_m : {0.45, 0.8}) {
        SCOPED_TRACE(testing::Message() << "sun " << sun_az_deg << " near " << near_m << " height " << height_m);
        const sim::Box b = test::box_ahead({0, 0, 0}, near_m, 0.4, 0.4, height_m, {0.7f, 0.7f, 0.65f}, 0.05);
        const vision::RgbView img = render_street_box(b, 40, sun_az_deg);
        vision::ObstacleParams off;
        off.edge_trim_foot = false;
        const vision::ObstacleResult a = run(img, off);
        long allocations = -1;
        const vision::ObstacleResult r = run(img, vision::ObstacleParams{}, &allocations);
        found_without += a.status.found;
        if (a.status.found) worst_near_without = std::max(worst_near_without, near_m - a.nearest_v.x());
        if (!r.status.found) continue;
        ++found;
        EXPECT_EQ(allocations, 0);
        worst_near = std::max(worst_near, near_m - r.nearest_v.x());
        worst_far = std::max(worst_far, r.nearest_v.x() - near_m);
      }
  // Measured: 17 of 20 found both ways; without the rule up to 0.52 m nearer, with it at most 0.10 m
  // nearer and 0.02 m farther.
  EXPECT_EQ(found, found_without);
  EXPECT_GE(found, 14);
  EXPECT_GT(worst_near_without, 0.4);
  EXPECT_LE(worst_near, 0.12);
  EXPECT_LE(worst_far, 0.05);
}

// A light gray box standing in a wall's shadow band that runs obliquely away toward the sun: its face
// in shade is as dark as the shaded ground behind its lower part, so its sides show only higher up,
// against the lit ground beyond the band, and their runs end mid-face. Without edge_extend_foot the
// face was placed where those runs end, behind the box (`eval perception --only obstacle` seed 14
// frame 386: 2.40 m for a box 1.40 m ahead); with it the face goes on down while its rows stay uniform,
// to the box's foot (the shaded ground in front has its grain). Boxes 0.75 m tall, the sun 40 deg up.
TEST_F(ObstacleEdges, AFaceInAShadowBandIsPlacedAtItsFootNotWhereItsSidesFade) {
  int found = 0, found_without = 0, cases = 0;
  double worst_far_without = -1, worst_far = -1, worst_near = -1;
  for (const double near_m : {1.4, 1.8})
    for (const double az_deg : {35.0, -35.0, 20.0})
      for (const double lat_m : {-0.3, 0.3}) {
        SCOPED_TRACE(testing::Message() << "near " << near_m << " sun azimuth " << az_deg << " lat " << lat_m);
        sim::Scene s = street();
        s.light.sun_elevation_deg = 40;
        s.light.sun_azimuth_deg = az_deg;
        const double az = az_deg * std::numbers::pi / 180, cx = near_m + 0.2 + 4.0 * std::cos(az), cy = lat_m + 4.0 * std::sin(az);
        const double tx = -std::sin(az) * 0.4, ty = std::cos(az) * 0.4;  // the wall across the sun, 0.8 m wide
        s.walls.push_back({{cx - tx, cy - ty}, {cx + tx, cy + ty}, 8.0, 0.2, {0.5f, 0.5f, 0.5f}});
        s.boxes.push_back(test::box_ahead({0, 0, 0}, near_m, 0.4, 0.35, 0.75, {0.7f, 0.7f, 0.65f}, lat_m));
        vision::ObstacleParams off;
        off.edge_extend_foot = false;
        const WithAndWithout both = run_with_and_without(render_scene(s), off);
        const vision::ObstacleResult& a = both.without;
        const vision::ObstacleResult& r = both.with;
        ++cases;
        found_without += a.status.found;
        if (a.status.found) worst_far_without = std::max(worst_far_without, a.nearest_v.x() - near_m);
        if (!r.status.found) continue;
        ++found;
        EXPECT_EQ(both.allocations, 0);
        worst_far = std::max(worst_far, r.nearest_v.x() - near_m);
        worst_near = std::max(worst_near, near_m - r.nearest_v.x());
      }
  std::printf("found %d of %d (without the rule %d), farther by at most %.2f m (without %.2f), nearer by at most %.2f m\n", found, cases,
              found_without, worst_far, worst_far_without, worst_near);
  // Measured: 10 of the 12 found both ways (a box whose background is shaded on both sides up to the
  // view's top shows no side), without the rule up to 0.19 m farther, with it 0.01 m, never nearer.
  EXPECT_GE(found, found_without);
  EXPECT_GE(found, cases / 2);
  EXPECT_GT(worst_far_without, 0.1) << "no case shows what the rule is for";
  EXPECT_LE(worst_far, 0.05);
  EXPECT_LE(worst_near, 0.10);
}

// A light gray bin 0.55 m across whose nearest point is near_m ahead of the dog, lat_m to its left.
sim::Bin gray_bin(double near_m, double lat_m, double height_m) {
  sim::Bin b;
  b.diameter_m = 0.55;
  b.height_m = height_m;
  b.color = {0.7f, 0.7f, 0.65f};
  b.pos_gcs = {near_m + 0.275, lat_m};
  return b;
}
// What a rule does over a scan of poses: found without and with it, lost, and how far the gained ones
// lie from the thing's nearest point (near_m; 0.07 m more at 0.2 m aside, from the vehicle centre).
struct RuleScan {
  int cases = 0, found_old = 0, found = 0, lost = 0;
  double worst_gained_m = 0;
  void add(const auto& both, double near_m) {  // a WithAndWithout
    const vision::ObstacleResult& a = both.without;
    const vision::ObstacleResult& r = both.with;
    ++cases;
    found_old += a.status.found;
    found += r.status.found;
    lost += a.status.found && !r.status.found;
    if (r.status.found) {
      EXPECT_EQ(both.allocations, 0);
    }
    if (r.status.found && !a.status.found) worst_gained_m = std::max(worst_gained_m, std::abs(r.nearest_v.x() - near_m));
  }
};

// A light gray bin 0.85 m tall, 0.55 m across, 1.0 or 1.3 m ahead, under a high sun: its lit face is the
// ground's colour and brightness (no stereo seeds, no standing outline), and its sides are its limbs'
// shading against the ground, whose step changes sign where the ground behind them changes (its shadow,
// lit ground) and whose runs break off (`eval perception --only obstacle` seed 13 frame 128: a gray bin
// 1.18 m ahead not found). Three rules of the vertical-edge cue: a side from the view's top starts
// within 3 deg of it (edge_top_start_cells: below a change of sign), of two runs of one side one that
// started below the view's top gives way to one starting nearer it, and two sides whose feet lie farther apart than a thing is deep still pair
// when the uniform face between them reaches the nearer foot (edge_pair_uneven).
TEST_F(ObstacleEdges, AGrayBinUnderAHighSunIsFoundBySidesThatChangeSignOrBreakOff) {
  RuleScan scan;
  for (const double el : {50.0, 65.0})
    for (const double az : {90.0, 120.0, 150.0, 180.0, 210.0, 240.0, 270.0})
      for (const double near_m : {1.0, 1.3})
        for (const double lat_m : {-0.2, 0.2}) {
          SCOPED_TRACE(testing::Message() << "sun " << el << " deg up at " << az << ", bin " << near_m << " m ahead, " << lat_m << " m left");
          sim::Scene s = street();
          s.light.sun_elevation_deg = el;
          s.light.sun_azimuth_deg = az;
          s.bins.push_back(gray_bin(near_m, lat_m, 0.85));
          vision::ObstacleParams old;
          old.edge_top_start_cells = 2;
          old.edge_pair_uneven = false;
          scan.add(run_with_and_without(render_scene(s), old), near_m);
        }
  // Measured: 32 of 56 found without the rules, 45 with them, none lost, those gained placed within
  // 0.15 m of the bin's nearest point (session 32); with session 33's edge_track_pair on in both
  // halves, 35 and 48.
  std::printf("found %d of %d (without the rules %d), lost %d, gained within %.2f m\n", scan.found, scan.cases, scan.found_old, scan.lost,
              scan.worst_gained_m);
  EXPECT_EQ(scan.lost, 0);
  EXPECT_GE(scan.found, scan.found_old + 8);
  EXPECT_LE(scan.worst_gained_m, 0.2);
}

// The same gray bin farther off, 2.2 or 2.4 m ahead, where Mirror A's view reaches only its lower part:
// in its own shade, its limb is a dark band a cell (0.5 deg) wide between the lit ground and its face, so
// the side's step has the other sign in the next cell, and in the three cells a side is followed in it
// was outvoted (`eval perception --only obstacle` seed 24 frame 264: a bin 0.75 m tall at 2.41 m not
// found). edge_track_pair holds the side in two of the three cells; a seam through the dog's foot point
// (the street has one along its line) is such a band too, but one of its edges runs on below the
// other's end (or ends above it), or both go on again below a painted line that crosses them, which a
// limb's do not.
TEST_F(ObstacleEdges, AFarGrayBinsLimbInItsOwnShadeIsASideButASeamIsNot) {
  RuleScan scan;
  int false_alarms = 0;
  for (const double el : {50.0, 65.0})
    for (const double az : {90.0, 120.0, 150.0, 180.0, 210.0, 240.0, 270.0}) {
      sim::Scene s = street();
      s.light.sun_elevation_deg = el;
      s.light.sun_azimuth_deg = az;
      // The street alone under this sun: its seam along the dog's line is no side.
      const vision::ObstacleResult empty = run(render_scene(s), vision::ObstacleParams{});
      false_alarms += empty.status.found;
      EXPECT_FALSE(empty.status.found) << "sun " << el << " deg up at " << az << ": " << empty.nearest_v.transpose();
      for (const double near_m : {2.2, 2.4})
        for (const double lat_m : {-0.2, 0.2}) {
          SCOPED_TRACE(testing::Message() << "sun " << el << " deg up at " << az << ", bin " << near_m << " m ahead, " << lat_m << " m left");
          sim::Scene sb = s;
          sb.bins.push_back(gray_bin(near_m, lat_m, 0.8));
          vision::ObstacleParams old;
          old.edge_track_pair = false;
          scan.add(run_with_and_without(render_scene(sb), old), near_m);
        }
    }
  std::printf("found %d of %d (without the rule %d), lost %d, gained within %.2f m; the street alone found in %d of 14 lights\n",
              scan.found, scan.cases, scan.found_old, scan.lost, scan.worst_gained_m, false_alarms);
  EXPECT_EQ(scan.lost, 0);
  EXPECT_GT(scan.found, scan.found_old) << "no case shows what the rule is for";
  EXPECT_LE(scan.worst_gained_m, 0.2);
}

// A brown box before the red curb: brown's hue range (24 +- 25 deg) holds the red curb's hue, and where
// the box stands before the curb in the image the hue growth ran on into the curb, whose pixels in the
// corridor (the dog turned 10 deg toward it) made the nearest point the corridor's edge (`eval perception
// --only obstacle` lost 6 brown boxes so on seeds 1 and 2). With the route's curb colour kept out of
// the growth the box is where it stands; a red box is still grown by its own colour, the curb's.
// The curb's colour as teaching learns it: 5x5-uniform samples of the street's curb in Mirror A from `pose`.
bool learn_street_curb(sim::Renderer& renderer, std::vector<std::uint8_t>& rgb, const sim::Scene& s, const sim::Pose2& pose,
                       vision::HueSatRange& curb_colour) {
  sim::World world(s);
  sim::GroundTruth gt;
  renderer.render(world, pose, 8.0f, 3, rgb, &gt);
  const auto is_curb = [&](int j) {
    return gt.mirror[static_cast<std::size_t>(j)] == 1 && gt.object[static_cast<std::size_t>(j)] < world.objects().size() &&
           world.objects()[gt.object[static_cast<std::size_t>(j)]].cls == sim::ObjectClass::curb;
  };
  std::vector<std::uint8_t> sample;
  for (int r = 2; r < 1198; r += 3)
    for (int c = 2; c < 1598; c += 3) {
      bool all = true;
      for (int dr = -2; dr <= 2 && all; ++dr)
        for (int dc = -2; dc <= 2 && all; ++dc) all = is_curb((r + dr) * 1600 + c + dc);
      if (!all) continue;
      const std::size_t i = 3 * static_cast<std::size_t>(r * 1600 + c);
      sample.insert(sample.end(), rgb.begin() + static_cast<long>(i), rgb.begin() + static_cast<long>(i) + 3);
    }
  return vision::learn_hue_sat(sample, curb_colour) && !curb_colour.any_hue;
}

TEST_F(ObstacleStanding, ABrownBoxBeforeTheRedCurbIsNotGrownIntoTheCurb) {
  // Turned 15 deg toward the curb (at 10 deg the standing cue's low form, when on, takes the box's own
  // region before the vertical-edge cue's face that touches the curb, and the growth keeps off the curb
  // without its colour at 1.2-1.5 m; at 15 deg it does not, from 1.0 to 2.4 m).
  const sim::Pose2 pose{0, 0.05, 15 * std::numbers::pi / 180};
  vision::HueSatRange curb_colour;
  ASSERT_TRUE(learn_street_curb(*renderer_, rgb_, street(), pose, curb_colour));
  int misplaced_without = 0;
  for (const double ahead_m : {1.2, 1.45, 1.7}) {
    sim::Scene s = street();
    s.boxes.push_back(test::box_ahead(pose, ahead_m, 0.3, 0.35, 0.35, {0.6f, 0.3f, 0.1f}));
    sim::World world(s);
    renderer_->render(world, pose, 8.0f, 4, rgb_);
    const vision::RgbView img{rgb_.data(), 1600, 1200, 4800};
    vision::ObstacleParams p;
    p.curb_colour = curb_colour;
    long allocations = -1;
    const vision::ObstacleResult r = run(img, p, &allocations);
    EXPECT_EQ(allocations, 0);
    ASSERT_TRUE(r.status.found) << ahead_m << " m: " << vision::to_string(r.status.reason);
    // Its near face: ahead_m ahead, from 0.175 m right to 0.175 m left.
    EXPECT_NEAR(r.nearest_v.x(), ahead_m, 0.1) << ahead_m << " m";
    EXPECT_LT(r.left_v.y(), 0.175 + 0.15) << ahead_m << " m: reaches toward the curb";
    EXPECT_GT(r.left_v.y(), 0.175 - 0.08) << ahead_m << " m";
    const vision::ObstacleResult off = run(img, vision::ObstacleParams{});
    misplaced_without += !off.status.found || std::abs(off.nearest_v.x() - ahead_m) > 0.3 || off.left_v.y() > 0.5;
    std::printf("%.2f m ahead: near (%.2f, %.2f) left %.2f right %.2f; without the curb's colour: found %d near (%.2f, %.2f) left %.2f\n", ahead_m, r.nearest_v.x(),
                r.nearest_v.y(), r.left_v.y(), r.right_v.y(), off.status.found, off.nearest_v.x(), off.nearest_v.y(), off.left_v.y());
  }
  EXPECT_GT(misplaced_without, 0) << "no pose needs the curb's colour: the test does not show what it is for";
  // A box of the curb's own colour: the growth cannot tell them apart, and is not cut (as without it).
  {
    sim::Scene s = street();
    s.boxes.push_back(test::box_ahead(pose, 1.45, 0.3, 0.35, 0.35, s.curb.color));
    sim::World world(s);
    renderer_->render(world, pose, 8.0f, 4, rgb_);
    const vision::RgbView img{rgb_.data(), 1600, 1200, 4800};
    vision::ObstacleParams p;
    p.curb_colour = curb_colour;
    const vision::ObstacleResult with = run(img, p), without = run(img, vision::ObstacleParams{});
    ASSERT_TRUE(with.status.found);
    EXPECT_EQ(with.area, without.area);
    EXPECT_EQ(with.nearest_v, without.nearest_v);
  }
}

// A red hydrant by the red curb, seen ahead while the dog is turned toward the curb (back from a
// detour): its colour is the curb's, so the colour cannot keep the hue growth off the curb, and from a
// face the vertical edges found the growth ran along the curb to where it enters the corridor (default
// variant 1015 so reported it 1.5 m nearer and reaching the corridor's edge, and stepped around
// nothing). A face found with its sides grows only within its bearings and 3 deg beyond.
TEST_F(ObstacleStanding, ARedHydrantByTheRedCurbIsNotGrownAlongTheCurb) {
  vision::HueSatRange curb_colour;
  ASSERT_TRUE(learn_street_curb(*renderer_, rgb_, street(), {0, 0, 0}, curb_colour));
  int faces = 0, along_without = 0;
  for (const double ahead_m : {2.3, 2.6, 2.9})
    for (const double sun_az_deg : {150.0, 60.0}) {
      sim::Scene s = street();
      s.light.sun_azimuth_deg = sun_az_deg;
      const double hx = 3.0, hy = 0.72, r_m = 0.125;  // 0.28 m inside the curb, as in the default scene
      s.hydrants.push_back({{hx, hy}});
      // Turned toward the curb so that the hydrant is straight ahead at ahead_m (its axis).
      const double th = std::asin((hy - (-0.1)) / ahead_m);
      const sim::Pose2 pose{hx - ahead_m * std::cos(th), -0.1, th};
      sim::World world(s);
      renderer_->render(world, pose, 8.0f, 5, rgb_);
      const vision::RgbView img{rgb_.data(), 1600, 1200, 4800};
      vision::ObstacleParams p;
      p.curb_colour = curb_colour;
      long allocations = -1;
      const vision::ObstacleResult r = run(img, p, &allocations);
      EXPECT_EQ(allocations, 0);
      vision::ObstacleParams unbounded = p;
      unbounded.curb_coloured_margin_deg = 180;
      const vision::ObstacleResult u = run(img, unbounded);
      std::printf("%.1f m, sun %.0f deg: found %d seeds %d standing %d edge %d near (%.2f, %.2f) left %.2f right %.2f; unbounded near (%.2f, %.2f) left %.2f\n",
                  ahead_m, sun_az_deg, r.status.found, r.seed_area, r.standing_area, r.edge_area, r.nearest_v.x(), r.nearest_v.y(), r.left_v.y(),
                  r.right_v.y(), u.nearest_v.x(), u.nearest_v.y(), u.left_v.y());
      if (!r.status.found) continue;
      faces += r.seed_area == 0;
      // Where it stands: its near face ahead_m - r_m ahead; across, its body within 8 cm on each side and
      // not on along the curb (the 3 deg take in the curb just behind it on the curb's side: up to 0.28 m).
      EXPECT_NEAR(r.nearest_v.x(), ahead_m - r_m, 0.15) << ahead_m << " m, sun " << sun_az_deg;
      EXPECT_LT(r.left_v.y(), r_m + 0.2) << ahead_m << " m, sun " << sun_az_deg << ": reaches along the curb";
      EXPECT_GT(r.left_v.y(), r_m - 0.08) << ahead_m << " m, sun " << sun_az_deg;
      EXPECT_LT(r.right_v.y(), -r_m + 0.08) << ahead_m << " m, sun " << sun_az_deg;
      EXPECT_GT(r.right_v.y(), -r_m - 0.12) << ahead_m << " m, sun " << sun_az_deg;
      along_without += u.status.found && (u.nearest_v.x() < ahead_m - r_m - 0.3 || u.left_v.y() > 0.5);
    }
  ASSERT_GT(faces, 0) << "no hydrant found by a face without stereo seeds: the test does not reach the bound";
  EXPECT_GT(along_without, 0) << "unbounded, no growth ran along the curb: the test does not show what the bound is for";
}

}  // namespace
}  // namespace gd
