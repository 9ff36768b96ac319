// SIL: `guidedog eval perception` on a small run: the detectors against the simulator's ground truth,
// with the targets where a small run can show them (the README reports the large run).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "../test_files.hpp"

namespace {

nlohmann::json run_eval(const std::string& args) {
  const std::string out = gd::test::temp_path("gd_sil_eval.json").string();
  const std::string cmd = std::string(GUIDEDOG_BINARY_DIR) + "/firmware/guidedog eval perception " + args + " > " + out;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return nlohmann::json::parse(gd::test::slurp(out));
}

void expect_rate(const nlohmann::json& j, const char* key) {
  ASSERT_TRUE(j.contains(key)) << key;
  const double v = j[key].get<double>();
  EXPECT_GE(v, 0.0) << key;
  EXPECT_LE(v, 1.0) << key;
}

TEST(EvalPerception, LandmarksCurbAndExposureMeetTheirTargetsOnASmallRun) {
  const nlohmann::json j = run_eval("--frames 12 --seed 5");
  for (const char* lm : {"light_pole", "hydrant"}) {
    SCOPED_TRACE(lm);
    const nlohmann::json& d = j[lm];
    expect_rate(d, "detection_rate");
    expect_rate(d, "false_positive_rate");
    EXPECT_EQ(d["frames_with"].get<int>(), 12);
    EXPECT_GE(d["detection_rate"].get<double>(), 11.0 / 12);
    EXPECT_LE(d["false_positive_rate"].get<double>(), 1.0 / 12);
    EXPECT_LE(d["error_median_m"].get<double>(), 0.05);
    EXPECT_LE(d["error_p95_m"].get<double>(), 0.25);  // a 12-frame p95 is nearly the maximum
  }
  const nlohmann::json& c = j["curb"];
  for (const char* colour : {"red", "gray", "yellow"}) {
    SCOPED_TRACE(colour);
    const nlohmann::json& b = c["by_colour"][colour];
    EXPECT_GE(b["frames"].get<int>(), 4);
    EXPECT_GE(b["detection_rate"].get<double>(), 0.98);
    EXPECT_LE(b["heading_error_median_deg"].get<double>(), 0.5);
    EXPECT_LE(b["distance_error_median_m"].get<double>(), 0.02);
  }
  // A line more than 10 cm or 5 deg off the curb is counted apart, not as found.
  expect_rate(c, "misplaced_rate");
  EXPECT_LE(c["detection_rate"].get<double>() + c["misplaced_rate"].get<double>(), 1.0 + 1e-9);
  EXPECT_GE(c["gap_frames"].get<int>(), 3);
  expect_rate(c, "gap_false_detection_rate");
  // Exposure: within Thr_Y after at most 8 captured frames with the 2-frame camera delay, never giving up.
  EXPECT_LE(j["exposure"]["frames_to_converge_max"].get<int>(), 8);
  EXPECT_GE(j["exposure"]["frames_to_converge_max"].get<int>(), 1);
  EXPECT_LE(j["exposure"]["gave_up"].get<int>(), j["exposure"]["runs"].get<int>() / 20);
  // The obstacle detector's figures are reported, not yet at the targets (see the README).
  expect_rate(j["obstacle"], "detection_rate");
  expect_rate(j["obstacle"], "false_alarm_rate");
  // Found more than 0.3 m from its footprint is not a detection: counted apart, never both.
  expect_rate(j["obstacle"], "misplaced_rate");
  EXPECT_LE(j["obstacle"]["detection_rate"].get<double>() + j["obstacle"]["misplaced_rate"].get<double>(), 1.0 + 1e-9);
  // Of the detections, those on the footprint's far side more than 0.3 m beyond its nearest point.
  expect_rate(j["obstacle"], "placed_too_far_rate");
  EXPECT_LE(j["obstacle"]["placed_too_far_rate"].get<double>(), j["obstacle"]["detection_rate"].get<double>() + 1e-9);
  // Where it is found: its nearest point (the 10 cm) and how far across the way it reaches (what
  // a detour must clear), both against the footprint.
  const nlohmann::json& o = j["obstacle"];
  if (o["detection_rate"].get<double>() > 0) {
    EXPECT_LE(o["error_median_m"].get<double>(), 0.10);
    EXPECT_LE(o["extent_error_median_m"].get<double>(), 0.15);
    expect_rate(o, "extent_narrow_rate");
  }
  for (const char* d : {"light_pole", "hydrant", "curb", "obstacle"}) EXPECT_GT(j["frames"][d].get<int>(), 0) << d;
}

TEST(EvalPerception, RefusesABadRequestWithAMessage) {
  const std::string cmd = std::string(GUIDEDOG_BINARY_DIR) + "/firmware/guidedog eval perception --frames 0 2>/dev/null";
  EXPECT_NE(std::system(cmd.c_str()), 0);
  const std::string cmd2 = std::string(GUIDEDOG_BINARY_DIR) + "/firmware/guidedog eval perception --calibration /nonexistent/cal.json 2>/dev/null";
  EXPECT_NE(std::system(cmd2.c_str()), 0);
}

}  // namespace
