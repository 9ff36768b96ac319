// The obstacle detector's top-edge triangulation (internal to it): a step in intensity found along the
// radial line in both mirrors, placed in space by the two elevations.
//
// Why: a gray box whose face matches the ground leaves stereo seeds only on its top (the top's edges are
// where the two views disagree); their lowest pixels' rays meet the ground far behind the box (a top
// 0.4 m up at 1.4 m from a focus 1 m up: 2.3 m), and the gray growth cannot reach down a face darker
// than the top. The two mirrors' foci lie on the optical axis, so a point's two views lie on one radial
// line of the image (the epipolar line): the step under the seeds (the top's near edge over the face)
// found on both is where the two rays through it meet. The optical axis is slanted up (thesis Fig
// 2.8b), so the baseline F_a F_b is not vertical and the two rays' bearings differ: the rays are met in
// 3D, not by elevations alone (docs/perception.md, "The top edge triangulated").
#pragma once
#include "obstacle_detector.hpp"

namespace gd::vision {

struct TriangulatedStep {
  double range_m = 0;   // horizontal, from the optical axis (F_a's foot)
  double height_m = 0;  // above the ground
  double step = 0;      // Mirror A's step, intensity levels (0..255), toward higher elevation
  Eigen::Vector3d point_v{0, 0, 0};  // the step's place, vehicle frame
};

// From Mirror A's image pixel (a_col, a_row), looks along its radial line for steps and along the radial
// line through Mirror B's pixel (b_col, b_row) (the ground match of A's pixel: it sees the same ground
// point, so the same bearing) for the step with the same plateaus on both sides, and triangulates the
// pair. False when A has no step there, B none that matches, two matches disagree, or the point is not
// between min_h_m and max_h_m up and nearer than max_range_m. Allocation-free.
bool triangulate_step(const RgbView& img, const VehicleRayTable& rays, int a_col, int a_row, int b_col, int b_row, double min_h_m, double max_h_m,
                      double max_range_m, TriangulatedStep& out);

}  // namespace gd::vision
