// Simulated camera: frame timing on the loop's clock, delayed exposure changes, requeued fixed buffers.
#include "sim_camera.hpp"

#include <algorithm>
#include <chrono>

namespace gd::sim {

SimCamera::SimCamera(Renderer& renderer, World& world, const PioneerSim& base, hal::Clock& clock, SimCameraConfig cfg)
    : renderer_(renderer), world_(world), base_(base), clock_(clock), cfg_(cfg),
      active_exposure_ms_(cfg.initial_exposure_ms), pending_exposure_ms_(cfg.initial_exposure_ms) {}

hal::Status SimCamera::start() {
  const std::size_t bytes = static_cast<std::size_t>(renderer_.width_px()) * renderer_.height_px() * 3;
  for (auto& b : buffers_) {
    if (b.size() != bytes) b.assign(bytes, 0);  // allocated once; outside the mirrors stays black
  }
  busy_.fill(false);
  streaming_ = true;
  next_frame_us_ = clock_.now_us();
  return hal::Status::ok;
}

hal::Status SimCamera::acquire(hal::FrameView& out, int timeout_ms) {
  if (!streaming_) return hal::Status::closed;
  const std::int64_t deadline = clock_.now_us() + static_cast<std::int64_t>(timeout_ms) * 1000;
  if (stalled_) {
    clock_.sleep_until(deadline);
    return hal::Status::timeout;
  }
  if (next_frame_us_ > deadline) {
    clock_.sleep_until(deadline);
    return hal::Status::timeout;
  }
  clock_.sleep_until(next_frame_us_);
  int idx = -1;
  for (int i = 0; i < kBuffers; ++i) {
    if (!busy_[i]) { idx = i; break; }
  }
  if (idx < 0) return hal::Status::would_block;  // caller holds every buffer
  if (pending_ && sequence_ >= pending_from_frame_) {
    active_exposure_ms_ = pending_exposure_ms_;
    pending_ = false;
  }
  const std::int64_t t_us = clock_.now_us();
  world_.set_time(static_cast<double>(t_us) * 1e-6);
  const auto r0 = std::chrono::steady_clock::now();
  renderer_.render(world_, base_.true_pose(), active_exposure_ms_, sequence_, buffers_[idx], want_gt_ ? &gt_ : nullptr);
  render_host_us_ += std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - r0).count();
  busy_[idx] = true;
  out.rgb = buffers_[idx].data();
  out.width_px = renderer_.width_px();
  out.height_px = renderer_.height_px();
  out.stride_bytes = out.width_px * 3;
  out.sequence = sequence_++;
  out.timestamp_us = t_us;
  out.exposure_ms = active_exposure_ms_;
  out.buffer_index = idx;
  // Frames come on a fixed period; a slow consumer skips frames rather than drifting.
  next_frame_us_ += static_cast<std::int64_t>(cfg_.frame_period_ms) * 1000;
  if (next_frame_us_ < t_us) next_frame_us_ = t_us + static_cast<std::int64_t>(cfg_.frame_period_ms) * 1000;
  return hal::Status::ok;
}

void SimCamera::release(const hal::FrameView& frame) {
  if (frame.buffer_index >= 0 && frame.buffer_index < kBuffers) busy_[frame.buffer_index] = false;
}

hal::Status SimCamera::set_exposure(float exposure_ms) {
  if (!(exposure_ms >= cfg_.min_exposure_ms && exposure_ms <= cfg_.max_exposure_ms)) return hal::Status::bad_arg;
  pending_exposure_ms_ = exposure_ms;
  pending_from_frame_ = sequence_ + static_cast<std::uint32_t>(cfg_.exposure_latency_frames);
  pending_ = true;
  return hal::Status::ok;
}

}  // namespace gd::sim
