// Camera on V4L2: format negotiated once, mmap buffers requested once and requeued, exposure through
// EXPOSURE_ABSOLUTE (auto off) or a documented fallback; RGB3 as is, YUYV or MJPEG converted once per frame,, a vanished device reported and reopened.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "device_config.hpp"
#include "hal/camera.hpp"
#include "mjpeg_decoder.hpp"

namespace gd::hal {

struct V4l2Counters {
  std::uint32_t frames = 0;
  std::uint32_t faults = 0;        // the device vanished or an ioctl failed while streaming
  std::uint32_t reopens = 0;       // successful restarts after a fault
  std::uint32_t short_frames = 0;  // a buffer with fewer bytes than the format needs (dropped)
  std::uint32_t bad_jpeg = 0;      // an MJPEG frame that did not decode (dropped)
};

class V4l2Camera final : public Camera {
 public:
  static constexpr int kMaxBuffers = 8;
  explicit V4l2Camera(DeviceConfig::Camera cfg);
  ~V4l2Camera() override;
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;

  // Opens, checks capabilities, negotiates the format, maps the buffers and streams. On failure the
  // reason is in last_error() and the device is closed again.
  Status start() override;
  void stop() override;
  // After a fault, acquire() tries to start again at most once a second and returns fault meanwhile.
  Status acquire(FrameView& out, int timeout_ms) override;
  void release(const FrameView& frame) override;
  Status set_exposure(float exposure_ms) override;
  ExposureRange exposure_range() const override { return range_; }
  int width_px() const override { return cfg_.width_px; }
  int height_px() const override { return cfg_.height_px; }

  const std::string& last_error() const { return error_; }
  const V4l2Counters& counters() const { return counters_; }
  // What was negotiated, for camera-check: the fourcc as text and the control that carries exposure.
  const char* pixel_format() const { return fourcc_; }
  ExposureControl exposure_control() const { return control_; }
  int fd() const { return fd_; }

 private:
  struct Mapped {
    void* data = nullptr;
    std::size_t length = 0;
  };
  Status open_and_stream();
  Status setup_exposure();
  void close_device();
  Status fail(const std::string& what);  // records the reason, closes, counts
  std::int64_t now_us() const;

  DeviceConfig::Camera cfg_;
  int fd_ = -1;
  std::uint32_t pixfmt_ = 0;
  char fourcc_[5] = "none";
  int bytes_per_line_ = 0;
  int n_buffers_ = 0;
  std::array<Mapped, kMaxBuffers> buf_{};
  std::vector<std::uint8_t> rgb_;   // conversion target (YUYV, MJPEG), allocated once in the constructor
  MjpegDecoder jpeg_;
  int held_ = -1;                   // the buffer lent to the caller (one at a time)
  bool streaming_wanted_ = false;
  std::int64_t next_retry_us_ = 0;

  ExposureControl control_ = ExposureControl::automatic;
  std::uint32_t control_id_ = 0;
  std::int32_t ctrl_min_ = 0, ctrl_max_ = 0;
  ExposureRange range_{};
  float exposure_ms_ = 0, pending_ms_ = 0;
  std::uint32_t pending_from_seq_ = 0;
  std::uint32_t last_seq_ = 0;

  std::string error_;
  V4l2Counters counters_;
};

// YUYV (4:2:2, BT.601 limited range) to packed RGB24 in scalar integer math: the reference that the
// camera's conversion (OpenCV's cvtColor, SIMD) is tested against.
void yuyv_to_rgb24(const std::uint8_t* yuyv, int bytes_per_line, int width_px, int height_px, std::uint8_t* rgb);

}  // namespace gd::hal
