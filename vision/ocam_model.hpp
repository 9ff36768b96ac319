// The Scaramuzza/OCamCalib omnidirectional camera model: pixel offset (x, y) back-projects to the ray
// (x, y, f(rho)), f(rho) = a0 + a1 rho + ... + aN rho^N (a1 = 0), and pixel = [c d; e 1] [x; y] + centre,
// where x runs along image ROWS (the toolbox's convention). Pixels here are 0-based.
#pragma once
#include <Eigen/Core>
#include <array>

namespace gd::vision {

struct OcamModel {
  static constexpr int kMaxDegree = 6;
  int degree = 4;
  std::array<double, kMaxDegree + 1> a{};  // a0 .. aN
  double center_row_px = 0, center_col_px = 0;
  double c = 1, d = 0, e = 0;
  int width_px = 0, height_px = 0;

  double f(double rho) const;
  // Camera-frame point -> pixel (row, col). False if no positive root of f(rho) = (Mz / |Mxy|) rho exists
  // within the search range.
  bool world_to_cam(const Eigen::Vector3d& m, double& row, double& col) const;
  // Pixel -> ray (not normalized): (x, y, f(rho)).
  Eigen::Vector3d cam_to_world(double row, double col) const;
};

}  // namespace gd::vision
