// Names of the mission's events (logs and reports).
#include "mission_log.hpp"

namespace gd::mission {

const char* to_string(EventKind k) {
  switch (k) {
    case EventKind::start_confirmed: return "start_confirmed";
    case EventKind::node_reached: return "node_reached";
    case EventKind::curb_fix: return "curb_fix";
    case EventKind::heading_fix: return "heading_fix";
    case EventKind::position_fix: return "position_fix";
    case EventKind::landmark_missed: return "landmark_missed";
    case EventKind::obstacle: return "obstacle";
    case EventKind::avoidance_node: return "avoidance_node";
    case EventKind::blocked: return "blocked";
    case EventKind::arrived: return "arrived";
    case EventKind::node_learned: return "node_learned";
    case EventKind::teach_error: return "teach_error";
    case EventKind::resumed: return "resumed";
  }
  return "?";
}

}  // namespace gd::mission
