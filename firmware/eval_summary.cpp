// Medians, percentiles and run counts of a mission evaluation.
#include "eval_summary.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace gd::firmware {
namespace {

// The upper middle of an even count: of 20 runs the 11th smallest.
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
// The smallest value at or above the fraction q of the runs (nearest rank).
double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())) - 1))];
}

void add_stats(nlohmann::json& out, const std::vector<const nlohmann::json*>& runs, const char* key) {
  std::vector<double> v;
  for (const nlohmann::json* s : runs)
    if (s->contains(key) && (*s)[key].is_number()) v.push_back((*s)[key].get<double>());
  if (v.empty()) return;
  const bool low_is_bad = std::string(key) == "min_curb_distance_m";
  out[key] = {{"median", median(v)},
              {"p95", low_is_bad ? percentile(v, 0.05) : percentile(v, 0.95)},
              {low_is_bad ? "min" : "max", low_is_bad ? *std::min_element(v.begin(), v.end()) : *std::max_element(v.begin(), v.end())}};
}

}  // namespace

nlohmann::json summarize_mission_runs(const std::vector<nlohmann::json>& results) {
  nlohmann::json out;
  int failed = 0, blocked = 0, waited = 0;
  std::vector<const nlohmann::json*> all, arrived;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const nlohmann::json& s = results[i];
    all.push_back(&s);
    const bool reported = !s.contains("error");
    if (reported && s.value("arrived", false)) {
      arrived.push_back(&s);
      continue;
    }
    ++failed;
    if (!reported || s.value("fault", std::string("?")) != "none" || s.value("collisions", 1) != 0) continue;
    // What a blocked sidewalk should end in, by the truth's rules; else it waited where a way was.
    if (s.value("blocked_without_passage", false)) ++blocked;
    else ++waited;
  }
  out["failed_runs"] = failed;
  out["blocked_runs"] = blocked;
  out["waited_runs"] = waited;
  out["arrived_runs"] = static_cast<int>(arrived.size());
  for (const char* key : {"arrival_error_m", "lateral_rms_m", "lateral_max_m", "lateral_rms_all_m", "collisions", "min_curb_distance_m", "landmark_fixes",
                          "landmarks_missed", "obstacles_avoided", "blocked", "overruns", "worst_cycle_ms", "odometry_end_error_m", "time_s"})
    add_stats(out, all, key);
  nlohmann::json a = nlohmann::json::object();
  for (const char* key : {"arrival_error_m", "lateral_rms_m", "lateral_max_m", "min_curb_distance_m"}) add_stats(a, arrived, key);
  out["arrived"] = a;
  return out;
}

}  // namespace gd::firmware
