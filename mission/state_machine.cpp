// The state machine's table lookup, the parent's health checks and the transitions.
#include "state_machine.hpp"

namespace gd::mission {

const char* to_string(State s) {
  constexpr const char* k[kStateCount] = {"idle", "learn", "navigate", "avoid", "localize", "paused", "safe_stop", "arrived"};
  const int i = static_cast<int>(s);
  return i >= 0 && i < kStateCount ? k[i] : "?";
}
const char* to_string(Trigger t) {
  constexpr const char* k[kTriggerCount] = {"teach", "go", "teach_done", "obstacle", "avoided", "landmark", "localized",
                                            "pause", "resume", "arrived", "fault", "clear", "finish"};
  const int i = static_cast<int>(t);
  return i >= 0 && i < kTriggerCount ? k[i] : "?";
}
const char* to_string(Fault f) {
  switch (f) {
    case Fault::none: return "none";
    case Fault::stop_button: return "stop button";
    case Fault::link_lost: return "base link lost";
    case Fault::camera_stalled: return "camera stopped delivering frames";
    case Fault::low_battery: return "low battery";
  }
  return "?";
}

bool lookup_transition(State from, Trigger t, State& to) {
  for (const Transition& tr : kTransitions)
    if (tr.from == from && tr.trigger == t) {
      to = tr.to;
      return true;
    }
  return false;
}

StateMachine::StateMachine(const std::array<StateBehaviour*, kStateCount>& b, HealthLimits limits) : beh_(b), lim_(limits) {}

void StateMachine::start(std::int64_t now) {
  state_ = State::idle;
  fault_ = Fault::none;
  if (StateBehaviour* b = beh_[static_cast<int>(state_)]) b->enter(now);
}

bool StateMachine::fire(Trigger t, std::int64_t now) {
  State to = state_;
  if (!lookup_transition(state_, t, to) || (t == Trigger::clear && health_ != Fault::none)) {
    ++rejected_;
    return false;
  }
  if (to != state_) {
    if (StateBehaviour* b = beh_[static_cast<int>(state_)]) b->exit(now);
    state_ = to;
    if (to != State::safe_stop) fault_ = Fault::none;
    ++transitions_;
    if (StateBehaviour* b = beh_[static_cast<int>(state_)]) b->enter(now);
  }
  return true;
}

Fault StateMachine::check_health(const HealthInputs& in) {
  if (in.stop_down) return Fault::stop_button;
  if (!in.link_connected || in.now_ms - in.last_sip_ms > lim_.link_timeout_ms) return Fault::link_lost;
  if (camera_needed_ && in.now_ms - in.last_frame_ms > lim_.camera_timeout_ms) return Fault::camera_stalled;
  if (in.battery_v > 0 && in.battery_v < lim_.low_battery_v) {
    if (low_since_ms_ < 0) low_since_ms_ = in.now_ms;
    if (in.now_ms - low_since_ms_ >= lim_.low_battery_hold_ms) return Fault::low_battery;
  } else {
    low_since_ms_ = -1;
  }
  return Fault::none;
}

void StateMachine::tick(const HealthInputs& in) {
  const Fault f = check_health(in);
  health_ = f == Fault::stop_button ? Fault::none : f;
  if (state_ == State::safe_stop) {
    // Stays stopped; the user's go (a clear trigger from outside) is only taken once the fault is gone.
    if (f != Fault::none && f != Fault::stop_button) fault_ = f;
  } else if (f != Fault::none) {
    fault_ = f;  // before the transition: safe_stop's enter reports it
    fire(Trigger::fault, in.now_ms);
    fault_ = f;
    return;
  }
  StateBehaviour* b = beh_[static_cast<int>(state_)];
  Trigger t = Trigger::fault;
  if (b && b->update(in.now_ms, t)) fire(t, in.now_ms);
}

}  // namespace gd::mission
