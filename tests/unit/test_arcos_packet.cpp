// ARCOS framing against the protocol document's golden bytes: checksum, encoders, receiver, SIP codec.
#include <gtest/gtest.h>

#include <cmath>

#include "../golden_bytes.hpp"
#include "hal/pioneer/arcos_packet.hpp"
#include "hal/pioneer/robot_info.hpp"
#include "hal/pioneer/sip.hpp"

#include <cstdio>
#include <vector>

namespace gd {
namespace {

using test::hex;

arcos::Packet encode(const test::GoldenCommand& g) {
  switch (g.kind) {
    case test::GoldenCommand::none: return arcos::command(static_cast<std::uint8_t>(g.cmd));
    case test::GoldenCommand::integer: return arcos::command_int(static_cast<std::uint8_t>(g.cmd), g.a);
    case test::GoldenCommand::two_bytes: return arcos::command_2bytes(static_cast<std::uint8_t>(g.cmd), g.a, g.b);
    case test::GoldenCommand::string: {
      const std::uint8_t s[2] = {static_cast<std::uint8_t>(g.a), static_cast<std::uint8_t>(g.b)};
      return arcos::command_str(static_cast<std::uint8_t>(g.cmd), s);
    }
  }
  return {};
}

TEST(ArcosPacket, EveryGoldenCommandEncodesByteForByte) {
  for (const auto& g : test::golden_commands()) {
    const arcos::Packet p = encode(g);
    const auto want = hex(g.bytes);
    EXPECT_EQ(std::vector<std::uint8_t>(p.view().begin(), p.view().end()), want) << g.what;
  }
}

TEST(ArcosPacket, ChecksumWorkedExamples) {
  const std::uint8_t vel[] = {0x0B, 0x3B, 0xC8, 0x00};
  EXPECT_EQ(arcos::checksum(vel), 0xD33B);
  const std::uint8_t sync1[] = {0x01};
  EXPECT_EQ(arcos::checksum(sync1), 0x0001);
}

TEST(ArcosPacket, ReceiverReassemblesAnyChunkingAndSkipsJunk) {
  std::vector<std::uint8_t> stream = {'W', 'M', 'S', '2', '\r', 0xFA, 0x00, 0xFA};  // junk, a lone FA, then FA FB...
  for (const char* g : {"FB 03 00 00 00", "FA FB 06 0B 3B C8 00 D3 3B"}) {
    auto b = hex(g);
    stream.insert(stream.end(), b.begin(), b.end());
  }
  arcos::Receiver rx;
  arcos::Packet p;
  std::vector<std::uint8_t> types;
  for (std::uint8_t b : stream)
    if (rx.push(b, p)) types.push_back(p.type());
  ASSERT_EQ(types.size(), 2u);
  EXPECT_EQ(types[0], arcos::PULSE);
  EXPECT_EQ(types[1], arcos::VEL);
  EXPECT_EQ(rx.junk_bytes(), 7u);
  int v = 0;
  ASSERT_TRUE(arcos::decode_int_arg(p, v));
  EXPECT_EQ(v, 200);
}

TEST(ArcosPacket, BadChecksumIsDroppedSilentlyAndCounted) {
  auto bytes = hex("FA FB 06 0B 3B C8 00 D3 3C");
  auto good = hex("FA FB 06 0B 1B C8 00 D3 1B");
  bytes.insert(bytes.end(), good.begin(), good.end());
  arcos::Receiver rx;
  arcos::Packet p;
  int n = 0, v = 0;
  for (std::uint8_t b : bytes)
    if (rx.push(b, p)) { ++n; arcos::decode_int_arg(p, v); }
  EXPECT_EQ(n, 1);
  EXPECT_EQ(v, -200);
  EXPECT_EQ(rx.bad_checksums(), 1u);
}

TEST(Sip, EncoderReproducesTheAmrisimSipAtRest) {
  arcos::Sip s;
  s.battery_dv = 0x82;
  s.flags = 0x1E;
  s.sonar_count = 16;
  for (int i = 0; i < 16; ++i) s.sonar[i] = {static_cast<std::uint8_t>(i), 5000};
  s.digin = 0xFF;
  s.digout = 0xFF;
  s.optional_fields = 7;  // AMRISim sends through STATEOFCHARGE
  s.battery_x10_dv = 0x82;
  s.temperature_c = -127;
  const arcos::Packet p = arcos::encode_sip(s);
  EXPECT_EQ(std::vector<std::uint8_t>(p.view().begin(), p.view().end()), hex(test::kSipAtRest));
  s.flags = 0x1F;  // after ENABLE 1 only the flags and the checksum change
  const arcos::Packet q = arcos::encode_sip(s);
  EXPECT_EQ(q.bytes[q.size - 2], 0xE8);
  EXPECT_EQ(q.bytes[q.size - 1], 0x2B);
}

TEST(Sip, DecoderReadsTheMovingGoldenSip) {
  arcos::Receiver rx;
  arcos::Packet p;
  bool got = false;
  for (std::uint8_t b : hex(test::kSipMoving)) got = rx.push(b, p) || got;
  ASSERT_TRUE(got);
  arcos::Sip s;
  ASSERT_TRUE(arcos::decode_sip(p, s));
  EXPECT_EQ(s.x_raw, 500);
  EXPECT_EQ(s.y_raw, 137);
  EXPECT_EQ(s.th_raw, 329);
  EXPECT_NEAR(s.th_raw * arcos::kAngleConvRad * 180 / M_PI, 28.9, 0.05);
  EXPECT_EQ(s.left_vel_mm_s, 168);
  EXPECT_EQ(s.right_vel_mm_s, 231);
  EXPECT_EQ(s.rotvel_ddeg_s, 100);
  EXPECT_EQ(s.flags, 0x1F);
  EXPECT_EQ(s.sonar_count, 16);
  EXPECT_EQ(s.temperature_c, -127);
  EXPECT_EQ(s.optional_fields, 7);
}

TEST(Sip, DecoderStopsCleanlyWhereverTheOptionalFieldsEnd) {
  arcos::Sip full;
  full.sonar_count = 2;
  full.optional_fields = 9;
  full.rotvel_ddeg_s = -123;
  full.flags3 = 0xDEADBEEF;
  for (int n = 0; n <= 9; ++n) {
    arcos::Sip s = full;
    s.optional_fields = n;
    arcos::Sip back;
    ASSERT_TRUE(arcos::decode_sip(arcos::encode_sip(s), back)) << n;
    EXPECT_EQ(back.optional_fields, n);
    if (n >= 3) {
      EXPECT_EQ(back.rotvel_ddeg_s, -123);
    }
    if (n == 9) {
      EXPECT_EQ(back.flags3, 0xDEADBEEFu);
    }
  }
}

TEST(Sip, TruncatedMandatoryPartIsRejected) {
  arcos::Sip s;
  s.sonar_count = 4;
  const arcos::Packet p = arcos::encode_sip(s);
  // Re-frame only the first 20 data bytes: sonar readings announced but missing.
  const arcos::Packet cut = arcos::frame({p.bytes.data() + 3, 20});
  arcos::Sip back;
  EXPECT_FALSE(arcos::decode_sip(cut, back));
}

TEST(Sip, FifteenBitOdometryWrapFollowsAria) {
  // Measured on AMRISim at 1000 mm/s: raw X 0x7FBD -> 0x8021, masked 0x7FBD -> 0x0021.
  EXPECT_EQ(arcos::wrap_delta_15bit(0x8021, 0x7FBD), 0x64);
  EXPECT_EQ(arcos::wrap_delta_15bit(0x0021, 0x7FBD), 0x64);
  EXPECT_EQ(arcos::wrap_delta_15bit(0x7FBD, 0x0021), -0x64);
  EXPECT_EQ(arcos::wrap_delta_15bit(1000, 900), 100);
  EXPECT_EQ(arcos::wrap_delta_angle(-2040, 2040), 16);
}

}  // namespace
}  // namespace gd

