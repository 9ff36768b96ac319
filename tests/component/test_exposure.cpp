// Sensor model: linear middle range (doubling exposure doubles mid-range values), saturation, and the
// camera's delayed exposure change.
#include <gtest/gtest.h>

#include <cmath>

#include "omni_optics.hpp"
#include "pioneer_sim.hpp"
#include "renderer.hpp"
#include "sim_camera.hpp"
#include "sim_clock.hpp"
#include "sim_dog.hpp"
#include "world.hpp"

namespace gd::sim {
namespace {

class Exposure : public ::testing::Test {
 protected:
  Exposure()
      : scene_(load_scene(resolve_scene_path("default"))), world_(scene_), optics_(camera_spec_for_width(400)), renderer_(optics_, 5) {}
  std::vector<std::uint8_t> shot(float exposure_ms, std::uint32_t frame) {
    std::vector<std::uint8_t> rgb(400 * 300 * 3, 0);
    renderer_.render(world_, Pose2{2, 0, 0.1}, exposure_ms, frame, rgb);
    return rgb;
  }
  Scene scene_;
  World world_;
  OmniOptics optics_;
  Renderer renderer_;
};

TEST_F(Exposure, DoublingExposureDoublesMidRangeValues) {
  const auto a = shot(4.0f, 11), b = shot(8.0f, 12);  // different frames: independent noise
  double sa = 0, sb = 0;
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] < 30 || a[i] > 95) continue;  // mid range at 4 ms, still below the knee at 8 ms
    sa += a[i];
    sb += b[i];
    ++n;
  }
  ASSERT_GT(n, 5000);
  EXPECT_NEAR(sb / sa, 2.0, 0.1) << "over " << n << " mid-range samples";
}

TEST_F(Exposure, OverExposureSaturatesBrightAreasAndUnderExposureCrushesThem) {
  const auto a = shot(8.0f, 1), hi = shot(64.0f, 2), lo = shot(0.5f, 3);
  int bright = 0, saturated = 0, dark = 0, crushed = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] > 80) {
      ++bright;
      if (hi[i] >= 250) ++saturated;
      ++dark;
      if (lo[i] <= 12) ++crushed;
    }
  }
  ASSERT_GT(bright, 5000);
  EXPECT_GT(saturated, bright * 95 / 100);
  EXPECT_GT(crushed, dark * 95 / 100);
}

TEST_F(Exposure, ResponseHasALinearMiddleAndAShoulder) {
  // Mean of one patch over an exposure sweep (thesis Fig 4.7): proportional in the middle, flat at the top.
  std::vector<double> means;
  for (float e : {1.0f, 2.0f, 4.0f, 8.0f, 16.0f, 32.0f, 64.0f, 128.0f}) {
    const auto img = shot(e, 0);
    double s = 0;
    int n = 0;
    for (int r = 260; r < 280; ++r)  // ground ahead, in Mirror A
      for (int c = 190; c < 210; ++c) { s += img[(static_cast<std::size_t>(r) * 400 + c) * 3 + 1]; ++n; }
    means.push_back(s / n);
  }
  EXPECT_NEAR(means[2] / means[1], 2.0, 0.1);
  EXPECT_NEAR(means[3] / means[2], 2.0, 0.1);
  EXPECT_GT(means.back(), 250);
  EXPECT_LT(means.back() - means[means.size() - 2], 5);  // saturated: no more gain
}

