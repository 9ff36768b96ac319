// Pioneer 3 robot side: ARCOS handshake and commands, 100 ms SIPs, 2 s watchdog, UMBmark odometry errors.
#include "pioneer_sim.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hal/pioneer/sip.hpp"
#include "hal/pioneer/sonar_ring.hpp"
#include "noise.hpp"
#include "world.hpp"

namespace gd::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
double wrap_pi(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}
double approach(double cur, double target, double up, double down, double dt) {
  // Accelerate with `up` when speeding up, decelerate with `down` when slowing down.
  const double rate = (std::abs(target) > std::abs(cur) && target * cur >= 0) ? up : down;
  const double step = rate * dt;
  if (target > cur) return std::min(target, cur + step);
  return std::max(target, cur - step);
}
}  // namespace

PioneerSim::PioneerSim(const World* world, BaseParams params, Odometry err, std::uint64_t seed, Pose2 start)
    : world_(world), params_(std::move(params)), err_(err), rng_(hash_seed(seed)), true_pose_(start) {
  max_v_ = params_.max_vel_m_s;
  max_w_ = params_.max_rotvel_deg_s * kDeg;
  accel_ = params_.accel_m_s2;
  decel_ = params_.decel_m_s2;
  rot_accel_ = params_.rot_accel_deg_s2 * kDeg;
  rot_decel_ = params_.rot_decel_deg_s2 * kDeg;
  // UMBmark: E_d = D_R / D_L with the mean diameter nominal; E_b = b_true / b_nominal.
  const double ed = err_.wheel_diameter_ratio;
  left_diam_m_ = params_.wheel_diameter_m * err_.mean_diameter_ratio * 2.0 / (ed + 1.0);
  right_diam_m_ = params_.wheel_diameter_m * err_.mean_diameter_ratio * 2.0 * ed / (ed + 1.0);
  true_base_m_ = params_.wheelbase_m * err_.wheelbase_ratio;
}

void PioneerSim::send(const arcos::Packet& p) {
  if (out_len_ + p.size > out_.size()) {  // host not reading: drop, as a UART would overrun
    ++out_dropped_;
    return;
  }
  std::copy(p.bytes.begin(), p.bytes.begin() + static_cast<std::ptrdiff_t>(p.size), out_.begin() + static_cast<std::ptrdiff_t>(out_len_));
  out_len_ += p.size;
}

std::size_t PioneerSim::take_output(std::span<std::uint8_t> out) {
  const std::size_t n = std::min(out.size(), out_len_);
  std::copy(out_.begin(), out_.begin() + static_cast<std::ptrdiff_t>(n), out.begin());
  std::copy(out_.begin() + static_cast<std::ptrdiff_t>(n), out_.begin() + static_cast<std::ptrdiff_t>(out_len_), out_.begin());
  out_len_ -= n;
  return n;
}

void PioneerSim::receive(std::span<const std::uint8_t> bytes, std::int64_t now_us) {
  // ARIA drops a partial packet after a 100 ms gap between bytes; so does the robot here.
  if (rx_.in_packet() && now_us - last_byte_us_ > 100000) rx_.reset();
  arcos::Packet p;
  for (std::uint8_t b : bytes) {
    if (rx_.push(b, p)) handle(p, now_us);
  }
  if (!bytes.empty()) last_byte_us_ = now_us;
}

