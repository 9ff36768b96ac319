// base-check: each leg is driven closed-loop on odometry, slowing near the goal, then measured at rest.
#include "base_check.hpp"

#include <algorithm>
#include <cmath>

namespace gd::firmware {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::int64_t kTickUs = 20000;  // 50 Hz: the link polls faster than SIPs arrive (100 ms)

double wrap(double a) { return std::remainder(a, 2 * kPi); }

struct Runner {
  hal::ArcosBaseLink& link;
  hal::Clock& clock;
  std::int64_t next_us = 0;
  void tick() {
    next_us = std::max(next_us + kTickUs, clock.now_us());
    clock.sleep_until(next_us);
    (void)link.poll(clock.now_us());
  }
  // Polls until pred() or the time runs out.
  template <class Pred>
  bool wait(int timeout_ms, Pred pred) {
    const std::int64_t end = clock.now_us() + timeout_ms * 1000LL;
    while (clock.now_us() < end) {
      tick();
      if (pred()) return true;
    }
    return false;
  }
  bool at_rest() const {
    const auto& s = link.state();
    return std::abs(s.left_vel_m_s) < 0.005 && std::abs(s.right_vel_m_s) < 0.005 && std::abs(s.rotvel_rad_s) < 0.01;
  }
  bool settle() {
    link.stop();
    int still = 0;  // three SIPs at rest: the robot has stopped, the odometry is final
    std::uint32_t sips = link.state().sips;
    return wait(5000, [&] {
      if (link.state().sips != sips) {
        sips = link.state().sips;
        still = at_rest() ? still + 1 : 0;
      }
      return still >= 3;
    });
  }
};

// Straight leg of `dist_m` (negative: backwards) along the heading at its start.
bool drive_leg(Runner& r, const BaseCheckOptions& o, double dist_m, double& measured_m) {
  const hal::OdometryPose p0 = r.link.state().odometry;
  const double dir = dist_m >= 0 ? 1.0 : -1.0, goal = std::abs(dist_m);
  auto along = [&] {
    const auto& p = r.link.state().odometry;
    return dir * ((p.x_m - p0.x_m) * std::cos(p0.heading_rad) + (p.y_m - p0.y_m) * std::sin(p0.heading_rad));
  };
  // The robot decelerates at ~0.3 m/s^2 after each new command: aim the slow-down so it ends on the goal.
  const bool reached = r.wait(o.leg_timeout_ms, [&] {
    if (!r.link.state().connected) return true;
    const double rest = goal - along();
    if (rest <= 0.002) return true;
    const double v = std::clamp(0.8 * rest + 0.01, 0.02, o.speed_m_s);
    r.link.set_velocity(dir * v, 0.0);
    return false;
  });
  const bool settled = r.settle();
  const auto& p = r.link.state().odometry;
  measured_m = dir * ((p.x_m - p0.x_m) * std::cos(p0.heading_rad) + (p.y_m - p0.y_m) * std::sin(p0.heading_rad));
  return reached && settled && r.link.state().connected;
}

bool turn_leg(Runner& r, const BaseCheckOptions& o, double angle_rad, double& measured_rad) {
  const double th0 = r.link.state().odometry.heading_rad;
  const double dir = angle_rad >= 0 ? 1.0 : -1.0, goal = std::abs(angle_rad);
  const double w_max = o.turn_deg_s * kPi / 180;
  const bool reached = r.wait(o.leg_timeout_ms, [&] {
    if (!r.link.state().connected) return true;
    const double rest = goal - dir * wrap(r.link.state().odometry.heading_rad - th0);
    if (rest <= 0.002) return true;
    r.link.set_velocity(0.0, dir * std::clamp(1.2 * rest + 0.02, 0.05, w_max));
    return false;
  });
  const bool settled = r.settle();
  measured_rad = wrap(r.link.state().odometry.heading_rad - th0);
  return reached && settled && r.link.state().connected;
}

}  // namespace

