// 3D geometry through the calibrated models (calibrated from the rendered calibration site), against the
// simulator's ground truth: stereo range, ground points and a vertical pole's axis.
#include <gtest/gtest.h>

#include <cmath>

#include "omni_optics.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "vision/led_markers.hpp"
#include "vision/omni_geometry.hpp"
#include "vision/pano_calibration.hpp"
#include "world.hpp"

namespace gd {
namespace {

struct Calibrated {
  sim::OmniOptics optics{sim::OmniCameraSpec{}};
  sim::Renderer renderer{optics, 21};
  vision::PanoCalibration cal;
  vision::MountConfig mount;
  Calibrated() {
    const sim::Scene scene = sim::load_scene(sim::resolve_scene_path("calibration"));
    sim::World world(scene);
    std::vector<std::uint8_t> rgb(1600 * 1200 * 3, 0);
    renderer.render(world, scene.start_pose, 8.0f, 0, rgb);
    std::vector<vision::KnownPoint> survey;
    for (std::size_t i = 0; i < scene.markers.size(); ++i)
      survey.push_back({static_cast<int>(i), -1, -1, scene.markers[i].x_m, scene.markers[i].y_m, scene.markers[i].z_m});
    const vision::CalibrationResult r = vision::calibrate_from_leds({rgb.data(), 1600, 1200, 4800}, survey, {});
    if (!r.ok) throw std::runtime_error(r.reason);
    cal = r.cal;
  }
};
Calibrated& calibrated() {
  static Calibrated c;
  return c;
}

TEST(OmniGeometry, StereoRangeOfLedMarkers) {
  Calibrated& c = calibrated();
  // LEDs at known ranges from F_a, spread over Mirror A's elevations and the upper half of the ring.
  sim::Scene scene;
  scene.sidewalk.centerline_gcs = {{-20, 0}, {20, 0}};
  scene.sidewalk.width_m = 6;
  struct Truth { double range_m; Eigen::Vector3d p_m; };
  std::vector<Truth> truth;
  const double ranges[] = {1.0, 1.5, 2.0, 3.0, 5.0};
  int k = 0;
  for (double d : ranges) {
    for (int j = 0; j < 5; ++j, ++k) {
      const double alpha = (8 + 7 * j) * M_PI / 180, theta = (-172 + 6.5 * k) * M_PI / 180;  // 6.5 deg apart: unambiguous pairing
      const Eigen::Vector3d pm = d * vision::direction_m(alpha, theta);
      const Eigen::Vector3d pv = vision::mirror_to_vehicle(c.mount, pm);
      if (pv.z() < 0.1) continue;
      sim::Marker m;
      m.x_m = pv.x(); m.y_m = pv.y(); m.z_m = pv.z();
      m.radius_m = 0.02 * d;  // about 2.5 px in Mirror B, whose 2.8 px/deg limit the range accuracy
      m.color = {0, 1, 0};
      m.emission = 2.0;
      scene.markers.push_back(m);
      truth.push_back({d, pm});
    }
  }
  sim::World world(scene);
  std::vector<std::uint8_t> rgb(1600 * 1200 * 3, 0);
  c.renderer.render(world, sim::Pose2{}, 8.0f, 3, rgb);
  const auto blobs = vision::find_green_leds({rgb.data(), 1600, 1200, 4800});
  // Pair blobs of Mirror A and B on the same azimuth (the pairing the vision code can do without truth).
  int checked = 0;
  for (const Truth& t : truth) {
    const double theta_t = std::atan2(t.p_m.y(), t.p_m.x());
    double best_a = -1, best_b = -1, ta = 0, tb = 0;
    for (const auto& b : blobs) {
      double alpha = 0, theta = 0;
      const vision::Mirror m = c.cal.pixel_to_ray(b.col_px, b.row_px, alpha, theta);
      if (std::abs(std::remainder(theta - theta_t, 2 * M_PI)) > 1.0 * M_PI / 180) continue;
      if (m == vision::Mirror::a) { best_a = alpha; ta = theta; }
      if (m == vision::Mirror::b) { best_b = alpha; tb = theta; }
    }
    if (best_a < -0.5 || best_b < -0.5) continue;
    Eigen::Vector3d p;
    ASSERT_TRUE(vision::stereo_point_m(c.mount, best_a, best_b, 0.5 * (ta + tb), p));
    const double err = std::abs(p.norm() - t.range_m) / t.range_m;
    if (getenv("GD_VERBOSE")) std::printf("range %.1f alpha_a %.2f alpha_b %.2f theta %.1f -> %.4f\n", t.range_m, best_a * 180 / M_PI, best_b * 180 / M_PI, theta_t * 180 / M_PI, p.norm());
    const double tol = t.range_m <= 2.0 ? 0.01 : t.range_m <= 3.0 ? 0.03 : 0.05;
    EXPECT_LT(err, tol) << "range " << t.range_m << " m measured " << p.norm();
    EXPECT_LT((p - t.p_m).norm(), tol * t.range_m * 1.5);
    ++checked;
  }
  EXPECT_GE(checked, 20);
}

TEST(OmniGeometry, GroundPointsAt2mFromEitherMirror) {
  Calibrated& c = calibrated();
  int checked = 0;
  for (int k = 0; k < 24; ++k) {
    const double az = (-60 + 5 * k) * M_PI / 180;  // around the front of the dog
    const Eigen::Vector3d g(2.0 * std::cos(az), 2.0 * std::sin(az), 0.0);
    const Eigen::Vector3d pm = vision::vehicle_to_mirror(c.mount, g);
    for (sim::MirrorId mid : {sim::MirrorId::a, sim::MirrorId::b}) {
      double col = 0, row = 0;
      if (!c.optics.project(mid, {pm.x(), pm.y(), pm.z()}, col, row)) continue;
      double alpha = 0, theta = 0;
      const vision::Mirror m = c.cal.pixel_to_ray(col, row, alpha, theta);
      if (m == vision::Mirror::none) continue;
      Eigen::Vector2d xy;
      ASSERT_TRUE(vision::ground_point_v(c.mount, m == vision::Mirror::b, alpha, theta, xy));
      EXPECT_LT((xy - g.head<2>()).norm(), 0.02) << "azimuth " << az * 180 / M_PI << " mirror " << static_cast<int>(m);
      ++checked;
    }
  }
  EXPECT_GE(checked, 30);
}

TEST(OmniGeometry, VerticalPoleAxisAt2mFromItsTwoPlanes) {
  Calibrated& c = calibrated();
  int checked = 0;
  for (double az_deg : {35.0, 50.0, -40.0, -60.0, 75.0}) {
    const double az = az_deg * M_PI / 180;
    const Eigen::Vector2d axis(2.0 * std::cos(az), 2.0 * std::sin(az));
    std::vector<Eigen::Vector3d> da, db;
    for (double z = 0.1; z <= 3.0; z += 0.1) {
      const Eigen::Vector3d pm = vision::vehicle_to_mirror(c.mount, {axis.x(), axis.y(), z});
      for (sim::MirrorId mid : {sim::MirrorId::a, sim::MirrorId::b}) {
        double col = 0, row = 0, alpha = 0, theta = 0;
        if (!c.optics.project(mid, {pm.x(), pm.y(), pm.z()}, col, row)) continue;
        const vision::Mirror m = c.cal.pixel_to_ray(col, row, alpha, theta);
        if (m == vision::Mirror::a) da.push_back(vision::direction_m(alpha, theta));
        if (m == vision::Mirror::b) db.push_back(vision::direction_m(alpha, theta));
      }
    }
    Eigen::Vector2d xy;
    ASSERT_TRUE(vision::vertical_line_v(c.mount, da, db, xy)) << az_deg;
    EXPECT_LT((xy - axis).norm(), 0.03) << "pole at azimuth " << az_deg << ": (" << xy.x() << ", " << xy.y() << ")";
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

TEST(OmniGeometry, PoleStraightAheadIsRefusedNotGuessed) {
  Calibrated& c = calibrated();
  std::vector<Eigen::Vector3d> da, db;
  for (double z = 0.2; z <= 2.0; z += 0.2) {
    const Eigen::Vector3d pm = vision::vehicle_to_mirror(c.mount, {2.0, 0.0, z});
    da.push_back(pm.normalized());
    db.push_back((pm - vision::focus_b_m(c.mount)).normalized());
  }
  Eigen::Vector2d xy;
  EXPECT_FALSE(vision::vertical_line_v(c.mount, da, db, xy));  // both planes contain the baseline
}

TEST(OmniGeometry, GlobalAndVehicleFramesRoundTrip) {
  const Eigen::Vector3d pose(3.0, -2.0, 0.7);
  const Eigen::Vector2d p(1.5, 0.4);
  const Eigen::Vector2d g = vision::vehicle_to_global(pose, p);
  EXPECT_NEAR(g.x(), 3.0 + 1.5 * std::cos(0.7) - 0.4 * std::sin(0.7), 1e-12);
  EXPECT_TRUE((vision::global_to_vehicle(pose, g) - p).norm() < 1e-12);
}

}  // namespace
}  // namespace gd
