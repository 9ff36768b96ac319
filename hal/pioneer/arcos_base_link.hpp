// Host side of the Pioneer link over any SerialPort: ARIA's handshake, VEL/RVEL with keep-alive, SIP decoding.
#pragma once
#include <array>

#include "arcos_packet.hpp"
#include "hal/base_link.hpp"
#include "hal/serial_port.hpp"
#include "robot_info.hpp"
#include "sip.hpp"

namespace gd::hal {

struct ArcosLinkConfig {
  int sync_reply_timeout_ms = 1000;  // per SYNC step (ARIA)
  int max_sync_attempts = 10;
  int keepalive_ms = 500;            // resend state at least this often (ARIA: 500 ms)
  int link_timeout_ms = 1000;        // no SIP for this long: link lost (ARIA waits 8 s; a guide dog must not)
  int retry_ms = 1000;               // pause before a new handshake after a loss
  double max_vel_m_s = 1.6;
  double max_rotvel_rad_s = 5.23;
};

class ArcosBaseLink final : public BaseLink {
 public:
  ArcosBaseLink(SerialPort& port, ArcosLinkConfig cfg = {});
  Status poll(std::int64_t now_us) override;
  void set_velocity(double v_m_s, double w_rad_s) override;
  void stop() override;
  void emergency_stop() override;
  void disconnect() override;
  void reconnect() { shut_down_ = false; phase_ = Phase::closed; }
  const BaseState& state() const override { return state_; }
  const BaseLinkCounters& counters() const override { return counters_; }
  // What the robot said of itself in the handshake (SYNC2), and its CONFIGpac once request_config() was
  // answered (commissioning: base-check). request_config() is ignored until the link runs.
  const arcos::RobotIdentity& identity() const { return identity_; }
  void request_config() { config_requested_ = true; }
  const arcos::RobotConfig& robot_config() const { return config_; }

 private:
  Status poll_once(std::int64_t now_us);
  enum class Phase : std::uint8_t { closed, sync0, sync1, sync2, running, backoff };
  Status send(const arcos::Packet& p);
  void on_packet(const arcos::Packet& p, std::int64_t now_us);
  void start_handshake(std::int64_t now_us);

  SerialPort& port_;
  ArcosLinkConfig cfg_;
  BaseState state_;
  BaseLinkCounters counters_;
  arcos::Receiver rx_;
  Phase phase_ = Phase::closed;
  int attempts_ = 0;
  std::int64_t phase_start_us_ = 0, last_send_us_ = 0, last_byte_us_ = 0;
  int cmd_v_mm_s_ = 0, cmd_w_deg_s_ = 0, sent_v_ = 1 << 20, sent_w_ = 1 << 20;
  bool stop_requested_ = false, estop_requested_ = false;
  bool shut_down_ = false;  // after disconnect(): poll() does nothing until reconnect()
  bool robot_reset_odometry(const arcos::Sip& first_of_session) const;
  bool have_last_ = false;        // a SIP of this session came before (deltas unwrap from it)
  bool had_session_ = false;      // a session was open before: the odometry goes on across a reconnect
  double frame_heading_rad_ = 0;  // our odometry frame's heading minus the robot's (non-zero after a reset)
  arcos::Sip last_sip_{};         // kept across sessions
  arcos::RobotIdentity identity_{};
  arcos::RobotConfig config_{};
  bool config_requested_ = false;
};

}  // namespace gd::hal
