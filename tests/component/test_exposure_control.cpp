// Dynamic exposure (Alg 4.2) on the simulated camera with its 2-frame delay: from any start in the camera's
// range, the window intensity is within Thr_Y of the learned value after at most 8 captured frames.
#include <gtest/gtest.h>

#include <cmath>

#include "pioneer_sim.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "sim_camera.hpp"
#include "sim_clock.hpp"
#include "sim_dog.hpp"
#include "vision/exposure_control.hpp"
#include "world.hpp"

namespace gd {
namespace {

struct Rig {
  sim::Scene scene = sim::load_scene(sim::resolve_scene_path("default"));
  sim::World world{scene};
  sim::OmniOptics optics{sim::camera_spec_for_width(400)};
  sim::Renderer renderer{optics, 3};
  sim::PioneerSim base{&world, sim::BaseParams{}, sim::Odometry{}, 1, sim::Pose2{3, 0, 0}};
  sim::SteppedClock clock;
  sim::SimCamera cam;
  // Ground ahead in Mirror A (400x300 image).
  const vision::PixelWindow win{165, 235, 235, 285};
  explicit Rig(sim::SimCameraConfig cfg) : cam(renderer, world, base, clock, cfg) { cam.start(); }
  vision::WindowIntensity grab(float& exposure_ms) {
    hal::FrameView f;
    EXPECT_EQ(cam.acquire(f, 1000), hal::Status::ok);
    const vision::WindowIntensity w = vision::window_intensity({f.rgb, f.width_px, f.height_px, f.stride_bytes}, win);
    exposure_ms = f.exposure_ms;
    cam.release(f);
    return w;
  }
  // Puts the camera at `ms` and waits until frames show it.
  void settle_at(float ms) {
    cam.set_exposure(ms);
    float e = 0;
    for (int i = 0; i < 5; ++i) grab(e);
  }
};

TEST(ExposureControl, ReachesTheLearnedIntensityWithin8FramesFromAnyStart) {
  sim::SimCameraConfig cfg;
  cfg.exposure_latency_frames = 2;
  Rig rig(cfg);
  // Learning: the trainer's exposure for this window, and the intensity it gave.
  rig.settle_at(6.0f);
  float e = 0;
  const double learned = rig.grab(e).mean_y;
  ASSERT_GT(learned, 40);
  ASSERT_LT(learned, 200);
  const double thr_y = 5.0;
  for (float start : {0.05f, 0.3f, 1.0f, 3.0f, 6.0f, 15.0f, 40.0f, 100.0f}) {
    rig.settle_at(start);
    vision::ExposureController ctl(cfg.min_exposure_ms, cfg.max_exposure_ms, learned, thr_y);
    ctl.start(start);
    int frames = 0;
    vision::ExposureController::State st = vision::ExposureController::State::waiting;
    double y = 0;
    while (frames < 20) {
      const vision::WindowIntensity w = rig.grab(e);
      ++frames;
      y = w.mean_y;
      const auto step = ctl.update(e, w);
      st = step.state;
      if (st == vision::ExposureController::State::settled || st == vision::ExposureController::State::gave_up) break;
      if (st == vision::ExposureController::State::adjusting) {
        ASSERT_EQ(rig.cam.set_exposure(step.request_ms), hal::Status::ok);
      }
    }
    std::printf("start %6.2f ms: %d frames, intensity %.1f (learned %.1f)\n", start, frames, y, learned);
    EXPECT_EQ(st, vision::ExposureController::State::settled) << "start " << start << " ms";
    EXPECT_LE(frames, 8) << "start " << start << " ms";
    EXPECT_NEAR(y, learned, thr_y) << "start " << start << " ms";
  }
}

TEST(ExposureControl, GivesUpWithAReasonWhenTheSceneCannotReachTheIntensity) {
  sim::SimCameraConfig cfg;
  cfg.max_exposure_ms = 0.5f;  // a camera whose longest exposure is far too short for this light
  cfg.initial_exposure_ms = 0.2f;
  Rig rig(cfg);
  vision::ExposureController ctl(cfg.min_exposure_ms, cfg.max_exposure_ms, 120.0, 5.0);
  ctl.start(0.2f);
  float e = 0;
  vision::ExposureController::Step step;
  for (int frames = 0; frames < 20; ++frames) {
    step = ctl.update(e, rig.grab(e));
    if (step.state == vision::ExposureController::State::gave_up || step.state == vision::ExposureController::State::settled) break;
    if (step.state == vision::ExposureController::State::adjusting) rig.cam.set_exposure(step.request_ms);
  }
  ASSERT_EQ(step.state, vision::ExposureController::State::gave_up);
  EXPECT_NE(std::string(step.reason).find("too dark"), std::string::npos) << step.reason;
}

}  // namespace
}  // namespace gd
