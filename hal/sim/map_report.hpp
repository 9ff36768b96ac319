// Top-down drawing of a simulated run: the scene, the true path, the robot's and the firmware's odometry.
#pragma once
#include <span>
#include <string>
#include <vector>

#include "hal/board.hpp"
#include "world.hpp"

namespace gd::sim {

struct TruthSample;

// Writes <out_dir>/map.png and <out_dir>/truth.csv. Throws std::runtime_error if the folder is not writable.
void write_map_report(const std::string& out_dir, const World& world, const std::vector<TruthSample>& truth,
                      std::span<const hal::TrackPoint> firmware_track);

// Pose composition: the odometry frame starts at the true start pose.
Pose2 compose(const Pose2& a, const Pose2& b);

}  // namespace gd::sim
