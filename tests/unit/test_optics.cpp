// Two-mirror optics: foci of Table 2.1, single viewpoint of every traced ray, projection = inverse of tracing.
#include <gtest/gtest.h>

#include <random>

#include "omni_optics.hpp"

namespace gd::sim {
namespace {

double line_distance(const Vec3& o, const Vec3& d, const Vec3& p) {
  const Vec3 v = p - o;
  return (v - d * v.dot(d)).norm();
}

// Elevation range (deg) each mirror's traced rays cover, sampling every `step`-th pixel.
void elevation_ranges(const OmniOptics& o, int step, double lo[2], double hi[2]) {
  lo[0] = lo[1] = 90;
  hi[0] = hi[1] = -90;
  for (int r = 0; r < o.spec().height_px; r += step) {
    for (int c = 0; c < o.spec().width_px; c += step) {
      const PixelRay pr = o.trace_pixel(c, r);
      if (pr.mirror != MirrorId::a && pr.mirror != MirrorId::b) continue;
      const int m = pr.mirror == MirrorId::a ? 0 : 1;
      const double alpha = std::asin(pr.dir.z) * 180 / M_PI;
      lo[m] = std::min(lo[m], alpha);
      hi[m] = std::max(hi[m], alpha);
    }
  }
}

TEST(Optics, FociAndBaselineFollowFromTable21) {
  const OmniCameraSpec s;
  EXPECT_NEAR(s.mirror_a.c_m(), 0.15, 2e-4);  // far focus 30 cm from the lens
  EXPECT_NEAR(s.mirror_b.c_m(), 0.05, 2e-4);  // far focus 10 cm from the lens
  const OmniOptics o(s);
  EXPECT_NEAR((o.focus(MirrorId::a) - o.focus(MirrorId::b)).norm(), 0.20, 5e-4);  // the 20 cm baseline
  EXPECT_NEAR(o.rim_radius_px(MirrorId::a), 591, 2);
  EXPECT_NEAR(o.rim_radius_px(MirrorId::b), 267, 2);
}

TEST(Optics, EveryReflectedRayPassesThroughItsMirrorsFarFocus) {
  for (int width : {400, 1600}) {
    const OmniOptics o(OmniCameraSpec{.width_px = width, .height_px = width * 3 / 4});
    const int step = width == 1600 ? 3 : 1;
    double worst[2] = {0, 0};
    int n[2] = {0, 0};
    for (int r = 0; r < o.spec().height_px; r += step) {
      for (int c = 0; c < o.spec().width_px; c += step) {
        const PixelRay pr = o.trace_pixel(c, r);
        if (pr.mirror != MirrorId::a && pr.mirror != MirrorId::b) continue;
        const int m = pr.mirror == MirrorId::a ? 0 : 1;
        worst[m] = std::max(worst[m], line_distance(pr.origin_m, pr.dir, o.focus(pr.mirror)));
        ++n[m];
      }
    }
    EXPECT_GT(n[0], 1000);
    EXPECT_GT(n[1], 1000);
    EXPECT_LT(worst[0], 1e-4) << "Mirror A, width " << width;
    EXPECT_LT(worst[1], 1e-4) << "Mirror B, width " << width;
  }
}

TEST(Optics, AnalyticProjectionInvertsTheTracedRay) {
  const OmniOptics o(OmniCameraSpec{});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> col(0, 1599), row(0, 1199), dist(0.5, 20);
  int checked = 0;
  for (int i = 0; i < 20000 && checked < 3000; ++i) {
    const double c = col(rng), r = row(rng);
    const PixelRay pr = o.trace_pixel(c, r);
    if (pr.mirror != MirrorId::a && pr.mirror != MirrorId::b) continue;
    const Vec3 p = pr.origin_m + pr.dir * dist(rng);
    double pc = 0, prow = 0;
    ASSERT_TRUE(o.project(pr.mirror, p, pc, prow)) << c << "," << r;
    EXPECT_NEAR(pc, c, 1e-3);
    EXPECT_NEAR(prow, r, 1e-3);
    ++checked;
  }
  EXPECT_GE(checked, 3000);
}

TEST(Optics, MirrorsSeeOverlappingElevationsAsDerived) {
  // Elevation alpha of a viewing direction from a focus: angle above the plane normal to the axis,
  // positive toward the lens (thesis eq 2.4 convention). docs/optics.md derives A: [4.7, 43.6] deg.
  const OmniOptics o(OmniCameraSpec{});
  double lo[2], hi[2];
  elevation_ranges(o, 2, lo, hi);
  EXPECT_NEAR(lo[0], 4.7, 0.6);
  EXPECT_NEAR(hi[0], 43.6, 0.6);
  EXPECT_NEAR(lo[1], -19.0, 0.8);
  EXPECT_GT(hi[1], 70.0);  // up to the camera body
  EXPECT_LT(lo[1], lo[0]);  // Mirror B's view contains Mirror A's: stereo everywhere A sees
  EXPECT_GT(hi[1], hi[0]);
}

TEST(Optics, SwappedAAndBConventionLeavesNoCommonView) {
  // Reading Table 2.1 with a and b swapped gives mirrors whose views do not overlap.
  OmniCameraSpec s;
  std::swap(s.mirror_a.a_m, s.mirror_a.b_m);
  std::swap(s.mirror_b.a_m, s.mirror_b.b_m);
  const OmniOptics o(s);
  double lo[2], hi[2];
  elevation_ranges(o, 4, lo, hi);
  EXPECT_TRUE(hi[0] < lo[1] || hi[1] < lo[0]) << "A [" << lo[0] << "," << hi[0] << "] B [" << lo[1] << "," << hi[1] << "]";
}

}  // namespace
}  // namespace gd::sim
