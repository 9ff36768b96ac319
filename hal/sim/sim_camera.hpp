// Camera HAL backend of the simulated dog: renders the world at the base's true pose into fixed buffers.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "hal/camera.hpp"
#include "hal/clock.hpp"
#include "pioneer_sim.hpp"
#include "renderer.hpp"

namespace gd::sim {

struct SimCameraConfig {
  int frame_period_ms = 125;       // 8 fps, the ARCAM-200SO at full resolution
  int exposure_latency_frames = 2; // a new exposure shows this many frames later (thesis 7.2: slow camera)
  float min_exposure_ms = 0.05f, max_exposure_ms = 100.0f;
  float initial_exposure_ms = 8.0f;
};

class SimCamera final : public hal::Camera {
 public:
  static constexpr int kBuffers = 3;
  SimCamera(Renderer& renderer, World& world, const PioneerSim& base, hal::Clock& clock, SimCameraConfig cfg = {});

  hal::Status start() override;
  void stop() override { streaming_ = false; }
  hal::Status acquire(hal::FrameView& out, int timeout_ms) override;
  void release(const hal::FrameView& frame) override;
  hal::Status set_exposure(float exposure_ms) override;
  hal::ExposureRange exposure_range() const override {
    return {cfg_.min_exposure_ms, cfg_.max_exposure_ms, cfg_.exposure_latency_frames};
  }
  int width_px() const override { return renderer_.width_px(); }
  int height_px() const override { return renderer_.height_px(); }

  // Fault injection: the camera stops delivering frames (cable, driver hang).
  void set_stalled(bool stalled) { stalled_ = stalled; }
  // Ground truth of the last delivered frame (tests only; filled when enabled).
  void enable_ground_truth(bool on) { want_gt_ = on; }
  const GroundTruth& ground_truth() const { return gt_; }
  std::uint32_t frames() const { return sequence_; }
  // Host (wall) time spent rendering frames so far, microseconds.
  std::int64_t render_host_us() const { return render_host_us_; }

 private:
  Renderer& renderer_;
  World& world_;
  const PioneerSim& base_;
  hal::Clock& clock_;
  SimCameraConfig cfg_;
  std::array<std::vector<std::uint8_t>, kBuffers> buffers_;
  std::array<bool, kBuffers> busy_{};
  bool streaming_ = false, stalled_ = false, want_gt_ = false;
  std::uint32_t sequence_ = 0;
  std::int64_t next_frame_us_ = 0;
  // Exposure pipeline: value requested at frame k is used from frame k + latency.
  float active_exposure_ms_;
  float pending_exposure_ms_;
  std::uint32_t pending_from_frame_ = 0;
  bool pending_ = false;
  GroundTruth gt_;
  std::int64_t render_host_us_ = 0;
};

}  // namespace gd::sim
