// The simulated handle: scripted presses (with contact bounce) in, buzzer and vibration recorded with times out.
#include <gtest/gtest.h>

#include "sim_clock.hpp"
#include "sim_handle.hpp"

namespace gd::sim {
namespace {

TEST(SimHandle, ScriptedPressesAppearAtTheirTimes) {
  SteppedClock clock;
  SimHandle h(clock);
  h.script({{1000, hal::Button::go, 200, 0}, {1500, hal::Button::stop, 100, 0}});
  clock.sleep_until(999000);
  EXPECT_FALSE(h.button_level(hal::Button::go));
  clock.sleep_until(1000000);
  EXPECT_TRUE(h.button_level(hal::Button::go));
  EXPECT_FALSE(h.button_level(hal::Button::stop));
  clock.sleep_until(1199000);
  EXPECT_TRUE(h.button_level(hal::Button::go));
  clock.sleep_until(1200000);
  EXPECT_FALSE(h.button_level(hal::Button::go));
  clock.sleep_until(1550000);
  EXPECT_TRUE(h.button_level(hal::Button::stop));
}

TEST(SimHandle, BouncingContactChattersAtBothEdges) {
  SteppedClock clock;
  SimHandle h(clock);
  h.script({{100, hal::Button::select, 300, 8}});
  int changes = 0;
  bool last = false;
  for (int ms = 90; ms < 430; ++ms) {
    clock.sleep_until(ms * 1000LL);
    const bool l = h.button_level(hal::Button::select);
    if (l != last) ++changes;
    last = l;
  }
  EXPECT_GT(changes, 8);  // a naive edge counter would see several presses
  EXPECT_FALSE(last);
}

TEST(SimHandle, OutputsAreRecordedWithTimesOnlyWhenTheyChange) {
  SteppedClock clock;
  SimHandle h(clock);
  clock.sleep_until(5000);
  h.set_output(hal::Output::buzzer, true);
  h.set_output(hal::Output::buzzer, true);  // no change: not recorded again
  clock.sleep_until(105000);
  h.set_output(hal::Output::buzzer, false);
  h.set_output(hal::Output::vibration, true);
  ASSERT_EQ(h.recorded().size(), 3u);
  EXPECT_EQ(h.recorded()[0].t_us, 5000);
  EXPECT_TRUE(h.recorded()[0].on);
  EXPECT_EQ(h.recorded()[1].t_us, 105000);
  EXPECT_EQ(h.recorded()[2].output, hal::Output::vibration);
  EXPECT_TRUE(h.output_level(hal::Output::vibration));
}

}  // namespace
}  // namespace gd::sim
