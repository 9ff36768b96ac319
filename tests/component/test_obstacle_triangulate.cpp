// The obstacle detector's top-edge triangulation on rendered frames, against the scene's truth: a light
// gray box's near top edge, found in both mirrors along the radial line, is placed where it stands
// (through the site calibration, not the simulator's optics); and a gray box seen only by its top's
// stereo seeds is placed at its face, where without the triangulation it lies where their rays meet the
// ground, far behind.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "obstacle_street.hpp"
#include "vision/obstacle_triangulate.hpp"

namespace gd {
namespace {

using ObstacleTopEdge = ObstacleStanding;

TEST_F(ObstacleTopEdge, ATopEdgeSeenByBothMirrorsIsPlacedWhereItStands) {
  const vision::PixelWindow& w = lut_->window();
  int placed = 0, seen = 0;
  for (const double near_m : {1.0, 1.4, 1.9})
    for (const double height_m : {0.25, 0.4, 0.55}) {
      // The sun behind the dog's right: the top lit, the face toward the dog in its own light, both
      // seen against the ground.
      const vision::RgbView img = render_box(near_m, height_m, {0.7f, 0.7f, 0.68f}, 200);
      // The middle of the near top edge (vehicle frame) and where the detector starts from: its lowest
      // stereo seed, the Mirror A pixel whose ground point Mirror B sees past that edge (B's ray
      // through the edge meets the ground there; by the simulator's optics, the truth). Its ground
      // match in B (the detector's table) then looks at the edge.
      const sim::Vec3 edge_v{near_m, 0.05, height_m};
      const sim::Vec3 fb_v = optics_->m_to_v(optics_->focus(sim::MirrorId::b));
      const sim::Vec3 ground_v = fb_v + (edge_v - fb_v) * (fb_v.z / (fb_v.z - edge_v.z));
      double col = 0, row = 0;
      // At 1.9 m an edge 0.55 m up is above Mirror A's view.
      if (!optics_->project(sim::MirrorId::a, optics_->v_to_m(edge_v), col, row)) continue;
      ASSERT_TRUE(optics_->project(sim::MirrorId::a, optics_->v_to_m(ground_v), col, row)) << near_m << " m, " << height_m << " m up";
      ++seen;
      const int c = static_cast<int>(std::lround(col)), r = static_cast<int>(std::lround(row));
      ASSERT_TRUE(c >= w.col0 && c < w.col1 && r >= w.row0 && r < w.row1) << near_m << " m, " << height_m << " m up";
      const vision::GroundMatchLut::Entry& e = lut_->at(c - w.col0, r - w.row0);
      ASSERT_GE(e.index, 0) << near_m << " m, " << height_m << " m up";
      vision::TriangulatedStep t;
      const bool ok = vision::triangulate_step(img, *rays_, c, r, e.index % 1600, e.index / 1600, 0.05, 1.2, 5.0, t);
      std::printf("box %.1f m, %.2f m up: %s at (%.3f, %.3f, %.3f), step %.0f\n", near_m, height_m, ok ? "placed" : "not placed", t.point_v.x(),
                  t.point_v.y(), t.point_v.z(), t.step);
      if (!ok) continue;
      ++placed;
      // Within 5 cm ahead and up (the calibration's error and a pixel of B at 2 m); across, on the edge.
      EXPECT_NEAR(t.point_v.x(), near_m, 0.05) << height_m << " m up";
      EXPECT_NEAR(t.point_v.z(), height_m, 0.05) << near_m << " m";
      EXPECT_GT(t.point_v.y(), -0.15) << near_m << " m, " << height_m << " m up";
      EXPECT_LT(t.point_v.y(), 0.25) << near_m << " m, " << height_m << " m up";
    }
  EXPECT_GE(seen, 8);
  EXPECT_GE(placed, seen - 1) << "of " << seen << " edges in Mirror A's view";
}

TEST_F(ObstacleTopEdge, AGrayBoxSeenByItsTopAloneIsPlacedAtItsFace) {
  // A light gray box with its face toward the dog in shade (the sun behind it): the face is darker than
  // the sunlit top, so the growth by brightness stops at the top edge, and the face is as uniform as
  // the ground in both mirrors, so only the top has stereo seeds. Without the triangulation it is
  // placed where the top's rays meet the ground, far behind its face (seed 1's frame 192 of `eval
  // perception --only obstacle`: 2.59 m for a face at 1.42 m).
  int shown = 0;
  for (const double near_m : {1.2, 1.4, 1.6})
    for (const double sun_az_deg : {110.0, 120.0, 130.0}) {
      const sim::Box b = test::box_ahead({0, 0, 0}, near_m, 0.4, 0.5, 0.45, {0.7f, 0.7f, 0.68f}, 0.1);
      const vision::RgbView img = render_street_box(b, 35, sun_az_deg);
      vision::ObstacleParams p;
      p.top_edge_fix = false;
      const vision::ObstacleResult without = run(img, p);
      p.top_edge_fix = true;
      long allocations = -1;
      const vision::ObstacleResult r = run(img, p, &allocations);
      std::printf("box at %.1f m, sun %.0f deg: without found %d seeds %d standing %d edge %d near (%.2f, %.2f); with near (%.2f, %.2f) left %.2f right %.2f\n",
                  near_m, sun_az_deg, without.status.found, without.seed_area, without.standing_area, without.edge_area, without.nearest_v.x(),
                  without.nearest_v.y(), r.nearest_v.x(), r.nearest_v.y(), r.left_v.y(), r.right_v.y());
      EXPECT_EQ(allocations, 0);
      ASSERT_TRUE(r.status.found) << near_m << " m, sun " << sun_az_deg;
      // The rule is for what the stereo seeds found alone (a face by its sides has its own foot).
      if (without.standing_area > 0 || without.edge_area > 0) continue;
      // Never farther than without (the triangulation only moves the bottom in); placed behind the face
      // without it, at the face with it. (Placed nearer, where the growth by brightness ran on over a
      // ground as bright toward the dog, it stays so: sun 130 deg.)
      EXPECT_LE(r.nearest_v.x(), without.nearest_v.x() + 1e-9);
      if (without.nearest_v.x() < near_m + 0.1) continue;
      EXPECT_NEAR(r.nearest_v.x(), near_m, 0.1) << "sun " << sun_az_deg;
      EXPECT_LT(r.left_v.y(), 0.35 + 0.1) << near_m << " m, sun " << sun_az_deg;
      EXPECT_GT(r.right_v.y(), -0.15 - 0.1) << near_m << " m, sun " << sun_az_deg;
      shown += without.status.found && without.nearest_v.x() > near_m + 0.3;
    }
  EXPECT_GT(shown, 0) << "no box placed behind its face without the triangulation: the test does not show what it is for";
}

}  // namespace
}  // namespace gd
