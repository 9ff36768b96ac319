// Obstacle detection and localization (thesis Alg 6.5): a pixel of the obstacle window in Mirror A and its
// ground-matching pixel in Mirror B see the same ground point if nothing stands there; where their
// intensities differ, something does. Morphology removes specks, the obstacle's hue is learned from the
// detected points and grows the whole obstacle, and its bottom boundary gives its ground position.
//
// Beyond the stereo's reach (a uniform face is the same in both mirrors; a tall thing's top is above Mirror
// A's view), the standing-outline cue finds coloured or black things that rise to the top of the view with
// vertical sides (see ObstacleParams). Flat things (shadows, painted markings, a flush sewer cover) look the same from
// both mirrors and have no such outline: they are not obstacles. A low fixed obstacle (a sewer cover's 5 cm handles) gives too small a parallax to be seen:
// it is learned into the map by the trainer (thesis §3.6.2) and avoided from there.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cassert>
#include <cstdint>

#include "color_kernels.hpp"
#include "env_window.hpp"
#include "ground_matching.hpp"
#include "image_view.hpp"
#include "perception_types.hpp"
#include "ray_table.hpp"

namespace gd::vision {

// The ground matching table compiled for the per-frame kernel: each window pixel's Mirror B pixel as
// an image index and bilinear weights (x256), and the box of Mirror B's pixels that the window uses.
// Built once at start-up.
struct GroundRect {
  double near_m = 0.8, far_m = 3.0, half_width_m = 0.8;  // vehicle frame, ahead of the vehicle centre
  double far_ext_m = 5.0;  // beyond far_m, pixels up to here still take part (tall obstacles' tops)
};
class GroundMatchLut {
 public:
  void build(const GroundMatchTable& table, const VehicleRayTable& rays, const GroundRect& rect);
  const PixelWindow& window() const { return win_; }
  // index: Mirror B's image pixel; b_offset: the top-left of its 4x4 neighbourhood in window_b()'s
  // buffer (stride kWinMaxWidth), -1 when there is no match.
  // top_edge: within 3 px of the end of Mirror A's ground view (Mirror B's rim, or the corridor's far
  // limit), where a thing taller than that view leaves the image.
  struct Entry { std::int32_t index = -1; std::int32_t b_offset = -1; std::uint8_t fx = 0, fy = 0; bool top_edge = false; };
  const Entry& at(int c, int r) const { return e_[static_cast<std::size_t>(r) * kWinMaxWidth + c]; }
  // The same per pixel as flat planes (stride kWinMaxWidth) for the per-frame passes to stream:
  // flags (kMatched, kTopEdge, kParallaxPlane: the parallax cue reads Mirror B's view here) and b_offset
  // with 0 where there is no match (read, then masked by the flag).
  static constexpr std::uint8_t kMatched = 1, kTopEdge = 2, kParallaxPlane = 4;
  const std::uint8_t* flags_row(int r) const { return flags_.data() + static_cast<std::size_t>(r) * kWinMaxWidth; }
  const std::int32_t* b_offset_row(int r) const { return b_off_.data() + static_cast<std::size_t>(r) * kWinMaxWidth; }
  // The parallax cue's geometry per window pixel (stride kWinMaxWidth): the unit image direction (nx,
  // ny) in which the ground range from Mirror A's foot grows (the radial, epipolar, direction), how far
  // along it Mirror B's view of a point kParallaxRefM up on Mirror A's ray lands nearer in A's grid
  // through the match (ref_px, px; 0: no geometry here), the ray's ground point (vehicle frame, m), and
  // whether the pixel lies within kParallaxBorderPx of the matched region's edge. Pixels whose ray meets
  // the ground nearer than kParallaxNearM have no geometry: the top edge of a box 4-25 cm tall seen there
  // stands 1.15-1.55 m ahead, where the other cues found every low box of `eval perception` seeds 1-8
  // (docs/perception.md), and the window's near rows hold most of its pixels and of the cue's time.
  static constexpr double kParallaxRefM = 0.10;
  static constexpr double kParallaxNearM = 1.6;
  static constexpr int kParallaxBorderPx = 6;
  struct Parallax {
    float nx = 0, ny = 0, ref_px = 0, gx_m = 0, gy_m = 0;
    bool border = true;
  };
  const Parallax& parallax(int c, int r) const { return par_[static_cast<std::size_t>(r) * kWinMaxWidth + c]; }
  // Per window row, the column spans [c0, c1) that hold its kParallaxPlane pixels (c0 == c1: unused; a
  // row with more runs has its last span cover the rest).
  struct Span {
    std::int16_t c0 = 0, c1 = 0;
    void add(int c) {  // columns come in increasing order
      if (c0 == c1) c0 = static_cast<std::int16_t>(c);
      c1 = static_cast<std::int16_t>(c + 1);
    }
  };
  static constexpr int kPlaneSpans = 4;
  const std::array<Span, kPlaneSpans>& plane_spans(int r) const { return plane_spans_[static_cast<std::size_t>(r)]; }
  // Per window row, the columns [c0, c1) from its first kMatched pixel to its last (c0 == c1: none): the
  // stereo difference's pass visits only these (about half the window's pixels have no match).
  const Span& matched_span(int r) const { return matched_span_[static_cast<std::size_t>(r)]; }
  // The same clipped to [lo, hi) (lo <= c0 <= c1 <= hi): a pass that must not touch the window's first or
  // last column (a 3x3 reaching outside) asks for [1, width - 1).
  Span matched_span(int r, int lo, int hi) const { return clip(matched_span(r), lo, hi); }
  // The vertical-edge cue's geometry (obstacle_edges.cpp): each window pixel's cell of 0.5 x 0.5 deg in
  // bearing and elevation of Mirror A's ray, as (elevation cell << 8) | bearing cell counted from
  // edge_bearing0() (kNoCell: not Mirror A, not down, or outside the 256 bearing cells); per bearing cell
  // the highest and lowest elevation cell of those pixels (-1 / kEdgeCells: none).
  static constexpr int kEdgeCells = 256;
  static constexpr std::uint16_t kNoCell = 0xFFFF;
  const std::uint16_t* edge_cell_row(int r) const { return edge_cell_.data() + static_cast<std::size_t>(r) * kWinMaxWidth; }
  // Per window row, the columns [c0, c1) from its first pixel with a cell to its last, clipped to [lo, hi)
  // as matched_span: outside it every pixel is kNoCell, which the cue's passes skip.
  Span edge_span(int r, int lo, int hi) const { return clip(edge_span_[static_cast<std::size_t>(r)], lo, hi); }
  int edge_bearing0() const { return edge_b0_; }
  const std::array<std::int16_t, kEdgeCells>& edge_top() const { return edge_top_; }
  const std::array<std::int16_t, kEdgeCells>& edge_bottom() const { return edge_bot_; }
  // Per cell, how many of its pixels the cue's sparse pass samples (every other one of every other row).
  std::uint16_t edge_samples(std::size_t cell) const { return edge_samples_[cell]; }
  const GroundRect& rect() const { return rect_; }
  const PixelWindow& window_b() const { return win_b_; }
  int entries() const { return n_; }

