// Space lines through the per-pixel ray table (thesis Alg 5.1) and the one-parameter vote for vertical lines
// (eq 5.9). A space line and a mirror's focus span a plane; every edge pixel of the line has a ray lying in
// that plane, so the rays vote for the plane's normal. A vertical line's plane is vertical: its normal is
// horizontal and the one parameter left is the line's bearing psi, the same for all of its pixels.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>

#include "ground_matching.hpp"
#include "ray_table.hpp"

namespace gd::vision {

// Signed votes over bearing: + where intensity grows with psi across the edge, - where it falls.
struct BearingHistogram {
  static constexpr int kBins = 2048;
  double psi0_rad = 0, bin_rad = 0;
  int bins = 0;
  std::array<std::int32_t, kBins> pos{}, neg{};
  double bin_center(double b) const { return psi0_rad + (b + 0.5) * bin_rad; }
};

// Votes every edge pixel of `win` (edges, gx, gy at `stride`, window-relative) whose gradient is across
// the vertical line through it (within acos(min_cos) of the gradient of psi), into psi0..psi1 at bin_rad.
// Returns the number of votes. accumulate: add to the histogram's votes (same range) instead of clearing it.
int vote_vertical_lines(const VehicleRayTable& rays, Mirror mirror, const PixelWindow& win, std::span<const std::uint8_t> edges,
                        std::span<const std::int16_t> gx, std::span<const std::int16_t> gy, int stride, double psi0_rad,
                        double psi1_rad, double bin_rad, BearingHistogram& h, double min_cos = 0.9, bool accumulate = false);

// Alg 5.1: the plane (through the mirror's focus) with the most edge rays. The normal is
// (cos b cos p, cos b sin p, sin b) in the vehicle frame, p in [0, 180) deg, b in [-90, 90] deg.
struct SpaceLineHough {
  static constexpr int kPhiBins = 360, kBetaBins = 360;  // 0.5 deg
  std::array<std::uint16_t, kPhiBins * kBetaBins> acc{};
  struct Peak { Eigen::Vector3d normal_v; int votes = 0; double phi_rad = 0, beta_rad = 0; };
  void clear() { acc.fill(0); }
  // Each edge pixel of the window votes once per phi bin. Returns the number of edge pixels used.
  int vote(const VehicleRayTable& rays, Mirror mirror, const PixelWindow& win, std::span<const std::uint8_t> edges, int stride);
  Peak best() const;
};

}  // namespace gd::vision
