// The firmware's parent checks against the mocked HAL with injected faults: a camera that stops or fails,
// a serial adapter that fails to write, a stop button that bounces; each to safe_stop with the fault cue.
#include <gtest/gtest.h>

#include "hal/mock/mock_hal.hpp"
#include "hal/pioneer/arcos_base_link.hpp"
#include "mission/handle_ui.hpp"
#include "mission/state_machine.hpp"

namespace gd {
namespace {

struct SafeStop : mission::StateBehaviour {
  mission::CuePlayer* cues = nullptr;
  int entered = 0;
  void enter(std::int64_t now) override {
    ++entered;
    cues->play(mission::Cue::fault, now);
  }
};

// The loop's health sampling as guidedog run does it, but over mocks.
struct Rig {
  hal::mock::MockClock clock;
  hal::mock::MockCamera camera{clock};
  hal::mock::MockHandle handle{clock};
  mission::CuePlayer cues;
  mission::ButtonDebouncer deb{30, 2000};
  SafeStop safe;
  std::unique_ptr<mission::StateMachine> sm;
  bool link_up = true;
  std::int64_t last_sip_ms = 0, last_frame_ms = 0;
  Rig() {
    safe.cues = &cues;
    std::array<mission::StateBehaviour*, mission::kStateCount> b{};
    b[static_cast<int>(mission::State::safe_stop)] = &safe;
    sm = std::make_unique<mission::StateMachine>(b);
    EXPECT_EQ(camera.start(), hal::Status::ok);
    sm->start(0);
    sm->set_camera_needed(true);
    EXPECT_TRUE(sm->fire(mission::Trigger::go, 0));
  }
  void tick() {
    clock.advance_us(50000);
    const std::int64_t now_ms = clock.now_us() / 1000;
    hal::FrameView f;
    if (camera.acquire(f, 0) == hal::Status::ok) {
      last_frame_ms = now_ms;
      camera.release(f);
    }
    if (link_up) last_sip_ms = now_ms;
    std::array<bool, hal::kButtonCount> raw{};
    for (int i = 0; i < hal::kButtonCount; ++i) raw[i] = handle.button_level(static_cast<hal::Button>(i));
    mission::FixedVector<mission::ButtonEdge, 16> edges;
    deb.sample(now_ms, raw, edges);
    mission::HealthInputs in;
    in.now_ms = now_ms;
    for (const auto& e : edges) in.stop_down |= e.button == hal::Button::stop && e.event == mission::ButtonEvent::down;
    in.link_connected = link_up;
    in.last_sip_ms = last_sip_ms;
    in.last_frame_ms = last_frame_ms;
    in.battery_v = 12.5;
    sm->tick(in);
    bool bz = false, vib = false;
    cues.update(now_ms, bz, vib);
    handle.set_output(hal::Output::buzzer, bz);
    handle.set_output(hal::Output::vibration, vib);
  }
  void run(int ticks) {
    for (int i = 0; i < ticks; ++i) tick();
  }
  int pulses(hal::Output o) const {
    int n = 0;
    for (const auto& c : handle.changes) n += c.output == o && c.on;
    return n;
  }
};

TEST(MockFaults, ACameraThatStopsDeliveringIsAFault) {
  Rig r;
  r.run(20);
  ASSERT_EQ(r.sm->state(), mission::State::navigate);
  r.camera.stalled = true;
  r.run(20);
  EXPECT_EQ(r.sm->state(), mission::State::safe_stop);
  EXPECT_EQ(r.sm->fault(), mission::Fault::camera_stalled);
  EXPECT_GE(r.pulses(hal::Output::buzzer), 3);
  EXPECT_GE(r.pulses(hal::Output::vibration), 3);
}

TEST(MockFaults, ACameraDeviceThatFailsIsAFault) {
  Rig r;
  r.run(10);
  r.camera.failed = true;
  r.run(20);
  EXPECT_EQ(r.sm->fault(), mission::Fault::camera_stalled);
}

TEST(MockFaults, ABouncingStopButtonIsOneStop) {
  Rig r;
  r.run(10);
  // 20 ms of bounce, then held.
  for (int k = 0; k < 4; ++k) {
    r.handle.level[static_cast<int>(hal::Button::stop)] = k % 2 == 0;
    r.clock.advance_us(5000);
  }
  r.handle.level[static_cast<int>(hal::Button::stop)] = true;
  r.run(4);
  r.handle.level[static_cast<int>(hal::Button::stop)] = false;
  r.run(10);
  EXPECT_EQ(r.sm->state(), mission::State::safe_stop);
  EXPECT_EQ(r.sm->fault(), mission::Fault::stop_button);
  EXPECT_EQ(r.safe.entered, 1);
}

TEST(MockFaults, ASerialAdapterThatFailsToWriteNeverConnectsAndIsCounted) {
  hal::mock::MockClock clock;
  hal::mock::MockSerialPort port;
  port.fail_write = true;
  hal::ArcosBaseLink link(port);
  hal::Status worst = hal::Status::ok;
  for (int i = 0; i < 60; ++i) {
    clock.advance_us(50000);
    const hal::Status s = link.poll(clock.now_us());
    if (s != hal::Status::ok) worst = s;
  }
  EXPECT_FALSE(link.state().connected);
  EXPECT_GT(link.counters().write_faults, 0u);
  EXPECT_NE(worst, hal::Status::ok);
  // And the parent, fed with that link, stops: not connected is a lost link.
  Rig r;
  r.link_up = false;
  r.tick();
  EXPECT_EQ(r.sm->fault(), mission::Fault::link_lost);
}

TEST(MockFaults, TheMockCameraShowsANewExposureFramesLater) {
  hal::mock::MockClock clock;
  hal::mock::MockCamera cam(clock);
  ASSERT_EQ(cam.start(), hal::Status::ok);
  ASSERT_EQ(cam.set_exposure(20.0f), hal::Status::ok);
  float seen[4] = {};
  for (float& e : seen) {
    hal::FrameView f;
    ASSERT_EQ(cam.acquire(f, 0), hal::Status::ok);
    e = f.exposure_ms;
    cam.release(f);
  }
  EXPECT_EQ(seen[0], 8.0f);
  EXPECT_EQ(seen[1], 8.0f);
  EXPECT_EQ(seen[2], 20.0f);
  EXPECT_EQ(cam.set_exposure(500.0f), hal::Status::bad_arg);
}

}  // namespace
}  // namespace gd
