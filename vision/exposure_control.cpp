// Exposure: the response is proportional to exposure in its middle range (the sensor's Fig 4.7), so from a
// single unsaturated measurement the proportional guess is close; bracketing covers the clipped ends.
#include "exposure_control.hpp"

#include <algorithm>
#include <cmath>

namespace gd::vision {

namespace {
// The sensor's linear middle (window mean, 0..255) and the change of light per millisecond of exposure
// that is taken for other light rather than the response's bend toward the knee.
constexpr double kLinearLo = 12.0, kLinearHi = 235.0, kLightChange = 0.25;
}  // namespace

WindowIntensity window_intensity(const RgbView& img, const PixelWindow& w) {
  double sum = 0;
  long n = 0, sat = 0;
  WindowIntensity out;
  for (int r = w.row0; r < w.row1; ++r) {
    const std::uint8_t* p = img.at(w.col0, r);
    for (int c = w.col0; c < w.col1; ++c, p += 3) {
      const double y = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
      sum += y;
      ++out.hist[static_cast<std::size_t>(std::min(WindowIntensity::kBins - 1, static_cast<int>(y) / 2))];
      sat += (p[0] >= 250 || p[1] >= 250 || p[2] >= 250);
      ++n;
    }
  }
  if (n > 0) {
    out.mean_y = sum / static_cast<double>(n);
    out.saturated_frac = static_cast<double>(sat) / static_cast<double>(n);
    out.pixels = static_cast<std::uint32_t>(n);
  }
  return out;
}

double ExposureController::clipped_scale(double aim) const {
  const double y0 = lo_w_.mean_y;
  if (y0 <= 0) return 1.0;
  if (lo_w_.pixels == 0) return aim / y0;
  // mean(k) = k y0 - what clips: sum over bins of max(0, k y_bin - 255), monotone in k: bisection.
  auto mean_at = [&](double k) {
    double lost = 0;
    for (int b = 0; b < WindowIntensity::kBins; ++b) {
      const double over = k * (2.0 * b + 1.0) - 255.0;
      if (over > 0) lost += over * lo_w_.hist[static_cast<std::size_t>(b)];
    }
    return k * y0 - lost / lo_w_.pixels;
  };
  double lo = 1.0, hi = 100.0;
  if (mean_at(hi) < aim) return hi;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mean_at(mid) < aim ? lo : hi) = mid;
  }
  return hi;
}

ExposureController::ExposureController(float min_ms, float max_ms, double target, double tol, int max_steps, double max_saturated)
    : min_ms_(min_ms), max_ms_(max_ms), target_(target), tol_(tol), max_steps_(max_steps), max_saturated_(max_saturated) {}

void ExposureController::start(float current_ms) {
  expected_ms_ = current_ms;
  steps_ = 0;
  have_lo_ = have_hi_ = hi_saturated_ = false;
}

ExposureController::Step ExposureController::update(float frame_ms, const WindowIntensity& w) {
  Step s;
  if (std::abs(frame_ms - expected_ms_) > 1e-4f * std::max(1.0f, expected_ms_)) return s;  // old exposure still showing
  const double y = w.mean_y;
  const bool saturated = w.saturated_frac > max_saturated_;
  // Within Thr_Y is settled even with some clipping: the learned intensity is what the task asked for.
  if (std::abs(y - target_) <= tol_) {
    s.state = State::settled;
    return s;
  }
  if (saturated && y < target_ - tol_) {
    // More exposure clips more of the window before its mean reaches the target: no exposure will do.
    s.state = State::gave_up;
    s.reason = "clipping: the window saturates before it reaches the learned intensity";
    return s;
  }
  // A bracket end measured in other light (a shadow's edge, a cloud, passed while searching) does not
  // bracket anything now: in the linear middle the intensity per millisecond of the two ends agrees
  // within the response's bend, and an end that disagrees by more is dropped, else the interpolation
  // between two lights crawls toward the stale end for the rest of the steps.
  auto stale = [&](double e_ms, double y_end) {
    if (saturated || y < kLinearLo || y_end < kLinearLo || y > kLinearHi || y_end > kLinearHi) return false;
    const double r = (y / frame_ms) / (y_end / e_ms);
    return r > 1.0 + kLightChange || r < 1.0 / (1.0 + kLightChange);
  };
  // A clipped frame's mean tells little, but clipping only takes light away: a mean above what the lower
  // end predicts for this exposure in the same light (and a dark frame at an exposure no shorter than the
  // upper end's) shows the light changed, however much of the window clips.
  auto brighter_than_lo = [&] {
    return lo_y_ >= kLinearLo && y > lo_y_ * std::max(1.0, frame_ms / lo_e_) * (1.0 + kLightChange);
  };
  if (y < target_ && !saturated) {
    if (have_hi_ && ((!hi_saturated_ && stale(hi_e_, hi_y_)) || frame_ms >= hi_e_)) have_hi_ = false;
    if (!have_lo_ || frame_ms > lo_e_ || stale(lo_e_, lo_y_)) { lo_e_ = frame_ms; lo_y_ = y; lo_w_ = w; have_lo_ = true; }
  } else {
    if (have_lo_ && (stale(lo_e_, lo_y_) || brighter_than_lo())) have_lo_ = false;
    if (!have_hi_ || frame_ms < hi_e_ || (!hi_saturated_ && stale(hi_e_, hi_y_))) { hi_e_ = frame_ms; hi_y_ = y; hi_saturated_ = saturated; hi_sat_frac_ = w.saturated_frac; have_hi_ = true; }
  }
  double next = frame_ms;
  if (have_lo_ && have_hi_ && !hi_saturated_) {
    next = lo_e_ + (target_ - lo_y_) * (hi_e_ - lo_e_) / (hi_y_ - lo_y_);  // linear interpolation in the bracket
  } else if (have_lo_) {
    // Proportional once the mean is above the sensor's last levels; in the dark, widen fast.
    // The response bends down toward the knee, so from below aim half a tolerance high: still inside it
    // where the response is linear, and one step fewer where it is not.
    // A long extrapolation (more than 3x) aims three quarters of a tolerance high.
    const double aim = target_ + (target_ > 3 * lo_y_ ? 0.75 : 0.5) * tol_;
    // What would clip on the way (a bright part of the window) is taken from the frame's histogram: a
    // window with 12 % sky came to 92 for a proportional 106 and took a fourth step (10 frames).
    next = lo_y_ >= 1.0 ? lo_e_ * std::min(100.0, clipped_scale(aim)) : lo_e_ * 16.0;
    if (have_hi_) next = std::min(next, lo_e_ + 0.9 * (hi_e_ - lo_e_));  // stay inside it (the top is clipped)
  } else {
    // Clipped: the mean says little, the clipped share says how far off it is (all clipped: 16x too long).
    next = hi_saturated_ ? hi_e_ / (2.0 + 14.0 * hi_sat_frac_) : hi_e_ * target_ / hi_y_;
  }
  next = std::clamp(next, static_cast<double>(min_ms_), static_cast<double>(max_ms_));
  if (std::abs(next - frame_ms) < 1e-6) {
    s.state = State::gave_up;
    s.reason = y < target_ ? "too dark: the longest exposure does not reach the learned intensity"
                           : "too bright: the shortest exposure does not come down to the learned intensity";
    return s;
  }
  if (++steps_ > max_steps_) {
    s.state = State::gave_up;
    s.reason = "no convergence within the allowed steps: the light is changing faster than the camera";
    return s;
  }
  expected_ms_ = static_cast<float>(next);
  s.state = State::adjusting;
  s.request_ms = expected_ms_;
  return s;
}

}  // namespace gd::vision
