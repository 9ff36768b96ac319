// Teaching tasks: Alg 3.2 (landmark position and pose) from noisy observations at several poses, and
// Alg 3.3 (a fixed obstacle from clicked point pairs) through a calibration's exact pixel <-> ray mapping.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "../synthetic_calibration.hpp"
#include "mission/teach_tasks.hpp"
#include "vision/omni_geometry.hpp"

namespace gd {
namespace {
using mission::Pose2;
using mission::Vec2;

Vec2 truth_to_vehicle(const Pose2& p, const Vec2& g) {
  const double c = std::cos(p.heading_rad), s = std::sin(p.heading_rad), dx = g.x - p.x_m, dy = g.y - p.y_m;
  return {c * dx + s * dy, -s * dx + c * dy};
}

TEST(TeachTasks, LandmarkIsTheMeanAndThePoseTheNearestWithTheMedianHeading) {
  const Vec2 hydrant{12.0, 0.72};
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0, 0.01);
  std::vector<mission::LandmarkObservation> obs;
  const Pose2 positions[] = {{10.0, 0.0, 0}, {10.8, 0.05, 0}, {9.5, -0.1, 0}};
  for (const Pose2& p : positions)
    for (double h : {-0.2, 0.0, 0.15})      // J orientations
      for (int k = 0; k < 3; ++k) {         // K images
        const Pose2 ph{p.x_m, p.y_m, h};
        Vec2 l = truth_to_vehicle(ph, hydrant);
        l.x += noise(rng);
        l.y += noise(rng);
        obs.push_back({ph, l});
      }
  mission::LearnedLandmark out;
  std::string why;
  ASSERT_TRUE(mission::learn_landmark(obs, out, why)) << why;
  EXPECT_NEAR(out.position_gcs.x, 12.0, 0.01);
  EXPECT_NEAR(out.position_gcs.y, 0.72, 0.01);
  EXPECT_EQ(out.positions, 3);
  EXPECT_EQ(out.observations, 27);
  EXPECT_DOUBLE_EQ(out.vehicle_pose.x_m, 10.8);  // the nearest of the three positions
  EXPECT_NEAR(out.vehicle_pose.heading_rad, 0.0, 1e-12);  // the median of -0.2, 0, 0.15
  EXPECT_LT(out.spread_m, 0.03);
  std::vector<mission::LandmarkObservation> none;
  EXPECT_FALSE(mission::learn_landmark(none, out, why));
  EXPECT_FALSE(why.empty());
}

// Two of eight sightings are strays (taken while the dog turned: 0.4 m and 0.25 m off): the position is
// the mean of the six that agree, and the spread still shows the trainer the strays. Under half agreeing,
// the mean of all.
TEST(TeachTasks, StraySightingsAreLeftOutOfTheLandmarkPosition) {
  const Vec2 pole{20.0, 1.0};
  std::vector<mission::LandmarkObservation> obs;
  for (int k = 0; k < 8; ++k) {
    const Pose2 p{18.3, 0.1, -0.1 + 0.03 * k};
    Vec2 l = truth_to_vehicle(p, pole);
    l.x += 0.004 * ((k % 3) - 1);
    if (k == 3) l.x += 0.4;
    if (k == 6) { l.x += 0.2; l.y += 0.15; }
    obs.push_back({p, l});
  }
  mission::LearnedLandmark out;
  std::string why;
  ASSERT_TRUE(mission::learn_landmark(obs, out, why)) << why;
  EXPECT_EQ(out.agreeing, 6);
  EXPECT_NEAR(out.position_gcs.x, 20.0, 0.005);
  EXPECT_NEAR(out.position_gcs.y, 1.0, 0.005);
  EXPECT_GT(out.spread_m, 0.1);
  // Every sighting at its own place (none within 5 cm of the median of the others): all count.
  std::vector<mission::LandmarkObservation> scattered;
  for (int k = 0; k < 5; ++k) {
    const Pose2 p{18.3, 0.1, 0};
    Vec2 l = truth_to_vehicle(p, pole);
    l.x += 0.2 * (k - 2);
    scattered.push_back({p, l});
  }
  ASSERT_TRUE(mission::learn_landmark(scattered, out, why)) << why;
  EXPECT_EQ(out.agreeing, 5);
  EXPECT_NEAR(out.position_gcs.x, 20.0, 1e-9);
}

TEST(TeachTasks, FixedObstacleFromClickedPairs) {
  const vision::PanoCalibration cal = test::synthetic_calibration(4.0);
  // Points on a sewer cover's handle, 1.6 m ahead and 0.4 m left, a few cm up; the dog at (20, 1, 0.3 rad).
  const Pose2 pose{20, 1, 0.3};
  std::vector<mission::ClickedPair> pairs;
  std::vector<Eigen::Vector3d> pts_v = {{1.6, 0.40, 0.05}, {1.7, 0.35, 0.05}, {1.55, 0.45, 0.04}};
  for (const Eigen::Vector3d& pv : pts_v) {
    const Eigen::Vector3d pm = vision::vehicle_to_mirror(cal.mount, pv), pb = pm - vision::focus_b_m(cal.mount);
    mission::ClickedPair c;
    ASSERT_TRUE(cal.ray_to_pixel(vision::Mirror::a, std::atan2(pm.z(), std::hypot(pm.x(), pm.y())), std::atan2(pm.y(), pm.x()), c.col_a_px, c.row_a_px));
    ASSERT_TRUE(cal.ray_to_pixel(vision::Mirror::b, std::atan2(pb.z(), std::hypot(pb.x(), pb.y())), std::atan2(pb.y(), pb.x()), c.col_b_px, c.row_b_px));
    pairs.push_back(c);
  }
  Vec2 obs;
  std::string why;
  ASSERT_TRUE(mission::fixed_obstacle_from_points(cal, pose, pairs, obs, why)) << why;
  // Truth: the mean of the points' ground positions in the GCS.
  double tx = 0, ty = 0;
  for (const Eigen::Vector3d& pv : pts_v) {
    tx += pose.x_m + std::cos(pose.heading_rad) * pv.x() - std::sin(pose.heading_rad) * pv.y();
    ty += pose.y_m + std::sin(pose.heading_rad) * pv.x() + std::cos(pose.heading_rad) * pv.y();
  }
  EXPECT_NEAR(obs.x, tx / 3, 0.03);
  EXPECT_NEAR(obs.y, ty / 3, 0.03);
  // A pair whose points are on different azimuths is not one point: refused with the reason.
  pairs[1].col_b_px += 40;
  EXPECT_FALSE(mission::fixed_obstacle_from_points(cal, pose, pairs, obs, why));
  EXPECT_NE(why.find("pair 1"), std::string::npos) << why;
}

}  // namespace
}  // namespace gd
