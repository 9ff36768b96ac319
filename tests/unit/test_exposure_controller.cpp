// The exposure controller (Alg 4.2) against a synthetic sensor whose window intensity is proportional to
// exposure (k per ms, clipped at 255) and whose light changes in the middle of a search: a bracket
// end measured in the old light must not steer the search in the new one.
#include <gtest/gtest.h>

#include <algorithm>

#include "vision/exposure_control.hpp"

namespace gd::vision {
namespace {

// Frames until settled, with the new exposure showing on the next frame; the light is k_before for the
// first `change_after` frames, k_after from then on. -1: gave up or never settled in 30 frames.
int frames_to_settle(double k_before, double k_after, int change_after, float start_ms, double target, double& y_end) {
  ExposureController ctl(0.05f, 100.0f, target, 8.0);
  ctl.start(start_ms);
  float e = start_ms;
  for (int frame = 0; frame < 30; ++frame) {
    const double k = frame < change_after ? k_before : k_after;
    WindowIntensity w;
    w.mean_y = std::min(255.0, k * e);
    w.saturated_frac = w.mean_y >= 250 ? 1.0 : 0.0;
    y_end = w.mean_y;
    const ExposureController::Step s = ctl.update(e, w);
    if (s.state == ExposureController::State::settled) return frame + 1;
    if (s.state == ExposureController::State::gave_up) return -1;
    if (s.state == ExposureController::State::adjusting) e = s.request_ms;
  }
  return -1;
}

TEST(ExposureController, ALightChangeInTheMiddleOfTheSearchDoesNotStrandIt) {
  struct Case {
    double k_before, k_after;  // shade then sun, sun then shade, and no change
    float start_ms;
  };
  // Default variant 1001 while teaching: bracketed in shade (11.8 ms gave 82), then in the sun 12.4 ms
  // gave 118 for a learned 100; the interpolation between the two lights crawled toward 11.8 ms and the
  // curb went unused for 3 m.
  const Case cases[] = {{82.0 / 11.8, 118.0 / 12.4, 11.8f}, {118.0 / 12.4, 82.0 / 11.8, 11.8f}, {7.0, 7.0, 30.0f}, {7.0, 7.0, 3.0f}};
  for (const Case& c : cases) {
    SCOPED_TRACE(testing::Message() << "k " << c.k_before << " then " << c.k_after << ", from " << c.start_ms << " ms");
    double y = 0;
    const int frames = frames_to_settle(c.k_before, c.k_after, 1, c.start_ms, 100.0, y);
    EXPECT_GT(frames, 0) << "never settled (last intensity " << y << ")";
    EXPECT_LE(frames, 6);
    EXPECT_NEAR(y, 100.0, 8.0);
  }
}

// Runs `ctl` from `start_ms` with the camera's 2-frame delay (a frame shows the exposure asked for two
// frames before) on the windows window(frame, exposure_ms) gives; frames until settled, -1 if it gave up
// or never settled in 30; y_end: the last frame's intensity.
template <class WindowAt>
int frames_to_settle_with_delay(ExposureController& ctl, float start_ms, WindowAt window, double& y_end) {
  constexpr int kDelay = 2;
  ctl.start(start_ms);
  float pipe[kDelay + 1] = {start_ms, start_ms, start_ms};
  for (int frame = 0; frame < 30; ++frame) {
    const double e = pipe[0];
    const WindowIntensity w = window(frame, e);
    y_end = w.mean_y;
    const ExposureController::Step s = ctl.update(static_cast<float>(e), w);
    if (s.state == ExposureController::State::settled) return frame + 1;
    if (s.state == ExposureController::State::gave_up) return -1;
    for (int k = 0; k < kDelay; ++k) pipe[k] = pipe[k + 1];
    if (s.state == ExposureController::State::adjusting) pipe[kDelay] = s.request_ms;
  }
  return -1;
}

// A window whose bright part (a fifth of it: sky, a sunlit rim) clips long before the mean reaches the
// target, with the camera's 2-frame delay. From a dark start the proportional guess lands short (the
// clipped part stops growing) and takes more steps; the frame's histogram foresees the clipping.
// Frames until settled; with_histogram false hands the controller only the mean (as before).
int frames_with_a_clipping_part(bool with_histogram, double& y_end) {
  constexpr double kDark = 1.944, kBright = 8 * kDark, kBrightShare = 0.2;  // luma per ms of exposure
  ExposureController ctl(0.05f, 100.0f, 100.0, 8.0);
  return frames_to_settle_with_delay(ctl, 3.0f, [&](int, double e) {
    const double yd = std::min(255.0, kDark * e), yb = std::min(255.0, kBright * e);
    WindowIntensity w;
    w.mean_y = (1 - kBrightShare) * yd + kBrightShare * yb;
    w.saturated_frac = yb >= 250 ? kBrightShare : 0.0;
    if (with_histogram) {
      w.pixels = 1000;
      w.hist[static_cast<std::size_t>(std::min(127.0, yd / 2))] += 800;
      w.hist[static_cast<std::size_t>(std::min(127.0, yb / 2))] += 200;
    }
    return w;
  }, y_end);
}

TEST(ExposureController, WhatClipsOnTheWayIsForeseenFromTheHistogram) {
  double y = 0;
  const int with = frames_with_a_clipping_part(true, y);
  EXPECT_GT(with, 0);
  EXPECT_NEAR(y, 100.0, 8.0);
  EXPECT_LE(with, 4);  // the dark frame, then one step with the delay
  const int without = frames_with_a_clipping_part(false, y);
  EXPECT_GT(without, with) << "the proportional guess alone was as quick: the case shows nothing";
}

// Stress variant 1008 while avoiding a box: the lower end was measured turning past shade (30.9 ms gave
// 95.7 for a learned 104); then, standing in the sun, 36 ms gave 144 with over a fifth of it clipped. A
// clipped upper end is no interpolation partner, so each step went 0.9 of the way back toward the stale
// 30.9 ms (35.4, 35.0, 34.6, 34.2 ms, all near 141) and the sidewalk stayed white for 8 s, the curb
// unseen, until a phantom obstacle had stopped the dog. A clipped mean can only fall short of what the
// lower end predicts in the same light, never exceed it: one that exceeds it shows the light changed.
// Frames until settled (-1: never in 30), with the camera's 2-frame delay; the window is 60 % ground
// (k_ground luma per ms) and 40 % a bright part that clips (k_bright), the light of frame 0 dimmer
// (the figures are the test's own, not the variant's).
int frames_after_the_sun_came_out(double& y_end) {
  constexpr double kGround0 = 88.0 / 30.9, kGround = 2.5, kBright = 10.0, kBrightShare = 0.4;
  ExposureController ctl(0.05f, 100.0f, 105.0, 8.0);
  return frames_to_settle_with_delay(ctl, 30.9f, [&](int frame, double e) {
    WindowIntensity w;
    if (frame == 0) {
      w.mean_y = kGround0 * e;  // in the shade: uniform, nothing clips
    } else {
      const double yg = std::min(255.0, kGround * e), yb = std::min(255.0, kBright * e);
      w.mean_y = (1 - kBrightShare) * yg + kBrightShare * yb;
      w.saturated_frac = (yb >= 250 ? kBrightShare : 0.0) + (yg >= 250 ? 1 - kBrightShare : 0.0);
    }
    return w;
  }, y_end);
}

TEST(ExposureController, AClippedWindowBrighterThanTheLowerEndAllowsDropsThatEnd) {
  double y = 0;
  const int frames = frames_after_the_sun_came_out(y);
  EXPECT_GT(frames, 0) << "never settled (last intensity " << y << ")";
  EXPECT_LE(frames, 12);  // the shaded frame, the sunlit one, then a step down and at most two more
  EXPECT_NEAR(y, 105.0, 8.0);
}

}  // namespace
}  // namespace gd::vision
