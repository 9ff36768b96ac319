// The light pole detector (Alg 5.2, 5.3) on rendered frames against the scene's truth, where an edge
// inside the pole outvotes its silhouette: default variant 1015's last pole seen from its look pose,
// 1.65 m away in a low sun, where the far boundary in both mirrors was taken about 1 deg inside (1.25
// deg in Mirror B) and the pole put 0.21 m too far with a diameter (0.183-0.189 m) the check passes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <vector>

#include "omni_optics.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "scene_variant.hpp"
#include "sim_dog.hpp"
#include "vision/env_window.hpp"
#include "vision/landmarks.hpp"
#include "vision/pano_calibration.hpp"
#include "vision/pano_tables.hpp"
#include "vision/ray_table.hpp"
#include "world.hpp"

#include "../site_calibration.hpp"

namespace gd {
namespace {

TEST(PoleDetector, ASilhouetteBeyondTheShadingEdgeIsTheBoundaryInLowSun) {
  const sim::OmniOptics optics(sim::camera_spec_for_width(1600));
  sim::Renderer renderer(optics, 0);
  std::vector<std::uint8_t> rgb(1600u * 1200u * 3u, 0);
  const vision::CalibrationResult cal = test::calibrate_at_site(renderer, rgb);
  ASSERT_TRUE(cal.ok) << cal.reason;
  auto inv = std::make_unique<vision::InversePanoTable>();
  auto rays = std::make_unique<vision::VehicleRayTable>();
  auto buf = std::make_unique<vision::PerceptionBuffers>();
  inv->build(cal.cal);
  rays->build(*inv, cal.cal);
  // Default variant 1015 at 163.3 s of its repeat (session 22), on the look pose of its last pole, the
  // sun low (21.8 deg) and behind-left; the pole's truth is where the variant put it.
  sim::Scene s = sim::load_scene(sim::resolve_scene_path("default"));
  sim::vary_scene(s, 1015);
  ASSERT_EQ(s.poles.size(), 3u);
  const sim::Vec2 pole = s.poles[2].pos_gcs;
  const sim::Pose2 pose{58.1677, 8.75202, 0.287148};
  const double th = pose.heading_rad;
  const double tx = std::cos(th) * (pole.x - pose.x_m) + std::sin(th) * (pole.y - pose.y_m);
  const double ty = -std::sin(th) * (pole.x - pose.x_m) + std::cos(th) * (pole.y - pose.y_m);
  ASSERT_NEAR(std::hypot(tx, ty), 1.65, 0.05) << "the variant no longer puts the pole where this pose looks at it";
  sim::World world(s);
  world.set_time(163.3);
  sim::Renderer street(optics, s.seed);  // the run's camera noise stream
  // The window where the map expects the pole (here: where it is), as the firmware builds it.
  const vision::EnvWindow win = vision::cylinder_window(cal.cal, {tx, ty}, 0.1 + 0.35, 0.15, 1.6);
  vision::PoleParams p;
  const double dist = std::hypot(tx - rays->focus_v[1].x(), ty - rays->focus_v[1].y());
  p.range_min_m = std::max(0.4, dist - 0.6);
  p.range_max_m = dist + 0.6;
  vision::PoleParams near_reach = p;
  near_reach.rim_reach_deg = 1.0;
  int found = 0, off_near_reach = 0;
  const int frames = 12;
  for (std::uint32_t seq = 0; seq < static_cast<std::uint32_t>(frames); ++seq) {
    street.render(world, pose, 29.9f, seq, rgb);
    const vision::RgbView img{rgb.data(), 1600, 1200, 4800};
    const vision::PoleResult r = vision::detect_pole(img, *rays, win, p, *buf);
    const vision::PoleResult q = vision::detect_pole(img, *rays, win, near_reach, *buf);
    const double err = std::hypot(r.center_v.x() - tx, r.center_v.y() - ty), err_q = std::hypot(q.center_v.x() - tx, q.center_v.y() - ty);
    std::printf("seq %u: found %d err %.3f m diameter %.3f; reach 1 deg: found %d err %.3f m diameter %.3f\n", seq, r.status.found, err, r.diameter_m,
                q.status.found, err_q, q.diameter_m);
    if (!r.status.found) continue;
    ++found;
    EXPECT_LT(err, 0.05) << "seq " << seq << ": diameter " << r.diameter_m;
    off_near_reach += !q.status.found || err_q > 0.1;
  }
  EXPECT_GE(found, frames - 1);
  EXPECT_GT(off_near_reach, 0) << "the 1 deg reach finds every frame too: the test does not show what the reach is for";
}

}  // namespace
}  // namespace gd
