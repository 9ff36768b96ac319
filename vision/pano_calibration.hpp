// Pano-mapping calibration of both mirrors (thesis section 3.2, Alg 3.1, done by least squares): the image
// centre from the rings, known points from LED markers or a trainer's points file, one radial model per mirror.
#pragma once
#include <span>
#include <string>
#include <vector>

#include "image_view.hpp"
#include "mirror_rings.hpp"
#include "omni_geometry.hpp"
#include "radial_model.hpp"

namespace gd::vision {

enum class Mirror : std::uint8_t { none = 0, a = 1, b = 2 };

struct PanoCalibration {
  int width_px = 0, height_px = 0;
  double center_col_px = 0, center_row_px = 0;
  double rim_a_px = 0, rim_b_px = 0;
  RadialModel model_a, model_b;
  MountConfig mount;
  double rms_a_px = 0, rms_b_px = 0;
  std::vector<int> outliers_a, outliers_b;  // ids of the known points left out, per mirror

  bool valid() const { return model_a.valid() && model_b.valid(); }
  // Pixel -> mirror, elevation (from that mirror's focus) and azimuth; Mirror::none outside the
  // calibrated rings (beyond the outermost or innermost known point of that mirror).
  Mirror pixel_to_ray(double col, double row, double& alpha_rad, double& theta_rad) const;
  // Elevation and azimuth -> pixel through one mirror's model.
  bool ray_to_pixel(Mirror m, double alpha_rad, double theta_rad, double& col, double& row) const;
};

// A known point: where the trainer saw it in the image and where it is (vehicle frame at the calibration pose).
struct KnownPoint {
  int id = -1;
  double col_px = -1, row_px = -1;   // < 0: not seen in this mirror
  double x_m = 0, y_m = 0, z_m = 0;  // vehicle frame (x forward, y left, z up)
};

struct CalibrationResult {
  bool ok = false;
  std::string reason;
  PanoCalibration cal;
  int matched_a = 0, matched_b = 0;  // known points used per mirror (before outlier removal)
};

struct CalibrationOptions {
  int degree_a = 5, degree_b = 5;
  MountConfig mount;
  // Elevations each mirror can see at all, from the mirror design (docs/optics.md section 4, with margin):
  // a surveyed point outside them is not looked for in that mirror.
  double design_alpha_a_deg[2] = {3.0, 46.0};
  double design_alpha_b_deg[2] = {-22.0, 80.0};
};

// From image points already paired with world points, per mirror (a points file).
CalibrationResult calibrate_from_points(const MirrorRings& rings, int width_px, int height_px, std::span<const KnownPoint> in_a,
                                        std::span<const KnownPoint> in_b, const CalibrationOptions& opt);

// From an image of the calibration site: rings, green LED markers, matched to the surveyed positions by
// azimuth (which the mirrors preserve) and by the order of elevation along each azimuth.
CalibrationResult calibrate_from_leds(const RgbView& img, std::span<const KnownPoint> survey, const CalibrationOptions& opt);

}  // namespace gd::vision
