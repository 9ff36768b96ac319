// The summary `guidedog eval mission` prints over its runs' summary.json objects.
#pragma once
#include <vector>

#include <nlohmann/json.hpp>

namespace gd::firmware {

// results[i]: run i's summary.json (or {"error": ...} when it was not taught or not repeated).
// Returns failed_runs (no arrival), blocked_runs (of those, waiting without a fault or a collision where
// the truth finds no passage), waited_runs (the same where it finds one),
// arrived_runs, and per key of summary.json its median, p95 and max over the runs that have it (for
// min_curb_distance_m the min and the 5th percentile); under "arrived" the same for the arrival and
// lateral keys over the runs that arrived.
nlohmann::json summarize_mission_runs(const std::vector<nlohmann::json>& results);

}  // namespace gd::firmware
