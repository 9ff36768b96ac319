// Monotonic time source of the firmware loop; the sim backend steps the simulated world when time advances.
#pragma once
#include <cstdint>

namespace gd::hal {

class Clock {
 public:
  virtual ~Clock() = default;
  // Monotonic microseconds since an arbitrary epoch.
  virtual std::int64_t now_us() const = 0;
  // Blocks (or, on a stepped clock, advances simulated time) until now_us() >= deadline_us.
  virtual void sleep_until(std::int64_t deadline_us) = 0;
};

}  // namespace gd::hal
