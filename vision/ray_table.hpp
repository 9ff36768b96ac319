// Per-pixel rays in the vehicle frame, built once from a calibration: for every pixel its mirror, the
// horizontal bearing psi and the elevation eps of its ray from that mirror's focus (x forward, y left, z up).
// psi is eq 5.9's one parameter: every point of a vertical line has the same psi from a focus.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "pano_tables.hpp"

namespace gd::vision {

constexpr double kRayUnitDeg = 0.01;  // psi and eps in 1/100 deg
constexpr double kRayUnitRad = kRayUnitDeg * 3.14159265358979323846 / 180.0;
// Half-degree bearing cells over the full turn (0..719) of a psi_q in (-18000, 18000]: the obstacle
// detector's radial scan and its vertical-edge cue tally by them (about 1.3 cm across at 1.5 m, finer
// than Mirror A's pixels there).
constexpr int kBearingCells = 720;
constexpr int bearing_cell(int psi_q) { return std::clamp((psi_q + 18000) / 50, 0, kBearingCells - 1); }
static_assert(bearing_cell(18000) == kBearingCells - 1 && bearing_cell(-17999) == 0 && bearing_cell(0) == 360);

struct VehicleRayTable {
  int width_px = 0, height_px = 0;
  Eigen::Vector3d focus_v[3];  // index by Mirror: F_a and F_b in the vehicle frame
  double center_col_px = 0, center_row_px = 0;  // image of the optical axis
  std::array<std::uint8_t, kMaxPixels> mirror{};
  std::array<std::int16_t, kMaxPixels> psi_q{};  // bearing, (-18000, 18000]
  std::array<std::int16_t, kMaxPixels> eps_q{};  // elevation, negative toward the ground

  // From the inverse table built from `cal`; allocation-free.
  void build(const InversePanoTable& inv, const PanoCalibration& cal);
  int index(int col, int row) const { return row * width_px + col; }
  Mirror mirror_at(int i) const { return static_cast<Mirror>(mirror[i]); }
  double psi_rad(int i) const { return psi_q[i] * kRayUnitRad; }
  double eps_rad(int i) const { return eps_q[i] * kRayUnitRad; }
  // Ground point (z_V = 0) of pixel i's ray (eq 6.1); false when the ray does not go down.
  bool ground_point(int i, Eigen::Vector2d& xy_v) const {
    const double eps = eps_rad(i);
    if (eps > -1e-3) return false;
    const Eigen::Vector3d& f = focus_v[mirror[i]];
    const double range = f.z() / std::tan(-eps);
    const double psi = psi_rad(i);
    xy_v = {f.x() + range * std::cos(psi), f.y() + range * std::sin(psi)};
    return true;
  }
};
static_assert(sizeof(VehicleRayTable) < 10u * 1024 * 1024, "the ray table must stay below 10 MiB");

}  // namespace gd::vision
