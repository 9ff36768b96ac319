// Handle HAL backend of the simulated dog: scripted button presses in, buzzer and vibration recorded out.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "hal/clock.hpp"
#include "hal/handle.hpp"

namespace gd::sim {

struct ButtonPress {
  std::int64_t at_ms = 0;
  hal::Button button = hal::Button::go;
  int hold_ms = 150;
  int bounce_ms = 0;  // contact bounce: the level chatters for this long at press and release
};

struct OutputEvent {
  std::int64_t t_us = 0;
  hal::Output output = hal::Output::buzzer;
  bool on = false;
};

class SimHandle final : public hal::Handle {
 public:
  static constexpr std::size_t kMaxRecorded = 4096;
  explicit SimHandle(const hal::Clock& clock) : clock_(clock) { recorded_.reserve(kMaxRecorded); }

  void script(std::vector<ButtonPress> presses) { presses_ = std::move(presses); }
  bool button_level(hal::Button b) override;
  hal::Status set_output(hal::Output o, bool on) override;

  const std::vector<OutputEvent>& recorded() const { return recorded_; }
  bool output_level(hal::Output o) const { return level_[static_cast<int>(o)]; }
  std::uint32_t dropped_records() const { return dropped_; }

 private:
  const hal::Clock& clock_;
  std::vector<ButtonPress> presses_;
  std::vector<OutputEvent> recorded_;
  std::array<bool, hal::kOutputCount> level_{};
  std::uint32_t dropped_ = 0;
};

}  // namespace gd::sim
