// Drive plan: loader errors name the line; the executor ends forward steps and turns on odometry.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "drive_plan.hpp"

namespace gd::firmware {
namespace {

// One file per test: CTest runs the tests of this binary in parallel processes.
std::string write_temp(const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto p = std::filesystem::temp_directory_path() / (std::string("gd_plan_") + info->name() + ".yaml");
  std::ofstream(p) << text;
  return p.string();
}

TEST(DrivePlan, BadStepIsRefusedWithItsLine) {
  try {
    load_drive_plan(write_temp("guidedog_drive_plan: 1\nsteps:\n  - forward: {distance_m: 2}\n  - jump: {height_m: 1}\n"));
    FAIL() << "accepted an unknown step";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":4: unknown step 'jump'"), std::string::npos) << e.what();
  }
}

TEST(DrivePlan, ExecutorFollowsOdometry) {
  const DrivePlan plan = load_drive_plan(write_temp(
      "guidedog_drive_plan: 1\nsteps:\n  - forward: {distance_m: 1.0, speed_m_s: 0.5}\n  - turn: {angle_deg: 90}\n  - snapshot: {name: a}\n"));
  PlanExecutor ex(plan);
  hal::OdometryPose odo;
  std::int64_t t = 0;
  DriveCommand c = ex.update(t, odo);
  EXPECT_NEAR(c.v_m_s, 0.5, 1e-9);
  odo.x_m = 0.999;  // forward ends within 5 mm
  c = ex.update(t += 50000, odo);
  EXPECT_EQ(ex.index(), 1u);
  EXPECT_GT(c.w_rad_s, 0);  // turning left
  odo.heading_rad = M_PI / 2;
  c = ex.update(t += 50000, odo);
  EXPECT_TRUE(c.snapshot);
  EXPECT_STREQ(c.snapshot_name, "a");
  c = ex.update(t += 50000, odo);
  EXPECT_TRUE(c.done);
}

}  // namespace
}  // namespace gd::firmware
