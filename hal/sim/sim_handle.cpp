// Simulated handle: button levels from the script (with optional contact bounce), outputs logged with times.
#include "sim_handle.hpp"

namespace gd::sim {

bool SimHandle::button_level(hal::Button b) {
  const std::int64_t t_ms = clock_.now_us() / 1000;
  for (const ButtonPress& p : presses_) {
    if (p.button != b) continue;
    const std::int64_t t0 = p.at_ms, t1 = p.at_ms + p.hold_ms;
    if (t_ms < t0 || t_ms >= t1 + p.bounce_ms) continue;
    // Bounce: 1 ms chatter after the press edge and after the release edge.
    if (p.bounce_ms > 0 && t_ms < t0 + p.bounce_ms) return ((t_ms - t0) % 2) == 0;
    if (t_ms >= t1) return p.bounce_ms > 0 && ((t_ms - t1) % 2) == 1;
    return true;
  }
  return false;
}

hal::Status SimHandle::set_output(hal::Output o, bool on) {
  bool& lv = level_[static_cast<int>(o)];
  if (lv == on) return hal::Status::ok;
  lv = on;
  if (recorded_.size() < kMaxRecorded) recorded_.push_back({clock_.now_us(), o, on});
  else ++dropped_;
  return hal::Status::ok;
}

}  // namespace gd::sim
