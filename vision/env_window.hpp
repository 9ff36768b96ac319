// Environment windows (thesis §3.4.1): for one task, the pair of image windows win_B (Mirror A's region)
// and win_S (Mirror B's region) that see the same part of the world. The mirrors share their axis, so one
// object lies on the same image azimuths in both; each window is the box of the object region's image.
// Also the fixed work buffers every detector takes as an argument.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>

#include "binary_ops.hpp"
#include "edges.hpp"
#include "ground_matching.hpp"
#include "line_hough.hpp"
#include "pano_calibration.hpp"

namespace gd::vision {

struct EnvWindow {
  PixelWindow a;  // thesis win_B: Mirror A
  PixelWindow b;  // thesis win_S: Mirror B
};

// Largest window any detector works on; a window is clipped to this around its centre.
constexpr int kWinMaxWidth = 640, kWinMaxHeight = 480;
constexpr int kWinMaxPixels = kWinMaxWidth * kWinMaxHeight;
static_assert(kWinMaxWidth <= ComponentLabeler::kMaxWidth && kWinMaxHeight <= ComponentLabeler::kMaxHeight,
              "the labeller must take the largest window");

// The windows of a vertical cylinder region (centre in the vehicle frame, radius, heights): a landmark's
// expected place, widened by the uncertainty of the dog's pose. Empty windows when a mirror cannot see it.
EnvWindow cylinder_window(const PanoCalibration& cal, const Eigen::Vector2d& center_v, double radius_m, double z0_m, double z1_m);
// The Mirror A window of a ground rectangle in the vehicle frame (x0..x1 ahead, y0..y1 to the left).
PixelWindow ground_window(const PanoCalibration& cal, double x0_m, double x1_m, double y0_m, double y1_m);
PixelWindow clip_window(const PixelWindow& w, int width_px, int height_px);

// Work buffers, allocated once at start-up (about 6 MB) and lent to the detectors.
struct PerceptionBuffers {
  static constexpr int kStride = kWinMaxWidth;
  std::array<std::uint8_t, kWinMaxPixels> gray{}, mask{}, tmp1{}, tmp2{}, sat{}, row_min{}, row_max{};
  std::array<std::int16_t, kWinMaxPixels> gx{}, gy{};
  std::array<std::uint16_t, kWinMaxPixels> mag{}, labels{};
  std::array<std::uint32_t, kWinMaxPixels> stack{};
  // Four counters per labelled component, for a detector's own tallies (the obstacle's parallax cue).
  std::array<std::int32_t, 4 * (ComponentLabeler::kMaxComponents + 1)> component_counts{};
  // 256 x 256 cells (elevation x bearing, a detector's own grid) with four counters each, for its
  // tallies along rays (the obstacle's vertical-edge cue); left zeroed after use.
  static constexpr int kCells = 256 * 256;
  std::array<std::uint8_t, kCells> cell_pos{}, cell_neg{}, cell_any{};
  std::array<std::uint32_t, kCells> cell_gray_sum{};  // ... and the summed intensity of a sample of each cell's pixels
  ComponentLabeler labeler;
  BearingHistogram hist;
  EdgeBuffers edge_buffers() { return {gx, gy, mag, mask, stack}; }
};
static_assert(sizeof(PerceptionBuffers) < 8u * 1024 * 1024, "perception buffers must stay below 8 MiB");

}  // namespace gd::vision
