// `guidedog eval perception`: every detector on rendered frames of the simulated dog against its ground truth.
#pragma once
#include <cstdint>
#include <string>

#include "vision/curb_detector.hpp"
#include "vision/obstacle_detector.hpp"

namespace gd::firmware {

struct EvalPerceptionOptions {
  std::string scene = "default";  // appearance of sidewalk, curb, landmarks (the layout is the evaluation's own)
  int frames = 200;               // per detector (and as many without the object, for false positives)
  std::uint64_t seed = 1;
  std::string calibration;        // pano calibration file; default: calibrate from the calibration site first
  std::string only;               // one detector: light_pole, hydrant, curb, obstacle
  bool verbose = false;           // one line per frame on stderr
  bool obstacle_parallax = vision::ObstacleParams{}.parallax_cue;  // the obstacle detector's parallax cue (the firmware's unless set)
  bool obstacle_no_edges = false;  // the obstacle detector's vertical-edge cue off (on in the firmware)
  bool obstacle_standing_low = vision::ObstacleParams{}.standing_low;  // the standing cue's low form (the firmware's unless set)
  bool obstacle_no_curb_colour = false;  // the obstacle's hue growth may take the curb's colour (kept off it in the firmware)
  double curb_face_reach = vision::CurbParams{}.face_reach;  // a gray curb's face in shade (the firmware's CurbParams::face_reach unless set)
};

// Prints one JSON object on stdout; returns the exit code.
int eval_perception(const EvalPerceptionOptions& o);

}  // namespace gd::firmware
