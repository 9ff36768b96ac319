// The task table loop on a stepped fake clock: rates, absolute deadlines, budget overruns, worst times,
// late ticks re-anchored rather than burst.
#include <gtest/gtest.h>

#include <vector>

#include "task_loop.hpp"

namespace gd {
namespace {

struct FakeClock : hal::Clock {
  std::int64_t t = 0;
  std::vector<std::int64_t> woke;
  std::int64_t now_us() const override { return t; }
  void sleep_until(std::int64_t d) override {
    if (d > t) t = d;
    woke.push_back(t);
  }
};

struct Work {
  FakeClock* clock;
  std::int64_t cost_us;
  std::vector<std::int64_t> at;
  static void run(void* ctx, std::int64_t now) {
    auto* w = static_cast<Work*>(ctx);
    w->at.push_back(now);
    w->clock->t += w->cost_us;  // the task's run time
  }
};

TEST(TaskLoop, RunsEachTaskAtItsRateOnAbsoluteDeadlines) {
  FakeClock c;
  Work control{&c, 2000, {}}, vision{&c, 30000, {}}, report{&c, 100, {}};
  const std::array<firmware::TaskSpec, 3> table{{
      {"control", 100000, 5000, &Work::run, &control},
      {"vision", 100000, 40000, &Work::run, &vision},
      {"report", 1000000, 1000, &Work::run, &report},
  }};
  firmware::TaskLoop<3> loop(c, table, 100000);
  loop.start();
  for (int k = 0; k < 50; ++k) loop.tick();
  EXPECT_EQ(control.at.size(), 50u);
  EXPECT_EQ(report.at.size(), 5u);
  // Deadlines are absolute: 32 ms of work per tick does not drift the 100 ms grid.
  for (std::size_t k = 0; k < c.woke.size(); ++k) EXPECT_EQ(c.woke[k], static_cast<std::int64_t>(k + 1) * 100000);
  EXPECT_EQ(loop.overruns(), 0);
  EXPECT_EQ(loop.late_ticks(), 0);
  EXPECT_EQ(loop.stats(1).worst_us, 30000);
  EXPECT_EQ(loop.worst_cycle_us(), 32000 + 100);
}

TEST(TaskLoop, CountsBudgetOverrunsAndLateTicksWithoutBursting) {
  FakeClock c;
  Work fast{&c, 1000, {}}, slow{&c, 10000, {}};
  const std::array<firmware::TaskSpec, 2> table{{
      {"fast", 100000, 5000, &Work::run, &fast},
      {"slow", 200000, 50000, &Work::run, &slow},
  }};
  firmware::TaskLoop<2> loop(c, table, 100000);
  loop.start();
  for (int k = 0; k < 10; ++k) loop.tick();
  EXPECT_EQ(loop.overruns(), 0);
  slow.cost_us = 60000;  // over its 50 ms budget, still inside the tick
  for (int k = 0; k < 10; ++k) loop.tick();
  EXPECT_EQ(loop.stats(1).overruns, 5);
  EXPECT_EQ(loop.late_ticks(), 0);
  slow.cost_us = 250000;  // past the next deadline: a late tick
  const std::size_t before = fast.at.size();
  for (int k = 0; k < 4; ++k) loop.tick();
  EXPECT_GE(loop.late_ticks(), 1);
  // After a late tick the loop re-anchors: no burst of back-to-back ticks at the same instant.
  for (std::size_t k = before + 1; k < fast.at.size(); ++k) EXPECT_GE(fast.at[k] - fast.at[k - 1], 100000);
  EXPECT_EQ(loop.stats(1).worst_us, 250000);
}

}  // namespace
}  // namespace gd
