// The real guide dog: V4L2 camera, the Pioneer on a termios UART and the handle on libgpiod, from the
// device configuration file.
#pragma once
#include <memory>

#include "device_config.hpp"
#include "gpiod_handle.hpp"
#include "hal/board.hpp"
#include "monotonic_clock.hpp"
#include "serial_termios.hpp"
#include "v4l2_camera.hpp"

namespace gd::hal {

constexpr const char* kDefaultDeviceConfig = "/etc/guidedog/device.yaml";

class LinuxBoard final : public Board {
 public:
  // Throws std::runtime_error with the file, key or device that is wrong.
  explicit LinuxBoard(const DeviceConfig& cfg);
  const char* name() const override { return "linux"; }
  Clock& clock() override { return clock_; }
  Camera& camera() override { return camera_; }
  SerialPort& base_serial() override { return serial_; }
  Handle& handle() override { return handle_; }
  void write_report(const std::string&, std::span<const TrackPoint>) override {}
  const DeviceConfig& config() const { return cfg_; }
  DeviceLimits limits() const override { return {cfg_.base.max_speed_m_s, cfg_.base.max_turn_deg_s * 3.14159265358979323846 / 180}; }

 private:
  DeviceConfig cfg_;
  MonotonicClock clock_;
  V4l2Camera camera_;
  TermiosSerialPort serial_;
  GpiodHandle handle_;
};

}  // namespace gd::hal
