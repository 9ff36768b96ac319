// The fixed-rate loop as data: one table of tasks with their period and time budget, ticked on absolute
// deadlines of the board's clock; per task the runs, the overruns of its budget and its worst time; for
// the loop the ticks whose work ran past the next deadline (a late tick re-anchors instead of bursting).
#pragma once
#include <array>
#include <cassert>
#include <cstdint>

#include "hal/clock.hpp"

namespace gd::firmware {

struct TaskSpec {
  const char* name = "";
  std::int64_t period_us = 0;   // a multiple of the loop's base period
  std::int64_t budget_us = 0;   // time the task may take; more counts as an overrun
  void (*fn)(void* ctx, std::int64_t now_us) = nullptr;
  void* ctx = nullptr;
};

struct TaskStats {
  long runs = 0, overruns = 0;
  std::int64_t worst_us = 0, total_us = 0;
};

// How long work takes is measured on `work_us` when given (the host's steady clock: a stepped simulation
// clock does not move while the firmware computes), else on the board's clock.
using WorkClock = std::int64_t (*)();

template <std::size_t N>
class TaskLoop {
 public:
  TaskLoop(hal::Clock& clock, const std::array<TaskSpec, N>& tasks, std::int64_t base_period_us, WorkClock work_us = nullptr)
      : clock_(clock), tasks_(tasks), base_us_(base_period_us), work_us_(work_us) {
    assert(base_us_ > 0);
    for ([[maybe_unused]] const TaskSpec& t : tasks_) assert(t.fn && t.period_us >= base_us_ && t.period_us % base_us_ == 0);
  }
  void start() { deadline_ = clock_.now_us(); tick_ = 0; }
  // Waits for the next deadline, then runs every task due at this tick, in table order.
  void tick() {
    deadline_ += base_us_;
    clock_.sleep_until(deadline_);
    const std::int64_t now = clock_.now_us(), w0 = work_now();
    for (std::size_t i = 0; i < N; ++i) {
      const TaskSpec& t = tasks_[i];
      if (tick_ % (t.period_us / base_us_) != 0) continue;
      const std::int64_t t0 = work_now();
      t.fn(t.ctx, now);
      const std::int64_t dt = work_now() - t0;
      TaskStats& s = stats_[i];
      ++s.runs;
      s.total_us += dt;
      if (dt > s.worst_us) s.worst_us = dt;
      if (dt > t.budget_us) ++s.overruns;
    }
    ++tick_;
    const std::int64_t cycle = work_now() - w0;
    if (cycle > worst_cycle_us_) worst_cycle_us_ = cycle;
    const std::int64_t end = clock_.now_us();
    if (end > deadline_ + base_us_) {  // the next deadline has passed already: count it, do not catch up
      ++late_ticks_;
      deadline_ = end - base_us_;
    }
  }
  const TaskStats& stats(std::size_t i) const { return stats_[i]; }
  const TaskSpec& spec(std::size_t i) const { return tasks_[i]; }
  long late_ticks() const { return late_ticks_; }
  long overruns() const {
    long n = 0;
    for (const TaskStats& s : stats_) n += s.overruns;
    return n;
  }
  std::int64_t worst_cycle_us() const { return worst_cycle_us_; }
  std::int64_t ticks() const { return tick_; }

 private:
  std::int64_t work_now() const { return work_us_ ? work_us_() : clock_.now_us(); }
  hal::Clock& clock_;
  std::array<TaskSpec, N> tasks_;
  std::array<TaskStats, N> stats_{};
  std::int64_t base_us_;
  WorkClock work_us_;
  std::int64_t deadline_ = 0, tick_ = 0, worst_cycle_us_ = 0;
  long late_ticks_ = 0;
};

}  // namespace gd::firmware
