// Alg 3.2 (landmark and pose) and Alg 3.3 (fixed obstacle) of the learning process.
#include "teach_tasks.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "vision/omni_geometry.hpp"

namespace gd::mission {
namespace {
std::string pair_msg(std::size_t i, const char* what) {
  std::string m = "pair ";
  m += std::to_string(i);
  m += ": ";
  m += what;
  return m;
}
Vec2 to_global(const Pose2& p, const Vec2& v) {
  const double c = std::cos(p.heading_rad), s = std::sin(p.heading_rad);
  return {p.x_m + c * v.x - s * v.y, p.y_m + s * v.x + c * v.y};
}
}  // namespace

bool learn_landmark(std::span<const LandmarkObservation> obs, LearnedLandmark& out, std::string& why, double same_m) {
  if (obs.empty()) {
    why = "no landmark observations";
    return false;
  }
  double sx = 0, sy = 0;
  for (const LandmarkObservation& o : obs) {
    const Vec2 g = to_global(o.vehicle_gcs, o.landmark_v);
    sx += g.x;
    sy += g.y;
  }
  const double n = static_cast<double>(obs.size());
  out.position_gcs = {sx / n, sy / n};
  double e2 = 0;
  for (const LandmarkObservation& o : obs) {
    const Vec2 g = to_global(o.vehicle_gcs, o.landmark_v);
    e2 += (g.x - out.position_gcs.x) * (g.x - out.position_gcs.x) + (g.y - out.position_gcs.y) * (g.y - out.position_gcs.y);
  }
  out.spread_m = std::sqrt(e2 / n);
  out.observations = static_cast<int>(obs.size());
  // Step 9: the recorded vehicle position nearest the landmark.
  std::size_t best = 0;
  double best_d = 1e300;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const double d = std::hypot(obs[i].vehicle_gcs.x_m - out.position_gcs.x, obs[i].vehicle_gcs.y_m - out.position_gcs.y);
    if (d < best_d) { best_d = d; best = i; }
  }
  // Distinct positions, and Step 10: the median orientation at the chosen one (angles around its first).
  constexpr std::size_t kMax = 256;
  std::array<double, kMax> headings{};
  std::size_t nh = 0;
  int positions = 0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    bool first = true;
    for (std::size_t j = 0; j < i; ++j)
      if (std::hypot(obs[i].vehicle_gcs.x_m - obs[j].vehicle_gcs.x_m, obs[i].vehicle_gcs.y_m - obs[j].vehicle_gcs.y_m) < same_m) { first = false; break; }
    positions += first;
    const bool here = std::hypot(obs[i].vehicle_gcs.x_m - obs[best].vehicle_gcs.x_m, obs[i].vehicle_gcs.y_m - obs[best].vehicle_gcs.y_m) < same_m;
    if (here && nh < kMax) headings[nh++] = wrap_angle(obs[i].vehicle_gcs.heading_rad - obs[best].vehicle_gcs.heading_rad);
  }
  std::sort(headings.begin(), headings.begin() + static_cast<long>(nh));
  out.positions = positions;
  out.vehicle_pose = {obs[best].vehicle_gcs.x_m, obs[best].vehicle_gcs.y_m, wrap_angle(obs[best].vehicle_gcs.heading_rad + headings[nh / 2])};
  return true;
}

bool fixed_obstacle_from_points(const vision::PanoCalibration& cal, const Pose2& pose, std::span<const ClickedPair> pairs, Vec2& obs, std::string& why,
                                double max_az_deg) {
  if (pairs.empty()) {
    why = "no point pairs";
    return false;
  }
  double sx = 0, sy = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const ClickedPair& p = pairs[i];
    double aa = 0, ta = 0, ab = 0, tb = 0;
    const vision::Mirror ma = cal.pixel_to_ray(p.col_a_px, p.row_a_px, aa, ta), mb = cal.pixel_to_ray(p.col_b_px, p.row_b_px, ab, tb);
    if (ma != vision::Mirror::a || mb != vision::Mirror::b) {
      why = pair_msg(i, "the points are not in Mirror A and Mirror B");
      return false;
    }
    const double dth = std::remainder(ta - tb, 2 * 3.14159265358979323846);
    if (std::abs(dth) * 180 / 3.14159265358979323846 > max_az_deg) {
      why = pair_msg(i, "the two points are not on the same azimuth (not the same point)");
      return false;
    }
    Eigen::Vector3d pm;
    if (!vision::stereo_point_m(cal.mount, aa, ab, ta - 0.5 * dth, pm)) {
      why = pair_msg(i, "the two rays do not meet in front of the camera");
      return false;
    }
    const Eigen::Vector3d pv = vision::mirror_to_vehicle(cal.mount, pm);
    const Vec2 g = to_global(pose, {pv.x(), pv.y()});  // dropped to the ground: the obstacle's footprint
    sx += g.x;
    sy += g.y;
  }
  obs = {sx / static_cast<double>(pairs.size()), sy / static_cast<double>(pairs.size())};
  return true;
}

}  // namespace gd::mission
