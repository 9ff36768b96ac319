// Calibration of a real omni-camera from checkerboard views (Scaramuzza/OCamCalib model family): linear
// estimate of the board poses and the polynomial (Scaramuzza et al. 2006), image centre by search, then
// Levenberg-Marquardt over centre, affine terms, polynomial and every pose.
#pragma once
#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "ocam_model.hpp"

namespace gd::vision {

struct BoardView {
  std::string name;
  std::vector<Eigen::Vector2d> board_mm;  // (X, Y) on the board plane
  std::vector<Eigen::Vector2d> pixel;     // (row, col), 0-based
};

struct BoardPose {
  Eigen::Vector3d rvec = Eigen::Vector3d::Zero();  // axis-angle, board -> camera
  Eigen::Vector3d t_mm = Eigen::Vector3d::Zero();
};

struct OcamCalibration {
  bool ok = false;
  std::string reason;
  OcamModel model;
  std::vector<BoardPose> poses;          // one per view
  double rms_px = 0;                     // per-point Euclidean RMS over all views
  std::vector<double> view_rms_px;
  int iterations = 0;
};

// Reprojection residuals (d_row, d_col) of one view under a model and pose.
double view_rms(const OcamModel& m, const BoardPose& pose, const BoardView& v);

OcamCalibration calibrate_ocam(std::span<const BoardView> views, int width_px, int height_px, int degree = 4);

}  // namespace gd::vision
