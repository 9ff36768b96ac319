// What the mission did, as it believed it: events with the pose estimate before and after, counted in
// fixed storage (written out after the loop; the sim's report compares them with the truth).
#pragma once
#include <cstdint>

#include "fixed_vector.hpp"
#include "guidance.hpp"
#include "handle_ui.hpp"
#include "state_machine.hpp"

namespace gd::mission {

enum class EventKind : std::uint8_t {
  start_confirmed, node_reached, curb_fix, heading_fix, position_fix, landmark_missed, obstacle, avoidance_node, blocked, arrived,
  node_learned, teach_error,
  resumed,  // the user's go after a safe stop in the middle of the route
};
const char* to_string(EventKind k);

struct MissionEvent {
  EventKind kind = EventKind::node_reached;
  std::int64_t t_ms = 0;
  Pose2 before, after;  // the estimate (route frame) before and after a fix; otherwise both the estimate
  Vec2 point;           // an obstacle, an avoidance node, a landmark
  int node = -1;        // route node index, when there is one
  // blocked: why no way around was taken on each side (a DetourRefusal of repeat.hpp; 0: none or not tried)
  std::uint8_t refused_away = 0, refused_curb_side = 0;
};
constexpr std::size_t kMaxEvents = 1024;

struct MissionLog {
  FixedVector<MissionEvent, kMaxEvents> events;
  long dropped = 0;  // events beyond the capacity (counted, never a crash)
  void add(const MissionEvent& e) {
    if (!events.push_back(e)) ++dropped;
  }
};

// What a mission step asks of the firmware this tick.
struct MissionTick {
  Command cmd;
  // Stop at once (the base's ESTOP, not its 0.3 m/s^2 ramp): what stopped the dog is close, and from
  // 0.5 m/s the ramp rolls 0.42 m on (stress variant 1009 rolled 0.4 m past its curb stop so).
  bool brake = false;
  bool fire = false;
  Trigger trigger = Trigger::go;
  Cue cue = Cue::none;
};

}  // namespace gd::mission
