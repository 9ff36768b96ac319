// Odometry calibration (eqs 4.1, 4.2, derived) against synthetic truth, the arrival principles of Fig 4.1,
// steering, curb following (Alg 6.3) and avoidance nodes (Fig 6.15).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mission/guidance.hpp"
#include "mission/localization.hpp"

namespace gd {
namespace {
using mission::Vec2;

TEST(Localization, HeadingFromTheCurbRecoversTheTrueHeading) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-M_PI, M_PI), e(-0.2, 0.2);
  for (int k = 0; k < 1000; ++k) {
    const double curb_gcs = u(rng), taught_heading = u(rng), true_heading = mission::wrap_angle(taught_heading + e(rng));
    // Taught: the curb seen at (curb - taught heading); now, turned to the taught heading by odometry that
    // is off, the vehicle really points at true_heading and sees (curb - true heading).
    const double taught_angle = mission::wrap_angle(curb_gcs - taught_heading), measured = mission::wrap_angle(curb_gcs - true_heading);
    EXPECT_NEAR(mission::wrap_angle(mission::heading_from_curb(taught_heading, taught_angle, measured) - true_heading), 0.0, 1e-12);
  }
}

TEST(Localization, PositionFromALandmarkRecoversTheTruePosition) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-20, 20), h(-M_PI, M_PI);
  for (int k = 0; k < 1000; ++k) {
    const Vec2 x{u(rng), u(rng)}, c{u(rng), u(rng)};
    const double hd = h(rng);
    // What the vehicle measures: the landmark in its own frame.
    const double dx = c.x - x.x, dy = c.y - x.y;
    const Vec2 l{std::cos(hd) * dx + std::sin(hd) * dy, -std::sin(hd) * dx + std::cos(hd) * dy};
    const Vec2 got = mission::position_from_landmark(c, l, hd);
    EXPECT_NEAR(got.x, x.x, 1e-9);
    EXPECT_NEAR(got.y, x.y, 1e-9);
  }
}

TEST(Guidance, ArrivalByEitherPrinciple) {
  const Vec2 a{0, 0}, b{10, 0};
  EXPECT_TRUE(mission::arrived({9.9, 0.05}, a, b));     // (a) within thr1
  EXPECT_TRUE(mission::arrived({10.02, 0.4}, a, b));    // (b) projection past the node, off to the side
  EXPECT_FALSE(mission::arrived({9.0, 0.0}, a, b));
  EXPECT_FALSE(mission::arrived({9.9, 0.4}, a, b));     // beside, not yet level with it
}

TEST(Guidance, SteerTurnsFirstThenDrives) {
  const mission::Command behind = mission::steer_to({0, 0, 0}, {-5, 0.1});
  EXPECT_EQ(behind.v_m_s, 0.0);
  EXPECT_GT(std::abs(behind.w_rad_s), 0.5);
  const mission::Command left = mission::steer_to({0, 0, 0}, {5, 1});
  EXPECT_GT(left.v_m_s, 0.3);
  EXPECT_GT(left.w_rad_s, 0.0);
  const mission::Command right = mission::steer_to({0, 0, 0}, {5, -1});
  EXPECT_LT(right.w_rad_s, 0.0);
}

TEST(Guidance, CurbFollowingKeepsTheSafeBand) {
  const double d1 = 0.4, d2 = 0.7, five = 5 * M_PI / 180;
  struct Case { double heading, dist; int side; double change; bool slow; };
  const Case cases[] = {
      {0.02, 0.55, +1, 0.02, false},   // in the band: parallel to the curb
      {-0.03, 0.55, -1, -0.03, false},
      {0.0, 0.9, +1, +five, true},     // too far from a curb on the left: turn left, slow
      {-0.05, 0.9, +1, 0.0, true},     // ... already heading toward it: keep
      {0.0, 0.2, +1, -five, true},     // too close: turn away
      {0.05, 0.2, +1, 0.0, true},      // ... already heading away: keep
      {0.0, 0.9, -1, -five, true},     // curb on the right, too far: turn right
      {0.0, 0.2, -1, +five, true},
  };
  for (const Case& c : cases) {
    const mission::CurbFollow f = mission::follow_curb(c.heading, c.dist, d1, d2, c.side);
    EXPECT_NEAR(f.heading_change_rad, c.change, 1e-12) << c.heading << " " << c.dist << " " << c.side;
    EXPECT_EQ(f.slow, c.slow);
  }
}

TEST(Guidance, AvoidanceNodeStaysOnTheSidewalkOrReportsBlocked) {
  const Vec2 a{0, 0}, b{10, 0};
  Vec2 n;
  // Curb on the left 0.8 m away, 1.2 m of sidewalk on the right: pass on the right.
  ASSERT_TRUE(mission::avoidance_node(a, b, {5, 0.1}, 0.7, 0.25, +1, 0.8, 1.2, n));
  EXPECT_NEAR(n.x, 5.0, 1e-9);
  EXPECT_NEAR(n.y, 0.1 - 0.7, 1e-9);
  // An obstacle on the right edge: the right has no room, the left (toward the curb) does.
  ASSERT_TRUE(mission::avoidance_node(a, b, {5, -0.8}, 0.6, 0.25, +1, 0.8, 1.2, n));
  EXPECT_NEAR(n.y, -0.8 + 0.6, 1e-9);
  // Wide obstacle in the middle of a narrow sidewalk: blocked.
  EXPECT_FALSE(mission::avoidance_node(a, b, {5, 0.0}, 0.9, 0.25, +1, 0.6, 0.6, n));
  // Mirror image with the curb on the right.
  ASSERT_TRUE(mission::avoidance_node(a, b, {5, -0.1}, 0.7, 0.25, -1, 0.8, 1.2, n));
  EXPECT_NEAR(n.y, -0.1 + 0.7, 1e-9);
}

}  // namespace
}  // namespace gd
