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

bool learn_landmark(std::span<const LandmarkObservation> obs, LearnedLandmark& out, std::string& why, double same_m, double agree_m) {
  if (obs.empty()) {
    why = "no landmark observations";
    return false;
  }
  // Eq 3.9's mean, over the observations that agree with their median (within agree_m): a stray one
  // (a person passing behind the pole, a reflection) moves a plain mean of eight by an eighth of its
  // error, and every fix at this landmark after it (default variant 1007's last pole: eight sightings
  // with a spread of 0.18 m; its fix moved the dog 11 cm, arriving 8.8 cm off, 1.3 cm without fixes).
  // Fewer than half agreeing: the mean of all, and the spread tells the trainer.
  constexpr std::size_t kMaxObs = 256;
  const std::size_t n_all = std::min(obs.size(), kMaxObs);
  std::array<Vec2, kMaxObs> g{};
  for (std::size_t i = 0; i < n_all; ++i) g[i] = to_global(obs[i].vehicle_gcs, obs[i].landmark_v);
  const std::span<const Vec2> pts(g.data(), n_all);
  int kept = agreeing_mean(pts, agree_m, out.position_gcs);
  if (2 * kept < static_cast<int>(n_all)) {
    double sx = 0, sy = 0;
    for (const Vec2& q : pts) {
      sx += q.x;
      sy += q.y;
    }
    kept = static_cast<int>(n_all);
    out.position_gcs = {sx / kept, sy / kept};
  }
  double e2 = 0;
  for (const Vec2& q : pts) e2 += (q.x - out.position_gcs.x) * (q.x - out.position_gcs.x) + (q.y - out.position_gcs.y) * (q.y - out.position_gcs.y);
  out.spread_m = std::sqrt(e2 / static_cast<double>(n_all));
  out.observations = static_cast<int>(obs.size());
  out.agreeing = kept;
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
