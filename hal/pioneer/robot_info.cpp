// SYNC2 strings and CONFIGpac decoding; a truncated packet is refused, not half-read.
#include "robot_info.hpp"

namespace gd::arcos {

bool decode_identity(const Packet& p, RobotIdentity& out) {
  out = {};
  if (p.size < 6 || p.type() != SYNC2) return false;
  Reader r(p.data());
  out.valid = r.cstr(out.name.data(), out.name.size()) && r.cstr(out.robot_class.data(), out.robot_class.size()) &&
              r.cstr(out.subclass.data(), out.subclass.size());
  return out.valid;
}

bool decode_config(const Packet& p, RobotConfig& c) {
  c = {};
  if (p.size < 6 || p.type() != kConfigPac) return false;
  Reader r(p.data());
  std::uint8_t u8v = 0, four_mots = 0;
  std::uint16_t u16v = 0;
  bool ok = r.cstr(c.type.data(), c.type.size()) && r.cstr(c.subtype.data(), c.subtype.size()) &&
            r.cstr(c.serial.data(), c.serial.size()) && r.u8(four_mots) && r.u16(c.rotvel_top_deg_s) &&
            r.u16(c.transvel_top_mm_s) && r.u16(c.rotacc_top) && r.u16(c.transacc_top) && r.u16(c.pwm_max) &&
            r.cstr(c.name.data(), c.name.size()) && r.u8(c.sip_cycle_ms) && r.u8(c.host_baud) && r.u8(c.aux1_baud) &&
            r.u16(u16v) /*HasGripper*/ && r.u16(u16v) /*FrontSonar*/ && r.u8(u8v) /*RearSonar*/ &&
            r.u16(c.low_battery_dv) && r.u16(c.rev_count) && r.u16(c.watchdog_ms) && r.u8(u8v) /*NormalMPacs*/ &&
            r.u16(u16v) && r.u16(u16v) && r.u16(u16v) && r.u16(u16v) /*Stall, JoyVel*/ && r.u16(c.rotvel_max_deg_s) &&
            r.u16(c.transvel_max_mm_s) && r.u16(c.rot_accel) && r.u16(c.rot_decel) && r.u16(u16v) && r.u16(u16v) &&
            r.u16(u16v) /*RotKP KV KI*/ && r.u16(c.trans_accel) && r.u16(c.trans_decel);
  if (!ok) return false;
  // The rest (gains, bumpers, drift, ticks, firmware version) is optional: read the version if it is there.
  std::int16_t i16v = 0;
  if (r.u16(u16v) && r.u16(u16v) && r.u16(u16v) /*TransKP KV KI*/ && r.u8(u8v) && r.u8(u8v) && r.u8(u8v) && r.u8(u8v) &&
      r.u8(u8v) && r.u8(u8v) /*bumps..GyroType*/ && r.i16(i16v) && r.u8(u8v) && r.u8(u8v) && r.u16(u16v) && r.u16(u16v))
    c.has_firmware = r.cstr(c.firmware.data(), c.firmware.size());
  c.valid = true;
  return true;
}

}  // namespace gd::arcos
