// Top-down drawing of a simulated run: the scene, the true path, the robot's and the firmware's odometry.
#pragma once
#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <vector>

#include "hal/board.hpp"
#include "world.hpp"

namespace gd::sim {

struct TruthSample;

// The scene from above (sidewalk, curb side, road, objects, markings, pedestrians' paths), GCS metres to
// pixels; 60 px of legend space at the bottom.
struct MapCanvas {
  cv::Mat img;
  double x0 = 0, y1 = 0, scale = 1;  // left edge and top edge in metres, px per metre
  cv::Point px(double x, double y) const { return {static_cast<int>((x - x0) * scale), static_cast<int>((y1 - y) * scale)}; }
};
MapCanvas draw_scene(const World& world);

// Writes <out_dir>/map.png and <out_dir>/truth.csv. Throws std::runtime_error if the folder is not writable.
void write_map_report(const std::string& out_dir, const World& world, const std::vector<TruthSample>& truth,
                      std::span<const hal::TrackPoint> firmware_track);

// Pose composition: the odometry frame starts at the true start pose.
Pose2 compose(const Pose2& a, const Pose2& b);

}  // namespace gd::sim
