// Names of the detector failure reasons, for logs and the evaluation report.
#include "perception_types.hpp"

namespace gd::vision {

const char* to_string(Reason r) {
  switch (r) {
    case Reason::ok: return "ok";
    case Reason::not_in_window: return "not in window";
    case Reason::too_few_points: return "too few points";
    case Reason::diameter_mismatch: return "diameter mismatch";
    case Reason::contour_out_of_range: return "contour out of range";
    case Reason::ambiguous: return "ambiguous";
    case Reason::geometry: return "geometry";
    case Reason::capacity: return "capacity";
  }
  return "?";
}

}  // namespace gd::vision
