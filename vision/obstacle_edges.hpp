// The obstacle detector's vertical-edge cue (internal to it): a tall face whose colour and brightness
// are the ground's, found by its two sides, which keep their bearing from its foot to the top of
// Mirror A's view.
//
// Why: a uniform face is the same in both mirrors, so the stereo difference sees only its top edge, and
// a thing taller than Mirror A's view (a light gray box in shade, beside its own shadow) has its top out
// of that view; the standing-outline cue needs a colour other than the ground's. Its sides still show:
// every point of a vertical edge has one bearing from a focus (eq 5.9), so in the omni-image it is a
// radial line, with the same step across it from top to bottom. Flat things give radial lines only
// through the dog's own foot point, and those run on to the bottom of the view instead of ending in the
// corridor; the parallel edges of a shadow or a seam change their bearing with distance.
#pragma once
#include "obstacle_parallax.hpp"

namespace gd::vision {

// Marks (1 in buf.labels) the pixels between pairs of such sides, from the nearer foot up, that are not
// marked yet, and adds them to `sums`. A side also starts below what is already marked in buf.labels
// within `marked` (window coordinates, end exclusive): a gray face's stereo seeds lie along its top edge.
// When what is marked is only stereo seeds (`marked_by_seeds`), one such side beside them makes a face
// with their bearings; and one side from the top of the view makes a face with the uniform cells on one
// side of it (the ground on the other has its grain).
// Needs buf.gray (Mirror A's intensity over the window); uses buf.mask, cell_pos, cell_neg and cell_any
// (the cells left zeroed). Returns the pixels added; `paired` says whether a face between two sides was
// among them (not only faces of one side).
int vertical_edge_regions(const RgbView& img, const VehicleRayTable& rays, const GroundMatchLut& lut, const ObstacleParams& p,
                          PerceptionBuffers& buf, const PixelWindow& marked, bool marked_by_seeds, SeedSums& sums, bool& paired);

}  // namespace gd::vision
