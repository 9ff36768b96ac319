// Inner-corner detection of a checkerboard in (strongly distorted) omni or fisheye images.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "image_view.hpp"

namespace gd::vision {

struct CornerDetection {
  bool found = false;
  std::string method;                  // which detector found the board
  std::vector<Eigen::Vector2d> pixel;  // (row, col), 0-based, sub-pixel, row-major over the inner-corner grid
};

// cols x rows counts inner corners. Tries OpenCV's sector-based detector (robust to distortion), then the
// classic detector with adaptive thresholds on the image and on a contrast-equalized copy, refining with
// cornerSubPix.
CornerDetection find_checkerboard(const RgbView& img, int cols, int rows);

}  // namespace gd::vision
