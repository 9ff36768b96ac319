// SIP encoder/decoder following the field order of the protocol document (section 3.8).
#include "sip.hpp"

namespace gd::arcos {

Packet encode_sip(const Sip& s) {
  Writer w(s.moving ? kSipMoving : kSipStopped);
  w.u16(s.x_raw);
  w.u16(s.y_raw);
  w.i16(s.th_raw);
  w.i16(s.left_vel_mm_s);
  w.i16(s.right_vel_mm_s);
  w.u8(s.battery_dv);
  w.u16(s.stall_bumpers);
  w.i16(s.control);
  w.u16(s.flags);
  w.u8(s.compass);
  w.u8(s.sonar_count);
  for (int i = 0; i < s.sonar_count && i < kMaxSonar; ++i) {
    w.u8(s.sonar[i].number);
    w.u16(s.sonar[i].range_mm);
  }
  w.u8(s.grip_state);
  w.u8(s.anport);
  w.u8(s.analog);
  w.u8(s.digin);
  w.u8(s.digout);
  const int n = s.optional_fields;
  if (n > 0) w.u16(s.battery_x10_dv);
  if (n > 1) w.u8(s.charge_state);
  if (n > 2) w.i16(s.rotvel_ddeg_s);
  if (n > 3) w.u16(s.fault_flags);
  if (n > 4) w.i16(s.latvel_mm_s);
  if (n > 5) w.i8(s.temperature_c);
  if (n > 6) w.u8(s.state_of_charge);
  if (n > 7) w.u32(s.uc_time_us);
  if (n > 8) w.u32(s.flags3);
  return w.finish();
}

bool decode_sip(const Packet& p, Sip& s) {
  if (p.size < 6) return false;
  const std::uint8_t t = p.type();
  if (t != kSipStopped && t != kSipMoving) return false;
  s = Sip{};
  s.moving = (t == kSipMoving);
  Reader r(p.data());
  bool ok = r.u16(s.x_raw) && r.u16(s.y_raw) && r.i16(s.th_raw) && r.i16(s.left_vel_mm_s) &&
            r.i16(s.right_vel_mm_s) && r.u8(s.battery_dv) && r.u16(s.stall_bumpers) && r.i16(s.control) &&
            r.u16(s.flags) && r.u8(s.compass) && r.u8(s.sonar_count);
  if (!ok || s.sonar_count > kMaxSonar) return false;
  for (int i = 0; i < s.sonar_count; ++i) {
    if (!r.u8(s.sonar[i].number) || !r.u16(s.sonar[i].range_mm)) return false;
  }
  ok = r.u8(s.grip_state) && r.u8(s.anport) && r.u8(s.analog) && r.u8(s.digin) && r.u8(s.digout);
  if (!ok) return false;
  // Optional fields: read each only while bytes remain, stop cleanly where the packet ends.
  int n = 0;
  if (r.u16(s.battery_x10_dv)) ++n; else goto done;
  if (r.u8(s.charge_state)) ++n; else goto done;
  if (r.i16(s.rotvel_ddeg_s)) ++n; else goto done;
  if (r.u16(s.fault_flags)) ++n; else goto done;
  if (r.i16(s.latvel_mm_s)) ++n; else goto done;
  if (r.i8(s.temperature_c)) ++n; else goto done;
  if (r.u8(s.state_of_charge)) ++n; else goto done;
  if (r.u32(s.uc_time_us)) ++n; else goto done;
  if (r.u32(s.flags3)) ++n;
done:
  s.optional_fields = n;
  return true;
}

int wrap_delta_15bit(std::uint16_t now_raw, std::uint16_t last_raw) {
  int d = static_cast<int>(now_raw & 0x7FFF) - static_cast<int>(last_raw & 0x7FFF);
  if (d > 0x1000) d -= 0x8000;
  if (d < -0x1000) d += 0x8000;
  return d;
}

int wrap_delta_angle(std::int16_t now_raw, std::int16_t last_raw) {
  int d = now_raw - last_raw;
  if (d > 2048) d -= 4096;
  if (d < -2048) d += 4096;
  return d;
}

}  // namespace gd::arcos
