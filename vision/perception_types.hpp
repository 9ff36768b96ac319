// What every detector returns: found or not, a confidence, and when not, why (issue 4 item 9).
#pragma once
#include <cstdint>

namespace gd::vision {

enum class Reason : std::uint8_t {
  ok = 0,
  not_in_window,     // the window is empty, outside the image or outside the mirror
  too_few_points,    // segmentation or edges gave too little to work with (also: a curb gap)
  diameter_mismatch, // a pole whose measured diameter is not the learned one
  contour_out_of_range,  // a hydrant blob whose PCA contour (omega, eta) is outside the learned ranges
  ambiguous,         // the evidence supports more than one answer, or the two mirrors disagree
  geometry,          // the rays do not converge (e.g. a line straight ahead, in the baseline's plane)
  capacity,          // a fixed buffer is too small for this window (a configuration error)
};
const char* to_string(Reason r);

// Confidence is in [0, 1]; 0 when found is false.
struct DetectionStatus {
  bool found = false;
  float confidence = 0;
  Reason reason = Reason::not_in_window;
  static DetectionStatus fail(Reason r) { return {false, 0.0f, r}; }
  static DetectionStatus success(float conf) { return {true, conf, Reason::ok}; }
};

}  // namespace gd::vision
