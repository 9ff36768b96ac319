// Pano-mapping calibration from a rendered image of the calibration site, as a trainer would do it (the
// survey of the LED markers and the mount; no ground truth), checked against the simulator's exact optics.
#include <gtest/gtest.h>

#include <cmath>

#include "omni_optics.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "vision/pano_calibration.hpp"
#include "world.hpp"

namespace gd {
namespace {

struct Site {
  sim::Scene scene = sim::load_scene(sim::resolve_scene_path("calibration"));
  sim::World world{scene};
  sim::OmniOptics optics{sim::OmniCameraSpec{}};
  sim::Renderer renderer{optics, 9};
  std::vector<std::uint8_t> rgb = std::vector<std::uint8_t>(1600 * 1200 * 3, 0);
  std::vector<vision::KnownPoint> survey;
  Site() {
    renderer.render(world, scene.start_pose, 8.0f, 0, rgb);
    for (std::size_t i = 0; i < scene.markers.size(); ++i)
      survey.push_back({static_cast<int>(i), -1, -1, scene.markers[i].x_m, scene.markers[i].y_m, scene.markers[i].z_m});
  }
  vision::RgbView view() const { return {rgb.data(), 1600, 1200, 1600 * 3}; }
};

Site& site() {
  static Site s;
  return s;
}

struct ElevationError {
  double rms_deg[2] = {0, 0}, max_deg[2] = {0, 0};
  int n[2] = {0, 0};
};

// Calibrated elevation of every 3rd pixel against the exact optics, over each mirror's calibrated ring.
ElevationError elevation_error(const vision::PanoCalibration& cal, const sim::OmniOptics& optics) {
  ElevationError e;
  double ss[2] = {0, 0};
  for (int r = 0; r < 1200; r += 3) {
    for (int c = 0; c < 1600; c += 3) {
      const sim::PixelRay pr = optics.trace_pixel(c, r);
      if (pr.mirror != sim::MirrorId::a && pr.mirror != sim::MirrorId::b) continue;
      double alpha = 0, theta = 0;
      const vision::Mirror m = cal.pixel_to_ray(c, r, alpha, theta);
      if (m == vision::Mirror::none) continue;
      const int k = m == vision::Mirror::a ? 0 : 1;
      if ((k == 0) != (pr.mirror == sim::MirrorId::a)) { e.max_deg[k] = 99; continue; }  // wrong mirror
      const double err = (alpha - std::asin(pr.dir.z)) * 180 / M_PI;
      ss[k] += err * err;
      e.max_deg[k] = std::max(e.max_deg[k], std::abs(err));
      ++e.n[k];
    }
  }
  for (int k = 0; k < 2; ++k) e.rms_deg[k] = std::sqrt(ss[k] / std::max(1, e.n[k]));
  return e;
}

TEST(PanoCalibration, RingsAreFoundConcentricWhereTheOpticsPutThem) {
  const vision::MirrorRings rings = vision::find_mirror_rings(site().view());
  ASSERT_TRUE(rings.ok) << rings.reason;
  EXPECT_NEAR(rings.center_col_px(), 799.5, 0.3);
  EXPECT_NEAR(rings.center_row_px(), 599.5, 0.3);
  EXPECT_NEAR(rings.rim_a.radius_px, site().optics.rim_radius_px(sim::MirrorId::a), 0.6);
  EXPECT_NEAR(rings.rim_b.radius_px, site().optics.rim_radius_px(sim::MirrorId::b), 0.6);
  EXPECT_LT(rings.concentric_offset_px, 0.5);
}

TEST(PanoCalibration, ElevationFromTheCalibratedModelsMatchesTheOptics) {
  const vision::CalibrationResult res = vision::calibrate_from_leds(site().view(), site().survey, {});
  ASSERT_TRUE(res.ok) << res.reason;
  EXPECT_GE(res.matched_a, 18);
  EXPECT_GE(res.matched_b, 30);
  const ElevationError e = elevation_error(res.cal, site().optics);
  std::printf("Mirror A: %d px, rms %.4f deg, max %.4f deg; Mirror B: %d px, rms %.4f deg, max %.4f deg; fit rms %.3f / %.3f px\n", e.n[0],
              e.rms_deg[0], e.max_deg[0], e.n[1], e.rms_deg[1], e.max_deg[1], res.cal.rms_a_px, res.cal.rms_b_px);
  EXPECT_GT(e.n[0], 50000);
  EXPECT_GT(e.n[1], 10000);
  EXPECT_LT(e.rms_deg[0], 0.05);
  EXPECT_LT(e.max_deg[0], 0.20);
  EXPECT_LT(e.rms_deg[1], 0.10);
  EXPECT_LT(e.max_deg[1], 0.40);
  EXPECT_TRUE(res.cal.outliers_a.empty());
}

}  // namespace
}  // namespace gd

namespace gd {
namespace {

TEST(PanoCalibration, ABadSurveyPointIsNamedAndDoesNotMoveTheElevations) {
  const vision::CalibrationResult good = vision::calibrate_from_leds(site().view(), site().survey, {});
  ASSERT_TRUE(good.ok) << good.reason;
  auto bad_survey = site().survey;
  bad_survey[9].z_m += 0.25;  // the trainer misread one marker's height by 25 cm (about 5 deg of elevation)
  const vision::CalibrationResult bad = vision::calibrate_from_leds(site().view(), bad_survey, {});
  ASSERT_TRUE(bad.ok) << bad.reason;
  ASSERT_EQ(bad.cal.outliers_a.size(), 1u);
  EXPECT_EQ(bad.cal.outliers_a[0], 9);
  const ElevationError eg = elevation_error(good.cal, site().optics), eb = elevation_error(bad.cal, site().optics);
  EXPECT_LT(std::abs(eb.rms_deg[0] - eg.rms_deg[0]), 0.02);
  EXPECT_LT(std::abs(eb.rms_deg[1] - eg.rms_deg[1]), 0.02);
}

TEST(PanoCalibration, PointSetsThatCannotConstrainTheFitAreRefused) {
  std::vector<vision::RadialPoint> pts;
  for (int i = 0; i < 5; ++i) pts.push_back({500.0 - 10 * i, (10 + 5 * i) * M_PI / 180, i});
  vision::RadialFit f = vision::fit_radial(pts);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.reason.find("too few points"), std::string::npos) << f.reason;
  pts.clear();
  for (int i = 0; i < 12; ++i) pts.push_back({400.0 + 0.1 * i, 20 * M_PI / 180, i});  // all at one elevation
  f = vision::fit_radial(pts);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.reason.find("do not constrain"), std::string::npos) << f.reason;
  pts.clear();
  for (int i = 0; i < 12; ++i) pts.push_back({400.0 - 20 * (i % 3), (10 + 10 * (i % 3)) * M_PI / 180, i});  // 3 elevations
  f = vision::fit_radial(pts);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.reason.find("distinct elevations"), std::string::npos) << f.reason;
}

TEST(PanoCalibration, NoMarkersInViewIsAClearFailure) {
  sim::Scene scene = site().scene;
  scene.markers.clear();
  sim::World world(scene);
  std::vector<std::uint8_t> rgb(1600 * 1200 * 3, 0);
  site().renderer.render(world, scene.start_pose, 8.0f, 1, rgb);
  const vision::CalibrationResult r = vision::calibrate_from_leds({rgb.data(), 1600, 1200, 4800}, site().survey, {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("too few points"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace gd
