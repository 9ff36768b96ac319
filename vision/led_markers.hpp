// Green LED calibration markers: saturated green blobs found in an omni-image, with sub-pixel centroids.
#pragma once
#include <vector>

#include "image_view.hpp"

namespace gd::vision {

struct Blob {
  double col_px = 0, row_px = 0;
  int pixels = 0;
};

// A pixel belongs to a marker when green exceeds both red and blue by `margin` and is at least `min_green`.
std::vector<Blob> find_green_leds(const RgbView& img, int margin = 80, int min_green = 120);

}  // namespace gd::vision
