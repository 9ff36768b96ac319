// What a Pioneer says about itself: the SYNC2 reply (name, class, subclass) and the CONFIGpac (0x20).
#pragma once
#include <array>
#include <cstdint>

#include "arcos_packet.hpp"

namespace gd::arcos {

using Text = std::array<char, 32>;  // fixed: the link decodes these in the loop

struct RobotIdentity {
  Text name{}, robot_class{}, subclass{};
  bool valid = false;
};

// CONFIGpac fields in the order of the protocol document §3.10 (the ones a commissioning engineer reads).
struct RobotConfig {
  Text type{}, subtype{}, serial{}, name{}, firmware{};
  std::uint16_t rotvel_top_deg_s = 0, transvel_top_mm_s = 0, rotacc_top = 0, transacc_top = 0, pwm_max = 0;
  std::uint8_t sip_cycle_ms = 0, host_baud = 0, aux1_baud = 0;
  std::uint16_t low_battery_dv = 0, rev_count = 0, watchdog_ms = 0;
  std::uint16_t rotvel_max_deg_s = 0, transvel_max_mm_s = 0, rot_accel = 0, rot_decel = 0;
  std::uint16_t trans_accel = 0, trans_decel = 0;
  bool has_firmware = false;  // the tail (firmware version) is optional in older ARCOS
  bool valid = false;
};

// False when the packet is not the kind or its mandatory part is truncated.
bool decode_identity(const Packet& sync2_reply, RobotIdentity& out);
bool decode_config(const Packet& config_pac, RobotConfig& out);

}  // namespace gd::arcos
