// The robot side of a Pioneer 3 (ARCOS): handshake, commands, SIPs, watchdog, drive physics and drifting odometry.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "hal/pioneer/arcos_packet.hpp"
#include "scene.hpp"

namespace gd::sim {

class World;

struct BaseParams {
  double wheel_diameter_m = 0.165;  // thesis 2.2.1
  double wheelbase_m = 0.33;        // nominal track width used by the robot's own odometry
  double max_vel_m_s = 1.6;
  double max_rotvel_deg_s = 300.0;
  double accel_m_s2 = 0.3, decel_m_s2 = 0.3;         // ARCOS defaults, changed by SETA
  double rot_accel_deg_s2 = 100, rot_decel_deg_s2 = 100;
  double half_length_m = 0.22, half_width_m = 0.19;  // body 44 x 38 cm
  double clearance_m = 0.03;                          // objects lower than this pass under the body
  int sip_period_ms = 100;
  int watchdog_ms = 2000;
  bool reset_odometry_on_open = false;  // AMRISim's way (protocol document 3.11); ARCOS keeps its counters
  double physics_step_s = 0.005;
  std::string name = "GuideDogSim", robot_class = "Pioneer", subclass = "p3dx-sh";
};

enum class LinkState : std::uint8_t { idle, sync1, sync2, ready, open };

// The last command the robot accepted, as decoded (for tests of the protocol).
struct CommandRecord {
  std::uint8_t type = 0xFF;
  bool has_arg = false;
  int arg = 0;
};

// Controller set-points, in SI units (for tests).
struct DriveSetpoints {
  double target_v_m_s = 0, target_w_rad_s = 0, heading_target_rad = 0;
  bool heading_mode = false;
  double max_v_m_s = 0, max_w_rad_s = 0, accel_m_s2 = 0, decel_m_s2 = 0, rot_accel_rad_s2 = 0, rot_decel_rad_s2 = 0;
};

class PioneerSim {
 public:
  PioneerSim(const World* world, BaseParams params, Odometry odo_errors, std::uint64_t seed, Pose2 start_true);

  // Bytes from the host (any chunking, junk allowed).
  void receive(std::span<const std::uint8_t> bytes, std::int64_t now_us);
  // Advances the physics and the SIP clock to now_us.
  void step_to(std::int64_t now_us);
  // Moves pending output bytes (replies, SIPs) into out; returns how many.
  std::size_t take_output(std::span<std::uint8_t> out);
  std::size_t pending_output() const { return out_len_; }

  // Ground truth and observable state.
  const Pose2& true_pose() const { return true_pose_; }
  Pose2 odometry_pose() const { return {odo_x_m_, odo_y_m_, odo_th_rad_}; }
  double velocity_m_s() const { return v_m_s_; }
  double rotvel_rad_s() const { return w_rad_s_; }
  bool motors_enabled() const { return motors_enabled_; }
  bool watchdog_tripped() const { return watchdog_tripped_; }
  bool stalled() const { return stalled_; }
  LinkState link_state() const { return state_; }
  std::uint32_t collisions() const { return collisions_; }
  int last_collision_object() const { return last_collision_object_; }
  double distance_travelled_m() const { return travelled_m_; }
  std::uint32_t bad_packets() const { return rx_.bad_checksums(); }
  std::uint32_t commands_handled() const { return commands_; }
  std::uint32_t sips_sent() const { return sips_; }
  std::uint32_t configs_sent() const { return configs_; }
  const CommandRecord& last_command() const { return last_cmd_; }
  DriveSetpoints setpoints() const {
    return {target_v_, target_w_, target_heading_, heading_mode_, max_v_, max_w_, accel_, decel_, rot_accel_, rot_decel_};
  }
  void set_battery_dv(int dv) { battery_dv_ = dv; }
  bool sonar_on() const { return sonar_on_; }
  void set_true_pose(const Pose2& p) { true_pose_ = p; }

  // Direct drive for tests of the physics (bypasses the serial protocol, same controller).
  void command_velocity(double v_m_s, double w_rad_s);

 private:
  void handle(const arcos::Packet& p, std::int64_t now_us);
  void send(const arcos::Packet& p);
  void send_sip(std::int64_t now_us);
  void send_config();
  void physics(double dt);

  const World* world_;
  bool sonar_on_ = true;  // ARCOS default at OPEN
  BaseParams params_;
  Odometry err_;
  std::uint64_t rng_;
  arcos::Receiver rx_;
  LinkState state_ = LinkState::idle;
  std::array<std::uint8_t, 8192> out_{};
  std::size_t out_len_ = 0;
  std::uint32_t out_dropped_ = 0;

  std::int64_t now_us_ = 0, last_contact_us_ = -10000000, last_cmd_us_ = 0, next_sip_us_ = 0, last_byte_us_ = 0;
  bool motors_enabled_ = false, watchdog_tripped_ = false, stalled_ = false, estop_ = false;
  bool heading_mode_ = false;
  double target_v_ = 0, target_w_ = 0, target_heading_ = 0;  // m/s, rad/s, rad (odometry frame)
  double max_v_, max_w_, accel_, decel_, rot_accel_, rot_decel_;
  double v_m_s_ = 0, w_rad_s_ = 0;                           // commanded (encoder) velocities
  Pose2 true_pose_;
  double odo_x_m_ = 0, odo_y_m_ = 0, odo_th_rad_ = 0;
  double left_diam_m_, right_diam_m_, true_base_m_;
  double travelled_m_ = 0;
  std::uint32_t collisions_ = 0, commands_ = 0, sips_ = 0, configs_ = 0;
  CommandRecord last_cmd_;
  int last_collision_object_ = -1;
  int battery_dv_ = 130;
};

}  // namespace gd::sim
