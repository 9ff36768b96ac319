// The vision side of the loop: the calibration's tables and the detectors' buffers, made once at start-up,
// and one frame processed under the mission's request (curb, obstacle, landmark, the curb's colour while
// teaching) with the dynamic exposure of Alg 4.2 held on the request's window. Allocation-free per frame.
#pragma once
#include <memory>

#include "hal/camera.hpp"
#include "mission/perception_link.hpp"
#include "vision/curb_detector.hpp"
#include "vision/env_window.hpp"
#include "vision/exposure_control.hpp"
#include "vision/landmarks.hpp"
#include "vision/obstacle_detector.hpp"
#include "vision/pano_calibration.hpp"
#include "vision/pano_tables.hpp"
#include "vision/ray_table.hpp"

namespace gd::firmware {

struct PerceptionCounters {
  long frames = 0, curb_found = 0, obstacle_found = 0, landmark_looks = 0, landmark_found = 0, exposure_changes = 0, exposure_gave_up = 0;
};

class Perception {
 public:
  // Throws std::runtime_error when the calibration does not fit the tables (start-up only).
  Perception(const vision::PanoCalibration& cal, int curb_side, hal::ExposureRange range);
  // One frame. Sets exposure_request_ms > 0 when the camera should change its exposure.
  void process(const hal::FrameView& f, const mission::PerceptionRequest& req, mission::PerceptionResult& out, float& exposure_request_ms);
  // The trainer's `curb left|right` while teaching: the curb window moves to that side (no heap).
  void set_curb_side(int curb_side);
  int curb_side() const { return side_; }
  const PerceptionCounters& counters() const { return n_; }
  const vision::PanoCalibration& calibration() const { return cal_; }

 private:
  void learn_curb_colour(const vision::RgbView& img, double lateral_m, mission::PerceptionResult& out);
  void build_curb_side();

  vision::PanoCalibration cal_;
  int side_;
  hal::ExposureRange range_;
  std::unique_ptr<vision::InversePanoTable> inv_;
  std::unique_ptr<vision::VehicleRayTable> rays_;
  std::unique_ptr<vision::PerceptionBuffers> buf_;
  std::unique_ptr<vision::GroundMatchTable> gm_;
  std::unique_ptr<vision::GroundMatchLut> lut_;
  std::unique_ptr<vision::CurbGrid> grid_;
  std::unique_ptr<vision::CurbScratch> scratch_;
  std::unique_ptr<std::array<std::uint8_t, 3 * 8192>> samples_;  // the curb colour sample (teaching)
  vision::PixelWindow ground_win_;
  vision::ExposureController ctl_;
  bool ctl_landmark_ = false, settled_ = false, debug_ = false;
  float ctl_target_ = -1, ctl_tol_ = -1;
  PerceptionCounters n_;
};

}  // namespace gd::firmware