void PioneerSim::handle(const arcos::Packet& p, std::int64_t now_us) {
  const std::uint8_t t = p.type();
  // Handshake: SYNC0/1/2 share their numbers with PULSE/OPEN/CLOSE; the state tells them apart.
  switch (state_) {
    case LinkState::idle:
      if (t == arcos::SYNC0) { send(arcos::command(arcos::SYNC0)); state_ = LinkState::sync1; }
      return;
    case LinkState::sync1:
      if (t == arcos::SYNC1) { send(arcos::command(arcos::SYNC1)); state_ = LinkState::sync2; }
      else if (t == arcos::SYNC0) { send(arcos::command(arcos::SYNC0)); }
      else state_ = LinkState::idle;  // real ARCOS restarts at SYNC0
      return;
    case LinkState::sync2:
      if (t == arcos::SYNC2) {
        arcos::Writer w(arcos::SYNC2);
        w.cstr(params_.name);
        w.cstr(params_.robot_class);
        w.cstr(params_.subclass);
        send(w.finish());
        state_ = LinkState::ready;
      } else if (t == arcos::SYNC0) {
        send(arcos::command(arcos::SYNC0));
        state_ = LinkState::sync1;
      } else {
        state_ = LinkState::idle;
      }
      return;
    case LinkState::ready:
      if (t == arcos::OPEN) {
        state_ = LinkState::open;
        if (params_.reset_odometry_on_open) odo_x_m_ = odo_y_m_ = odo_th_rad_ = 0;
        last_cmd_us_ = now_us;
        next_sip_us_ = now_us + params_.sip_period_ms * 1000;
        watchdog_tripped_ = false;
      } else if (t == arcos::SYNC0) {
        send(arcos::command(arcos::SYNC0));
        state_ = LinkState::sync1;
      } else if (t == arcos::CLOSE) {
        state_ = LinkState::idle;
      }
      return;
    case LinkState::open:
      break;
  }
  ++commands_;
  last_cmd_us_ = now_us;
  watchdog_tripped_ = false;  // ARCOS resumes as soon as communication is restored
  int arg = 0;
  const bool has_arg = arcos::decode_int_arg(p, arg);
  last_cmd_ = {t, has_arg, arg};
  switch (t) {
    case arcos::PULSE: break;
    case arcos::CLOSE:
      motors_enabled_ = false;
      target_v_ = target_w_ = 0;
      v_m_s_ = w_rad_s_ = 0;
      state_ = LinkState::idle;
      break;
    case arcos::ENABLE:
      motors_enabled_ = has_arg && arg != 0;
      if (motors_enabled_) estop_ = false;
      break;
    case arcos::SETA:
      if (has_arg && arg > 0) accel_ = arg / 1000.0;
      if (has_arg && arg < 0) decel_ = -arg / 1000.0;
      break;
    case arcos::SETV:
      if (has_arg) max_v_ = std::clamp(arg / 1000.0, 0.0, params_.max_vel_m_s);
      break;
    case arcos::SETRA:
      if (has_arg && arg > 0) rot_accel_ = arg * kDeg;
      if (has_arg && arg < 0) rot_decel_ = -arg * kDeg;
      break;
    case arcos::SETRV:
      if (has_arg) max_w_ = std::clamp(arg * kDeg, 0.0, params_.max_rotvel_deg_s * kDeg);
      break;
    case arcos::SETO:
      odo_x_m_ = odo_y_m_ = odo_th_rad_ = 0;
      break;
    case arcos::VEL:
      if (has_arg) { target_v_ = arg / 1000.0; estop_ = false; }
      break;
    case arcos::RVEL:
    case arcos::ROTATE:
      if (has_arg) { target_w_ = arg * kDeg; heading_mode_ = false; estop_ = false; }
      break;
    case arcos::VEL2:
      if (has_arg) {
        const auto raw = static_cast<std::uint16_t>(static_cast<std::int16_t>(arg));
        const int left = static_cast<std::int8_t>(raw >> 8) * arcos::kVel2Divisor_mm_s;
        const int right = static_cast<std::int8_t>(raw & 0xFF) * arcos::kVel2Divisor_mm_s;
        target_v_ = (left + right) / 2000.0;
        target_w_ = (right - left) / 1000.0 / params_.wheelbase_m;
        heading_mode_ = false;
        estop_ = false;
      }
      break;
    case arcos::HEAD:
      if (has_arg) { target_heading_ = wrap_pi(arg * kDeg); heading_mode_ = true; estop_ = false; }
      break;
    case arcos::DHEAD:
      if (has_arg) { target_heading_ = wrap_pi(odo_th_rad_ + arg * kDeg); heading_mode_ = true; estop_ = false; }
      break;
    case arcos::STOP:
      target_v_ = target_w_ = 0;
      heading_mode_ = false;
      break;
    case arcos::ESTOP:
      target_v_ = target_w_ = 0;
      v_m_s_ = w_rad_s_ = 0;  // maximum deceleration
      heading_mode_ = false;
      estop_ = true;
      break;
    case arcos::CONFIG:
      send_config();
      ++configs_;
      break;
    case arcos::SONAR:
      // The protocol document (3.x): SONAR 0 sets the SIP's sonar count to 0 and clears flag bits 1-4.
      if (has_arg) sonar_on_ = arg != 0;
      break;
    default:
      break;  // ENCODER, HOSTBAUD, BATTERYINFO, SAY...: accepted and ignored, like AMRISim
  }
}

