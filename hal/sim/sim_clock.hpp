// Clocks of the simulated dog: stepped (deterministic, for tests) or real time (for the demo).
#pragma once
#include <chrono>
#include <functional>
#include <thread>

#include "hal/clock.hpp"

#pragma once

namespace gd::sim {

// Time moves only when the firmware sleeps; every advance first steps the simulated world.
class SteppedClock final : public hal::Clock {
 public:
  using StepFn = void (*)(void* ctx, std::int64_t now_us);
  void set_step_hook(StepFn fn, void* ctx) { fn_ = fn; ctx_ = ctx; }
  std::int64_t now_us() const override { return now_us_; }
  void sleep_until(std::int64_t deadline_us) override {
    while (now_us_ < deadline_us) {
      now_us_ = std::min(deadline_us, now_us_ + max_step_us_);
      if (fn_) fn_(ctx_, now_us_);
    }
  }
  void set_max_step_us(std::int64_t us) { max_step_us_ = us; }

 private:
  std::int64_t now_us_ = 0;
  std::int64_t max_step_us_ = 5000;
  StepFn fn_ = nullptr;
  void* ctx_ = nullptr;
};

// Wall-clock time; the world is stepped in the same small increments while the firmware waits.
class RealtimeClock final : public hal::Clock {
 public:
  using StepFn = SteppedClock::StepFn;
  RealtimeClock() : t0_(std::chrono::steady_clock::now()) {}
  void set_step_hook(StepFn fn, void* ctx) { fn_ = fn; ctx_ = ctx; }
  std::int64_t now_us() const override {
    return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0_).count();
  }
  void sleep_until(std::int64_t deadline_us) override {
    for (;;) {
      const std::int64_t now = now_us();
      if (fn_) fn_(ctx_, now);
      if (now >= deadline_us) return;
      std::this_thread::sleep_for(std::chrono::microseconds(std::min<std::int64_t>(2000, deadline_us - now)));
    }
  }

 private:
  std::chrono::steady_clock::time_point t0_;
  StepFn fn_ = nullptr;
  void* ctx_ = nullptr;
};

}  // namespace gd::sim
