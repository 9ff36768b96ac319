// Image centre and the two mirror rings (Mirror A's rim, Mirror B's rim) found in an omni-image.
#pragma once
#include "image_view.hpp"

namespace gd::vision {

struct Circle {
  double col_px = 0, row_px = 0, radius_px = 0;
  int inliers = 0;
  double rms_px = 0;
};

struct MirrorRings {
  bool ok = false;
  const char* reason = "";     // why it failed, for the trainer
  Circle rim_a;                // outer edge of Mirror A (the black surround starts here)
  Circle rim_b;                // edge of Mirror B (inner ring, hides the centre of Mirror A)
  double concentric_offset_px = 0;
  // The image centre: Mirror A's rim centre (fitted on far more edge points than Mirror B's).
  double center_col_px() const { return rim_a.col_px; }
  double center_row_px() const { return rim_a.row_px; }
};

struct RingSearch {
  int rays = 720;
  int dark_level = 12;            // luma of the unlit surround is below this
  double b_min_frac = 0.30, b_max_frac = 0.62;  // where to look for Mirror B's rim, as fractions of rim A
  double max_offset_px = 3.0;     // rings farther apart than this are not concentric: refuse
};

MirrorRings find_mirror_rings(const RgbView& img, const RingSearch& cfg = {});

// Least-squares circle through points (algebraic fit, then geometric refinement).
Circle fit_circle(const double* cols, const double* rows, int n);

}  // namespace gd::vision