void PioneerSim::send_config() {
  arcos::Writer w(arcos::kConfigPac);
  w.cstr(params_.robot_class);
  w.cstr(params_.subclass);
  w.cstr("SIM");
  w.u8(0);
  w.u16(static_cast<std::uint16_t>(params_.max_rotvel_deg_s));
  w.u16(static_cast<std::uint16_t>(params_.max_vel_m_s * 1000));
  w.u16(static_cast<std::uint16_t>(params_.rot_accel_deg_s2));
  w.u16(static_cast<std::uint16_t>(params_.accel_m_s2 * 1000));
  w.u16(400);  // PwmMax
  w.cstr(params_.name);
  w.u8(static_cast<std::uint8_t>(params_.sip_period_ms));
  w.u8(0);
  w.u8(0);
  w.u16(0);
  w.u16(1);
  w.u8(1);
  w.u16(110);  // LowBattery, decivolts
  w.u16(0);
  w.u16(static_cast<std::uint16_t>(params_.watchdog_ms));
  w.u8(0);
  w.u16(0); w.u16(0); w.u16(0); w.u16(0);
  w.u16(static_cast<std::uint16_t>(max_w_ / kDeg));
  w.u16(static_cast<std::uint16_t>(max_v_ * 1000));
  w.u16(static_cast<std::uint16_t>(rot_accel_ / kDeg));
  w.u16(static_cast<std::uint16_t>(rot_decel_ / kDeg));
  for (int i = 0; i < 3; ++i) w.u16(0);
  w.u16(static_cast<std::uint16_t>(accel_ * 1000));
  w.u16(static_cast<std::uint16_t>(decel_ * 1000));
  for (int i = 0; i < 3; ++i) w.u16(0);
  w.cstr("S.0");
  send(w.finish());
}

void PioneerSim::command_velocity(double v, double w) {
  motors_enabled_ = true;
  heading_mode_ = false;
  target_v_ = v;
  target_w_ = w;
  last_cmd_us_ = now_us_;
}

void PioneerSim::step_to(std::int64_t now_us) {
  while (now_us_ < now_us) {
    const std::int64_t step_us = std::min<std::int64_t>(now_us - now_us_, static_cast<std::int64_t>(params_.physics_step_s * 1e6));
    now_us_ += step_us;
    if (state_ == LinkState::open && now_us_ - last_cmd_us_ > params_.watchdog_ms * 1000LL) watchdog_tripped_ = true;
    physics(static_cast<double>(step_us) * 1e-6);
    if (state_ == LinkState::open && now_us_ >= next_sip_us_) {
      send_sip(now_us_);
      next_sip_us_ += params_.sip_period_ms * 1000LL;
    }
  }
}

void PioneerSim::physics(double dt) {
  double tv = target_v_, tw = target_w_;
  if (heading_mode_) {
    const double err = wrap_pi(target_heading_ - odo_th_rad_);
    tw = std::clamp(3.0 * err, -max_w_, max_w_);
    if (std::abs(err) < 0.2 * kDeg) tw = 0;
  }
  if (!motors_enabled_ || watchdog_tripped_ || estop_) tv = tw = 0;
  tv = std::clamp(tv, -max_v_, max_v_);
  tw = std::clamp(tw, -max_w_, max_w_);
  v_m_s_ = approach(v_m_s_, tv, accel_, decel_, dt);
  w_rad_s_ = approach(w_rad_s_, tw, rot_accel_, rot_decel_, dt);
  if (v_m_s_ == 0 && w_rad_s_ == 0) { stalled_ = false; return; }

  // The motor controller tracks encoder speeds computed with the nominal geometry.
  const double d_left_enc = (v_m_s_ - w_rad_s_ * params_.wheelbase_m / 2) * dt;
  const double d_right_enc = (v_m_s_ + w_rad_s_ * params_.wheelbase_m / 2) * dt;
  // The ground sees the true wheel diameters, wheelbase and random slip (variance grows with distance).
  double d_left = d_left_enc * left_diam_m_ / params_.wheel_diameter_m;
  double d_right = d_right_enc * right_diam_m_ / params_.wheel_diameter_m;
  if (err_.slip_sigma_per_sqrt_m > 0) {
    auto gauss = [&]() {
      const double u1 = (static_cast<double>(splitmix64(rng_) >> 11) + 1.0) / 9007199254740993.0;
      const double u2 = static_cast<double>(splitmix64(rng_) >> 11) / 9007199254740992.0;
      return std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
    };
    d_left += gauss() * err_.slip_sigma_per_sqrt_m * std::sqrt(std::abs(d_left));
    d_right += gauss() * err_.slip_sigma_per_sqrt_m * std::sqrt(std::abs(d_right));
  }
  const double dth = (d_right - d_left) / true_base_m_, ds = 0.5 * (d_left + d_right);
  Pose2 next = true_pose_;
  next.x_m += ds * std::cos(true_pose_.heading_rad + 0.5 * dth);
  next.y_m += ds * std::sin(true_pose_.heading_rad + 0.5 * dth);
  next.heading_rad = wrap_pi(true_pose_.heading_rad + dth);
  int obj = -1;
  if (world_ && world_->footprint_collides(next, params_.half_length_m, params_.half_width_m, params_.clearance_m, obj)) {
    // One collision per contact: pushing on against the same obstacle is not counted again until the
    // body has been free of contact for a second.
    if (!stalled_ && now_us_ - last_contact_us_ > 1000000) {
      ++collisions_;
      last_collision_object_ = obj;
    }
    last_contact_us_ = now_us_;
    stalled_ = true;  // the wheels stall against the obstacle: no motion, no encoder counts
    v_m_s_ = w_rad_s_ = 0;
    return;
  }
  stalled_ = false;
  true_pose_ = next;
  travelled_m_ += std::abs(ds);
  const double dth_o = (d_right_enc - d_left_enc) / params_.wheelbase_m, ds_o = 0.5 * (d_left_enc + d_right_enc);
  odo_x_m_ += ds_o * std::cos(odo_th_rad_ + 0.5 * dth_o);
  odo_y_m_ += ds_o * std::sin(odo_th_rad_ + 0.5 * dth_o);
  odo_th_rad_ = wrap_pi(odo_th_rad_ + dth_o);
}

