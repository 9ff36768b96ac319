// The real dog's device configuration (/etc/guidedog/device.yaml): device paths, GPIO lines, camera size,
// mount, speeds and the state directory, validated whole at start with messages that name the key.
#pragma once
#include <array>
#include <string>

#include "hal/handle.hpp"

namespace gd::hal {

// How the exposure algorithm's milliseconds reach the sensor.
enum class ExposureControl : std::uint8_t {
  automatic,          // the first that the device offers, in the order below
  exposure_absolute,  // V4L2_CID_EXPOSURE_ABSOLUTE (100 us units), auto exposure switched off
  gain,               // V4L2_CID_GAIN (auto gain off): a sensor without an exposure control
  brightness,         // V4L2_CID_BRIGHTNESS: last resort (a webcam or vivid), monotone in the picture
};
const char* to_string(ExposureControl c);

struct GpioLine {
  int offset = -1;       // line offset on the chip, or -1 when `name` is used
  std::string name;      // line name (gpio-line-names in the device tree)
  bool active_low = false;
};

struct DeviceConfig {
  static constexpr int kVersion = 1;

  struct Camera {
    std::string device = "/dev/video0";
    int width_px = 1600, height_px = 1200;
    std::string pixel_format = "auto";  // auto (RGB3, then YUYV, then MJPG), RGB3, YUYV or MJPG
    int input = -1;                     // V4L2 input to select, -1: leave as is
    double fps = 10.0;
    ExposureControl exposure = ExposureControl::automatic;
    int exposure_latency_frames = 2;     // frames until a new exposure shows (measured by camera-check)
    int buffers = 4;
    double mount_height_m = 0.90;        // Mirror A's focus above the ground (thesis H)
    double slant_deg = 35.0;             // optical axis slanted up (thesis gamma)
  } camera;

  struct Base {
    std::string port = "/dev/ttyS0";
    int baud = 9600;
    double max_speed_m_s = 0.6;
    double max_turn_deg_s = 60.0;
  } base;

  struct Gpio {
    std::string chip = "gpiochip0";  // name, path (/dev/gpiochipN) or label
    std::array<GpioLine, kButtonCount> buttons{};  // go, stop, select
    std::array<GpioLine, kOutputCount> outputs{};  // buzzer, vibration
  } gpio;

  std::string state_dir = "/var/lib/guidedog";
};

// Reads and validates a configuration. Throws std::runtime_error with "<path>: <key>: <what is wrong>"
// for a missing file, bad YAML, a missing or unknown key, a wrong type or a value out of range, or a
// version this firmware does not know.
DeviceConfig load_device_config(const std::string& path);
// The same from YAML text (`origin` names it in messages).
DeviceConfig parse_device_config(const std::string& yaml_text, const std::string& origin);

}  // namespace gd::hal
