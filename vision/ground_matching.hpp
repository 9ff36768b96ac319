// The ground matching table (thesis 6.2.1, Alg 6.4): for each pixel of the obstacle window in Mirror A, the
// Mirror B pixel that sees the same ground point. Built from the calibrated geometry, or learned from images
// of the coloured calibration line (Fig 6.10) while the dog is moved around.
#pragma once
#include <array>
#include <cstdint>

#include "image_view.hpp"
#include "omni_geometry.hpp"
#include "pano_calibration.hpp"

namespace gd::vision {

struct PixelWindow {
  int col0 = 0, row0 = 0, col1 = 0, row1 = 0;  // half-open, image pixels
  int width() const { return col1 - col0; }
  int height() const { return row1 - row0; }
};

// The bounding box, in Mirror A, of a ground rectangle in the vehicle frame (x from near to far, |y| <= half).
PixelWindow obstacle_window(const PanoCalibration& cal, double near_m, double far_m, double half_width_m);

class GroundMatchTable {
 public:
  static constexpr int kMaxWidth = 640, kMaxHeight = 400;

  void reset(const PixelWindow& win);
  const PixelWindow& window() const { return win_; }
  // The Mirror B pixel (col, row) for an A pixel in the window; false if none is recorded.
  bool lookup(int col, int row, double& b_col, double& b_row) const;
  void add(int col, int row, double b_col, double b_row);  // averages repeated observations
  int entries() const;

 private:
  PixelWindow win_;
  std::array<float, kMaxWidth * kMaxHeight> sum_col_{}, sum_row_{};
  std::array<std::uint16_t, kMaxWidth * kMaxHeight> count_{};
};
static_assert(sizeof(GroundMatchTable) < 4u * 1024 * 1024, "the ground matching table must stay below 4 MiB");

// From the calibration: A pixel -> ground point (eq 6.1) -> Mirror B pixel. Allocation-free.
void build_geometric(const PanoCalibration& cal, GroundMatchTable& table);

// Alg 6.4, learned from images of the calibration line while the dog is moved around. The mirrors share
// their axis, so a ground point lies on one image azimuth in both mirrors: along each azimuth the line's
// crossing in Mirror A pairs with its crossing in Mirror B. Crossings are collected per azimuth bin over
// many images, then the table is filled by interpolating each bin's (r_A -> r_B) pairs.
class LineCorrespondences {
 public:
  static constexpr int kBins = 1440;   // 0.25 deg
  static constexpr int kPerBin = 96;

  // One image: adds the crossings found on every azimuth through the window. Returns how many.
  // `margin`: blue chromaticity above 0.45, x 255, that counts as the line (the blue paint reads about 60).
  int record(const RgbView& img, const PanoCalibration& cal, const PixelWindow& win, int margin = 25);
  // Fills the table from a cubic r_B(r_A) per bin fitted to its crossings (outliers over 0.4 px dropped),
  // where crossings lie within max_gap_px on both sides along the radius.
  void fill(const PanoCalibration& cal, GroundMatchTable& table, double max_gap_px = 25.0) const;
  int observations() const;

 private:
  struct Pair { float r_a, r_b; };
  std::array<std::array<Pair, kPerBin>, kBins> pairs_{};
  std::array<std::uint8_t, kBins> n_{};
};
static_assert(sizeof(LineCorrespondences) < 2u * 1024 * 1024, "line correspondences must stay below 2 MiB");

}  // namespace gd::vision