// The robot's self-description: AMRISim's CONFIG reply (golden bytes of the protocol document, §6.2) and
// the SYNC2 strings; a truncated CONFIGpac is refused.
namespace gd {
namespace {

arcos::Packet packet_from_hex(const char* hex) {
  arcos::Packet p;
  unsigned v = 0;
  int n = 0;
  while (std::sscanf(hex, "%2x%n", &v, &n) == 1) {
    p.bytes[p.size++] = static_cast<std::uint8_t>(v);
    hex += n;
    while (*hex == ' ' || *hex == '\n') ++hex;
  }
  return p;
}

constexpr const char* kAmrisimConfig =
    "FA FB 7C 20 50 69 6F 6E 65 65 72 00 70 33 64 78 2D 73 68 00 53 49 4D 00 00 0F 27 0F 27 0F 27 0F 27 90 01 "
    "41 4D 52 49 53 69 6D 00 64 00 00 00 00 01 00 01 00 00 00 00 D0 07 00 00 00 00 00 00 00 00 00 96 00 B8 0B "
    "64 00 64 00 00 00 00 00 00 00 2C 01 2C 01 00 00 00 00 00 00 00 00 00 00 02 00 00 00 00 00 00 00 00 00 53 "
    "2E 30 00 00 00 00 00 00 0F 27 0F 27 00 00 00 00 00 00 00 00 77 85";

TEST(RobotInfo, DecodesAmrisimsConfigReply) {
  const arcos::Packet p = packet_from_hex(kAmrisimConfig);
  ASSERT_EQ(p.size, 127u);
  arcos::RobotConfig c;
  ASSERT_TRUE(arcos::decode_config(p, c));
  EXPECT_STREQ(c.type.data(), "Pioneer");
  EXPECT_STREQ(c.subtype.data(), "p3dx-sh");
  EXPECT_STREQ(c.serial.data(), "SIM");
  EXPECT_STREQ(c.name.data(), "AMRISim");
  EXPECT_EQ(c.sip_cycle_ms, 100);
  EXPECT_EQ(c.watchdog_ms, 2000);
  EXPECT_EQ(c.rotvel_max_deg_s, 150);
  EXPECT_EQ(c.transvel_max_mm_s, 3000);
  EXPECT_EQ(c.rot_accel, 100);
  EXPECT_EQ(c.rot_decel, 100);
  EXPECT_EQ(c.trans_accel, 300);
  EXPECT_EQ(c.trans_decel, 300);
  ASSERT_TRUE(c.has_firmware);
  EXPECT_STREQ(c.firmware.data(), "S.0");
}

TEST(RobotInfo, TruncatedConfigIsRefusedWhole) {
  const arcos::Packet full = packet_from_hex(kAmrisimConfig);
  // Re-frame the first 40 data bytes (a valid packet whose CONFIG body stops in the middle).
  std::vector<std::uint8_t> td(full.bytes.begin() + 3, full.bytes.begin() + 3 + 40);
  const arcos::Packet cut = arcos::frame(td);
  arcos::RobotConfig c;
  EXPECT_FALSE(arcos::decode_config(cut, c));
  EXPECT_FALSE(c.valid);
}

TEST(RobotInfo, DecodesTheSync2Strings) {
  const std::uint8_t td[] = {arcos::SYNC2, 'A', 'M', 'R', 'I', 'S', 'i', 'm', 0, 'P', 'i', 'o', 'n', 'e', 'e', 'r', 0, 'p', '3', 'd', 'x', '-', 's', 'h', 0};
  const arcos::Packet p = arcos::frame(td);
  arcos::RobotIdentity id;
  ASSERT_TRUE(arcos::decode_identity(p, id));
  EXPECT_STREQ(id.name.data(), "AMRISim");
  EXPECT_STREQ(id.robot_class.data(), "Pioneer");
  EXPECT_STREQ(id.subclass.data(), "p3dx-sh");
  const std::uint8_t bad[] = {arcos::SYNC2, 'A', 'M', 0, 'P'};
  EXPECT_FALSE(arcos::decode_identity(arcos::frame(bad), id));
}

}  // namespace
}  // namespace gd
