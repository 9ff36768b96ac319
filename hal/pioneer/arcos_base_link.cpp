// Host side of the Pioneer link: handshake state machine, commands on change and every 500 ms, SIP odometry unwrap.
#include "arcos_base_link.hpp"

#include <algorithm>
#include <cmath>

namespace gd::hal {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

ArcosBaseLink::ArcosBaseLink(SerialPort& port, ArcosLinkConfig cfg) : port_(port), cfg_(cfg) {}

Status ArcosBaseLink::send(const arcos::Packet& p) {
  const Status s = port_.write(p.view());
  if (s != Status::ok) ++counters_.write_faults;
  return s;
}

void ArcosBaseLink::start_handshake(std::int64_t now_us) {
  rx_.reset();
  state_.connected = false;
  static constexpr std::uint8_t kModemInit[] = {'W', 'M', 'S', '2', '\r'};  // ARIA's init string; the robot ignores it
  (void)port_.write(kModemInit);
  phase_ = Phase::sync0;
  phase_start_us_ = now_us;
  attempts_ = 1;
  send(arcos::command(arcos::SYNC0));
}

Status ArcosBaseLink::poll(std::int64_t now_us) {
  // A write that failed during this poll is a link fault the caller hears of (and it is counted).
  const std::uint32_t write_faults = counters_.write_faults;
  const Status s = poll_once(now_us);
  if (s == Status::ok && counters_.write_faults != write_faults) return Status::fault;
  return s;
}

Status ArcosBaseLink::poll_once(std::int64_t now_us) {
  if (shut_down_) return Status::closed;
  if (!port_.is_open()) {
    if (port_.open() != Status::ok) return Status::fault;
    phase_ = Phase::closed;
  }
  if (phase_ == Phase::closed) start_handshake(now_us);
  if (phase_ == Phase::backoff && now_us - phase_start_us_ >= cfg_.retry_ms * 1000LL) start_handshake(now_us);

  std::array<std::uint8_t, 512> buf{};
  for (int guard = 0; guard < 64; ++guard) {
    std::size_t n = 0;
    const Status s = port_.read(buf, n);
    if (s == Status::fault) {
      port_.close();
      cmd_v_mm_s_ = cmd_w_deg_s_ = 0;
      if (state_.connected) ++counters_.link_losses;
      state_.connected = false;
      phase_ = Phase::closed;
      return Status::fault;
    }
    if (n == 0) break;
    if (rx_.in_packet() && now_us - last_byte_us_ > 100000) rx_.reset();  // stale partial packet
    last_byte_us_ = now_us;
    arcos::Packet p;
    for (std::size_t i = 0; i < n; ++i)
      if (rx_.push(buf[i], p)) on_packet(p, now_us);
  }
  counters_.bad_packets = rx_.bad_checksums();
  counters_.junk_bytes = rx_.junk_bytes();

  switch (phase_) {
    case Phase::sync0:
    case Phase::sync1:
    case Phase::sync2:
      if (now_us - phase_start_us_ > cfg_.sync_reply_timeout_ms * 1000LL) {
        if (++attempts_ > cfg_.max_sync_attempts) {
          ++counters_.handshake_failures;
          phase_ = Phase::backoff;
          phase_start_us_ = now_us;
          return Status::timeout;
        }
        // ARIA: after missing replies send CLOSE, then restart at SYNC0.
        send(arcos::command(arcos::CLOSE));
        phase_ = Phase::sync0;
        phase_start_us_ = now_us;
        send(arcos::command(arcos::SYNC0));
      }
      return Status::ok;
    case Phase::running: {
      if (now_us - state_.last_sip_us > cfg_.link_timeout_ms * 1000LL) {
        ++counters_.link_losses;
        cmd_v_mm_s_ = cmd_w_deg_s_ = 0;  // a returning line must not drive on the old command
        state_.connected = false;
        phase_ = Phase::backoff;
        phase_start_us_ = now_us;
        return Status::timeout;
      }
      if (config_requested_) {
        send(arcos::command_int(arcos::CONFIG, 1));
        config_requested_ = false;
      }
      if (estop_requested_) {
        send(arcos::command(arcos::ESTOP));
        estop_requested_ = false;
        stop_requested_ = false;
        sent_v_ = sent_w_ = 0;
        last_send_us_ = now_us;
      } else if (stop_requested_) {
        send(arcos::command(arcos::STOP));
        stop_requested_ = false;
        sent_v_ = sent_w_ = 0;
        last_send_us_ = now_us;
      }
      const bool due = now_us - last_send_us_ >= cfg_.keepalive_ms * 1000LL;
      if (cmd_v_mm_s_ != sent_v_ || due) { send(arcos::command_int(arcos::VEL, cmd_v_mm_s_)); sent_v_ = cmd_v_mm_s_; last_send_us_ = now_us; }
      if (cmd_w_deg_s_ != sent_w_ || due) { send(arcos::command_int(arcos::RVEL, cmd_w_deg_s_)); sent_w_ = cmd_w_deg_s_; last_send_us_ = now_us; }
      return Status::ok;
    }
    default:
      return Status::ok;
  }
}

void ArcosBaseLink::on_packet(const arcos::Packet& p, std::int64_t now_us) {
  const std::uint8_t t = p.type();
  switch (phase_) {
    case Phase::sync0:
      if (t == arcos::SYNC0) { phase_ = Phase::sync1; phase_start_us_ = now_us; send(arcos::command(arcos::SYNC1)); }
      else if (t == arcos::kSipStopped || t == arcos::kSipMoving) send(arcos::command(arcos::CLOSE));  // stale session
      return;
    case Phase::sync1:
      if (t == arcos::SYNC1) { phase_ = Phase::sync2; phase_start_us_ = now_us; send(arcos::command(arcos::SYNC2)); }
      else { phase_ = Phase::sync0; phase_start_us_ = now_us; send(arcos::command(arcos::SYNC0)); }
      return;
    case Phase::sync2:
      if (t != arcos::SYNC2) { phase_ = Phase::sync0; phase_start_us_ = now_us; send(arcos::command(arcos::SYNC0)); return; }
      (void)arcos::decode_identity(p, identity_);  // names are for the log; a robot without them still drives
      send(arcos::command_int(arcos::OPEN, 1));
      send(arcos::command_int(arcos::ENABLE, 1));
      send(arcos::command_int(arcos::SONAR, 1));  // on at OPEN on a P3 already; a robot left with it off is not
      send(arcos::command_int(arcos::SETV, static_cast<int>(cfg_.max_vel_m_s * 1000)));
      send(arcos::command_int(arcos::SETRV, static_cast<int>(cfg_.max_rotvel_rad_s * 180 / kPi)));
      phase_ = Phase::running;
      state_.last_sip_us = now_us;  // the first SIP is due within one SIP period
      have_last_ = false;
      if (had_session_) ++counters_.reconnects;
      sent_v_ = sent_w_ = 1 << 20;
      last_send_us_ = now_us;
      return;
    case Phase::running:
      if (t == arcos::kConfigPac) {
        if (!arcos::decode_config(p, config_)) ++counters_.bad_sips;  // malformed robot packets are counted together
        return;
      }
      if (t == arcos::kSipStopped || t == arcos::kSipMoving) {
        arcos::Sip s;
        if (!arcos::decode_sip(p, s)) { ++counters_.bad_sips; return; }
        if (have_last_ || (had_session_ && !robot_reset_odometry(s))) {
          // Within a session, or a reconnect to a robot that kept its counters: the motion since the last
          // SIP (also what it coasted while the line was silent) unwraps from it, turned into our frame.
          const double dx = arcos::wrap_delta_15bit(s.x_raw, last_sip_.x_raw) * 1e-3;
          const double dy = arcos::wrap_delta_15bit(s.y_raw, last_sip_.y_raw) * 1e-3;
          const double c = std::cos(frame_heading_rad_), sn = std::sin(frame_heading_rad_);
          state_.odometry.x_m += c * dx - sn * dy;
          state_.odometry.y_m += sn * dx + c * dy;
        } else if (had_session_) {
          // The robot reset its odometry at OPEN (AMRISim does; the protocol document, 3.11): its new
          // origin is where we last knew it to be. What it moved while the line was silent is lost.
          frame_heading_rad_ = state_.odometry.heading_rad;
          ++counters_.odometry_resets;
        } else {
          // First SIP of the first session: start from the robot's own counters, read as signed 15-bit
          // values (+-16.4 m), so that our frame is the robot's odometry frame; deltas unwrap after it.
          auto signed15 = [](std::uint16_t raw) { const int v = raw & 0x7FFF; return (v >= 0x4000 ? v - 0x8000 : v) * 1e-3; };
          state_.odometry.x_m = signed15(s.x_raw);
          state_.odometry.y_m = signed15(s.y_raw);
        }
        state_.odometry.heading_rad = std::remainder(s.th_raw * arcos::kAngleConvRad + frame_heading_rad_, 2 * kPi);
        had_session_ = true;
        last_sip_ = s;
        have_last_ = true;
        state_.left_vel_m_s = s.left_vel_mm_s * 1e-3;
        state_.right_vel_m_s = s.right_vel_mm_s * 1e-3;
        state_.rotvel_rad_s = s.optional_fields >= 3 ? s.rotvel_ddeg_s * 0.1 * kPi / 180
                                                     : (s.right_vel_mm_s - s.left_vel_mm_s) * 0.5 * arcos::kDiffConv;
        state_.battery_v = (s.optional_fields >= 1 ? s.battery_x10_dv : s.battery_dv) * 0.1;
        state_.motors_enabled = (s.flags & 1) != 0;
        state_.stalled = (s.stall_bumpers & 0x0101) != 0;
        for (int i = 0; i < s.sonar_count; ++i) {
          const arcos::SonarReading& r = s.sonar[static_cast<std::size_t>(i)];
          if (r.number < hal::kMaxSonars) state_.sonar[r.number] = {r.range_mm * 1e-3, now_us};  // RangeConvFactor 1.0
        }
        state_.connected = true;
        state_.last_sip_us = now_us;
        ++state_.sips;
      }
      return;
    default:
      return;
  }
}

bool ArcosBaseLink::robot_reset_odometry(const arcos::Sip& s) const {
  // A robot that resets at OPEN reports its origin at the first SIP (it was at rest: the command was
  // zeroed at the loss). One that kept its counters reports about where it was; only a robot that was
  // near its origin already is ambiguous, and there both readings agree within the margins.
  auto signed15 = [](std::uint16_t raw) { const int v = raw & 0x7FFF; return (v >= 0x4000 ? v - 0x8000 : v) * 1e-3; };
  const bool at_origin = std::abs(signed15(s.x_raw)) < 0.05 && std::abs(signed15(s.y_raw)) < 0.05 && std::abs(s.th_raw * arcos::kAngleConvRad) < 0.035;
  const bool was_away = std::abs(signed15(last_sip_.x_raw)) > 0.2 || std::abs(signed15(last_sip_.y_raw)) > 0.2 ||
                        std::abs(last_sip_.th_raw * arcos::kAngleConvRad) > 0.09;
  return at_origin && was_away;
}

void ArcosBaseLink::set_velocity(double v_m_s, double w_rad_s) {
  cmd_v_mm_s_ = static_cast<int>(std::lround(std::clamp(v_m_s, -cfg_.max_vel_m_s, cfg_.max_vel_m_s) * 1000));
  cmd_w_deg_s_ = static_cast<int>(std::lround(std::clamp(w_rad_s, -cfg_.max_rotvel_rad_s, cfg_.max_rotvel_rad_s) * 180 / kPi));
}

void ArcosBaseLink::stop() {
  cmd_v_mm_s_ = cmd_w_deg_s_ = 0;
  stop_requested_ = true;
}

void ArcosBaseLink::emergency_stop() {
  cmd_v_mm_s_ = cmd_w_deg_s_ = 0;
  estop_requested_ = true;
}

void ArcosBaseLink::disconnect() {
  if (port_.is_open() && phase_ == Phase::running) {
    send(arcos::command(arcos::STOP));
    send(arcos::command_int(arcos::ENABLE, 0));
    send(arcos::command_int(arcos::CLOSE, 1));
  }
  phase_ = Phase::closed;
  state_.connected = false;
  shut_down_ = true;
}

}  // namespace gd::hal
