// Checkerboard corners with OpenCV: findChessboardCornersSB first, the classic detector as fallback.
#include "checkerboard.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace gd::vision {

CornerDetection find_checkerboard(const RgbView& img, int cols, int rows) {
  CornerDetection out;
  const cv::Mat rgb(img.height_px, img.width_px, CV_8UC3, const_cast<std::uint8_t*>(img.data), static_cast<std::size_t>(img.stride_bytes));
  cv::Mat gray;
  cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY);
  const cv::Size pattern(cols, rows);
  std::vector<cv::Point2f> c;
  if (cv::findChessboardCornersSB(gray, pattern, c, cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY)) {
    out.method = "sector-based";
  } else {
    cv::Mat eq;
    cv::equalizeHist(gray, eq);
    for (const cv::Mat* g : {&gray, &eq}) {
      if (cv::findChessboardCorners(*g, pattern, c, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FILTER_QUADS)) {
        cv::cornerSubPix(gray, c, cv::Size(5, 5), cv::Size(-1, -1), cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 0.01));
        out.method = g == &gray ? "classic" : "classic, equalized";
        break;
      }
      c.clear();
    }
  }
  if (c.size() != static_cast<std::size_t>(cols * rows)) return out;
  out.found = true;
  for (const cv::Point2f& p : c) out.pixel.emplace_back(p.y, p.x);
  return out;
}

}  // namespace gd::vision
