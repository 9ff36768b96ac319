// Environment intensity (thesis Alg 3.2, eqs 3.7-3.8) and dynamic exposure adjustment (Alg 4.2): bracket the
// learned intensity, then interpolate, acting only on frames taken with the exposure last asked for (the
// camera shows a new exposure some frames later).
#pragma once
#include <array>
#include <cstdint>

#include "ground_matching.hpp"
#include "image_view.hpp"

namespace gd::vision {

struct WindowIntensity {
  static constexpr int kBins = 128;  // luma histogram, 2 levels a bin
  double mean_y = 0;          // eq 3.7 luma, averaged over the window (eq 3.8)
  double saturated_frac = 0;  // pixels with a channel at 250 or more
  // How the luma spreads: what a longer exposure clips (bright sky or a sunlit rim in a dark window
  // reaches 255 long before the mean reaches the target). pixels == 0: not known (no histogram).
  std::array<std::uint32_t, kBins> hist{};
  std::uint32_t pixels = 0;
};
WindowIntensity window_intensity(const RgbView& img, const PixelWindow& win);

class ExposureController {
 public:
  enum class State : std::uint8_t { waiting, adjusting, settled, gave_up };
  struct Step {
    State state = State::waiting;
    float request_ms = 0;   // exposure to ask the camera for (adjusting)
    const char* reason = "";
  };

  // target: the learned environment intensity; tolerance: Thr_Y.
  // max_saturated: above this fraction of clipped pixels the mean no longer follows the exposure and the
  // frame counts as too bright whatever its mean (a window with some sky or a sunlit rim stays below it).
  ExposureController(float min_ms, float max_ms, double target_y, double tolerance_y, int max_steps = 12, double max_saturated = 0.2);
  // Starts an adjustment from the exposure the camera has now.
  void start(float current_ms);
  // One captured frame: the exposure it was really taken with (FrameView::exposure_ms) and its intensity.
  Step update(float frame_exposure_ms, const WindowIntensity& w);
  int steps() const { return steps_; }

 private:
  float min_ms_, max_ms_;
  double target_, tol_;
  int max_steps_, steps_ = 0;
  double max_saturated_;
  float expected_ms_ = 0;
  bool have_lo_ = false, have_hi_ = false;
  double lo_e_ = 0, lo_y_ = 0, hi_e_ = 0, hi_y_ = 0;  // exposures known to give too little / too much
  bool hi_saturated_ = false;
  double hi_sat_frac_ = 0;
  WindowIntensity lo_w_;  // the frame that set the lower bracket end, with its histogram
  // The exposure factor that brings lo_w_'s mean to `aim` when each pixel grows with exposure and clips
  // at 255 (the plain ratio aim / mean when nothing would clip).
  double clipped_scale(double aim) const;
};

}  // namespace gd::vision
