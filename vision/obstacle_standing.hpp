// The obstacle detector's standing-outline cue (internal to it): what the stereo difference cannot
// see, a uniform face, has an outline of another colour than the ground's whose sides are vertical edges.
//
// Why: a uniform face is the same in both mirrors, so the stereo difference sees only its top edge, and
// not even that when the top lies above Mirror A's view (a tall box beyond 1.5 m) or its parallax band
// inside one of Mirror B's coarse pixels (a low box at 2 m). A vertical edge has one bearing from a
// focus at every height; a flat thing's side at a lateral offset turns with distance.
#pragma once
#include <algorithm>
#include <cstdint>
#include <cstdlib>

#include "obstacle_detector.hpp"

namespace gd::vision {

// An inclusive pixel box in window coordinates that the passes over labels visit instead of the window.
struct Box {
  int c0 = 1 << 30, r0 = 1 << 30, c1 = -1, r1 = -1;
  void add(int c, int r) { c0 = std::min(c0, c), c1 = std::max(c1, c), r0 = std::min(r0, r), r1 = std::max(r1, r); }
  void add(const Box& b) {
    if (b.c1 >= 0) add(b.c0, b.r0), add(b.c1, b.r1);
  }
};

// The colour cut between neighbouring candidate pixels (obstacle_standing.cpp clears one of a pair it
// cuts, so that labelling keeps the two things apart). In integers from ObstacleParams and the ground:
// for sums s = R+G+B of 0..765 and chroma (R-G, B-G)/s.
struct ColourCut {
  int min_sum = 0;         // below it a pixel has no chroma to speak of (p.chroma_min_sum)
  int dark_sum = 0;        // below it a pixel is dark (p.dark_ratio times the lit ground's sum)
  int dark_ratio_x8 = 0;   // a dark pixel is cut from a lit one at least this many eighths as bright (0: never)
  std::int64_t cut_q = 0;  // chroma difference (L1 of the two components) cutting two lit pixels, in 1/1024

  // Pixel p = (R, G, B) with sum sp against its neighbour n (an RGB triple).
  bool differs(int R, int G, int B, int sp, const std::uint8_t* n) const {
    const int sn = n[0] + n[1] + n[2];
    // A pixel too dark for any chroma (a black face in shade) joins a dark neighbour, not a lit one;
    // between dark ones (a black face in the sun, a red curb's shaded face) the chroma is noisier and
    // the cut twice as wide.
    const bool noise_p = sp < min_sum, noise_n = sn < min_sum;
    if (noise_p || noise_n) return (noise_p ? sn : sp) >= dark_sum;
    std::int64_t scale = 1;
    if (sp < dark_sum || sn < dark_sum) {
      // A dark pixel beside a lit one far brighter: its chroma is too noisy to join them by (a black bin's
      // noise as green as the grass beside it).
      const int hi = std::max(sp, sn);
      if (dark_ratio_x8 > 0 && hi >= dark_sum && 8 * hi >= dark_ratio_x8 * std::min(sp, sn)) return true;
      scale = 2;
    }
    const std::int64_t d = std::abs(static_cast<std::int64_t>(R - G) * sn - static_cast<std::int64_t>(n[0] - n[1]) * sp) +
                           std::abs(static_cast<std::int64_t>(B - G) * sn - static_cast<std::int64_t>(n[2] - n[1]) * sp);
    return d * 1024 > scale * cut_q * sp * sn;
  }
  bool differs(const std::uint8_t* p, const std::uint8_t* n) const { return differs(p[0], p[1], p[2], p[0] + p[1] + p[2], n); }
};

// The standing-outline cue: regions of a colour other than the ground's or far darker (opened, labelled into
// buf.mag) that rise from a bottom inside the corridor (not at its sides) to the top of Mirror A's view,
// whose sides keep their bearing from the bottom up to there (a vertical edge has one bearing at every
// height; the side of a flat thing at a lateral offset y is seen at atan(y/x), turning with distance).
// A side whose top lies on the corridor's edge is the corridor's, not the region's, and is not judged;
// one side must be free. With p.standing_low also regions below the top of the view that one free side,
// a vertical edge over 8 cm of height at its foot, makes standing (the low form, in the .cpp). Marks them
// 1 in buf.labels and returns their pixels; sums their colour into sr, sg, sb (pixels not already seeds)
// and adds them to `marked`; `mixed` (set, never cleared) when two of them differ in chroma by more than
// the colour cut. Uses buf.mask, tmp1, tmp2, mag and the labeler as scratch.
int standing_regions(const RgbView& img, const VehicleRayTable& rays, const GroundMatchLut& lut, const ObstacleParams& p, PerceptionBuffers& buf,
                     long& sr, long& sg, long& sb, Box& marked, bool& mixed);

}  // namespace gd::vision
