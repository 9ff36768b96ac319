// The handle the blind user holds: buttons in (raw levels), buzzer and vibration motor out.
#pragma once
#include <cstdint>

#include "hal/status.hpp"

namespace gd::hal {

enum class Button : std::uint8_t { go = 0, stop = 1, select = 2, count = 3 };
enum class Output : std::uint8_t { buzzer = 0, vibration = 1, count = 2 };

constexpr int kButtonCount = static_cast<int>(Button::count);
constexpr int kOutputCount = static_cast<int>(Output::count);

class Handle {
 public:
  virtual ~Handle() = default;
  // Raw (undebounced) level of a button at the time of the call: true = pressed.
  virtual bool button_level(Button b) = 0;
  virtual Status set_output(Output o, bool on) = 0;
};

}  // namespace gd::hal
