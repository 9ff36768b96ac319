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

// The firmware's loop as `guidedog run` builds it: the task table (link, handle, control), the state
// machine with its parent's checks, the debouncer and the cue player, through a route-number cue, driving,
// and a stop press that ends in safe_stop with the fault cue: no heap allocation after start-up.
struct LoopRig {
  hal::ArcosBaseLink* link = nullptr;
  hal::Handle* handle = nullptr;
  mission::StateMachine* sm = nullptr;
  mission::CuePlayer cues;
  mission::ButtonDebouncer deb{30, 2000};
  bool stop_down = false;
  struct Drive : mission::StateBehaviour {
    LoopRig* r = nullptr;
    bool update(std::int64_t, mission::Trigger&) override {
      r->link->set_velocity(0.4, 0.0);
      return false;
    }
  } drive;
  struct Safe : mission::StateBehaviour {
    LoopRig* r = nullptr;
    void enter(std::int64_t now) override {
      r->link->emergency_stop();
      r->cues.play(mission::Cue::fault, now);
    }
  } safe;
  static void link_task(void* c, std::int64_t now) { static_cast<LoopRig*>(c)->link->poll(now); }
  static void handle_task(void* c, std::int64_t now_us) {
    LoopRig& r = *static_cast<LoopRig*>(c);
    std::array<bool, hal::kButtonCount> raw{};
    for (int i = 0; i < hal::kButtonCount; ++i) raw[i] = r.handle->button_level(static_cast<hal::Button>(i));
    mission::FixedVector<mission::ButtonEdge, 16> edges;
    r.deb.sample(now_us / 1000, raw, edges);
    for (const auto& e : edges) {
      if (e.button == hal::Button::stop && e.event == mission::ButtonEvent::down) r.stop_down = true;
      if (e.button == hal::Button::select && e.event == mission::ButtonEvent::press) r.cues.play(mission::Cue::route_number, now_us / 1000, 2);
    }
    bool bz = false, vib = false;
    r.cues.update(now_us / 1000, bz, vib);
    r.handle->set_output(hal::Output::buzzer, bz);
    r.handle->set_output(hal::Output::vibration, vib);
  }
  static void control_task(void* c, std::int64_t now_us) {
    LoopRig& r = *static_cast<LoopRig*>(c);
    const hal::BaseState& st = r.link->state();
    mission::HealthInputs in;
    in.now_ms = now_us / 1000;
    in.stop_down = r.stop_down;
    r.stop_down = false;
    in.link_connected = st.connected;
    in.last_sip_ms = st.last_sip_us / 1000;
    in.battery_v = st.battery_v;
    if (r.sm->state() == mission::State::idle) {
      if (st.connected) r.sm->fire(mission::Trigger::go, in.now_ms);
      return;
    }
    r.sm->tick(in);
  }
};

TEST(NoAlloc, TheFirmwareLoopWithStateMachineHandleAndCuesIsAllocationFree) {
  hal::BoardOptions opt;
  opt.width_px = 320;
  opt.presses = "select@4,stop@9";
  sim::SimDog dog(opt);
  hal::ArcosBaseLink link(dog.base_serial());
  LoopRig rig;
  rig.link = &link;
  rig.handle = &dog.handle();
  rig.drive.r = &rig;
  rig.safe.r = &rig;
  std::array<mission::StateBehaviour*, mission::kStateCount> beh{};
  beh[static_cast<int>(mission::State::navigate)] = &rig.drive;
  beh[static_cast<int>(mission::State::safe_stop)] = &rig.safe;
  mission::StateMachine sm(beh);
  rig.sm = &sm;
  const std::array<firmware::TaskSpec, 3> tasks{{
      {"link", 50000, 2000, &LoopRig::link_task, &rig},
      {"handle", 50000, 1000, &LoopRig::handle_task, &rig},
      {"control", 50000, 5000, &LoopRig::control_task, &rig},
  }};
  firmware::TaskLoop<3> loop(dog.clock(), tasks, 50000);
  sm.start(dog.clock().now_us() / 1000);
  loop.start();
  for (int i = 0; i < 40; ++i) loop.tick();  // start-up: handshake, first SIPs
  ASSERT_TRUE(link.state().connected);
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 200; ++i) loop.tick();  // to 12 s: the route cue at 4 s, driving, the stop at 9 s
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(sm.state(), mission::State::safe_stop);
  EXPECT_EQ(sm.fault(), mission::Fault::stop_button);
  EXPECT_EQ(rig.cues.playing(), mission::Cue::fault);
  EXPECT_GT(dog.base().distance_travelled_m(), 1.0);
  EXPECT_GT(dog.sim_handle().recorded().size(), 10u);  // the route cue's and the fault cue's pulses
}

}  // namespace
}  // namespace gd
