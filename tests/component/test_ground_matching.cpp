// The ground matching table learned from the calibration line (Alg 6.4, the dog turned in place over the
// line) against the one built from the calibrated geometry: coverage and agreement.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "omni_optics.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "vision/ground_matching.hpp"
#include "vision/pano_calibration.hpp"
#include "world.hpp"

namespace gd {
namespace {

TEST(GroundMatching, LearnedFromTheCalibrationLineAgreesWithTheGeometry) {
  const sim::Scene scene = sim::load_scene(sim::resolve_scene_path("calibration"));
  sim::World world(scene);
  const sim::OmniOptics optics{sim::OmniCameraSpec{}};
  sim::Renderer renderer(optics, 17);
  std::vector<std::uint8_t> rgb(1600 * 1200 * 3, 0);
  renderer.render(world, scene.start_pose, 8.0f, 0, rgb);
  std::vector<vision::KnownPoint> survey;
  for (std::size_t i = 0; i < scene.markers.size(); ++i)
    survey.push_back({static_cast<int>(i), -1, -1, scene.markers[i].x_m, scene.markers[i].y_m, scene.markers[i].z_m});
  const vision::CalibrationResult cal = vision::calibrate_from_leds({rgb.data(), 1600, 1200, 4800}, survey, {});
  ASSERT_TRUE(cal.ok) << cal.reason;

  // The obstacle window: ground 0.8 to 3 m ahead, 0.8 m to either side, in Mirror A.
  const vision::PixelWindow win = vision::obstacle_window(cal.cal, 0.8, 3.0, 0.8);
  ASSERT_GT(win.width() * win.height(), 10000);
  auto geo = std::make_unique<vision::GroundMatchTable>(), learned = std::make_unique<vision::GroundMatchTable>();
  auto line = std::make_unique<vision::LineCorrespondences>();
  geo->reset(win);
  learned->reset(win);
  vision::build_geometric(cal.cal, *geo);
  const sim::Roi roi_a{win.col0, win.row0, win.col1, win.row1};
  // All of Mirror B: Alg 6.4 scans B's whole radius at each azimuth, so no stale pixels may remain there.
  const int cb = static_cast<int>(cal.cal.center_col_px), rb = static_cast<int>(cal.cal.center_row_px), bb = static_cast<int>(cal.cal.rim_b_px) + 2;
  const sim::Roi roi_b{cb - bb, rb - bb, cb + bb + 1, rb + bb + 1};
  // The trainer drives the dog up to the line, square to it, stopping every 2.5 cm from 4.6 m to 0.55 m (the line runs along x
  // from 0.4 to 8 m; the dog faces +y from 4 m along it), so that the line sweeps the whole window.
  int frames = 0;
  for (double d = 0.55; d <= 4.6; d += 0.025) {  // beyond the window's ground: its bounding box reaches further
    const sim::Pose2 pose{4.0, -d, M_PI / 2};
    renderer.render(world, pose, 8.0f, static_cast<std::uint32_t>(frames + 1), rgb, nullptr, roi_a);
    renderer.render(world, pose, 8.0f, static_cast<std::uint32_t>(frames + 1), rgb, nullptr, roi_b);
    line->record({rgb.data(), 1600, 1200, 4800}, cal.cal, win);
    ++frames;
  }
  line->fill(cal.cal, *learned);
  int both = 0, geo_n = 0, worse = 0;
  double worst = 0, sum = 0;
  for (int r = win.row0; r < win.row1; ++r) {
    for (int c = win.col0; c < win.col1; ++c) {
      double gc = 0, gr = 0, lc = 0, lr = 0;
      if (!geo->lookup(c, r, gc, gr)) continue;
      ++geo_n;
      if (!learned->lookup(c, r, lc, lr)) continue;
      ++both;
      const double d = std::hypot(lc - gc, lr - gr);
      worst = std::max(worst, d);
      sum += d;
      worse += d >= 1.0;
    }
  }
  // Both tables against the exact optics: an A pixel's true ground point projected into Mirror B.
  double eg = 0, el = 0;
  int ng = 0;
  for (int r = win.row0; r < win.row1; r += 3) {
    for (int c = win.col0; c < win.col1; c += 3) {
      const sim::PixelRay pr = optics.trace_pixel(c, r);
      if (pr.mirror != sim::MirrorId::a) continue;
      const sim::Vec3 ov = optics.m_to_v(pr.origin_m), dv = optics.rot_v_m(pr.dir);
      if (dv.z >= 0) continue;
      const sim::Vec3 g = ov + dv * (-ov.z / dv.z);
      double tc = 0, tr = 0, gc = 0, gr = 0, lc = 0, lr = 0;
      if (!optics.project(sim::MirrorId::b, optics.v_to_m(g), tc, tr)) continue;
      if (geo->lookup(c, r, gc, gr)) { eg = std::max(eg, std::hypot(gc - tc, gr - tr)); ++ng; }
      if (learned->lookup(c, r, lc, lr)) el = std::max(el, std::hypot(lc - tc, lr - tr));
    }
  }
  EXPECT_GT(ng, 10000);
  EXPECT_LT(eg, 0.2) << "geometric table against the exact optics";
  EXPECT_LT(el, 1.0) << "learned table against the exact optics";
  const double coverage = static_cast<double>(both) / geo_n;
  std::printf("window %dx%d, %d ground pixels, learned from %d frames (%d crossings): coverage %.1f %%, mean disagreement %.3f px, worst %.3f px, %d >= 1 px; against the exact optics: geometric %.3f px, learned %.3f px\n",
              win.width(), win.height(), geo_n, frames, line->observations(), 100 * coverage, sum / both, worst, worse, eg, el);
  EXPECT_GE(coverage, 0.90);
  EXPECT_EQ(worse, 0);
}

}  // namespace
}  // namespace gd
