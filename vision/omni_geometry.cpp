// Two-mirror geometry: law-of-sines stereo, ray-ground intersection, intersection of two vertical planes.
#include "omni_geometry.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace gd::vision {
namespace {
// Axes of the mirror frame in the vehicle frame for a slant g (docs/optics.md section 5).
void axes(const MountConfig& m, Eigen::Vector3d& ex, Eigen::Vector3d& ey, Eigen::Vector3d& ez) {
  const double g = m.slant_rad;
  ez = {std::cos(g), 0, std::sin(g)};
  ey = {std::sin(g), 0, -std::cos(g)};
  ex = ey.cross(ez);
}
}  // namespace

Eigen::Vector3d direction_m(double a, double th) { return {std::cos(a) * std::cos(th), std::cos(a) * std::sin(th), std::sin(a)}; }

Eigen::Vector3d mirror_dir_to_vehicle(const MountConfig& m, const Eigen::Vector3d& d) {
  Eigen::Vector3d ex, ey, ez;
  axes(m, ex, ey, ez);
  return ex * d.x() + ey * d.y() + ez * d.z();
}

Eigen::Vector3d mirror_to_vehicle(const MountConfig& m, const Eigen::Vector3d& p) {
  return Eigen::Vector3d(m.forward_m, 0, m.height_m) + mirror_dir_to_vehicle(m, p);
}

Eigen::Vector3d vehicle_to_mirror(const MountConfig& m, const Eigen::Vector3d& p) {
  Eigen::Vector3d ex, ey, ez;
  axes(m, ex, ey, ez);
  const Eigen::Vector3d q = p - Eigen::Vector3d(m.forward_m, 0, m.height_m);
  return {q.dot(ex), q.dot(ey), q.dot(ez)};
}

bool stereo_point_m(const MountConfig& m, double aa, double ab, double th, Eigen::Vector3d& p) {
  const double s = std::sin(aa - ab);
  if (s <= 1e-9) return false;
  const double d = m.baseline_m * std::cos(ab) / s;  // eq 2.2 with sin(90 + alpha_b) = cos(alpha_b)
  p = d * direction_m(aa, th);
  return true;
}

bool ground_point_v(const MountConfig& m, bool mirror_b, double a, double th, Eigen::Vector2d& xy) {
  const Eigen::Vector3d f = mirror_to_vehicle(m, mirror_b ? focus_b_m(m) : Eigen::Vector3d::Zero());
  const Eigen::Vector3d d = mirror_dir_to_vehicle(m, direction_m(a, th));
  if (d.z() >= -1e-6) return false;
  const double t = -f.z() / d.z();
  xy = {f.x() + t * d.x(), f.y() + t * d.y()};
  return true;
}

namespace {
// Normal (in the ground plane) of the vertical plane through the focus that best contains the directions:
// minimise sum (n . d_i)^2 over unit n = (cos phi, sin phi): the smallest eigenvector of the 2x2 scatter.
bool vertical_plane_normal(const MountConfig& m, std::span<const Eigen::Vector3d> dirs_m, Eigen::Vector2d& n) {
  if (dirs_m.size() < 2) return false;
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
  for (const auto& d : dirs_m) {
    const Eigen::Vector3d v = mirror_dir_to_vehicle(m, d);
    const Eigen::Vector2d h(v.x(), v.y());
    S += h * h.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(S);
  n = es.eigenvectors().col(0);
  return true;
}
}  // namespace

bool vertical_line_v(const MountConfig& m, std::span<const Eigen::Vector3d> da, std::span<const Eigen::Vector3d> db, Eigen::Vector2d& xy) {
  Eigen::Vector2d na, nb;
  if (!vertical_plane_normal(m, da, na) || !vertical_plane_normal(m, db, nb)) return false;
  const Eigen::Vector3d fa = mirror_to_vehicle(m, Eigen::Vector3d::Zero()), fb = mirror_to_vehicle(m, focus_b_m(m));
  Eigen::Matrix2d A;
  A << na.x(), na.y(), nb.x(), nb.y();
  const double det = A.determinant();
  if (std::abs(det) < 0.02) return false;  // planes within ~1 deg of parallel
  const Eigen::Vector2d b(na.dot(Eigen::Vector2d(fa.x(), fa.y())), nb.dot(Eigen::Vector2d(fb.x(), fb.y())));
  xy = A.inverse() * b;
  return true;
}

Eigen::Vector2d vehicle_to_global(const Eigen::Vector3d& pose, const Eigen::Vector2d& p) {
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  return {c * p.x() - s * p.y() + pose.x(), s * p.x() + c * p.y() + pose.y()};
}

Eigen::Vector2d global_to_vehicle(const Eigen::Vector3d& pose, const Eigen::Vector2d& p) {
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  const double dx = p.x() - pose.x(), dy = p.y() - pose.y();
  return {c * dx + s * dy, -s * dx + c * dy};
}

}  // namespace gd::vision
