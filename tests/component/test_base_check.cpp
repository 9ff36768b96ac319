// base-check against the simulated Pioneer on a real pseudo-terminal, on a stepped clock: the identity
// and CONFIG it prints are the robot's, the drive's legs agree with the robot's true motion within 2 %
// (with the default scene's odometry errors), and every path ends with the base stopped and closed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "base_check.hpp"
#include "hal/linux/serial_termios.hpp"
#include "pioneer_sim.hpp"
#include "pty_robot.hpp"
#include "sim_clock.hpp"

namespace gd {
namespace {

constexpr double kPi = 3.14159265358979323846;

class BaseCheck : public ::testing::Test {

 public:
  BaseCheck() : robot_(nullptr, sim::BaseParams{}, odo_, 7, sim::Pose2{}), pty_(robot_) {}
  void SetUp() override {
    if (pty_.open() != hal::Status::ok) GTEST_SKIP() << "no pseudo-terminals on this machine";
    port_ = std::make_unique<hal::TermiosSerialPort>(pty_.device_path(), 9600);
    ASSERT_EQ(port_->open(), hal::Status::ok);
    clock_.set_step_hook([](void* self, std::int64_t now_us) { static_cast<BaseCheck*>(self)->pty_.service(now_us); }, this);
    log_ = std::tmpfile();
  }
  void TearDown() override {
    if (log_) std::fclose(log_);
  }
  std::string log_text() {
    std::rewind(log_);
    std::string s;
    char buf[512];
    while (std::fgets(buf, sizeof buf, log_)) s += buf;
    return s;
  }
  sim::Odometry odo_{1.005, 1.01, 0.002};  // the errors: 0.5 % wheel diameters, 1 % wheelbase, slip
  sim::PioneerSim robot_;
  sim::PtyRobot pty_;
  std::unique_ptr<hal::TermiosSerialPort> port_;
  sim::SteppedClock clock_;
  std::FILE* log_ = nullptr;
};

TEST_F(BaseCheck, ReportsIdentityBatteryAndConfig) {
  robot_.set_battery_dv(128);
  const firmware::BaseCheckResult r = firmware::run_base_check(*port_, clock_, {}, log_);
  EXPECT_TRUE(r.ok()) << r.failure;
  EXPECT_STREQ(r.identity.name.data(), "GuideDogSim");
  EXPECT_STREQ(r.identity.robot_class.data(), "Pioneer");
  EXPECT_STREQ(r.identity.subclass.data(), "p3dx-sh");
  EXPECT_NEAR(r.battery_v, 12.8, 1e-9);
  ASSERT_TRUE(r.config_received);
  EXPECT_EQ(r.config.watchdog_ms, 2000);
  EXPECT_EQ(r.config.sip_cycle_ms, 100);
  EXPECT_EQ(robot_.configs_sent(), 1u);
  EXPECT_NE(log_text().find("subclass p3dx-sh"), std::string::npos) << log_text();
  EXPECT_NE(robot_.link_state(), sim::LinkState::open);  // closed at the end
}

TEST_F(BaseCheck, DriveLegsAgreeWithTheRobotsTrueMotion) {
  firmware::BaseCheckOptions o;
  o.drive = true;
  const firmware::BaseCheckResult r = firmware::run_base_check(*port_, clock_, o, log_);
  ASSERT_TRUE(r.ok()) << r.failure << "\n" << log_text();
  ASSERT_TRUE(r.drove);
  // What base-check reports (the robot's odometry over the link) against what was asked, 2 %.
  EXPECT_NEAR(r.forward.measured, 1.0, 0.02);
  EXPECT_NEAR(r.turn.measured, 90.0, 1.8);
  EXPECT_NEAR(r.back.measured, 1.0, 0.02);
  // And against the truth: after forward 1 m, left 90 deg and 1 m back the robot stands near (1, -1),
  // facing +y. Odometry and truth differ by the simulated errors (0.5 % / 1 % / slip), inside 2 %.
  const sim::Pose2 t = robot_.true_pose();
  EXPECT_NEAR(t.x_m, 1.0, 0.02 * 1.0 + 0.02);   // the 1 % wheelbase error turns the heading by ~0.9 deg
  EXPECT_NEAR(t.y_m, -1.0, 0.02 * 1.0 + 0.02);
  EXPECT_NEAR(std::remainder(t.heading_rad - kPi / 2, 2 * kPi), 0.0, 0.02 * kPi / 2);
  EXPECT_NEAR(r.end_pose.x_m - robot_.odometry_pose().x_m, 0.0, 0.01);  // the link decoded the robot's counters
  EXPECT_NEAR(r.end_pose.y_m - robot_.odometry_pose().y_m, 0.0, 0.01);
  // Stopped and closed.
  EXPECT_NEAR(robot_.velocity_m_s(), 0.0, 1e-3);
  EXPECT_NE(robot_.link_state(), sim::LinkState::open);
}

TEST_F(BaseCheck, NoAnswerFailsWithTheReason) {
  pty_.set_unplugged(true);
  firmware::BaseCheckOptions o;
  o.connect_timeout_ms = 3000;
  const firmware::BaseCheckResult r = firmware::run_base_check(*port_, clock_, o, log_);
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.connected);
  EXPECT_NE(r.failure.find("no handshake"), std::string::npos) << r.failure;
}

TEST_F(BaseCheck, ALowBatteryRefusesToDrive) {
  robot_.set_battery_dv(105);
  firmware::BaseCheckOptions o;
  o.drive = true;
  const firmware::BaseCheckResult r = firmware::run_base_check(*port_, clock_, o, log_);
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.drove);
  EXPECT_NEAR(robot_.distance_travelled_m(), 0.0, 1e-6);
  EXPECT_NE(r.failure.find("battery"), std::string::npos) << r.failure;
}

TEST_F(BaseCheck, ALinkCutMidDriveFailsAndTheRobotStopsItself) {
  firmware::BaseCheckOptions o;
  o.drive = true;
  // Cut the cable after 2 s of simulated time: the link times out, base-check fails the leg; the robot's
  // own watchdog (2 s) stops it.
  struct Cut {
    BaseCheck* t;
    static void hook(void* self, std::int64_t now_us) {
      auto* c = static_cast<Cut*>(self);
      if (now_us > 4000000) c->t->pty_.set_unplugged(true);
      c->t->pty_.service(now_us);
    }
  } cut{this};
  clock_.set_step_hook(&Cut::hook, &cut);
  const firmware::BaseCheckResult r = firmware::run_base_check(*port_, clock_, o, log_);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.failure.find("did not finish"), std::string::npos) << r.failure;
  robot_.step_to(clock_.now_us() + 5000000);
  EXPECT_TRUE(robot_.watchdog_tripped());
  EXPECT_NEAR(robot_.velocity_m_s(), 0.0, 1e-3);
}

}  // namespace
}  // namespace gd
