// The mission evaluation's summary over its runs: the counts of arrived, blocked and waiting runs, and
// the arrival figures over the arrived runs beside those over all.
#include <gtest/gtest.h>

#include "eval_summary.hpp"

namespace gd::firmware {
namespace {

nlohmann::json arrived(double err_m, double lat_rms_m) {
  return {{"arrived", true}, {"arrival_error_m", err_m}, {"lateral_rms_m", lat_rms_m}, {"collisions", 0}, {"fault", "none"}, {"min_curb_distance_m", 0.9}};
}

TEST(EvalSummary, CountsEachEndAndGivesTheArrivalFiguresOverTheArrivedRuns) {
  std::vector<nlohmann::json> runs;
  for (int i = 1; i <= 5; ++i) runs.push_back(arrived(0.01 * i, 0.02));  // 1..5 cm
  // Waiting at a box with no passage (the safe stop), waiting at a passable one, a collision, an error.
  runs.push_back({{"arrived", false}, {"arrival_error_m", 40.0}, {"collisions", 0}, {"fault", "none"}, {"blocked_without_passage", true}, {"min_curb_distance_m", 0.95}});
  runs.push_back({{"arrived", false}, {"arrival_error_m", 20.0}, {"collisions", 0}, {"fault", "none"}, {"blocked_without_passage", false}, {"min_curb_distance_m", 0.95}});
  runs.push_back({{"arrived", false}, {"arrival_error_m", 30.0}, {"collisions", 2}, {"fault", "none"}, {"min_curb_distance_m", 0.5}});
  runs.push_back({{"error", "teaching failed"}});
  const nlohmann::json s = summarize_mission_runs(runs);
  EXPECT_EQ(s["arrived_runs"], 5);
  EXPECT_EQ(s["failed_runs"], 4);
  EXPECT_EQ(s["blocked_runs"], 1);
  EXPECT_EQ(s["waited_runs"], 1);
  // Over all 8 runs that have it: the upper middle of 8 is the 5th smallest (5 cm).
  EXPECT_DOUBLE_EQ(s["arrival_error_m"]["median"].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(s["arrival_error_m"]["max"].get<double>(), 40.0);
  EXPECT_DOUBLE_EQ(s["collisions"]["max"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(s["min_curb_distance_m"]["min"].get<double>(), 0.5);
  // Over the 5 that arrived.
  EXPECT_DOUBLE_EQ(s["arrived"]["arrival_error_m"]["median"].get<double>(), 0.03);
  EXPECT_DOUBLE_EQ(s["arrived"]["arrival_error_m"]["max"].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(s["arrived"]["arrival_error_m"]["p95"].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(s["arrived"]["lateral_rms_m"]["max"].get<double>(), 0.02);
  EXPECT_DOUBLE_EQ(s["arrived"]["min_curb_distance_m"]["min"].get<double>(), 0.9);
}

// A run that ended in a fault (a lost link, say) did not wait at a box, whatever the box's truth says.
TEST(EvalSummary, AFaultIsNeitherBlockedNorWaiting) {
  const std::vector<nlohmann::json> runs{{{"arrived", false}, {"collisions", 0}, {"fault", "link_lost"}, {"blocked_without_passage", false}},
                                         {{"arrived", false}, {"collisions", 0}, {"fault", "link_lost"}, {"blocked_without_passage", true}}};
  const nlohmann::json s = summarize_mission_runs(runs);
  EXPECT_EQ(s["failed_runs"], 2);
  EXPECT_EQ(s["blocked_runs"], 0);
  EXPECT_EQ(s["waited_runs"], 0);
}

TEST(EvalSummary, NoRunArrivedLeavesTheArrivedFiguresEmpty) {
  const std::vector<nlohmann::json> runs{{{"error", "the repeat did not run"}}};
  const nlohmann::json s = summarize_mission_runs(runs);
  EXPECT_EQ(s["arrived_runs"], 0);
  EXPECT_EQ(s["failed_runs"], 1);
  EXPECT_EQ(s["waited_runs"], 0);
  EXPECT_TRUE(s["arrived"].empty());
  EXPECT_FALSE(s.contains("arrival_error_m"));
}

}  // namespace
}  // namespace gd::firmware
