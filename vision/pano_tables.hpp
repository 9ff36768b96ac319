// Fixed-size lookup tables built from a calibration: the pano-mapping tables of thesis Fig 3.3 (elevation,
// azimuth -> pixel) per mirror, and the inverse per-pixel table (pixel -> mirror, elevation, azimuth) that
// the vision kernels use. Sizes and quantization are in docs/calibration.md.
#pragma once
#include <array>
#include <cstdint>

#include "pano_calibration.hpp"

namespace gd::vision {

constexpr int kMaxImageWidth = 1600, kMaxImageHeight = 1200;
constexpr int kMaxPixels = kMaxImageWidth * kMaxImageHeight;

// Elevation in units of 1/200 deg (int16: +-163 deg), azimuth in 1/65536 of a turn.
constexpr double kElevUnitRad = (1.0 / 200.0) * 3.14159265358979323846 / 180.0;
constexpr double kAzimUnitRad = 2 * 3.14159265358979323846 / 65536.0;

struct InversePanoTable {
  int width_px = 0, height_px = 0;
  std::array<std::uint8_t, kMaxPixels> mirror{};    // Mirror: 0 none, 1 A, 2 B
  std::array<std::int16_t, kMaxPixels> elev_q{};
  std::array<std::uint16_t, kMaxPixels> azim_q{};

  // Fills the table for the calibration's image size (asserts it fits). Allocation-free; call at start-up.
  void build(const PanoCalibration& cal);
  Mirror lookup(int col, int row, double& alpha_rad, double& theta_rad) const {
    const int i = row * width_px + col;
    alpha_rad = elev_q[i] * kElevUnitRad;
    theta_rad = azim_q[i] * kAzimUnitRad;
    return static_cast<Mirror>(mirror[i]);
  }
};
static_assert(sizeof(InversePanoTable) < 10u * 1024 * 1024, "inverse table must stay below 10 MiB");

// Thesis Fig 3.3: for azimuth theta_i (0.5 deg steps) and elevation alpha_j (kElevSteps over the
// mirror's calibrated range), the image point, in 1/8 px fixed point.
struct PanoMappingTable {
  static constexpr int kAzimSteps = 720, kElevSteps = 256;
  double alpha0_rad = 0, dalpha_rad = 0;
  std::array<std::array<std::int16_t, 2>, kAzimSteps * kElevSteps> uv_8{};  // (col, row) * 8

  void build(const PanoCalibration& cal, Mirror m);
  // Nearest entry; false outside the elevation range.
  bool lookup(double alpha_rad, double theta_rad, double& col, double& row) const;
};
static_assert(sizeof(PanoMappingTable) < 1u * 1024 * 1024, "a pano-mapping table must stay below 1 MiB");

}  // namespace gd::vision
