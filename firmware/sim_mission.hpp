// Simulator tools around teach and repeat: the calibration session at the simulated calibration site, the
// trainer's teach plan for a scene, the report that compares a repeat with the truth, `eval mission`.
#pragma once
#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>
#include <functional>
#include <utility>
#include <vector>

#include "vision/pano_calibration.hpp"

namespace gd::firmware {

// The trainer's calibration session (guidedog pano-calibrate on an image of the calibration site), in-process.
vision::PanoCalibration calibrate_at_sim_site(int width_px = 1600);

// The teach plan a trainer who looks at the street writes for a scene (variant 0: as written).
std::string teach_plan_for_scene(const std::string& scene, std::uint64_t variant);

struct ReportOptions {
  std::string scene = "default";
  std::uint64_t variant = 0;
  std::string teach_dir = "out/teach", repeat_dir = "out/repeat", out_dir = "out";
  std::string map_name = "map.png";
};
// Writes OUT/summary.json and the map; returns the summary as compact JSON text.
std::string mission_report(const ReportOptions& o);

// Registers sim-calibrate, teach-plan, report and `eval mission` (under the eval command).
void add_mission_tools(CLI::App& app, CLI::App* eval, std::vector<std::pair<CLI::App*, std::function<int()>>>& out);

}  // namespace gd::firmware
