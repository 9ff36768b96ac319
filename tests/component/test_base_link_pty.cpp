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

}  // namespace
}  // namespace gd
