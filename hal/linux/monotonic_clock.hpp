// The real dog's clock: CLOCK_MONOTONIC, slept on absolute deadlines (clock_nanosleep TIMER_ABSTIME).
#pragma once
#include <cerrno>
#include <ctime>

#include "hal/clock.hpp"

namespace gd::hal {

class MonotonicClock final : public Clock {
 public:
  std::int64_t now_us() const override {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
  }
  // Returns early on a signal (SIGTERM): the loop checks its stop flag and the deadline itself.
  void sleep_until(std::int64_t deadline_us) override {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(deadline_us / 1000000);
    ts.tv_nsec = static_cast<long>((deadline_us % 1000000) * 1000);
    (void)clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
  }
};

}  // namespace gd::hal
