// Curb detection (thesis Alg 6.1, 6.2): the curb's colour in a ground grid beside the dog, the inner
// boundary point of each grid row, a robust line fit through their ground positions (eqs 6.1, 6.6), and
// the saturation threshold chosen by the smallest fitting error.
#pragma once
#include <array>
#include <cstdint>

#include "color_kernels.hpp"
#include "ground_matching.hpp"
#include "image_view.hpp"
#include "pano_calibration.hpp"
#include "perception_types.hpp"

namespace gd::vision {

// The curb task's window, on the ground in the vehicle frame: rows ahead (x), lateral samples outward
// from the dog toward the curb side.
struct CurbWindowSpec {
  double x0_m = 0.9, x1_m = 2.5, dx_m = 0.02;
  double lat0_m = 0.05, lat1_m = 1.9, dlat_m = 0.01;
  int side = +1;  // +1: the curb is on the left (y > 0), -1: on the right
};

// Ground grid -> Mirror A pixel, built once per window from the calibration (the per-task table). The
// boundary scan walks each row from the dog outward, like the thesis's row-by-row scan, but on the
// ground so that one step is one centimetre everywhere.
class CurbGrid {
 public:
  static constexpr int kRows = 128, kCols = 256;
  void build(const PanoCalibration& cal, const CurbWindowSpec& spec);
  const CurbWindowSpec& spec() const { return spec_; }
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  std::int32_t pixel(int r, int c) const { return pix_[static_cast<std::size_t>(r) * kCols + c]; }  // col + row * width, -1: unseen
  // The same ground point in Mirror B (for the gray curb's height check), -1: unseen.
  std::int32_t pixel_b(int r, int c) const { return pix_b_[static_cast<std::size_t>(r) * kCols + c]; }
  // The box of Mirror B's pixels the grid uses, with the 5x5 neighbourhoods of the height check.
  PixelWindow window_b() const { return win_b_; }
  int width_px() const { return width_; }
  int height_px() const { return height_; }

 private:
  CurbWindowSpec spec_;
  int rows_ = 0, cols_ = 0, width_ = 0, height_ = 0;
  PixelWindow win_b_;
  std::array<std::int32_t, kRows * kCols> pix_{}, pix_b_{};
};

struct CurbParams {
  HueSatRange color{340, 25, 0.35f, 1.0f, false};  // learned from a sample while teaching
  int steps = 5;                 // dynamic threshold: this many values of the separating S bound
  float s_spread = 0.5f;         // tried between (1 - s_spread) and (1 + s_spread) times the learned bound
  int run = 3;                   // consecutive curb samples that make a boundary
  double inlier_m = 0.02;        // robust fit: residual that counts as an inlier
  double min_span_m = 0.5;       // inliers must cover this much of the window's length
  int min_points = 12;
  double min_distance_m = 0.25;  // a line nearer the vehicle centre is a silhouette's edge (the body is 0.19 m wide each side)
  // Learned brightness of the curb over the sidewalk's beside it (same light, so shade does not change
  // it). Separates a gray curb from the dark road seen through a gap. 0..1e9: not used.
  float intensity_ratio_min = 0.0f, intensity_ratio_max = 1e9f;
  // ... but a run darker than that range is the curb's face in shade when its lit top follows within
  // face_reach of the run's lateral (plus 2 cm): a face of height h seen from a focus at f covers
  // h / (f - h) of its distance on the ground (0.18 for a 0.15 m curb and a 1 m focus). 0: not used.
  // On since session 25 (docs/perception.md, "A face in shade"): the curb's ends beside a driveway
  // fooled it at first. At a gap's start (stress 1003's teaching) face rows along a radial line bridged
  // the curb and the gap's edge: face rows in a minority must make a line of their own (half a curb
  // line's points and span, so that the curb's start beside a gap's end still does).
  double face_reach = 0.25;
  // A gray curb's colour does not tell it from the road seen through a gap (a driveway): its height
  // does. Just beyond a raised curb's inner line the two mirrors see different things (Mirror A already
  // the top, Mirror B still the face; then A the road, B the top), on flat ground the same. Below this
  // share of rows with such a step the line is the sidewalk's edge, not a curb. 0: not checked.
  double step_min_share = 0.08;
  // ... and a raised curb's inner line has its top's outer edge beyond it: below this share of the line's
  // rows with contrast beyond it, the line is a flat edge with the road behind (a driveway's).
  double step_min_contrast_share = 0.4;
  // ... and flat ground's shifts are as often outward as inward: more than this share of the rows with
  // a shift having it outward is no raised line either (curb_detector.cpp, step_share).
  double step_max_outward_share = 0.22;
  // A gray curb's boundary that jumps by more than this between neighbouring stretches of rows (the
  // medians of 5 rows either side) is two things: beside a gap's end, the gap's sidewalk edge and the
  // curb 0.15 m nearer. Each stretch is then fitted and height-checked alone, the longest first.
  double boundary_jump_m = 0.08;
  // A gray curb's line refused by the height check is often a flat one nearer than the curb (a shadow
  // band's edge on the sidewalk reads gray too): its rows are scanned again beyond the end of their gray
  // run, at most this many times. Through a gap the gray runs on to the window's end: nothing beyond.
  int looks_beyond_flat = 2;
  // ... and a line found so must hold this share of the grid's rows: a curb seen past a shadow's edge
  // runs through the window, while past a refused real curb line the scan finds short pieces on its
  // top and beyond, 0.2 m out, whose step is real (stress 1009's teaching, session 23: 14-48 of 81 rows).
  double beyond_min_row_share = 0.8;
};

struct CurbResult {
  DetectionStatus status;
  double heading_rad = 0;   // the curb line's direction from the vehicle's x axis (eq 6.6's slope angle)
  double distance_m = 0;    // perpendicular distance from the vehicle centre to the inner curb line
  double slope = 0, offset_m = 0;  // lateral (outward) = slope * x + offset
  double rms_m = 0;
  int points = 0, inliers = 0;
  float s_bound = 0;        // the separating saturation bound chosen
  float step_share = -1;    // gray curb: share of rows where the mirrors see a step beyond the line (-1: not checked)
  int flat_refused = 0;     // gray curb: flat lines refused nearer than the one returned (looks_beyond_flat)
};

// Scratch: per-sample saturation bytes of one frame.
struct CurbScratch {
  std::array<std::uint8_t, CurbGrid::kRows * CurbGrid::kCols> s8{};
  std::array<std::uint8_t, CurbGrid::kRows * CurbGrid::kCols> i8{};  // mean intensity of the sample
  std::array<float, CurbGrid::kRows> px{}, py{};
  // Per grid row, the boundary's lateral position at the level being scanned and at the best fit's
  // (NaN: none in that row): the gray curb's height check reads only the rows of the line it checks.
  std::array<float, CurbGrid::kRows> row_lat{}, best_row_lat{};
  // Per boundary point of the level being scanned (the order of px / py): its grid row, and whether
  // the face rule found it.
  std::array<std::int16_t, CurbGrid::kRows> pt_row{};
  std::array<bool, CurbGrid::kRows> pt_face{};
  // Per grid row, the first column scanned (beyond a refused flat line's gray run; 0 at first).
  std::array<std::int16_t, CurbGrid::kRows> start_col{};
};

CurbResult detect_curb(const RgbView& img, const CurbGrid& grid, const CurbParams& p, CurbScratch& scratch);

}  // namespace gd::vision
