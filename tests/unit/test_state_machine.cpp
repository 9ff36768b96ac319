// The state machine walked through a table of cases: every legal transition, every illegal one refused,
// every fault the parent handles from every state, and recovery only once the fault has gone.
#include <gtest/gtest.h>

#include <vector>

#include "mission/state_machine.hpp"

namespace gd {
namespace {
using mission::Fault;
using mission::State;
using mission::Trigger;

struct Probe : mission::StateBehaviour {
  int enters = 0, exits = 0, updates = 0;
  bool want = false;
  Trigger next = Trigger::fault;
  void enter(std::int64_t) override { ++enters; }
  void exit(std::int64_t) override { ++exits; }
  bool update(std::int64_t, Trigger& t) override {
    ++updates;
    if (!want) return false;
    want = false;
    t = next;
    return true;
  }
};

struct Rig {
  std::array<Probe, mission::kStateCount> probes;
  mission::StateMachine sm;
  std::int64_t t = 1000;
  static std::array<mission::StateBehaviour*, mission::kStateCount> ptrs(std::array<Probe, mission::kStateCount>& p) {
    std::array<mission::StateBehaviour*, mission::kStateCount> a{};
    for (int i = 0; i < mission::kStateCount; ++i) a[i] = &p[i];
    return a;
  }
  Rig() : sm(ptrs(probes)) { sm.start(t); }
  mission::HealthInputs healthy() const {
    mission::HealthInputs in;
    in.now_ms = t;
    in.link_connected = true;
    in.last_sip_ms = t - 50;
    in.last_frame_ms = t - 60;
    in.battery_v = 12.6;
    return in;
  }
  void tick() { sm.tick(healthy()); t += 100; }
  Probe& of(State s) { return probes[static_cast<int>(s)]; }
};

// A way to reach each state from idle.
std::vector<Trigger> path_to(State s) {
  switch (s) {
    case State::idle: return {};
    case State::learn: return {Trigger::teach};
    case State::navigate: return {Trigger::go};
    case State::avoid: return {Trigger::go, Trigger::obstacle};
    case State::localize: return {Trigger::go, Trigger::landmark};
    case State::paused: return {Trigger::go, Trigger::pause};
    case State::safe_stop: return {Trigger::fault};
    case State::arrived: return {Trigger::go, Trigger::arrived};
  }
  return {};
}

TEST(StateMachine, EveryRowOfTheTableIsTakenWithExitAndEnter) {
  for (const mission::Transition& tr : mission::kTransitions) {
    SCOPED_TRACE(std::string(mission::to_string(tr.from)) + " --" + mission::to_string(tr.trigger) + "--> " + mission::to_string(tr.to));
    Rig r;
    for (Trigger t : path_to(tr.from)) ASSERT_TRUE(r.sm.fire(t, r.t));
    ASSERT_EQ(r.sm.state(), tr.from);
    const int exits = r.of(tr.from).exits, enters = r.of(tr.to).enters;
    EXPECT_TRUE(r.sm.fire(tr.trigger, r.t));
    EXPECT_EQ(r.sm.state(), tr.to);
    EXPECT_EQ(r.of(tr.from).exits, exits + 1);
    EXPECT_EQ(r.of(tr.to).enters, enters + 1);
  }
}

TEST(StateMachine, EverythingNotInTheTableIsRefusedAndChangesNothing) {
  int refused = 0;
  for (int s = 0; s < mission::kStateCount; ++s)
    for (int t = 0; t < mission::kTriggerCount; ++t) {
      State to;
      if (mission::lookup_transition(static_cast<State>(s), static_cast<Trigger>(t), to)) continue;
      Rig r;
      for (Trigger p : path_to(static_cast<State>(s))) ASSERT_TRUE(r.sm.fire(p, r.t));
      const long before = r.sm.rejected();
      EXPECT_FALSE(r.sm.fire(static_cast<Trigger>(t), r.t)) << mission::to_string(static_cast<State>(s)) << " " << mission::to_string(static_cast<Trigger>(t));
      EXPECT_EQ(r.sm.state(), static_cast<State>(s));
      EXPECT_EQ(r.sm.rejected(), before + 1);
      ++refused;
    }
  EXPECT_GT(refused, 60);  // the table is sparse: most pairs are illegal
}

struct FaultCase {
  const char* name;
  Fault expected;
  void (*inject)(mission::HealthInputs&);
};
const FaultCase kFaults[] = {
    {"stop button", Fault::stop_button, [](mission::HealthInputs& in) { in.stop_down = true; }},
    {"link disconnected", Fault::link_lost, [](mission::HealthInputs& in) { in.link_connected = false; }},
    {"no SIP for 1.2 s", Fault::link_lost, [](mission::HealthInputs& in) { in.last_sip_ms = in.now_ms - 1200; }},
    {"camera silent 0.8 s", Fault::camera_stalled, [](mission::HealthInputs& in) { in.last_frame_ms = in.now_ms - 800; }},
};

TEST(StateMachine, TheParentHandlesEveryFaultFromEveryState) {
  for (const FaultCase& fc : kFaults)
    for (int s = 0; s < mission::kStateCount; ++s) {
      if (static_cast<State>(s) == State::safe_stop) continue;
      SCOPED_TRACE(std::string(fc.name) + " in " + mission::to_string(static_cast<State>(s)));
      Rig r;
      r.sm.set_camera_needed(true);
      for (Trigger p : path_to(static_cast<State>(s))) ASSERT_TRUE(r.sm.fire(p, r.t));
      r.tick();
      ASSERT_EQ(r.sm.state(), static_cast<State>(s));
      mission::HealthInputs in = r.healthy();
      fc.inject(in);
      const int updates = r.of(static_cast<State>(s)).updates;
      r.sm.tick(in);
      EXPECT_EQ(r.sm.state(), State::safe_stop);
      EXPECT_EQ(r.sm.fault(), fc.expected);
      EXPECT_EQ(r.of(State::safe_stop).enters, 1);                    // safe_stop's enter stops the base
      EXPECT_EQ(r.of(static_cast<State>(s)).updates, updates);        // the fault wins over the child's update
    }
}

TEST(StateMachine, LowBatteryMustLastAndADipDoesNotStop) {
  Rig r;
  ASSERT_TRUE(r.sm.fire(Trigger::go, r.t));
  for (int k = 0; k < 15; ++k) {  // 1.5 s below the limit, then back
    mission::HealthInputs in = r.healthy();
    in.battery_v = 10.6;
    r.sm.tick(in);
    r.t += 100;
  }
  r.tick();
  EXPECT_EQ(r.sm.state(), State::navigate);
  for (int k = 0; k < 25; ++k) {
    mission::HealthInputs in = r.healthy();
    in.battery_v = 10.6;
    r.sm.tick(in);
    r.t += 100;
  }
  EXPECT_EQ(r.sm.state(), State::safe_stop);
  EXPECT_EQ(r.sm.fault(), Fault::low_battery);
}

TEST(StateMachine, TheCameraCountsOnlyWhereItIsNeeded) {
  Rig r;
  ASSERT_TRUE(r.sm.fire(Trigger::go, r.t));
  mission::HealthInputs in = r.healthy();
  in.last_frame_ms = in.now_ms - 5000;
  r.sm.tick(in);
  EXPECT_EQ(r.sm.state(), State::navigate);  // blind segment: no camera needed
  r.sm.set_camera_needed(true);
  r.sm.tick(in);
  EXPECT_EQ(r.sm.state(), State::safe_stop);
  EXPECT_EQ(r.sm.fault(), Fault::camera_stalled);
}

TEST(StateMachine, ClearIsTakenOnlyOnceTheFaultHasGone) {
  Rig r;
  ASSERT_TRUE(r.sm.fire(Trigger::go, r.t));
  mission::HealthInputs lost = r.healthy();
  lost.link_connected = false;
  r.sm.tick(lost);
  ASSERT_EQ(r.sm.state(), State::safe_stop);
  EXPECT_FALSE(r.sm.fire(Trigger::clear, r.t));  // the link is still down
  EXPECT_EQ(r.sm.state(), State::safe_stop);
  r.tick();  // the link is back
  EXPECT_TRUE(r.sm.fire(Trigger::clear, r.t));
  EXPECT_EQ(r.sm.state(), State::idle);
  EXPECT_EQ(r.sm.fault(), Fault::none);
}

TEST(StateMachine, AChildsTriggerIsFiredByTheTick) {
  Rig r;
  ASSERT_TRUE(r.sm.fire(Trigger::go, r.t));
  r.of(State::navigate).want = true;
  r.of(State::navigate).next = Trigger::arrived;
  r.tick();
  EXPECT_EQ(r.sm.state(), State::arrived);
  // A child asking for something illegal is refused and counted, not obeyed.
  r.of(State::arrived).want = true;
  r.of(State::arrived).next = Trigger::obstacle;
  const long before = r.sm.rejected();
  r.tick();
  EXPECT_EQ(r.sm.state(), State::arrived);
  EXPECT_EQ(r.sm.rejected(), before + 1);
}

}  // namespace
}  // namespace gd
