// Commissioning of the Pioneer: handshake, identity, battery and CONFIG, and an optional slow drive
// (1 m forward, 90 deg left, 1 m back) measured by the robot's own odometry. Pure over a SerialPort and a
// Clock, so that the test drives it against the simulated base on a stepped clock.
#pragma once
#include <cstdio>
#include <string>

#include "hal/clock.hpp"
#include "hal/pioneer/arcos_base_link.hpp"
#include "hal/serial_port.hpp"

namespace gd::firmware {

struct BaseCheckOptions {
  bool drive = false;
  double speed_m_s = 0.2;      // slow: a commissioning drive on a bench or a floor
  double turn_deg_s = 30.0;
  double leg_m = 1.0;
  double turn_deg = 90.0;
  double tolerance = 0.02;     // each leg within 2 % of what was asked
  int connect_timeout_ms = 10000;
  int leg_timeout_ms = 30000;
};

struct LegResult {
  double asked = 0;     // m or deg
  double measured = 0;  // by odometry, after the robot came to rest
  bool ok = false;
};

struct BaseCheckResult {
  bool connected = false;
  bool config_received = false;
  arcos::RobotIdentity identity;
  arcos::RobotConfig config;
  double battery_v = 0;
  bool drove = false;
  LegResult forward, turn, back;
  hal::OdometryPose end_pose;
  std::string failure;  // empty when every check passed
  bool ok() const { return failure.empty(); }
};

// Runs the check and prints what it finds to `out`. The base is stopped and the link closed on every path.
BaseCheckResult run_base_check(hal::SerialPort& port, hal::Clock& clock, const BaseCheckOptions& o, std::FILE* out);

}  // namespace gd::firmware
