// The learning tasks of teaching (Alg 3.4 step 3): a landmark's position and the vehicle pose to see it
// from (Alg 3.2, eq 3.9), and a fixed obstacle from pairs of image points the trainer clicked in the two
// mirrors (Alg 3.3, eq 3.10).
#pragma once
#include <span>
#include <string>

#include "localization.hpp"
#include "path_map.hpp"
#include "vision/pano_calibration.hpp"

namespace gd::mission {

struct LandmarkObservation {
  Pose2 vehicle_gcs;  // the (odometry) pose the image was taken from
  Vec2 landmark_v;    // the detector's landmark position in the vehicle frame
};

struct LearnedLandmark {
  Vec2 position_gcs;     // eq 3.9: the mean of the observations that agree with their median
  Pose2 vehicle_pose;    // Step 9-10: the recorded position nearest the landmark, the median orientation there
  double spread_m = 0;   // RMS distance of all observations from the position (the trainer sees it)
  int observations = 0, positions = 0;
  int agreeing = 0;      // observations within agree_m of their median (all of them when under half agree)
};

// Positions within same_position_m of each other count as one vehicle position (several orientations
// and images there). Observations farther than agree_m from the median position are left out of the
// mean unless fewer than half agree. False with a reason when there are no observations.
bool learn_landmark(std::span<const LandmarkObservation> obs, LearnedLandmark& out, std::string& why, double same_position_m = 0.05,
                    double agree_m = 0.05);

struct ClickedPair {
  double col_a_px = 0, row_a_px = 0;  // the point in Mirror A
  double col_b_px = 0, row_b_px = 0;  // the same point in Mirror B
};

// Alg 3.3: each pair's stereo point (the mirrors share the azimuth; a pair whose azimuths differ by more
// than max_azimuth_deg is not one point and refuses the whole set), dropped to the ground, in the GCS
// from the vehicle pose; the mean (eq 3.10).
bool fixed_obstacle_from_points(const vision::PanoCalibration& cal, const Pose2& vehicle_gcs, std::span<const ClickedPair> pairs, Vec2& obs_gcs,
                                std::string& why, double max_azimuth_deg = 2.0);

}  // namespace gd::mission
