// Building the per-pixel vehicle-frame ray table from the inverse pano table.
#include "ray_table.hpp"

#include <cassert>

#include "omni_geometry.hpp"

namespace gd::vision {

void VehicleRayTable::build(const InversePanoTable& inv, const PanoCalibration& cal) {
  const MountConfig& mount = cal.mount;
  center_col_px = cal.center_col_px;
  center_row_px = cal.center_row_px;
  assert(inv.width_px * inv.height_px <= kMaxPixels);
  width_px = inv.width_px;
  height_px = inv.height_px;
  focus_v[0] = Eigen::Vector3d::Zero();
  focus_v[1] = mirror_to_vehicle(mount, Eigen::Vector3d::Zero());
  focus_v[2] = mirror_to_vehicle(mount, focus_b_m(mount));
  const int n = width_px * height_px;
  for (int i = 0; i < n; ++i) {
    mirror[i] = inv.mirror[i];
    if (inv.mirror[i] == 0) { psi_q[i] = 0; eps_q[i] = 0; continue; }
    const Eigen::Vector3d d = mirror_dir_to_vehicle(mount, direction_m(inv.elev_q[i] * kElevUnitRad, inv.azim_q[i] * kAzimUnitRad));
    const double psi = std::atan2(d.y(), d.x()), eps = std::atan2(d.z(), std::hypot(d.x(), d.y()));
    psi_q[i] = static_cast<std::int16_t>(std::lround(psi / kRayUnitRad));
    eps_q[i] = static_cast<std::int16_t>(std::lround(eps / kRayUnitRad));
  }
}

}  // namespace gd::vision
