// The firmware's Pioneer link (termios) against the simulated robot on a real pseudo-terminal:
// handshake, odometry through the 15-bit wrap, garbled packets, a cut cable and reconnection.
#include <gtest/gtest.h>

#include <cmath>

#include "hal/linux/serial_termios.hpp"
#include "hal/pioneer/arcos_base_link.hpp"
#include "pioneer_sim.hpp"
#include "pty_robot.hpp"

namespace gd {
namespace {

class LinkOverPty : public ::testing::Test {
 protected:
  LinkOverPty() : robot_(nullptr, sim::BaseParams{}, sim::Odometry{}, 1, sim::Pose2{}), pty_(robot_) {}
  void SetUp() override {
    if (pty_.open() != hal::Status::ok) GTEST_SKIP() << "no pseudo-terminals on this machine";
    port_ = std::make_unique<hal::TermiosSerialPort>(pty_.device_path(), 9600);
    link_ = std::make_unique<hal::ArcosBaseLink>(*port_);
  }
  // Runs the link at 50 Hz against the robot for `seconds` of simulated time.
  void run(double seconds) {
    const std::int64_t end = now_ + static_cast<std::int64_t>(seconds * 1e6);
    while (now_ < end) {
      for (int i = 0; i < 4; ++i) {
        now_ += 5000;
        pty_.service(now_);
      }
      link_->poll(now_);
    }
  }
  sim::PioneerSim robot_;
  sim::PtyRobot pty_;
  std::unique_ptr<hal::TermiosSerialPort> port_;
  std::unique_ptr<hal::ArcosBaseLink> link_;
  std::int64_t now_ = 0;
};

TEST_F(LinkOverPty, HandshakeConnectsAndEnablesTheMotors) {
  run(0.5);
  EXPECT_TRUE(link_->state().connected);
  EXPECT_EQ(robot_.link_state(), sim::LinkState::open);
  EXPECT_TRUE(robot_.motors_enabled());
  EXPECT_GE(link_->state().sips, 3u);
  EXPECT_NEAR(link_->state().battery_v, 13.0, 1e-9);
}

TEST_F(LinkOverPty, OdometryFollowsTheRobotThroughThe15BitWrap) {
  run(0.5);
  link_->set_velocity(1.5, 0.0);
  run(30.0);  // 45 m: the x counter wraps (32.767 m)
  const auto& o = link_->state().odometry;
  EXPECT_GT(robot_.odometry_pose().x_m, 33.0);
  EXPECT_NEAR(o.x_m, robot_.odometry_pose().x_m, 0.2);  // SIP is up to 100 ms old
  link_->set_velocity(0.0, 0.5);
  run(3.0);
  link_->stop();
  run(6.0);  // 1.5 m/s at the 0.3 m/s^2 default deceleration
  EXPECT_NEAR(link_->state().odometry.x_m, robot_.odometry_pose().x_m, 0.002);
  EXPECT_NEAR(link_->state().odometry.y_m, robot_.odometry_pose().y_m, 0.002);
  EXPECT_NEAR(link_->state().odometry.heading_rad, robot_.odometry_pose().heading_rad, 0.002);
  EXPECT_NEAR(robot_.velocity_m_s(), 0.0, 1e-9);
}

TEST_F(LinkOverPty, KeepAliveHoldsOffTheWatchdog) {
  run(0.5);
  link_->set_velocity(0.3, 0.0);
  run(10.0);  // unchanged command for 10 s: only the 500 ms refresh keeps the robot going
  EXPECT_FALSE(robot_.watchdog_tripped());
  EXPECT_NEAR(robot_.velocity_m_s(), 0.3, 1e-6);
}

TEST_F(LinkOverPty, GarbledPacketsAreCountedAndOdometryStaysRight) {
  run(0.5);
  pty_.set_corrupt_every(3);  // every third chunk of robot output gets a flipped byte
  link_->set_velocity(0.5, 0.2);
  run(10.0);
  pty_.set_corrupt_every(0);
  link_->stop();
  run(3.0);
  EXPECT_GT(link_->counters().bad_packets + link_->counters().bad_sips, 5u);
  EXPECT_TRUE(link_->state().connected);
  EXPECT_NEAR(link_->state().odometry.x_m, robot_.odometry_pose().x_m, 0.002);
  EXPECT_NEAR(link_->state().odometry.y_m, robot_.odometry_pose().y_m, 0.002);
}

TEST_F(LinkOverPty, CutCableIsALinkLossAndTheLinkReconnects) {
  run(0.5);
  link_->set_velocity(0.4, 0.0);
  run(1.0);
  pty_.set_unplugged(true);
  run(1.2);  // no SIP for more than link_timeout_ms
  EXPECT_FALSE(link_->state().connected);
  EXPECT_EQ(link_->counters().link_losses, 1u);
  run(2.5);  // and the robot's own watchdog has stopped it (2 s, then 0.4 m/s at 0.3 m/s^2)
  EXPECT_TRUE(robot_.watchdog_tripped());
  EXPECT_EQ(robot_.velocity_m_s(), 0.0);
  pty_.set_unplugged(false);
  run(3.0);
  EXPECT_TRUE(link_->state().connected);
}

TEST_F(LinkOverPty, DisconnectStopsAndClosesTheSession) {
  run(0.5);
  link_->set_velocity(0.4, 0.0);
  run(1.0);
  link_->disconnect();
  run(0.2);
  EXPECT_EQ(robot_.link_state(), sim::LinkState::idle);
  EXPECT_FALSE(robot_.motors_enabled());
}

// A reconnect in the middle of a route must not move the firmware's odometry: the dog's position on its
// map is built on it. Past 16.4 m the robot's 15-bit counters no longer read as the pose itself, and a
// robot may keep its counters across sessions (ARCOS) or reset them at OPEN (AMRISim): both go on.
TEST(LinkReconnect, TheOdometryGoesOnAcrossAReconnectWhetherOrNotTheRobotResetsIt) {
  for (const bool resets : {false, true}) {
    SCOPED_TRACE(resets ? "robot resets its odometry at OPEN" : "robot keeps its counters");
    sim::BaseParams bp;
    bp.reset_odometry_on_open = resets;
    sim::PioneerSim robot(nullptr, bp, sim::Odometry{}, 1, sim::Pose2{});
    sim::PtyRobot pty(robot);
    if (pty.open() != hal::Status::ok) GTEST_SKIP() << "no pseudo-terminals on this machine";
    hal::TermiosSerialPort port(pty.device_path(), 9600);
    hal::ArcosBaseLink link(port);
    std::int64_t now = 0;
    auto run = [&](double seconds) {
      const std::int64_t end = now + static_cast<std::int64_t>(seconds * 1e6);
      while (now < end) {
        for (int i = 0; i < 4; ++i) pty.service(now += 5000);
        link.poll(now);
      }
    };
    run(0.5);
    link.set_velocity(1.2, 0.0);
    run(16.0);  // 19 m: beyond +16.4 m the counters read negative as signed 15-bit values
    link.set_velocity(0.4, 0.3);
    run(2.0);
    pty.set_unplugged(true);  // the cable is pulled while it drives: it coasts until its own watchdog stops it
    run(5.0);
    ASSERT_FALSE(link.state().connected);
    const hal::OdometryPose before = link.state().odometry;  // frozen while the line is silent
    pty.set_unplugged(false);
    run(2.0);
    ASSERT_TRUE(link.state().connected);
    EXPECT_EQ(link.counters().reconnects, 1u);
    EXPECT_EQ(link.counters().odometry_resets, resets ? 1u : 0u);
    link.set_velocity(0.5, -0.2);
    run(4.0);
    link.stop();
    run(4.0);
    const hal::OdometryPose& o = link.state().odometry;
    const sim::Pose2 r = robot.odometry_pose();
    if (!resets) {
      // The same frame as the robot's, the coasting included.
      EXPECT_NEAR(o.x_m, r.x_m, 0.005);
      EXPECT_NEAR(o.y_m, r.y_m, 0.005);
      EXPECT_NEAR(std::remainder(o.heading_rad - r.heading_rad, 2 * M_PI), 0.0, 0.002);
    } else {
      // The robot's new origin is where the link last knew it: before (+) the robot's pose since OPEN.
      const double c = std::cos(before.heading_rad), sn = std::sin(before.heading_rad);
      EXPECT_NEAR(o.x_m, before.x_m + c * r.x_m - sn * r.y_m, 0.005);
      EXPECT_NEAR(o.y_m, before.y_m + sn * r.x_m + c * r.y_m, 0.005);
      EXPECT_NEAR(std::remainder(o.heading_rad - (before.heading_rad + r.heading_rad), 2 * M_PI), 0.0, 0.002);
    }
    EXPECT_GT(std::hypot(o.x_m, o.y_m), 19.0);  // not thrown back by a counter read as a pose
  }
}

}  // namespace
}  // namespace gd
