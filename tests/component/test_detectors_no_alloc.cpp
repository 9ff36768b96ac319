// After start-up (calibration, tables, buffers), every detector runs on a rendered frame without touching
// the heap: counted through a replaced operator new, on frames where each detector finds its object.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include "omni_optics.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "sim_dog.hpp"
#include "vision/curb_detector.hpp"
#include "vision/env_window.hpp"
#include "vision/landmarks.hpp"
#include "vision/obstacle_detector.hpp"
#include "vision/pano_calibration.hpp"
#include "vision/pano_tables.hpp"
#include "vision/ray_table.hpp"
#include "world.hpp"

#include "../site_calibration.hpp"

#include "../alloc_counter.hpp"

namespace gd {
namespace {

TEST(DetectorsNoAlloc, EveryDetectorOnARenderedFrame) {
  sim::OmniOptics optics{sim::camera_spec_for_width(1600)};
  sim::Renderer renderer{optics, 11};
  std::vector<std::uint8_t> rgb(1600u * 1200u * 3u, 0);
  // Start-up: calibrate at the calibration site, build the tables and buffers once.
  vision::PanoCalibration cal;
  {
    const vision::CalibrationResult r = test::calibrate_at_site(renderer, rgb);
    ASSERT_TRUE(r.ok) << r.reason;
    cal = r.cal;
  }
  auto inv = std::make_unique<vision::InversePanoTable>();
  auto rays = std::make_unique<vision::VehicleRayTable>();
  auto buf = std::make_unique<vision::PerceptionBuffers>();
  auto gm = std::make_unique<vision::GroundMatchTable>();
  auto lut = std::make_unique<vision::GroundMatchLut>();
  auto grid = std::make_unique<vision::CurbGrid>();
  auto scratch = std::make_unique<vision::CurbScratch>();
  inv->build(cal);
  rays->build(*inv, cal);
  const vision::GroundRect rect;
  gm->reset(vision::obstacle_window(cal, rect.near_m, rect.far_ext_m, rect.half_width_m * rect.far_ext_m / rect.far_m));
  vision::build_geometric(cal, *gm);
  lut->build(*gm, *rays, rect);
  grid->build(cal, vision::CurbWindowSpec{});

  // One street: red curb on the left, a pole and a hydrant on the right, a blue box ahead.
  sim::Scene s;
  s.sidewalk.centerline_gcs = {{-20, 0}, {20, 0}};
  s.light.sun_elevation_deg = 50;
  s.light.sun_azimuth_deg = 200;
  s.poles.push_back({});
  s.poles.back().pos_gcs = {1.8, -1.2};
  s.hydrants.push_back({});
  s.hydrants.back().pos_gcs = {1.0, -1.0};  // not in the curb's window: a tall red object there hides the curb
  s.boxes.push_back({});
  s.boxes.back().pos_gcs = {2.0, -0.1};
  s.boxes.back().height_m = 0.4;
  sim::World world(s);
  renderer.render(world, {0, 0, 0}, 10.0f, 1, rgb);
  const vision::RgbView img{rgb.data(), 1600, 1200, 4800};
  const vision::EnvWindow pole_win = vision::cylinder_window(cal, {1.85, -1.15}, 0.45, 0.15, 1.6);
  const vision::EnvWindow hyd_win = vision::cylinder_window(cal, {1.05, -0.95}, 0.45, 0.0, 0.8);
  vision::PoleParams pp;
  pp.range_min_m = 1.0;
  pp.range_max_m = 2.8;
  vision::HydrantParams hp;  // contour ranges not taught here: wide open
  hp.omega_min_deg = -90; hp.omega_max_deg = 90; hp.eta_min = 0; hp.eta_max = 1e9;
  vision::CurbParams cp;

  g_allocations = 0;
  g_counting = true;
  const vision::PoleResult pole = vision::detect_pole(img, *rays, pole_win, pp, *buf);
  const vision::HydrantResult hyd = vision::detect_hydrant(img, *rays, hyd_win, hp, *buf);
  const vision::CurbResult curb = vision::detect_curb(img, *grid, cp, *scratch);
  const vision::ObstacleResult obs = vision::detect_obstacle(img, *rays, *lut, vision::ObstacleParams{}, *buf);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  // The full paths ran: each found its object, where the scene put it.
  ASSERT_TRUE(pole.status.found) << vision::to_string(pole.status.reason);
  EXPECT_NEAR(pole.center_v.x(), 1.8, 0.05);
  EXPECT_NEAR(pole.center_v.y(), -1.2, 0.05);
  ASSERT_TRUE(hyd.status.found) << vision::to_string(hyd.status.reason);
  EXPECT_NEAR(hyd.center_v.x(), 1.0, 0.05);
  EXPECT_NEAR(hyd.center_v.y(), -1.0, 0.05);
  ASSERT_TRUE(curb.status.found) << vision::to_string(curb.status.reason);
  EXPECT_NEAR(curb.distance_m, 1.0, 0.02);
  EXPECT_NEAR(curb.heading_rad, 0.0, 0.01);
  ASSERT_TRUE(obs.status.found) << vision::to_string(obs.status.reason);
  EXPECT_NEAR(obs.range_m, 1.75, 0.2);  // the box's near face is 1.75 m ahead
  // And how far across the way it reaches: 0.4 m wide, from 0.3 m right to 0.1 m left.
  EXPECT_NEAR(obs.left_v.y(), 0.1, 0.06);
  EXPECT_NEAR(obs.right_v.y(), -0.3, 0.06);

  // Failures come with a reason: the same pole window on a frame without the pole.
  s.poles.clear();
  sim::World empty(s);
  renderer.render(empty, {0, 0, 0}, 10.0f, 2, rgb);
  g_allocations = 0;
  g_counting = true;
  const vision::PoleResult none = vision::detect_pole(img, *rays, pole_win, pp, *buf);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_FALSE(none.status.found);
  EXPECT_NE(none.status.reason, vision::Reason::ok);
}

}  // namespace
}  // namespace gd
