// The guide dog's hierarchical state machine (thesis Figs 3.15 and 4.x): learn, navigate, avoid and
// localize under an operating parent that handles, once for all of them, the stop button, a lost base
// link, a camera that stops delivering frames, low battery and the user's pause. Each state has enter,
// exit and update; the legal transitions stand in one table (kTransitions). Time is an argument.
#pragma once
#include <array>
#include <cstdint>

namespace gd::mission {

enum class State : std::uint8_t { idle, learn, navigate, avoid, localize, paused, safe_stop, arrived };
constexpr int kStateCount = 8;
const char* to_string(State s);

enum class Trigger : std::uint8_t {
  teach,        // trainer: long press of select (or the trainer console)
  go,           // user: go with a route selected and the start pose confirmed
  teach_done,   // the trainer saved the route
  obstacle,     // something in the way: avoidance nodes inserted
  avoided,      // back on the taught path
  landmark,     // at a localization node: look for the landmark
  localized,    // a fix was made, or the retries ran out (go on blind, the user told)
  pause,        // user: go pressed while moving
  resume,       // user: go pressed while paused
  arrived,      // the terminal node reached
  fault,        // the parent's checks (see Fault)
  clear,        // user: go after the fault has gone
  finish,       // arrived acknowledged: back to idle
};
constexpr int kTriggerCount = 13;
const char* to_string(Trigger t);

enum class Fault : std::uint8_t { none, stop_button, link_lost, camera_stalled, low_battery };
const char* to_string(Fault f);

struct Transition {
  State from;
  Trigger trigger;
  State to;
};

// Every legal transition. A fault goes to safe_stop from every state but safe_stop itself (the parent's
// check); everything else is here, row by row.
constexpr std::array<Transition, 21> kTransitions{{
    {State::idle, Trigger::teach, State::learn},
    {State::idle, Trigger::go, State::navigate},
    {State::learn, Trigger::teach_done, State::idle},
    {State::navigate, Trigger::obstacle, State::avoid},
    {State::navigate, Trigger::landmark, State::localize},
    {State::navigate, Trigger::arrived, State::arrived},
    {State::navigate, Trigger::pause, State::paused},
    {State::avoid, Trigger::avoided, State::navigate},
    {State::avoid, Trigger::pause, State::paused},
    {State::localize, Trigger::localized, State::navigate},
    {State::localize, Trigger::pause, State::paused},
    {State::paused, Trigger::resume, State::navigate},
    {State::arrived, Trigger::finish, State::idle},
    {State::safe_stop, Trigger::clear, State::idle},
    {State::idle, Trigger::fault, State::safe_stop},
    {State::learn, Trigger::fault, State::safe_stop},
    {State::navigate, Trigger::fault, State::safe_stop},
    {State::avoid, Trigger::fault, State::safe_stop},
    {State::localize, Trigger::fault, State::safe_stop},
    {State::paused, Trigger::fault, State::safe_stop},
    {State::arrived, Trigger::fault, State::safe_stop},
}};
// The target of (from, trigger), or false when the table has no such row.
bool lookup_transition(State from, Trigger t, State& to);

// What the parent watches, sampled by the loop every control tick.
struct HealthInputs {
  std::int64_t now_ms = 0;
  bool stop_down = false;          // the debounced stop button's down edge this tick
  bool link_connected = false;     // the base link's state (handshake done and SIPs arriving)
  std::int64_t last_sip_ms = 0;
  std::int64_t last_frame_ms = 0;  // the last camera frame's time
  double battery_v = 0;
};
struct HealthLimits {
  int link_timeout_ms = 1000;      // no SIP this long: lost (SIPs come every 100 ms; ARIA waits 8 s, a guide dog stops sooner)
  int camera_timeout_ms = 500;     // no frame this long while the camera is needed
  double low_battery_v = 11.0;     // a Pioneer's 12 V pack under load
  int low_battery_hold_ms = 2000;  // sustained, not a dip when the motors start
};

// One state's behaviour. The machine calls enter/exit on transitions and update every tick; update
// returns a trigger to fire, or false for none.
class StateBehaviour {
 public:
  virtual ~StateBehaviour() = default;
  virtual void enter(std::int64_t /*now_ms*/) {}
  virtual void exit(std::int64_t /*now_ms*/) {}
  virtual bool update(std::int64_t /*now_ms*/, Trigger& /*fire*/) { return false; }
};

class StateMachine {
 public:
  // behaviours[i] for State i; a null entry is a state with no behaviour of its own. safe_stop's enter
  // must stop the base (the machine does not know the base).
  explicit StateMachine(const std::array<StateBehaviour*, kStateCount>& behaviours, HealthLimits limits = {});
  void start(std::int64_t now_ms);  // enters idle
  // One tick: the parent's checks first (a fault wins over anything a child wants), then the state's update.
  void tick(const HealthInputs& in);
  // Fires a trigger from outside (buttons, the console). False, counted, and nothing changes when the table
  // has no row for it in this state, or for `clear` while the fault is still there.
  bool fire(Trigger t, std::int64_t now_ms);
  State state() const { return state_; }
  Fault fault() const { return fault_; }
  // The last tick's health check (the stop button's edge excluded): none once a fault has gone.
  Fault health() const { return health_; }
  // The parent needs the camera only where a state uses it.
  void set_camera_needed(bool needed) { camera_needed_ = needed; }
  long rejected() const { return rejected_; }
  long transitions() const { return transitions_; }

 private:
  Fault check_health(const HealthInputs& in);
  std::array<StateBehaviour*, kStateCount> beh_;
  HealthLimits lim_;
  State state_ = State::idle;
  Fault fault_ = Fault::none;
  Fault health_ = Fault::none;  // the last tick's check, edges (the stop button) excluded
  bool camera_needed_ = false;
  std::int64_t low_since_ms_ = -1;
  long rejected_ = 0, transitions_ = 0;
};

}  // namespace gd::mission
