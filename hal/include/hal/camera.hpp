// Camera interface: fixed buffers filled by the device, borrowed by the caller and given back.
#pragma once
#include <cstdint>

#include "hal/status.hpp"

namespace gd::hal {

// A borrowed frame: valid until release() is called with the same index.
struct FrameView {
  const std::uint8_t* rgb = nullptr;  // packed RGB24, row-major
  int width_px = 0;
  int height_px = 0;
  int stride_bytes = 0;
  std::uint32_t sequence = 0;       // frame counter from the device
  std::int64_t timestamp_us = 0;    // capture time on the loop's clock
  float exposure_ms = 0.0f;         // exposure that this frame was actually taken with
  int buffer_index = -1;            // to hand back in release()
};

struct ExposureRange {
  float min_ms = 0.0f;
  float max_ms = 0.0f;
  int latency_frames = 0;  // a new exposure appears this many frames after set_exposure()
};

class Camera {
 public:
  virtual ~Camera() = default;
  virtual Status start() = 0;
  virtual void stop() = 0;
  // Waits up to timeout_ms for the next frame.
  virtual Status acquire(FrameView& out, int timeout_ms) = 0;
  virtual void release(const FrameView& frame) = 0;
  virtual Status set_exposure(float exposure_ms) = 0;
  virtual ExposureRange exposure_range() const = 0;
  virtual int width_px() const = 0;
  virtual int height_px() const = 0;
};

}  // namespace gd::hal
