// The parent state's faults injected into the simulated dog while it navigates: the stop button (with
// contact bounce), an unplugged cable, a camera that stops, a low battery. Each must end in safe_stop with
// its reason, the base commanded to rest, and the fault cue on the handle's buzzer and vibration.
#include <gtest/gtest.h>

#include <functional>
#include <memory>

#include "hal/pioneer/arcos_base_link.hpp"
#include "mission/handle_ui.hpp"
#include "mission/state_machine.hpp"
#include "sim_dog.hpp"

namespace gd {
namespace {

struct Navigate : mission::StateBehaviour {
  hal::ArcosBaseLink* link = nullptr;
  bool update(std::int64_t, mission::Trigger&) override {
    link->set_velocity(0.3, 0.0);
    return false;
  }
};
struct SafeStop : mission::StateBehaviour {
  hal::ArcosBaseLink* link = nullptr;
  mission::CuePlayer* cues = nullptr;
  std::int64_t entered_ms = -1;
  void enter(std::int64_t now) override {
    link->stop();
    cues->play(mission::Cue::fault, now);
    entered_ms = now;
  }
  bool update(std::int64_t, mission::Trigger&) override {
    link->set_velocity(0, 0);
    return false;
  }
};

struct Rig {
  hal::BoardOptions opt;
  std::unique_ptr<sim::SimDog> dog;
  std::unique_ptr<hal::ArcosBaseLink> link;
  Navigate nav;
  SafeStop stop;
  mission::CuePlayer cues;
  mission::ButtonDebouncer deb{30, 2000};
  std::unique_ptr<mission::StateMachine> sm;
  std::int64_t last_frame_ms = 0;
  Rig() {
    opt.width_px = 400;
    dog = std::make_unique<sim::SimDog>(opt);
    link = std::make_unique<hal::ArcosBaseLink>(dog->base_serial());
    nav.link = link.get();
    stop.link = link.get();
    stop.cues = &cues;
    std::array<mission::StateBehaviour*, mission::kStateCount> b{};
    b[static_cast<int>(mission::State::navigate)] = &nav;
    b[static_cast<int>(mission::State::safe_stop)] = &stop;
    sm = std::make_unique<mission::StateMachine>(b);
    EXPECT_EQ(dog->camera().start(), hal::Status::ok);
  }
  // One 50 ms control tick of the loop: link, camera, buttons, the machine, the cues.
  void tick() {
    hal::Clock& c = dog->clock();
    c.sleep_until(c.now_us() + 50000);
    const std::int64_t now_us = c.now_us(), now_ms = now_us / 1000;
    link->poll(now_us);
    hal::FrameView f;
    if (dog->camera().acquire(f, 0) == hal::Status::ok) {
      last_frame_ms = now_ms;
      dog->camera().release(f);
    }
    mission::FixedVector<mission::ButtonEdge, 16> edges;
    std::array<bool, hal::kButtonCount> raw{};
    for (int i = 0; i < hal::kButtonCount; ++i) raw[i] = dog->handle().button_level(static_cast<hal::Button>(i));
    deb.sample(now_ms, raw, edges);
    mission::HealthInputs in;
    in.now_ms = now_ms;
    for (const auto& e : edges) in.stop_down |= e.button == hal::Button::stop && e.event == mission::ButtonEvent::down;
    const hal::BaseState& st = link->state();
    in.link_connected = st.connected;
    in.last_sip_ms = st.last_sip_us / 1000;
    in.last_frame_ms = last_frame_ms;
    in.battery_v = st.battery_v;
    sm->tick(in);
    bool bz = false, vib = false;
    cues.update(now_ms, bz, vib);
    dog->handle().set_output(hal::Output::buzzer, bz);
    dog->handle().set_output(hal::Output::vibration, vib);
  }
  // Connect, start navigating with the camera needed, run a while.
  void start_navigating() {
    for (int k = 0; k < 100 && !link->state().connected; ++k) tick();
    ASSERT_TRUE(link->state().connected);
    sm->start(dog->clock().now_us() / 1000);
    sm->set_camera_needed(true);
    ASSERT_TRUE(sm->fire(mission::Trigger::go, dog->clock().now_us() / 1000));
    for (int k = 0; k < 20; ++k) tick();
    ASSERT_EQ(sm->state(), mission::State::navigate);
    ASSERT_GT(dog->base().setpoints().target_v_m_s, 0.2);
  }
};

struct Case {
  const char* name;
  mission::Fault fault;
  std::function<void(Rig&)> inject;
  int max_ms;  // from the injection to safe_stop
};

TEST(ParentFaults, EachFaultEndsInASafeStopWithTheFaultCue) {
  const Case cases[] = {
      {"stop button (bouncing)", mission::Fault::stop_button,
       [](Rig& r) {
         const std::int64_t t = r.dog->clock().now_us() / 1000;
         r.dog->sim_handle().script({{t + 100, hal::Button::stop, 300, 15}});
       },
       300},
      {"cable unplugged", mission::Fault::link_lost, [](Rig& r) { r.dog->pty().set_unplugged(true); }, 1300},
      {"camera stops", mission::Fault::camera_stalled, [](Rig& r) { r.dog->sim_camera().set_stalled(true); }, 700},
      {"battery at 10.5 V", mission::Fault::low_battery, [](Rig& r) { r.dog->base().set_battery_dv(105); }, 2600},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Rig r;
    r.start_navigating();
    const std::int64_t t0 = r.dog->clock().now_us() / 1000;
    c.inject(r);
    int ticks = 0;
    while (r.sm->state() != mission::State::safe_stop && ticks < 100) {
      r.tick();
      ++ticks;
    }
    ASSERT_EQ(r.sm->state(), mission::State::safe_stop);
    EXPECT_EQ(r.sm->fault(), c.fault) << mission::to_string(r.sm->fault());
    EXPECT_LE(r.stop.entered_ms - t0, c.max_ms);
    for (int k = 0; k < 30; ++k) r.tick();
    EXPECT_EQ(r.sm->state(), mission::State::safe_stop);
    // The base is commanded to rest (for the unplugged cable, the robot's own watchdog stops it).
    if (c.fault != mission::Fault::link_lost) {
      EXPECT_EQ(r.dog->base().setpoints().target_v_m_s, 0.0);
    }
    EXPECT_LT(std::abs(r.dog->base().velocity_m_s()), 0.05);
    // The fault cue: 100 ms pulses on both outputs, recorded by the handle.
    int bz_on = 0, vib_on = 0;
    for (const sim::OutputEvent& e : r.dog->sim_handle().recorded()) {
      if (e.t_us / 1000 < r.stop.entered_ms || !e.on) continue;
      bz_on += e.output == hal::Output::buzzer;
      vib_on += e.output == hal::Output::vibration;
    }
    EXPECT_GE(bz_on, 5);
    EXPECT_GE(vib_on, 5);
    EXPECT_EQ(r.cues.playing(), mission::Cue::fault);
  }
}

TEST(ParentFaults, AGarbledByteNowAndThenIsNotAFault) {
  Rig r;
  r.start_navigating();
  r.dog->pty().set_corrupt_every(25);
  for (int k = 0; k < 100; ++k) r.tick();
  EXPECT_EQ(r.sm->state(), mission::State::navigate);
  EXPECT_GT(r.link->counters().bad_packets + r.link->counters().bad_sips + r.link->counters().junk_bytes, 0u);
}

// A pulled camera or serial line stops the dog (above); when the device comes back the fault goes, the
// user's go clears the safe stop (refused while the device is still away) and the dog can go again.
TEST(ParentFaults, APulledDeviceRecoversWhenItReturns) {
  struct Pull {
    const char* name;
    mission::Fault fault;
    std::function<void(Rig&, bool)> set_away;
  };
  const Pull pulls[] = {
      {"serial line", mission::Fault::link_lost, [](Rig& r, bool away) { r.dog->pty().set_unplugged(away); }},
      {"camera", mission::Fault::camera_stalled, [](Rig& r, bool away) { r.dog->sim_camera().set_stalled(away); }},
  };
  for (const Pull& p : pulls) {
    SCOPED_TRACE(p.name);
    Rig r;
    r.start_navigating();
    p.set_away(r, true);
    for (int k = 0; k < 60 && r.sm->state() != mission::State::safe_stop; ++k) r.tick();
    ASSERT_EQ(r.sm->state(), mission::State::safe_stop);
    EXPECT_EQ(r.sm->fault(), p.fault);
    for (int k = 0; k < 20; ++k) r.tick();
    const std::int64_t now = r.dog->clock().now_us() / 1000;
    EXPECT_FALSE(r.sm->fire(mission::Trigger::clear, now)) << "cleared while the device is still away";
    EXPECT_EQ(r.sm->state(), mission::State::safe_stop);
    p.set_away(r, false);
    // The link re-handshakes after its retry pause; frames flow again at once.
    bool cleared = false;
    for (int k = 0; k < 100 && !cleared; ++k) {
      r.tick();
      cleared = r.sm->fire(mission::Trigger::clear, r.dog->clock().now_us() / 1000);
    }
    ASSERT_TRUE(cleared);
    EXPECT_EQ(r.sm->state(), mission::State::idle);
    EXPECT_TRUE(r.link->state().connected);
    ASSERT_TRUE(r.sm->fire(mission::Trigger::go, r.dog->clock().now_us() / 1000));
    for (int k = 0; k < 30; ++k) r.tick();
    EXPECT_EQ(r.sm->state(), mission::State::navigate);
    EXPECT_GT(r.dog->base().velocity_m_s(), 0.1);  // moving again
  }
}

}  // namespace
}  // namespace gd
