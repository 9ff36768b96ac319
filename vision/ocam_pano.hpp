// The same pano-mapping tables from an OCamCalib model: a one-mirror calibration whose radial function is
// the elevation of the model's rays, so PanoMappingTable and InversePanoTable work unchanged.
#pragma once
#include "ocam_model.hpp"
#include "pano_calibration.hpp"

namespace gd::vision {

// Elevation of the ray (x, y, f(rho)) above the plane normal to the optical axis, positive toward the side
// the centre ray looks at (-z for OCamCalib's a0 < 0). The affine terms (c, d, e) are not in the radial
// table; they are within 2e-4 of the identity for the published cameras (0.1 px at the image edge).
double ocam_elevation_rad(const OcamModel& m, double rho_px);

// Fails (model_a invalid) if the elevation is not monotonic over [0, rho_max].
PanoCalibration pano_from_ocam(const OcamModel& m, double rho_max_px, int degree = 6);

}  // namespace gd::vision
