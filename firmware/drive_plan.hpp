// A scripted drive plan (forward / turn / wait / snapshot steps) executed on odometry; the demo's stand-in for teach-and-repeat.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "hal/base_link.hpp"

namespace gd::firmware {

struct PlanStep {
  enum class Kind : std::uint8_t { forward, turn, wait, snapshot } kind = Kind::wait;
  double distance_m = 0, speed_m_s = 0.5;  // forward
  double angle_rad = 0, rate_rad_s = 0.5;  // turn (positive = left)
  double duration_s = 0;                   // wait
  std::string name;                        // snapshot
};

struct DrivePlan {
  std::vector<PlanStep> steps;
};

// Throws std::runtime_error("<file>:<line>: <reason>").
DrivePlan load_drive_plan(const std::string& path);

struct DriveCommand {
  double v_m_s = 0, w_rad_s = 0;
  bool snapshot = false;  // take an image now, named snapshot_name
  const char* snapshot_name = "";
  bool done = false;
};

// Closed loop on odometry: forward steps hold the plan's heading, turns end on the odometry heading.
class PlanExecutor {
 public:
  explicit PlanExecutor(const DrivePlan& plan) : plan_(plan) {}
  DriveCommand update(std::int64_t now_us, const hal::OdometryPose& odo);
  const PlanStep* current_step() const { return index_ < plan_.steps.size() ? &plan_.steps[index_] : nullptr; }
  std::size_t index() const { return index_; }

 private:
  const DrivePlan& plan_;
  std::size_t index_ = 0;
  bool started_ = false;
  std::int64_t step_start_us_ = 0;
  hal::OdometryPose step_start_{};
  double plan_heading_rad_ = 0;
  bool have_heading_ = false;
};

}  // namespace gd::firmware