 private:
  PixelWindow win_, win_b_;
  GroundRect rect_;
  int n_ = 0;
  std::array<Entry, kWinMaxPixels> e_{};
  std::array<std::uint8_t, kWinMaxPixels> flags_{};
  std::array<std::int32_t, kWinMaxPixels> b_off_{};
  std::array<Parallax, kWinMaxPixels> par_{};
  std::array<std::array<Span, kPlaneSpans>, kWinMaxHeight> plane_spans_{};
  std::array<Span, kWinMaxHeight> matched_span_{};
  std::array<std::uint16_t, kWinMaxPixels> edge_cell_{};
  std::array<Span, kWinMaxHeight> edge_span_{};
  std::array<std::int16_t, kEdgeCells> edge_top_{}, edge_bot_{};
  std::array<std::uint16_t, kEdgeCells * kEdgeCells> edge_samples_{};
  int edge_b0_ = 0;
  static Span clip(const Span& s, int lo, int hi) {
    assert(lo <= hi);
    const int c0 = std::clamp<int>(s.c0, lo, hi);
    return {static_cast<std::int16_t>(c0), static_cast<std::int16_t>(std::clamp<int>(s.c1, c0, hi))};
  }
  void build_parallax(const VehicleRayTable& rays);  // obstacle_parallax.cpp
  void build_edge_cells(const VehicleRayTable& rays);  // obstacle_edges.cpp
};

struct ObstacleParams {
  int diff_min = 8;          // intensity difference (0..255) that is not noise
  float diff_rel = 0.06f;     // ... or this fraction of the brighter of the two
  int min_area = 30;         // pixels of a seed component of the (unopened) difference mask
  double hue_tol_deg = 25;    // hue growth around the learned obstacle hue
  double min_growth_s = 0.10; // below this mean saturation the obstacle's hue is not used (gray)
  // The curb's learned colour (the route's; any_hue: none, a gray curb). The hue growth does not take
  // its pixels unless the obstacle's own colour is the curb's: a brown box's hue range holds a red curb's
  // hue, and a box standing before the curb in the image grew into it and was placed at the corridor's
  // edge where the curb crosses it.
  HueSatRange curb_colour{};
  // ... and when its colour is the curb's, so that the colour cannot tell them apart, a face found with
  // its sides (no stereo seeds: the standing outline, the vertical edges) grows only within its bearings
  // and this much beyond.
  double curb_coloured_margin_deg = 3.0;
  double gray_growth_tol = 0.12;       // ... and a gray one grows by brightness within this fraction of its seeds'
  double gray_growth_margin_deg = 0.5; // ... within its seeds' bearings and this much beyond (0 tol: no growth)
  bool gray_growth_local = true;       // ... and its 3x3 mean too, the mask opened 3x3 (not along a thin seam)
  double min_range_m = 0.3;
  double max_depth_m = 0.6;   // the deepest thing assumed: its extent's points lie no farther behind the nearest
  // The parallax cue (obstacle_parallax.hpp: a low thing's top edge, a band of parallax too thin for the
  // range test above). At a pixel where the ground hypothesis fails (the intensity difference), points
  // 4 to 32 cm up on Mirror A's ray are tried against Mirror B's view; a height of at least
  // parallax_min_h_m whose 3x3 absolute difference is below parallax_gain of the ground's is a candidate,
  // at an edge across the radial direction only (along it a shift changes nothing) and a step between
  // two plateaus (a thin joint, which B's coarser pixels alias, is not). Candidates are labelled; a
  // component counts with parallax_min_core pixels left by a 3x3 opening (since session 30; before, the
  // opened mask was labelled), parallax_min_area pixels standing in the corridor, not touching the
  // matched region's edge, and at most parallax_max_lateral_share of it beside the corridor (a curb that
  // crosses the corridor runs on beside it). Only where the ray meets the ground 1.6 m or farther
  // (GroundMatchLut::kParallaxNearM). On since session 29: over `eval perception --only obstacle` seeds
  // 1-8 it finds 11 more frames' obstacles (0 false alarms) for about 0.4 ms a frame (docs/perception.md).
  bool parallax_cue = true;
  double parallax_gain = 0.5;
  double parallax_min_h_m = 0.07;
  int parallax_min_grad = 6;            // mean |gradient along the radial direction| over the 3x3, levels/px
  double parallax_dir_ratio = 2.0;      // ... at least this times the gradient across it
  int parallax_min_step = 12;           // levels between the plateaus 3 px either side along it
  int parallax_min_area = 100;
  bool parallax_place = true;           // a gray thing by its seeds alone stands no farther than the seeds' measured foot
  int parallax_min_core = 30;           // pixels of a component left by a 3x3 opening; 0: the opened mask is the components
  double parallax_max_lateral_share = 0.2;
  // The standing-outline cue (for what the stereo difference cannot see: a uniform face is the same in
  // both mirrors, so only its top edge differs, and a tall thing's top lies above Mirror A's view):
  // a region of a colour other than the ground's that rises from a bottom inside the corridor to the top
  // of Mirror A's view, with sides that keep their bearing over that height (vertical edges).
  bool standing_cue = true;
  double chroma_tol = 0.12;        // L1 distance in (R-G, B-G)/(R+G+B) from the ground's chroma
  int chroma_min_sum = 30;         // R+G+B below this has no trustworthy chroma
  // ... and R+G+B below this fraction of the ground's (its most common R+G+B) is a candidate by itself: a
  // black face, in shade or in the sun. Shadowed ground is darker than the sun's by the sky's share of the
  // light, and its dark joints darker still. 0.15 against 0.1: 1 frame more of 1200 found
  // (`eval perception --only obstacle`, seeds 1-6, session 17; docs/perception.md), and a black face in
  // the sun found (component test); neither gave a false alarm.
  double dark_ratio = 0.15;
  // ... of the lit ground's R+G+B, which is the brightest peak of the ground's chroma with at least
  // dark_lit_share of the largest peak's count, when that largest is below dark_lit_ratio of it (a black
  // face filling the window, not a shadow; obstacle_standing.cpp, ground_chroma).
  double dark_lit_share = 0.25, dark_lit_ratio = 0.2;
  double chroma_cut = 0.2;         // neighbours whose chroma differs by more are cut apart (0: no cut)
  // ... and a pixel darker than the dark_ratio bound beside a lit one (at or above it) this many times as
  // bright, whatever their chroma (0: not by brightness): a near-black pixel's chroma is its noise (a
  // black bin's (10, 12, 10) is as green as the grass behind it, seed 11 frame 22).
  double chroma_cut_dark_ratio = 2.0;
  int standing_min_area = 200;     // pixels of the region after opening
  double standing_side_tol_deg = 0.8;  // a side's bearing at the top of the view against its widest
  double standing_min_width_deg = 1.5;
  // ... and its low form (a region below the top of that view: a low box at 2 m whose top edge's
  // parallax Mirror B's coarse pixels blur; or one that reaches it by its top face, not its near edges):
  // a free side vertical over the elevation of standing_low_min_h_m of height at its foot, turning by at
  // most standing_low_max_share of what a flat side there would (at least standing_low_min_flat_deg).
  // On since session 26: the default worlds' mission evaluation with it (em47) repeated every world as
  // without it (docs/perception.md).
  bool standing_low = true;
  double standing_low_min_h_m = 0.08;
  double standing_low_max_share = 0.1;
  double standing_low_max_residual_share = 0.06;  // ... and its line fit's largest residual at most this share
  double standing_low_min_flat_deg = 0.4;
  // The vertical-edge cue (obstacle_edges.hpp: a tall face of the ground's colour, by its two sides):
  // a step across the radial direction of at least edge_min_rel of the intensity (not below
  // edge_min_intensity) and edge_dir_ratio times the step along it, in runs from the top of Mirror A's
  // view of at least edge_min_len_deg that fill edge_fill of their cells and end in the corridor, two of
  // them at least edge_min_width_deg apart.
  bool edge_cue = true;
  double edge_min_rel = 0.08;
  int edge_min_intensity = 24;
  double edge_dir_ratio = 2.0;
  double edge_min_len_deg = 4.0;
  double edge_fill = 0.75;
  double edge_min_width_deg = 1.5;
  double edge_max_busy = 0.3;  // share of the cells between two sides with a step in any direction
  // ... whose vertical parts share this much elevation (a seam running on below a box's foot from under
  // what the standing cue marked is no side of the face above it)
  double edge_pair_min_overlap_deg = 2.0;
  bool edge_trim_foot = true;    // a face ends where the rows between its sides stop being uniform (not down a shadow's edge)
  double edge_max_drift = 0.03;  // slope of a side's vertical part, bearing cells per elevation cell
  double edge_min_turn = 0.15;   // ... and of what goes on below its foot, at least
  bool edge_seed_side = true;    // one side running down beside the stereo seeds makes a face with them
  bool edge_one_side = true;     // one side from the top of the view with a uniform face beside it,
  double edge_one_side_min_width_m = 0.15, edge_one_side_max_width_m = 0.8;  // ... so wide at its foot,
  double edge_one_side_max_busy = 0.15;  // ... its cells above the foot with a step in any direction at most
  bool edge_extend_foot = true;  // a face goes on down below its sides' feet while its rows stay uniform (a face in shade)
  double edge_extend_tol = 0.25;  // ... and as bright as the face above the foot, within this share of it
  bool edge_pair_uneven = true;  // two sides whose feet lie farther apart than max_depth_m pair when the face between reaches the nearer
  int edge_top_start_cells = 6;  // a side from the top of the view starts within this many cells of it (3 deg)
  bool edge_track_pair = true;   // a side held in two of the three cells it is followed in, the other sign in the third
  int edge_top_gap_cells = 2;    // missed cells in a row that end a side within its first edge_min_len_deg (1 after)
  // The top edge triangulated (obstacle_triangulate.hpp): where the stereo seeds' lowest pixel in a
  // bearing cell has a step that both mirrors see, between top_edge_min_h_m and top_edge_max_h_m up,
  // the cell's bottom moves in to it when it is nearer by top_edge_min_move_m; with top_edge_min_bins
  // such cells, the others are kept within top_edge_tol_m beyond the farthest of them.
  bool top_edge_fix = true;
  double top_edge_min_h_m = 0.05, top_edge_max_h_m = 1.2;
  double top_edge_min_move_m = 0.10;
  int top_edge_min_bins = 3;
  double top_edge_tol_m = 0.15;
  int top_edge_support_cells = 10;   // ... each with two more within this many cells (0.5 deg each)
  double top_edge_support_m = 0.10;  // ... and this much of its range
};

struct ObstacleResult {
  DetectionStatus status;
  Eigen::Vector2d nearest_v{0, 0};  // the obstacle's bottom point nearest to the dog, vehicle frame
  // Its bottom points farthest to the left (largest y) and right (smallest y), clipped to the window's
  // corridor: how far across the way it reaches (vehicle frame, m).
  Eigen::Vector2d left_v{0, 0}, right_v{0, 0};
  double range_m = 0;               // from the vehicle centre
  double hue_deg = 0, sat = 0;      // learned from the detected points
  int seed_area = 0, area = 0;      // pixels from the intensity difference, and after the hue growth
  int standing_area = 0;            // pixels of regions taken by the standing-outline cue
  int edge_area = 0;                // ... and by the vertical-edge cue
};

ObstacleResult detect_obstacle(const RgbView& img, const VehicleRayTable& rays, const GroundMatchLut& lut, const ObstacleParams& p,
                               PerceptionBuffers& buf);

}  // namespace gd::vision