TEST_F(Exposure, ACloudDimsSunlitGroundByTheLightModelsFactorAtMostTwo) {
  // default scene: a cloud from 40 s, ramping for 3 s, holding 6 s at sun_factor 0.45.
  const auto& l = scene_.light;
  const double sun = l.sun_irradiance * std::sin(l.sun_elevation_deg * M_PI / 180);
  const double predicted = (sun + l.sky_irradiance) / (l.clouds[0].sun_factor * sun + l.sky_irradiance);
  GroundTruth gt;
  std::vector<std::uint8_t> clear(400 * 300 * 3, 0), cloudy(400 * 300 * 3, 0);
  world_.set_time(0);
  renderer_.render(world_, Pose2{2, 0, 0.1}, 4.0f, 1, clear, &gt);
  world_.set_time(45);
  renderer_.render(world_, Pose2{2, 0, 0.1}, 4.0f, 2, cloudy);
  world_.set_time(0);
  double sc = 0, sd = 0;
  int n = 0;
  for (std::size_t k = 0; k < gt.object.size(); ++k) {
    if (gt.object[k] != kObjSidewalk || gt.mirror[k] != 1) continue;
    if (world_.in_shadow(gt.point_gcs[k] + Vec3f{0, 0, 2e-3f})) continue;  // sunlit ground only
    sc += clear[3 * k + 1];
    sd += cloudy[3 * k + 1];
    ++n;
  }
  ASSERT_GT(n, 2000);
  EXPECT_NEAR(sc / sd, predicted, 0.05 * predicted);
  EXPECT_LE(sc / sd, 2.0);
  EXPECT_GT(sc / sd, 1.3);  // a real change, over the 3 s ramp
}

TEST(SimCameraLatency, NewExposureAppearsAfterTheConfiguredFrames) {
  const Scene scene = load_scene(resolve_scene_path("default"));
  World world(scene);
  const OmniOptics optics(camera_spec_for_width(400));
  Renderer renderer(optics, 1);
  PioneerSim base(&world, BaseParams{}, Odometry{}, 1, scene.start_pose);
  SteppedClock clock;
  SimCameraConfig cfg;
  cfg.exposure_latency_frames = 3;
  cfg.initial_exposure_ms = 4.0f;
  SimCamera cam(renderer, world, base, clock, cfg);
  ASSERT_EQ(cam.start(), hal::Status::ok);
  EXPECT_EQ(cam.exposure_range().latency_frames, 3);
  EXPECT_EQ(cam.set_exposure(500.0f), hal::Status::bad_arg);
  std::vector<float> used;
  std::vector<double> mean;
  for (int k = 0; k < 7; ++k) {
    hal::FrameView f;
    ASSERT_EQ(cam.acquire(f, 1000), hal::Status::ok);
    used.push_back(f.exposure_ms);
    double s = 0;
    for (int i = 0; i < f.width_px * f.height_px * 3; ++i) s += f.rgb[i];
    mean.push_back(s);
    cam.release(f);
    if (k == 0) {
      ASSERT_EQ(cam.set_exposure(8.0f), hal::Status::ok);
    }
  }
  // Requested after frame 0: frames 1..3 still at 4 ms, frame 4 onward at 8 ms.
  for (int k = 0; k < 7; ++k) {
    EXPECT_EQ(used[k], k <= 3 ? 4.0f : 8.0f) << k;
  }
  EXPECT_GT(mean[4], 1.6 * mean[3]);
  EXPECT_NEAR(mean[2], mean[1], 0.02 * mean[1]);
}

TEST(SimCameraLatency, StalledCameraTimesOutAndRecovers) {
  const Scene scene = load_scene(resolve_scene_path("default"));
  World world(scene);
  const OmniOptics optics(camera_spec_for_width(160));
  Renderer renderer(optics, 1);
  PioneerSim base(&world, BaseParams{}, Odometry{}, 1, scene.start_pose);
  SteppedClock clock;
  SimCamera cam(renderer, world, base, clock);
  ASSERT_EQ(cam.start(), hal::Status::ok);
  hal::FrameView f;
  cam.set_stalled(true);
  const std::int64_t t0 = clock.now_us();
  EXPECT_EQ(cam.acquire(f, 300), hal::Status::timeout);
  EXPECT_EQ(clock.now_us() - t0, 300000);
  cam.set_stalled(false);
  EXPECT_EQ(cam.acquire(f, 300), hal::Status::ok);
  cam.release(f);
}

}  // namespace
}  // namespace gd::sim