BaseCheckResult run_base_check(hal::SerialPort& port, hal::Clock& clock, const BaseCheckOptions& o, std::FILE* out) {
  BaseCheckResult res;
  hal::ArcosBaseLink link(port);
  Runner r{link, clock, clock.now_us()};
  struct StopOnExit {  // every path out stops the base and closes the session
    Runner& r;
    ~StopOnExit() {
      r.link.stop();
      for (int i = 0; i < 3; ++i) r.tick();
      r.link.disconnect();
      r.tick();
    }
  } guard{r};

  if (!r.wait(o.connect_timeout_ms, [&] { return link.state().connected; })) {
    const auto& c = link.counters();
    res.failure = "no handshake with the base within " + std::to_string(o.connect_timeout_ms / 1000) + " s (bad packets " +
                  std::to_string(c.bad_packets) + ", junk bytes " + std::to_string(c.junk_bytes) + ", handshake failures " +
                  std::to_string(c.handshake_failures) + "): wrong port, baud or cable, or the robot is off";
    std::fprintf(out, "base-check: FAIL %s\n", res.failure.c_str());
    return res;
  }
  res.connected = true;
  res.identity = link.identity();
  link.request_config();
  res.config_received = r.wait(2000, [&] { return link.robot_config().valid; });
  res.config = link.robot_config();
  res.battery_v = link.state().battery_v;
  const auto& id = res.identity;
  std::fprintf(out, "base-check: connected\n  name %s, class %s, subclass %s\n  battery %.1f V\n", id.name.data(),
               id.robot_class.data(), id.subclass.data(), res.battery_v);
  if (res.config_received) {
    const auto& c = res.config;
    std::fprintf(out,
                 "  CONFIG: type %s, subtype %s, serial %s, name %s, firmware %s\n"
                 "          sip_cycle %d ms, watchdog %d ms, low_battery %.1f V, host_baud code %d\n"
                 "          transvel top/max %d/%d mm/s, rotvel top/max %d/%d deg/s\n"
                 "          trans accel/decel %d/%d mm/s2, rot accel/decel %d/%d deg/s2\n",
                 c.type.data(), c.subtype.data(), c.serial.data(), c.name.data(), c.has_firmware ? c.firmware.data() : "-",
                 c.sip_cycle_ms, c.watchdog_ms, c.low_battery_dv * 0.1, c.host_baud, c.transvel_top_mm_s, c.transvel_max_mm_s,
                 c.rotvel_top_deg_s, c.rotvel_max_deg_s, c.trans_accel, c.trans_decel, c.rot_accel, c.rot_decel);
  } else {
    std::fprintf(out, "  CONFIG: no reply within 2 s (older ARCOS?)\n");
  }
  if (res.battery_v < 11.0) {
    res.failure = "battery " + std::to_string(res.battery_v).substr(0, 4) + " V is below 11 V: charge before driving";
  }
  if (o.drive && res.ok()) {
    res.drove = true;
    std::fprintf(out, "base-check: driving %.2f m forward, %.0f deg left, %.2f m back at %.2f m/s\n", o.leg_m, o.turn_deg, o.leg_m, o.speed_m_s);
    double m = 0;
    auto judge = [&](LegResult& leg, bool done, const char* what, const char* unit) {
      leg.ok = done && std::abs(leg.measured - leg.asked) <= o.tolerance * std::abs(leg.asked);
      std::fprintf(out, "  %-8s asked %7.3f %s, odometry %7.3f %s (%+.1f %%)%s\n", what, leg.asked, unit, leg.measured, unit,
                   100.0 * (leg.measured - leg.asked) / leg.asked, leg.ok ? "" : "  <-- out of tolerance");
      if (!leg.ok && res.failure.empty())
        res.failure = std::string(what) + (done ? " leg out of tolerance" : " leg did not finish (link lost, stalled or timed out)");
    };
    res.forward.asked = o.leg_m;
    bool done = drive_leg(r, o, o.leg_m, m);
    res.forward.measured = m;
    judge(res.forward, done, "forward", "m");
    if (done) {
      res.turn.asked = o.turn_deg;
      done = turn_leg(r, o, o.turn_deg * kPi / 180, m);
      res.turn.measured = m * 180 / kPi;
      judge(res.turn, done, "turn", "deg");
    }
    if (done) {
      res.back.asked = o.leg_m;
      done = drive_leg(r, o, -o.leg_m, m);
      res.back.measured = m;
      judge(res.back, done, "back", "m");
    }
    res.end_pose = link.state().odometry;
    std::fprintf(out, "  end pose by odometry: x %.3f m, y %.3f m, heading %.1f deg\n", res.end_pose.x_m, res.end_pose.y_m,
                 res.end_pose.heading_rad * 180 / kPi);
  }
  std::fprintf(out, "base-check: %s%s\n", res.ok() ? "OK" : "FAIL ", res.failure.c_str());
  return res;
}

}  // namespace gd::firmware