void PioneerSim::send_sip(std::int64_t now_us) {
  arcos::Sip s;
  s.moving = (v_m_s_ != 0 || w_rad_s_ != 0);
  // Positions are int16 accumulators on the robot; the host keeps only 15 bits.
  s.x_raw = static_cast<std::uint16_t>(static_cast<std::int32_t>(std::lround(odo_x_m_ * 1000)) & 0xFFFF);
  s.y_raw = static_cast<std::uint16_t>(static_cast<std::int32_t>(std::lround(odo_y_m_ * 1000)) & 0xFFFF);
  s.th_raw = static_cast<std::int16_t>(std::lround(odo_th_rad_ / arcos::kAngleConvRad));
  s.left_vel_mm_s = static_cast<std::int16_t>(std::lround((v_m_s_ - w_rad_s_ * params_.wheelbase_m / 2) * 1000));
  s.right_vel_mm_s = static_cast<std::int16_t>(std::lround((v_m_s_ + w_rad_s_ * params_.wheelbase_m / 2) * 1000));
  s.battery_dv = static_cast<std::uint8_t>(battery_dv_);
  s.stall_bumpers = stalled_ ? 0x0101 : 0;
  s.flags = static_cast<std::uint16_t>((motors_enabled_ ? 1 : 0) | (sonar_on_ ? 0x1E : 0));
  // All 16 transducers every SIP, ranged in the world from the true pose (a real ring fires in turn and
  // reports a few per SIP; AMRISim without a map reports 5000 mm, as here without a world).
  s.sonar_count = sonar_on_ ? static_cast<std::uint8_t>(arcos::kP3dxSonars.size()) : 0;
  const double c = std::cos(true_pose_.heading_rad), sn = std::sin(true_pose_.heading_rad);
  for (std::size_t i = 0; i < s.sonar_count; ++i) {
    const arcos::SonarMount& m = arcos::kP3dxSonars[i];
    double range_m = arcos::kSonarMaxRangeM;
    if (world_)
      range_m = world_->sonar_range_m(true_pose_.x_m + c * m.x_m - sn * m.y_m, true_pose_.y_m + sn * m.x_m + c * m.y_m, arcos::kSonarHeightM,
                                      true_pose_.heading_rad + m.heading_deg * kDeg, arcos::kSonarHalfBeamDeg * kDeg, arcos::kSonarMaxRangeM);
    s.sonar[i] = {static_cast<std::uint8_t>(i), static_cast<std::uint16_t>(std::lround(range_m * 1000))};
  }
  s.digin = 0xFF;
  s.digout = 0xFF;
  s.optional_fields = 9;
  s.battery_x10_dv = static_cast<std::uint16_t>(battery_dv_);
  s.rotvel_ddeg_s = static_cast<std::int16_t>(std::lround(w_rad_s_ / kDeg * 10));
  s.temperature_c = -127;
  s.uc_time_us = static_cast<std::uint32_t>(now_us);
  send(arcos::encode_sip(s));
  ++sips_;
}

}  // namespace gd::sim
