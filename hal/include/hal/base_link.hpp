// The mobile base as the firmware sees it: velocity commands out, odometry and status in.
#pragma once
#include <array>
#include <cstdint>

#include "hal/status.hpp"

namespace gd::hal {

struct OdometryPose {
  double x_m = 0, y_m = 0, heading_rad = 0;  // robot odometry frame (reset at connect)
};

// One sonar transducer's last reading, by the number the robot gives it (its place on the body is the
// robot's: hal/pioneer/sonar_ring.hpp for the P3-DX).
struct SonarRange {
  double range_m = 0;
  std::int64_t at_us = -1;  // when it arrived; -1: never (a robot with its sonar off sends none)
};
inline constexpr int kMaxSonars = 16;

struct BaseState {
  bool connected = false;        // handshake done and SIPs arriving
  bool motors_enabled = false;
  bool stalled = false;          // a wheel stalled (collision)
  OdometryPose odometry;         // unwrapped from the 15-bit counters
  double left_vel_m_s = 0, right_vel_m_s = 0;
  double rotvel_rad_s = 0;
  double battery_v = 0;
  std::array<SonarRange, kMaxSonars> sonar{};
  std::uint32_t sips = 0;
  std::int64_t last_sip_us = 0;
};

struct BaseLinkCounters {
  std::uint32_t bad_packets = 0;    // dropped for checksum or framing
  std::uint32_t junk_bytes = 0;
  std::uint32_t bad_sips = 0;       // truncated or malformed SIP
  std::uint32_t handshake_failures = 0;
  std::uint32_t link_losses = 0;
  std::uint32_t write_faults = 0;
  std::uint32_t reconnects = 0;        // sessions opened after the first
  std::uint32_t odometry_resets = 0;   // reconnects where the robot had reset its odometry (AMRISim does)
};

class BaseLink {
 public:
  virtual ~BaseLink() = default;
  // Non-blocking: reads what arrived, advances the handshake, sends due commands and keep-alives.
  virtual Status poll(std::int64_t now_us) = 0;
  virtual void set_velocity(double v_m_s, double w_rad_s) = 0;
  virtual void stop() = 0;         // decelerate to rest
  virtual void emergency_stop() = 0;
  virtual void disconnect() = 0;   // ENABLE 0, CLOSE
  virtual const BaseState& state() const = 0;
  virtual const BaseLinkCounters& counters() const = 0;
};

}  // namespace gd::hal
