// After start-up, one cycle of the simulated dog (pty service, base link, camera frame, handle) does not touch the heap.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "hal/pioneer/arcos_base_link.hpp"
#include "mission/handle_ui.hpp"
#include "mission/state_machine.hpp"
#include "mission/teach.hpp"
#include "sim_dog.hpp"
#include "task_loop.hpp"

#include "../alloc_counter.hpp"

namespace gd {
namespace {

TEST(NoAlloc, CountingWorks) {
  g_allocations = 0;
  g_counting = true;
  auto* v = new std::vector<int>(100);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations.load(), 1);  // the counter itself can fail
}

// The trainer's console is read inside the loop (the trainer mode): a line and its reply, good or bad,
// parse without the heap, and a bad one still says what is wrong.
TEST(NoAlloc, AConsoleLineParsesWithoutTheHeap) {
  struct Line { const char* text; bool ok; const char* says; };
  const Line lines[] = {
      {"follow_curb 3.5 1.1   # to the corner", true, ""},
      {"obstacle_px 0.1 10 20 11 21 30 40 31 41", true, ""},
      {"route a_much_longer_route_name_ok", true, ""},
      {"fly_to_the_moon_with_a_very_long_verb_name_indeed 3", false, "unknown verb 'fly_to_the_moon"},
      {"turn 1234567890123456789012345678901234567890", false, "is not a number"},
      {"turn 9x", false, "turn: '9x' is not a number"},
      {"route a_name_that_is_longer_than_thirty_one_chars", false, "route: name too long"},
      {"learn_pole 1", false, "learn_pole: needs 2 numbers"},
      {"curb up", false, "curb: left or right"},
  };
  for (const Line& l : lines) {
    mission::TeachCommand c;
    mission::TeachWhy why{};
    g_allocations = 0;
    g_counting = true;
    const bool ok = mission::parse_teach_line(l.text, c, why);
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0) << l.text;
    EXPECT_EQ(ok, l.ok) << l.text << ": " << why.data();
    EXPECT_NE(std::string(why.data()).find(l.says), std::string::npos) << l.text << ": " << why.data();
  }
}

TEST(NoAlloc, SimulatedDogCycleIsAllocationFree) {
  hal::BoardOptions opt;
  opt.width_px = 320;
  sim::SimDog dog(opt);
  hal::ArcosBaseLink link(dog.base_serial());
  ASSERT_EQ(dog.camera().start(), hal::Status::ok);
  hal::Clock& clock = dog.clock();
  std::int64_t deadline = clock.now_us();
  auto cycle = [&](int i) {
    deadline += 50000;
    clock.sleep_until(deadline);
    link.poll(clock.now_us());
    link.set_velocity(0.5, 0.1 * (i % 3 - 1));
    (void)dog.handle().button_level(hal::Button::go);
    dog.handle().set_output(hal::Output::buzzer, (i % 4) == 0);
    if (i % 3 == 0) {
      hal::FrameView f;
      if (dog.camera().acquire(f, 200) == hal::Status::ok) dog.camera().release(f);
    }
  };
  for (int i = 0; i < 40; ++i) cycle(i);  // start-up: handshake, first frames, first truth samples
  ASSERT_TRUE(link.state().connected);
  g_allocations = 0;
  g_counting = true;
  for (int i = 40; i < 240; ++i) cycle(i);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(link.state().connected);
  EXPECT_GT(dog.base().distance_travelled_m(), 3.0);
}

// The whole firmware's loop (task table, state machine, handle, vision, teach and repeat, a stop press into
// safe_stop) is counted in tests/sil/test_dog_no_alloc.cpp.

}  // namespace
}  // namespace gd
