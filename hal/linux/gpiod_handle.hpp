// The handle on libgpiod 1.6 (GPIO character device): buttons as both-edge events, buzzer and vibration
// as output lines. Debounce and long press are the mission's (handle_ui); patterns are timed by the loop.
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "device_config.hpp"
#include "hal/handle.hpp"

struct gpiod_chip;
struct gpiod_line;

namespace gd::hal {

struct GpioCounters {
  std::uint32_t edges = 0;        // button edge events read
  std::uint32_t read_faults = 0;  // an event read failed (the chip went away)
  std::uint32_t write_faults = 0;
};

class GpiodHandle final : public Handle {
 public:
  // Opens the chip and requests every line; throws std::runtime_error naming the line on any failure.
  explicit GpiodHandle(const DeviceConfig::Gpio& cfg, const char* consumer = "guidedog");
  ~GpiodHandle() override;
  GpiodHandle(const GpiodHandle&) = delete;
  GpiodHandle& operator=(const GpiodHandle&) = delete;

  // The level after the last edge event (non-blocking: drains the line's event queue first).
  bool button_level(Button b) override;
  Status set_output(Output o, bool on) override;
  const GpioCounters& counters() const { return counters_; }
  const std::string& chip_name() const { return chip_name_; }
  int offset_of(Button b) const;
  int offset_of(Output o) const;

 private:
  gpiod_line* find(const GpioLine& l, const char* what);
  // Finds the line and requests it (an edge-event input or an output); throws naming it.
  gpiod_line* request(const GpioLine& l, const char* what, int request_type, const char* consumer);
  gpiod_chip* chip_ = nullptr;
  std::string chip_name_;
  std::array<gpiod_line*, kButtonCount> buttons_{};
  std::array<bool, kButtonCount> level_{};
  std::array<gpiod_line*, kOutputCount> outputs_{};
  std::array<int, kOutputCount> out_state_{};  // -1 unknown
  GpioCounters counters_;
};

}  // namespace gd::hal
