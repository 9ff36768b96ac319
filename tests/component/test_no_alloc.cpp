// After start-up, one cycle of the simulated dog (pty service, base link, camera frame, handle) does not touch the heap.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "hal/pioneer/arcos_base_link.hpp"
#include "sim_dog.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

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

}  // namespace
}  // namespace gd
