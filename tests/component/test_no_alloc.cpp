// After start-up, one cycle of the simulated dog (pty service, base link, camera frame, handle) does not touch the heap.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "hal/pioneer/arcos_base_link.hpp"
#include "mission/handle_ui.hpp"
#include "mission/state_machine.hpp"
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
