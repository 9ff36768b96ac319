// The obstacle detector's standing-outline cue (internal to it): what the stereo difference cannot
// see, a uniform face, has an outline of another colour than the ground's whose sides are vertical edges.
//
// Why: a uniform face is the same in both mirrors, so the stereo difference sees only its top edge, and
// not even that when the top lies above Mirror A's view (a tall box beyond 1.5 m) or its parallax band
// inside one of Mirror B's coarse pixels (a low box at 2 m). A vertical edge has one bearing from a
// focus at every height; a flat thing's side at a lateral offset turns with distance.
#pragma once
#include <algorithm>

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
