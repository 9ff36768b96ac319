// The obstacle detector's parallax cue (internal to it): a low thing's top edge, where the ground
// hypothesis fails but a point some centimetres up on Mirror A's ray explains Mirror B's view.
//
// Why: the stereo difference tests A's 3x3 range against B's 4x4 range around the match (robust to
// B's coarser, blurrier pixels), so it only fires where the two views disagree over a band wider than
// B's support. A box 10-20 cm tall shifts its top edge by a few of A's pixels between the views, a
// band that test cannot see. Here the shift itself is tested: the two mirrors' foci lie on the optical
// axis, so the epipolar lines are the image's radial lines, and a raised point's view in B lands,
// through the ground match, a known distance nearer along A's radial direction (docs/perception.md).
#pragma once
#include "obstacle_detector.hpp"

namespace gd::vision {

// What the cue adds to the detector's seeds (colour and intensity sums, the bearings, the pixel box in
// window coordinates).
struct SeedSums {
  long r = 0, g = 0, b = 0, intensity = 0;
  int n = 0;
  int psi_lo = 1 << 30, psi_hi = -(1 << 30);  // hundredths of a degree
  int c0 = 1 << 30, r0 = 1 << 30, c1 = -1, r1 = -1;
  void add(const std::uint8_t* rgb, int intensity_px, int psi_q, int col, int row);
};

// Per bearing cell (ray_table.hpp's bearing_cell) the nearest foot of the parallax seeds added: the
// point found kHeightsM up on Mirror A's ray, brought straight down (vehicle frame); what the cue
// measured of where the thing stands, which the rays of its top edge, meeting the ground behind it, are not.
// A cell's height is the lower median of its seeds' (one in twenty is a mismatch two or three steps up
// the grid, which would bring the foot half a metre nearer), at the ground point nearest of its seeds'.
struct ParallaxFeet {
  static constexpr int kHeights = 8;  // obstacle_parallax.cpp's grid
  std::array<float, kBearingCells> range_m;  // < 0: no seed in the cell
  std::array<Eigen::Vector2f, kBearingCells> foot_v;
  std::array<std::array<std::uint16_t, kHeights>, kBearingCells> votes;  // seeds per height index
  std::array<Eigen::Vector2f, kBearingCells> ground_v;  // the seeds' nearest ground point
  int cell_lo = kBearingCells, cell_hi = -1;
  ParallaxFeet() { range_m.fill(-1.0f); }
};

// Marks (1 in buf.labels) the pixels of the parallax components that stand in the corridor and are not
// marked yet, and adds them to `sums`. Uses buf.gx, gy, mask, tmp2, row_min, row_max, mag and the
// labeler as scratch; needs buf.gray (Mirror A's intensity) and buf.sat (Mirror B's, over
// lut.window_b()) as the stereo difference left them. Returns the pixels added; their feet in `feet`.
int parallax_seeds(const RgbView& img, const VehicleRayTable& rays, const GroundMatchLut& lut, const ObstacleParams& p,
                   PerceptionBuffers& buf, SeedSums& sums, ParallaxFeet& feet);

}  // namespace gd::vision
