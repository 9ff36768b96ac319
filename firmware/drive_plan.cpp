// Drive plan loader (YAML) and its odometry-based executor.
#include "drive_plan.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gd::firmware {
namespace {
constexpr double kPi = 3.14159265358979323846;
[[noreturn]] void fail(const std::string& path, const YAML::Node& n, const std::string& why) {
  throw std::runtime_error(path + ":" + std::to_string(n.Mark().line + 1) + ": " + why);
}
double num(const std::string& path, const YAML::Node& m, const char* key, double lo, double hi, double def, bool required) {
  const YAML::Node n = m[key];
  if (!n) {
    if (required) fail(path, m, std::string("missing field '") + key + "'");
    return def;
  }
  double v = 0;
  try { v = n.as<double>(); } catch (const YAML::Exception&) { fail(path, n, std::string("'") + key + "' must be a number"); }
  if (!(v >= lo && v <= hi)) fail(path, n, std::string("'") + key + "' = " + std::to_string(v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}
}  // namespace

DrivePlan load_drive_plan(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ":0: cannot open the drive plan");
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap() || !root["guidedog_drive_plan"] || root["guidedog_drive_plan"].as<int>() != 1)
    throw std::runtime_error(path + ":1: not a version-1 drive plan (guidedog_drive_plan: 1)");
  const YAML::Node steps = root["steps"];
  if (!steps || !steps.IsSequence() || steps.size() == 0) fail(path, root, "'steps' must be a non-empty list");
  DrivePlan plan;
  for (const auto& s : steps) {
    if (!s.IsMap() || s.size() != 1) fail(path, s, "each step is one of forward, turn, wait, snapshot");
    const std::string k = s.begin()->first.as<std::string>();
    const YAML::Node a = s.begin()->second;
    PlanStep st;
    if (k == "forward") {
      st.kind = PlanStep::Kind::forward;
      st.distance_m = num(path, a, "distance_m", 0.01, 1000, 0, true);
      st.speed_m_s = num(path, a, "speed_m_s", 0.05, 1.6, 0.5, false);
    } else if (k == "turn") {
      st.kind = PlanStep::Kind::turn;
      st.angle_rad = num(path, a, "angle_deg", -360, 360, 0, true) * kPi / 180;
      st.rate_rad_s = num(path, a, "rate_deg_s", 5, 300, 30, false) * kPi / 180;
    } else if (k == "wait") {
      st.kind = PlanStep::Kind::wait;
      st.duration_s = num(path, a, "duration_s", 0, 3600, 0, true);
    } else if (k == "snapshot") {
      st.kind = PlanStep::Kind::snapshot;
      if (!a["name"]) fail(path, a, "snapshot needs a name");
      st.name = a["name"].as<std::string>();
      if (st.name.empty() || st.name.find('/') != std::string::npos) fail(path, a["name"], "snapshot name must be a plain file name");
    } else {
      fail(path, s, "unknown step '" + k + "' (forward, turn, wait, snapshot)");
    }
    plan.steps.push_back(st);
  }
  return plan;
}

DriveCommand PlanExecutor::update(std::int64_t now_us, const hal::OdometryPose& odo) {
  DriveCommand cmd;
  if (!have_heading_) { plan_heading_rad_ = odo.heading_rad; have_heading_ = true; }
  while (index_ < plan_.steps.size()) {
    const PlanStep& st = plan_.steps[index_];
    if (!started_) { started_ = true; step_start_us_ = now_us; step_start_ = odo; }
    bool finished = false;
    switch (st.kind) {
      case PlanStep::Kind::forward: {
        const double d = std::hypot(odo.x_m - step_start_.x_m, odo.y_m - step_start_.y_m);
        const double left = st.distance_m - d;
        if (left <= 0.005) { finished = true; break; }
        // Slow down over the last 0.5 m; hold the plan's heading with a P controller.
        cmd.v_m_s = std::min(st.speed_m_s, std::max(0.08, left * 1.2));
        cmd.w_rad_s = std::clamp(2.0 * std::remainder(plan_heading_rad_ - odo.heading_rad, 2 * kPi), -0.5, 0.5);
        return cmd;
      }
      case PlanStep::Kind::turn: {
        const double target = plan_heading_rad_ + st.angle_rad;
        const double err = std::remainder(target - odo.heading_rad, 2 * kPi);
        if (std::abs(err) < 0.003) { plan_heading_rad_ = target; finished = true; break; }
        cmd.w_rad_s = std::clamp(2.5 * err, -st.rate_rad_s, st.rate_rad_s);
        if (std::abs(cmd.w_rad_s) < 0.03) cmd.w_rad_s = std::copysign(0.03, err);
        return cmd;
      }
      case PlanStep::Kind::wait:
        if (now_us - step_start_us_ >= static_cast<std::int64_t>(st.duration_s * 1e6)) { finished = true; break; }
        return cmd;
      case PlanStep::Kind::snapshot:
        cmd.snapshot = true;
        cmd.snapshot_name = st.name.c_str();
        ++index_;
        started_ = false;
        return cmd;
    }
    if (finished) { ++index_; started_ = false; }
  }
  cmd.done = true;
  return cmd;
}

}  // namespace gd::firmware
