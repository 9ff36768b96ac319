// The blind user's interface on the handle: debounced buttons with long press, and buzzer and vibration
// patterns played by the loop (no sleeps). Time is an argument, in milliseconds.
#pragma once
#include <array>
#include <cstdint>

#include "fixed_vector.hpp"
#include "hal/handle.hpp"

namespace gd::mission {

enum class ButtonEvent : std::uint8_t {
  press,       // a short press, on release (go/pause, select route)
  long_press,  // held for long_press_ms, once while held (select: trainer mode)
  down,        // the stable press itself: the stop button acts on this, at once
};
struct ButtonEdge {
  hal::Button button = hal::Button::go;
  ButtonEvent event = ButtonEvent::press;
  std::int64_t t_ms = 0;
};

// A level must hold for debounce_ms before it counts; a bouncing contact makes one press.
class ButtonDebouncer {
 public:
  explicit ButtonDebouncer(int debounce_ms = 30, int long_press_ms = 2000) : debounce_ms_(debounce_ms), long_ms_(long_press_ms) {}
  // One sample of the raw levels; appends the events it makes to `out` (dropped and counted if full).
  void sample(std::int64_t t_ms, const std::array<bool, hal::kButtonCount>& raw, FixedVector<ButtonEdge, 16>& out);
  long dropped() const { return dropped_; }

 private:
  struct State {
    bool stable = false, last_raw = false, long_sent = false;
    std::int64_t raw_since_ms = 0, pressed_at_ms = 0;
  };
  int debounce_ms_, long_ms_;
  std::array<State, hal::kButtonCount> st_{};
  long dropped_ = 0;
};

// What the dog tells the user; each pattern is distinct by sound alone and by touch alone (the README has
// the table a trainer teaches).
enum class Cue : std::uint8_t {
  none, acknowledged, route_number, starting, obstacle_avoiding, blocked_waiting, landmark_missed, arrived, fault,
};
constexpr int kCueCount = 9;
const char* to_string(Cue c);

// A pattern is a list of steps: both outputs' levels for a duration.
struct PatternStep {
  bool buzzer = false, vibration = false;
  std::uint16_t ms = 0;
};
constexpr std::size_t kMaxPatternSteps = 40;
using Pattern = FixedVector<PatternStep, kMaxPatternSteps>;
// The pattern of a cue; route_number uses n (1..9 pulses); repeat: blocked and fault repeat until replaced.
Pattern pattern_of(Cue c, int n = 1);
bool repeats(Cue c);
// Higher wins: a fault is never cut short by an acknowledgement.
int priority(Cue c);

class CuePlayer {
 public:
  // Starts a cue now unless a higher-priority one is playing.
  void play(Cue c, std::int64_t t_ms, int n = 1);
  void stop() { cue_ = Cue::none; }
  // Output levels at t_ms (call every loop tick).
  void update(std::int64_t t_ms, bool& buzzer, bool& vibration);
  Cue playing() const { return cue_; }

 private:
  Cue cue_ = Cue::none;
  Pattern pat_;
  std::int64_t start_ms_ = 0;
  std::int64_t total_ms_ = 0;
};

}  // namespace gd::mission
