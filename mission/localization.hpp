// Odometry calibration (thesis §4.2.2, Alg 4.1): the heading from the curb line (eq 4.1) and then the
// position from a landmark whose map position is known (eq 4.2). Both equations are derived here in our
// frames (vehicle x forward, y left; GCS counter-clockwise); docs/mission.md shows the thesis's typos.
#pragma once
#include <span>

#include "path_map.hpp"

namespace gd::mission {

struct Vec2 {
  double x = 0, y = 0;
};

// One front sonar reading, vehicle frame: the point on the transducer's axis at the measured range (where
// the firmware puts the echo) and the transducer itself. The reflector is the nearest surface inside the
// cone, so anywhere on that range's arc within half_beam_rad of the axis.
struct NearEcho {
  Vec2 at_v, from_v;
  double half_beam_rad = 0;
  // false: the beam ranged nothing out to at_v (its maximum range): what stood inside it has gone.
  bool echoed = true;
  // The arc's point at `frac` of the half beam (-1: the cone's clockwise edge, 0: the axis, 1: the other).
  Vec2 arc(double frac) const;
};

// The curb's direction in the GCS is fixed: taught heading + taught curb angle = true heading + measured
// curb angle. Returns the true heading (eq 4.1: P_th' = P_th - (theta' - theta)), wrapped to (-pi, pi].
double heading_from_curb(double taught_heading_rad, double taught_curb_angle_rad, double measured_curb_angle_rad);

// A landmark at map position c_gcs, measured at l_v in the vehicle frame, with the vehicle's true
// heading h: the vehicle is at c - R(h) l (eq 4.2).
Vec2 position_from_landmark(const Vec2& c_gcs, const Vec2& l_v, double heading_rad);
// The points within agree_m of the points' component-wise median: their mean into `mean`, their number
// returned (0 for no points). A stray landmark sighting is left out so, in teaching and in a fix.
int agreeing_mean(std::span<const Vec2> pts, double agree_m, Vec2& mean);

// Wraps an angle to (-pi, pi].
double wrap_angle(double a_rad);

// Rigid 2D poses: compose(a, b) is b expressed in a's frame taken to a's parent; inverse(a) undoes a.
Pose2 compose(const Pose2& a, const Pose2& b);
Pose2 inverse(const Pose2& a);
Vec2 to_vehicle(const Pose2& vehicle, const Vec2& p);  // a point of the pose's frame into the vehicle frame
Vec2 to_parent(const Pose2& vehicle, const Vec2& v);   // a vehicle-frame point into the pose's frame

// A straight curb line in a frame: direction dir_rad and offset n . q for its points q, n = (-sin, cos).
struct Line2 {
  double dir_rad = 0, offset_m = 0;
};
// The line a detector saw from pose p: its heading in the vehicle frame and the distance from the vehicle
// centre, on side (+1 left). And back: what the detector should see of a known line from p.
Line2 line_from_measurement(const Pose2& p, double curb_heading_rad, double curb_distance_m, int side);
void measure_line(const Line2& l, const Pose2& p, int side, double& curb_heading_rad, double& curb_distance_m);

// The pose estimate: est = correction o odometry. A fix (heading or position) changes the correction so
// that the estimate at the odometry pose of that moment becomes the fixed one; odometry itself is never
// touched (it is the base's).
class PoseEstimate {
 public:
  Pose2 estimate(const Pose2& odometry) const { return compose(corr_, odometry); }
  void set(const Pose2& odometry, const Pose2& est) { corr_ = compose(est, inverse(odometry)); }
  void reset() { corr_ = {}; }
  const Pose2& correction() const { return corr_; }

 private:
  Pose2 corr_;
};

}  // namespace gd::mission
