// The standard SIP (motor packet 0x32/0x33): fields, encoder (robot side) and decoder (host side).
#pragma once
#include <array>
#include <cstdint>

#include "arcos_packet.hpp"

namespace gd::arcos {

constexpr int kMaxSonar = 32;

struct SonarReading {
  std::uint8_t number = 0;
  std::uint16_t range_mm = 0;
};

struct Sip {
  bool moving = false;             // TYPE 0x33 (real P3 while moving) vs 0x32
  std::uint16_t x_raw = 0;         // 15-bit wrapping counter, mm (DistConvFactor 1.0 on p3dx-sh)
  std::uint16_t y_raw = 0;
  std::int16_t th_raw = 0;         // units of AngleConvFactor (2*pi/4096 rad)
  std::int16_t left_vel_mm_s = 0;
  std::int16_t right_vel_mm_s = 0;
  std::uint8_t battery_dv = 0;     // decivolts
  std::uint16_t stall_bumpers = 0; // bit 0 left stall, bit 8 right stall
  std::int16_t control = 0;
  std::uint16_t flags = 0;         // bit 0 motors enabled, bits 1-4 sonar arrays, bit 5 STOP pressed
  std::uint8_t compass = 0;
  std::uint8_t sonar_count = 0;
  std::array<SonarReading, kMaxSonar> sonar{};
  std::uint8_t grip_state = 0;
  std::uint8_t anport = 0;
  std::uint8_t analog = 0;
  std::uint8_t digin = 0;
  std::uint8_t digout = 0;
  // Optional fields (17 onward): present only if the packet carries them.
  int optional_fields = 0;         // how many of the fields below were present (0..9)
  std::uint16_t battery_x10_dv = 0;
  std::uint8_t charge_state = 0;
  std::int16_t rotvel_ddeg_s = 0;  // deg/s * 10
  std::uint16_t fault_flags = 0;
  std::int16_t latvel_mm_s = 0;
  std::int8_t temperature_c = -127;
  std::uint8_t state_of_charge = 0;
  std::uint32_t uc_time_us = 0;
  std::uint32_t flags3 = 0;
};

constexpr double kAngleConvRad = 0.001534;  // ARIA's AngleConvFactor for p3dx-sh
constexpr double kDiffConv = 0.0056;         // rad/s per mm/s of half wheel difference (p3dx-sh)
constexpr int kVel2Divisor_mm_s = 20;

// Encodes `optional_fields` of the optional fields (AMRISim sends 7: through STATEOFCHARGE).
Packet encode_sip(const Sip& s);
// Returns false if the packet is not a SIP or the mandatory part is truncated.
bool decode_sip(const Packet& p, Sip& out);

// ARIA's wrap rule for the 15-bit position counters: returns the signed step in raw units.
int wrap_delta_15bit(std::uint16_t now_raw, std::uint16_t last_raw);
// Heading step on the 12-bit angle (the int16 wraps at +-2048 units = +-180 deg).
int wrap_delta_angle(std::int16_t now_raw, std::int16_t last_raw);

}  // namespace gd::arcos
