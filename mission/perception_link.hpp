// What the mission asks of the next camera frame and what the vision side found in it: the only channel
// between mission/ (poses, nodes, decisions) and the detectors (pixels). Vehicle frame: x forward, y left, m.
#pragma once
#include <cstdint>

#include "localization.hpp"
#include "path_map.hpp"

namespace gd::mission {

enum class LandmarkKind : std::uint8_t { none, light_pole, hydrant };

struct PerceptionRequest {
  bool curb = false;      // the curb line on the route's curb side
  const TaskParams* curb_params = nullptr;  // its learned colour (and a gray curb's brightness ratio)
  bool obstacle = false;  // the obstacle window ahead
  LandmarkKind landmark = LandmarkKind::none;
  Vec2 landmark_expected_v;    // where the map puts it, seen from the current pose estimate
  double landmark_radius_m = 0;
  bool landmark_learning = false;  // teaching: wide contour ranges, no learned height (they are being learned)
  const TaskParams* landmark_params = nullptr;  // the learned colour, contour, height, diameter
  // Dynamic exposure (Alg 4.2): the window whose intensity the exposure holds, and its learned target.
  bool expose_landmark = false;  // false: the curb / ground window
  float target_intensity = 100;
  float thr_y = 8;
  float manual_exposure_ms = 0;  // > 0: the trainer set the exposure by hand; the dynamic exposure rests
  // Teaching only: learn the curb's colour from the ground strip just beyond this distance from the centre.
  bool learn_curb_colour = false;
  double curb_lateral_m = 0;
  const char* snapshot_name = nullptr;  // save this frame as an image (the trainer's console)
};

struct PerceptionResult {
  std::uint32_t frame = 0;
  std::int64_t t_ms = 0;
  float exposure_ms = 0;
  float window_intensity = 0;   // of the exposure window, 0..255
  bool exposure_settled = false;
  bool curb_found = false;
  double curb_heading_rad = 0, curb_distance_m = 0;  // the curb line's direction in the vehicle frame; centre to curb
  bool obstacle_found = false;
  Vec2 obstacle_v;             // nearest bottom point
  Vec2 obstacle_left_v, obstacle_right_v;  // its bottom points farthest left and right: how far across the way it reaches
  // Which cue found it, in image pixels: the stereo difference's seeds, the standing outline, the vertical
  // edges (the maintainer's clue to a detour around nothing; vision/obstacle_detector.hpp).
  std::int32_t obstacle_seed_px = 0, obstacle_standing_px = 0, obstacle_edge_px = 0;
  bool landmark_found = false;
  Vec2 landmark_v;             // the axis
  double omega_deg = 0, eta = 0, height_m = 0, diameter_m = 0;  // what teaching learns from
  const char* landmark_reason = "";
  bool colour_learned = false;  // learn_curb_colour: the curb's colour and its brightness over the sidewalk's
  ColourParams curb_colour;
  float curb_ratio_min = 0, curb_ratio_max = 1e9f;
};

}  // namespace gd::mission
