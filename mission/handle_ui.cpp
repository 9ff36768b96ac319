// Debouncing and the cue patterns.
#include "handle_ui.hpp"

namespace gd::mission {

void ButtonDebouncer::sample(std::int64_t t, const std::array<bool, hal::kButtonCount>& raw, FixedVector<ButtonEdge, 16>& out) {
  auto emit = [&](int b, ButtonEvent e) {
    if (!out.push_back({static_cast<hal::Button>(b), e, t})) ++dropped_;
  };
  for (int b = 0; b < hal::kButtonCount; ++b) {
    State& s = st_[b];
    if (raw[b] != s.last_raw) {
      s.last_raw = raw[b];
      s.raw_since_ms = t;
    }
    if (raw[b] != s.stable && t - s.raw_since_ms >= debounce_ms_) {
      s.stable = raw[b];
      if (s.stable) {
        s.pressed_at_ms = t;
        s.long_sent = false;
        emit(b, ButtonEvent::down);
      } else if (!s.long_sent) {
        emit(b, ButtonEvent::press);
      }
    }
    if (s.stable && !s.long_sent && t - s.pressed_at_ms >= long_ms_) {
      s.long_sent = true;
      emit(b, ButtonEvent::long_press);
    }
  }
}

const char* to_string(Cue c) {
  switch (c) {
    case Cue::none: return "none";
    case Cue::acknowledged: return "acknowledged";
    case Cue::route_number: return "route_number";
    case Cue::starting: return "starting";
    case Cue::obstacle_avoiding: return "obstacle_avoiding";
    case Cue::blocked_waiting: return "blocked_waiting";
    case Cue::landmark_missed: return "landmark_missed";
    case Cue::arrived: return "arrived";
    case Cue::fault: return "fault";
  }
  return "?";
}

namespace {
void add(Pattern& p, bool bz, bool vib, int ms) { (void)p.push_back({bz, vib, static_cast<std::uint16_t>(ms)}); }
// n pulses on both outputs: on_ms on, off_ms off.
void pulses(Pattern& p, int n, int on_ms, int off_ms, bool bz = true, bool vib = true) {
  for (int i = 0; i < n; ++i) {
    add(p, bz, vib, on_ms);
    add(p, false, false, off_ms);
  }
}
}  // namespace

// Rhythms, the same on both outputs so that either alone carries the message:
//  acknowledged       one short pulse (80 ms)
//  route_number N     N medium pulses (200 ms on, 250 ms off), then a pause
//  starting           three rising: 100, 200, 400 ms
//  obstacle_avoiding  two quick pulses (60 ms on, 60 off), twice
//  blocked_waiting    one long pulse (1 s), 1 s off, repeated
//  landmark_missed    long-short (500 ms, 150 ms)
//  arrived            one very long pulse (1.5 s)
//  fault              fast pulses (100 on, 100 off) for 2 s, 1 s off, repeated
Pattern pattern_of(Cue c, int n) {
  Pattern p;
  switch (c) {
    case Cue::none: break;
    case Cue::acknowledged: pulses(p, 1, 80, 200); break;
    case Cue::route_number: pulses(p, n < 1 ? 1 : (n > 9 ? 9 : n), 200, 250); add(p, false, false, 600); break;
    case Cue::starting: add(p, true, true, 100); add(p, false, false, 150); add(p, true, true, 200); add(p, false, false, 150); add(p, true, true, 400); add(p, false, false, 300); break;
    case Cue::obstacle_avoiding: pulses(p, 2, 60, 60); add(p, false, false, 200); pulses(p, 2, 60, 60); add(p, false, false, 300); break;
    case Cue::blocked_waiting: add(p, true, true, 1000); add(p, false, false, 1000); break;
    case Cue::landmark_missed: add(p, true, true, 500); add(p, false, false, 150); add(p, true, true, 150); add(p, false, false, 400); break;
    case Cue::arrived: add(p, true, true, 1500); add(p, false, false, 300); break;
    case Cue::fault: pulses(p, 10, 100, 100); add(p, false, false, 1000); break;
  }
  return p;
}

bool repeats(Cue c) { return c == Cue::blocked_waiting || c == Cue::fault; }

int priority(Cue c) {
  switch (c) {
    case Cue::fault: return 5;
    case Cue::blocked_waiting: return 4;
    case Cue::obstacle_avoiding: return 3;
    case Cue::landmark_missed: case Cue::arrived: case Cue::starting: return 2;
    case Cue::route_number: case Cue::acknowledged: return 1;
    case Cue::none: return 0;
  }
  return 0;
}

void CuePlayer::play(Cue c, std::int64_t t, int n) {
  if (cue_ != Cue::none && priority(cue_) > priority(c)) return;
  cue_ = c;
  pat_ = pattern_of(c, n);
  start_ms_ = t;
  total_ms_ = 0;
  for (const PatternStep& s : pat_) total_ms_ += s.ms;
}

void CuePlayer::update(std::int64_t t, bool& buzzer, bool& vibration) {
  buzzer = vibration = false;
  if (cue_ == Cue::none || total_ms_ == 0) return;
  std::int64_t dt = t - start_ms_;
  if (dt >= total_ms_) {
    if (!repeats(cue_)) { cue_ = Cue::none; return; }
    dt %= total_ms_;
  }
  for (const PatternStep& s : pat_) {
    if (dt < s.ms) { buzzer = s.buzzer; vibration = s.vibration; return; }
    dt -= s.ms;
  }
}

}  // namespace gd::mission
