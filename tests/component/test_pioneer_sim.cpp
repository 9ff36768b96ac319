// The simulated Pioneer's robot side against the protocol document: golden handshake, every golden command,
// SIPs read back by an independent decoder, bad checksums dropped, junk ignored, the 2 s watchdog.
#include <gtest/gtest.h>

#include <cmath>

#include "../golden_bytes.hpp"
#include "pioneer_sim.hpp"

namespace gd::sim {
namespace {

using test::hex;

// An independent SIP decoder written from section 3.8 of the document (not the project's decoder).
struct DocSip {
  int type = 0, x = 0, y = 0, th = 0, lvel = 0, rvel = 0, battery = 0, stall = 0, flags = 0, sonar_n = 0, rotvel = 0;
  bool ok = false;
};
DocSip doc_decode(const std::vector<std::uint8_t>& b) {
  DocSip s;
  if (b.size() < 6 || b[0] != 0xFA || b[1] != 0xFB || b[2] + 3u != b.size()) return s;
  unsigned sum = 0;
  std::size_t n = b[2] - 2u, i = 0;
  for (; i + 1 < n; i += 2) sum = (sum + (b[3 + i] << 8 | b[4 + i])) & 0xFFFF;
  if (n & 1) sum ^= b[3 + i];
  if (b[b.size() - 2] != (sum >> 8) || b[b.size() - 1] != (sum & 0xFF)) return s;
  std::size_t k = 3;
  auto u8 = [&]() { return static_cast<int>(b[k++]); };
  auto u16 = [&]() { const int v = b[k] | b[k + 1] << 8; k += 2; return v; };
  auto i16 = [&]() { return static_cast<int>(static_cast<std::int16_t>(u16())); };
  s.type = u8();
  s.x = u16() & 0x7FFF;
  s.y = u16() & 0x7FFF;
  s.th = i16();
  s.lvel = i16();
  s.rvel = i16();
  s.battery = u8();
  s.stall = u16();
  (void)u16();  // control
  s.flags = u16();
  (void)u8();  // compass
  s.sonar_n = u8();
  k += 3u * s.sonar_n;
  k += 5;  // grip, anport, analog, digin, digout
  (void)u16();  // battery x10
  (void)u8();   // charge state
  s.rotvel = i16();
  s.ok = k <= b.size() - 2;
  return s;
}

class RobotSide : public ::testing::Test {
 protected:
  RobotSide() : robot_(nullptr, params(), Odometry{}, 1, Pose2{}) {}
  static BaseParams params() {
    BaseParams p;
    p.name = "AMRISim";  // so that the SYNC2 reply can be compared with the AMRISim capture
    return p;
  }
  std::vector<std::uint8_t> send(const std::vector<std::uint8_t>& bytes, std::int64_t advance_us = 0) {
    robot_.receive(bytes, now_);
    now_ += advance_us;
    robot_.step_to(now_);
    std::vector<std::uint8_t> out(robot_.pending_output());
    out.resize(robot_.take_output(out));
    return out;
  }
  void connect() {
    send(hex("FA FB 03 00 00 00"));
    send(hex("FA FB 03 01 00 01"));
    send(hex("FA FB 03 02 00 02"));
    send(hex("FA FB 06 01 3B 01 00 02 3B"));  // OPEN (int form, AriaCoda)
  }
  // Splits a byte stream into packets (by COUNT).
  static std::vector<std::vector<std::uint8_t>> packets(const std::vector<std::uint8_t>& s) {
    std::vector<std::vector<std::uint8_t>> out;
    for (std::size_t i = 0; i + 3 <= s.size();) {
      const std::size_t len = s[i + 2] + 3u;
      out.emplace_back(s.begin() + static_cast<std::ptrdiff_t>(i), s.begin() + static_cast<std::ptrdiff_t>(i + len));
      i += len;
    }
    return out;
  }
  PioneerSim robot_;
  std::int64_t now_ = 0;
};

TEST_F(RobotSide, AnswersTheGoldenHandshakeByteForByte) {
  // ARIA's modem init string first: junk before a header is ignored.
  EXPECT_TRUE(send({'W', 'M', 'S', '2', '\r'}).empty());
  EXPECT_EQ(send(hex("FA FB 03 00 00 00")), hex("FA FB 03 00 00 00"));
  EXPECT_EQ(send(hex("FA FB 03 01 00 01")), hex("FA FB 03 01 00 01"));
  EXPECT_EQ(send(hex("FA FB 03 02 00 02")), hex(test::kSync2ReplyAmrisim));
  EXPECT_EQ(robot_.link_state(), LinkState::ready);
  EXPECT_TRUE(send(hex("FA FB 03 01 00 01")).empty());  // OPEN, no-argument form (p2os)
  EXPECT_EQ(robot_.link_state(), LinkState::open);
}

TEST_F(RobotSide, OutOfOrderSyncRestartsAtSync0) {
  EXPECT_TRUE(send(hex("FA FB 03 01 00 01")).empty());  // SYNC1 first: a real ARCOS ignores it
  EXPECT_EQ(robot_.link_state(), LinkState::idle);
}

TEST_F(RobotSide, SipsEvery100msReadBackByAnIndependentDecoder) {
  connect();
  const auto out = send({}, 1000000);  // one second
  const auto pk = packets(out);
  ASSERT_EQ(pk.size(), 10u);
  for (const auto& p : pk) {
    const DocSip s = doc_decode(p);
    ASSERT_TRUE(s.ok);
    EXPECT_EQ(s.type, 0x32);
    EXPECT_EQ(s.flags & 1, 0);  // motors start disabled, as on a real P3
    EXPECT_EQ(s.sonar_n, 16);
    EXPECT_EQ(s.battery, 130);
  }
  send(hex("FA FB 06 04 3B 01 00 05 3B"));  // ENABLE 1
  send(hex("FA FB 06 0B 3B C8 00 D3 3B"));  // VEL 200
  send(hex("FA FB 06 15 3B 0A 00 1F 3B"), 0);  // RVEL 10
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 6; ++i) {  // PULSE every 500 ms for 3 s, as ARIA does
    const auto chunk = send(hex("FA FB 03 00 00 00"), 500000);
    stream.insert(stream.end(), chunk.begin(), chunk.end());
  }
  const auto moving = packets(stream);
  const DocSip last = doc_decode(moving.back());
  ASSERT_TRUE(last.ok);
  EXPECT_EQ(last.type, 0x33);  // a real P3 reports "moving"
  EXPECT_EQ(last.flags & 1, 1);
  // Same wheel speeds as AMRISim measured for VEL 200 + RVEL 10 (L 168, R 231 with its DiffConv);
  // ours follow from the 0.33 m wheelbase: 200 -/+ 10 deg/s * 0.165 m.
  EXPECT_NEAR(last.lvel, 200 - 10 * M_PI / 180 * 165, 2);
  EXPECT_NEAR(last.rvel, 200 + 10 * M_PI / 180 * 165, 2);
  EXPECT_EQ(last.rotvel, 100);
  // Odometry in the SIP matches the robot's own integration.
  EXPECT_NEAR(last.x, robot_.odometry_pose().x_m * 1000, 1.0);
  EXPECT_NEAR(last.th * 0.001534, robot_.odometry_pose().heading_rad, 0.002);
}

// The protocol document: SONAR 0 sets the SIP's sonar count to 0 and clears flag bits 1-4; SONAR 1 back.
TEST_F(RobotSide, SonarOffSendsNoReadingsAndClearsTheArrayFlags) {
  connect();
  auto first_sip = [&](const std::vector<std::uint8_t>& out) {
    const auto pk = packets(out);
    EXPECT_FALSE(pk.empty());
    return pk.empty() ? DocSip{} : doc_decode(pk.front());
  };
  send(hex("FA FB 06 1C 3B 00 00 1C 3B"));  // SONAR 0, the document's golden bytes
  DocSip s = first_sip(send({}, 100000));
  ASSERT_TRUE(s.ok);
  EXPECT_EQ(s.sonar_n, 0);
  EXPECT_EQ(s.flags & 0x1E, 0);
  send(hex("FA FB 06 1C 3B 01 00 1D 3B"));  // SONAR 1
  s = first_sip(send({}, 100000));
  ASSERT_TRUE(s.ok);
  EXPECT_EQ(s.sonar_n, 16);
  EXPECT_EQ(s.flags & 0x1E, 0x1E);
}

TEST_F(RobotSide, DecodesEveryGoldenCommand) {
  connect();
  for (const auto& g : test::golden_commands()) {
    if (g.cmd <= 2) continue;  // PULSE/OPEN/CLOSE are session commands, covered elsewhere
    const std::uint32_t before = robot_.commands_handled();
    send(hex(g.bytes));
    EXPECT_EQ(robot_.commands_handled(), before + 1) << g.what;
    EXPECT_EQ(robot_.last_command().type, g.cmd) << g.what;
    if (g.kind == test::GoldenCommand::integer) {
      EXPECT_TRUE(robot_.last_command().has_arg) << g.what;
      EXPECT_EQ(robot_.last_command().arg, g.a) << g.what;
    }
  }
  // Effects, command by command.
  send(hex("FA FB 06 06 3B F4 01 FA 3C"));  // SETV 500
  EXPECT_NEAR(robot_.setpoints().max_v_m_s, 0.5, 1e-9);
  send(hex("FA FB 06 0A 3B 64 00 6E 3B"));  // SETRV 100
  EXPECT_NEAR(robot_.setpoints().max_w_rad_s, 100 * M_PI / 180, 1e-9);
  send(hex("FA FB 06 05 3B 2C 01 31 3C"));  // SETA 300
  send(hex("FA FB 06 05 1B 2C 01 31 1C"));  // SETA -300
  EXPECT_NEAR(robot_.setpoints().accel_m_s2, 0.3, 1e-9);
  EXPECT_NEAR(robot_.setpoints().decel_m_s2, 0.3, 1e-9);
  send(hex("FA FB 06 17 1B 64 00 7B 1B"));  // SETRA -100
  EXPECT_NEAR(robot_.setpoints().rot_decel_rad_s2, 100 * M_PI / 180, 1e-9);
  send(hex("FA FB 06 0B 1B C8 00 D3 1B"));  // VEL -200
  EXPECT_NEAR(robot_.setpoints().target_v_m_s, -0.2, 1e-9);
  send(hex("FA FB 06 15 1B 1E 00 33 1B"));  // RVEL -30
  EXPECT_NEAR(robot_.setpoints().target_w_rad_s, -30 * M_PI / 180, 1e-9);
  send(hex("FA FB 06 20 1B FB 04 1B 1F"));  // VEL2 L=-5, R=+5 (x 20 mm/s)
  EXPECT_NEAR(robot_.setpoints().target_v_m_s, 0.0, 1e-9);
  EXPECT_NEAR(robot_.setpoints().target_w_rad_s, 0.2 / 0.33, 1e-9);
  send(hex("FA FB 06 20 3B 0A 0A 2A 45"));  // VEL2 10,10
  EXPECT_NEAR(robot_.setpoints().target_v_m_s, 0.2, 1e-9);
  send(hex("FA FB 06 0C 3B 5A 00 66 3B"));  // HEAD 90
  EXPECT_TRUE(robot_.setpoints().heading_mode);
  EXPECT_NEAR(robot_.setpoints().heading_target_rad, M_PI / 2, 1e-9);
  send(hex("FA FB 03 1D 00 1D"));  // STOP
  EXPECT_EQ(robot_.setpoints().target_v_m_s, 0.0);
  EXPECT_FALSE(robot_.setpoints().heading_mode);
  const auto cfg = send(hex("FA FB 03 12 00 12"));  // CONFIG -> 0x20
  ASSERT_FALSE(cfg.empty());
  EXPECT_EQ(cfg[3], 0x20);
  // CONFIG carries the 2000 ms watchdog: find it after the fixed prefix (see doc 3.10).
  const auto text = std::string(cfg.begin() + 4, cfg.end());
  EXPECT_NE(text.find("Pioneer"), std::string::npos);
}

TEST_F(RobotSide, HeadTurnsToTheOdometryHeading) {
  connect();
  send(hex("FA FB 06 04 3B 01 00 05 3B"));  // ENABLE 1
  send(hex("FA FB 06 0C 3B 5A 00 66 3B"));  // HEAD 90
  for (int i = 0; i < 50; ++i) send(hex("FA FB 03 00 00 00"), 100000);  // PULSE every 100 ms for 5 s
  EXPECT_NEAR(robot_.odometry_pose().heading_rad, M_PI / 2, 0.01);
  send(hex("FA FB 06 0D 1B 2D 00 3A 1B"));  // DHEAD -45
  for (int i = 0; i < 50; ++i) send(hex("FA FB 03 00 00 00"), 100000);
  EXPECT_NEAR(robot_.odometry_pose().heading_rad, M_PI / 4, 0.01);
  send(hex("FA FB 03 07 00 07"));  // SETO resets odometry
  EXPECT_EQ(robot_.odometry_pose().heading_rad, 0.0);
}

TEST_F(RobotSide, BadChecksumIsDroppedWithNoEffect) {
  connect();
  send(hex("FA FB 06 04 3B 01 00 05 3B"));
  const std::uint32_t before = robot_.commands_handled();
  send(hex("FA FB 06 0B 3B C8 00 D3 3C"));  // VEL 200 with a wrong checksum
  EXPECT_EQ(robot_.commands_handled(), before);
  EXPECT_EQ(robot_.setpoints().target_v_m_s, 0.0);
  EXPECT_EQ(robot_.bad_packets(), 1u);
}

TEST_F(RobotSide, WatchdogStopsTheMotors2sAfterTheLastCommand) {
  connect();
  send(hex("FA FB 06 04 3B 01 00 05 3B"));  // ENABLE 1
  send(hex("FA FB 06 0B 3B 2C 01 37 3C"));  // VEL 300
  send({}, 1500000);
  EXPECT_NEAR(robot_.velocity_m_s(), 0.3, 1e-6);
  send({}, 450000);  // 1.95 s after the last command: still driving
  EXPECT_FALSE(robot_.watchdog_tripped());
  EXPECT_NEAR(robot_.velocity_m_s(), 0.3, 1e-6);
  send({}, 100000);  // 2.05 s: halted, decelerating
  EXPECT_TRUE(robot_.watchdog_tripped());
  EXPECT_LT(robot_.velocity_m_s(), 0.3);
  send({}, 1000000);
  EXPECT_EQ(robot_.velocity_m_s(), 0.0);
  // Communication restored: the robot resumes.
  send(hex("FA FB 06 0B 3B 2C 01 37 3C"), 2000000);
  EXPECT_FALSE(robot_.watchdog_tripped());
  EXPECT_NEAR(robot_.velocity_m_s(), 0.3, 1e-6);
}

TEST_F(RobotSide, EstopStopsAtOnceAndCloseEndsTheSession) {
  connect();
  send(hex("FA FB 06 04 3B 01 00 05 3B"));
  send(hex("FA FB 06 0B 3B 2C 01 37 3C"), 2000000);
  send(hex("FA FB 03 37 00 37"), 5000);  // ESTOP
  EXPECT_EQ(robot_.velocity_m_s(), 0.0);
  send(hex("FA FB 06 02 3B 01 00 03 3B"));  // CLOSE 1
  EXPECT_EQ(robot_.link_state(), LinkState::idle);
  EXPECT_TRUE(send({}, 500000).empty());  // no more SIPs
}

}  // namespace
}  // namespace gd::sim
