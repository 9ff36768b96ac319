// The curb detector on rendered frames whose light differs from where the curb's colour was learned:
// a sunlit red top that clips in its red channel, a face in shade more saturated than the learned range.
// Against the scene's truth (the curb's inner line 1 m to the left, along the dog's heading). And a gray
// curb with and without a gap, told apart by its height.
#include <numbers>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "omni_optics.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "sim_dog.hpp"
#include "vision/curb_detector.hpp"
#include "vision/pano_calibration.hpp"
#include "world.hpp"

#include "../site_calibration.hpp"

#include "../alloc_counter.hpp"

namespace gd {
namespace {

class CurbLight : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    optics_ = std::make_unique<sim::OmniOptics>(sim::camera_spec_for_width(1600));
    renderer_ = std::make_unique<sim::Renderer>(*optics_, 21);
    rgb_.assign(1600u * 1200u * 3u, 0);
    const vision::CalibrationResult r = test::calibrate_at_site(*renderer_, rgb_);
    ASSERT_TRUE(r.ok) << r.reason;
    grid_ = std::make_unique<vision::CurbGrid>();
    grid_->build(r.cal, vision::CurbWindowSpec{});
    scratch_ = std::make_unique<vision::CurbScratch>();
  }
  static void TearDownTestSuite() {
    grid_.reset();
    scratch_.reset();
    renderer_.reset();
    optics_.reset();
  }
  // A straight sidewalk with the red curb 1 m to the left, rendered at `exposure_ms`.
  static vision::RgbView street(float exposure_ms, double sun_elevation_deg, double sun_azimuth_deg, bool wall = false, bool hydrant = false) {
    sim::Scene s;
    s.sidewalk.centerline_gcs = {{-20, 0}, {20, 0}};
    // A hydrant on the sidewalk in front of the curb, as where a hydrant is learned (its red is more
    // saturated than the curb's).
    if (hydrant) s.hydrants.push_back({{1.75, 0.72}});
    // A building's wall on the far side of the sidewalk: with the sun behind it, its shadow covers the
    // sidewalk and stops short of the curb, which stays in the sun.
    if (wall) s.walls.push_back({{-20, -4.5}, {20, -4.5}, 6.0});
    s.light.sun_elevation_deg = sun_elevation_deg;
    s.light.sun_azimuth_deg = sun_azimuth_deg;
    s.light.sun_irradiance = 1.11;
    sim::World world(s);
    renderer_->render(world, {0, 0, 0}, exposure_ms, 3, rgb_);
    return {rgb_.data(), 1600, 1200, 4800};
  }
  // Each curb-window sample whose ground point lies between lat_lo and lat_hi to the left: its pixel.
  template <class F>
  static void for_band(const vision::RgbView& img, double lat_lo, double lat_hi, F&& f) {
    const vision::CurbWindowSpec& sp = grid_->spec();
    for (int r = 0; r < grid_->rows(); ++r)
      for (int c = 0; c < grid_->cols(); ++c) {
        const double lat = sp.lat0_m + c * sp.dlat_m;
        const std::int32_t p = grid_->pixel(r, c);
        if (p >= 0 && lat >= lat_lo && lat <= lat_hi) f(img.at(p % img.width_px, p / img.width_px));
      }
  }
  // The share of the samples on the curb (its face and top, 1.02-1.3 m in ground projection) whose
  // strongest channel clips.
  static double clipped_share_on_curb(const vision::RgbView& img) {
    int on = 0, clipped = 0;
    for_band(img, 1.02, 1.3, [&](const std::uint8_t* q) {
      ++on;
      clipped += std::max({q[0], q[1], q[2]}) >= 250;
    });
    return on ? static_cast<double>(clipped) / on : 0.0;
  }
  // The median saturation of the curb's samples (1.02-1.3 m out) whose hue is red.
  static double curb_saturation_median(const vision::RgbView& img) {
    std::vector<double> sat;
    for_band(img, 1.02, 1.3, [&](const std::uint8_t* q) {
      const int sum = q[0] + q[1] + q[2], m = std::min({q[0], q[1], q[2]});
      if (sum > 0 && q[0] > q[1] && q[0] > q[2]) sat.push_back(1.0 - 3.0 * m / sum);
    });
    if (sat.empty()) return 0.0;
    std::nth_element(sat.begin(), sat.begin() + static_cast<long>(sat.size() / 2), sat.end());
    return sat[sat.size() / 2];
  }
  static double sidewalk_mean(const vision::RgbView& img) {
    double sum = 0;
    int n = 0;
    for_band(img, 0.3, 0.8, [&](const std::uint8_t* q) {
      sum += (q[0] + q[1] + q[2]) / 3.0;
      ++n;
    });
    return n ? sum / n : 0.0;
  }
  static vision::CurbParams red(float s_min, float s_max) {
    vision::CurbParams cp;
    cp.color = {348.0f, 14.0f, s_min, s_max, false};
    return cp;
  }
  static std::unique_ptr<sim::OmniOptics> optics_;
  static std::unique_ptr<sim::Renderer> renderer_;
  static std::vector<std::uint8_t> rgb_;
  static std::unique_ptr<vision::CurbGrid> grid_;
  static std::unique_ptr<vision::CurbScratch> scratch_;
};
std::unique_ptr<sim::OmniOptics> CurbLight::optics_;
std::unique_ptr<sim::Renderer> CurbLight::renderer_;
std::vector<std::uint8_t> CurbLight::rgb_;
std::unique_ptr<vision::CurbGrid> CurbLight::grid_;
std::unique_ptr<vision::CurbScratch> CurbLight::scratch_;

// The sidewalk in a wall's shadow and exposed for it (about 130 of 255), the curb beside it in the sun
// with its red channel at 255 (default variant 1003 lost its curb so while teaching): its hue and a
// saturation that reads low, never high, still tell it from the gray sidewalk.
TEST_F(CurbLight, ASunlitCurbWhoseRedChannelClipsIsStillFound) {
  const vision::RgbView img = street(30.0f, 44.3, 301.3, true);
  ASSERT_GT(clipped_share_on_curb(img), 0.5) << "the frame does not clip the curb: the case is not exercised";
  ASSERT_LT(sidewalk_mean(img), 200) << "the sidewalk itself is overexposed";
  const vision::CurbResult r = vision::detect_curb(img, *grid_, red(0.45f, 0.75f), *scratch_);
  ASSERT_TRUE(r.status.found) << vision::to_string(r.status.reason);
  EXPECT_NEAR(r.distance_m, 1.0, 0.03);
  EXPECT_NEAR(r.heading_rad, 0.0, 0.02);
}

// Learned where the curb read 0.30-0.40 (say in low sun), seen where it reads more saturated: below the
// learned S_max nothing fits, above it the curb does.
TEST_F(CurbLight, ACurbMoreSaturatedThanItsLearnedRangeIsFound) {
  const vision::RgbView img = street(10.0f, 50, 200);
  const vision::CurbResult r = vision::detect_curb(img, *grid_, red(0.30f, 0.40f), *scratch_);
  ASSERT_TRUE(r.status.found) << vision::to_string(r.status.reason);
  EXPECT_NEAR(r.distance_m, 1.0, 0.03);
  EXPECT_NEAR(r.heading_rad, 0.0, 0.02);
  EXPECT_GT(r.s_bound, 0.0f);
}

// Learned where the curb read a little less saturated than here, with a hydrant standing in front of
// it. Below the learned S_max the curb hardly passes (in default variant 1003 its blurred edge samples
// lined up into a line 1.86 m out beside the true curb at 1.43 m); with no upper bound, the hydrant's
// near boundary, stretched outward by the ground projection, makes a longer line than the curb rows it
// hides. S_max raised a step takes the curb and leaves the more saturated hydrant out.
TEST_F(CurbLight, ACurbJustAboveItsLearnedRangeIsFoundPastTheHydrantInFrontOfIt) {
  const vision::RgbView img = street(10.0f, 50, 200, false, true);
  const double s_med = curb_saturation_median(img);
  ASSERT_GT(s_med, 0.3) << "the curb does not read red here: the case is not exercised";
  const auto s_max = static_cast<float>(s_med - 0.08);
  const vision::CurbResult r = vision::detect_curb(img, *grid_, red(s_max - 0.10f, s_max), *scratch_);
  ASSERT_TRUE(r.status.found) << vision::to_string(r.status.reason);
  EXPECT_NEAR(r.distance_m, 1.0, 0.03) << "curb saturation median " << s_med;
  EXPECT_NEAR(r.heading_rad, 0.0, 0.02);
}

// The same hydrant with the curb's colour learned wide enough to take in the hydrant's red too (a
// learned S_max of 0.95): the ground the hydrant hides from the camera is a wedge that fans out from
// it, and the wedge's edge lines up into a longer line than the curb rows left beside it, a radial line
// through the dog (default variant 1006 steered on one, 2 cm from its centre at 22 deg, into the curb).
TEST_F(CurbLight, AHydrantsRadialEdgeIsNotTakenForTheCurb) {
  const vision::RgbView img = street(10.0f, 50, 200, false, true);
  const double s_med = curb_saturation_median(img);
  const vision::CurbResult r = vision::detect_curb(img, *grid_, red(static_cast<float>(s_med - 0.1), 0.95f), *scratch_);
  ASSERT_TRUE(r.status.found) << vision::to_string(r.status.reason);
  EXPECT_NEAR(r.distance_m, 1.0, 0.03) << "heading " << r.heading_rad << " rad";
  EXPECT_NEAR(r.heading_rad, 0.0, 0.02);
}

// A gray curb: its colour is nearly the road's, so a gap (a driveway) shows the road where the curb
// was, and the colour test draws the sidewalk's edge there as a curb line. The curb's height tells
// them apart: Mirror B sees the raised top's edges nearer than Mirror A does, flat ground the same.
class GrayCurb : public CurbLight {
 protected:
  // gap_end_s: where the gap ends (arc length from x = -20; the window sees 0.9-2.5 m ahead, s 20.9-22.5).
  static sim::Scene gray_scene(bool gap, double gap_end_s = 24.0, double gap_start_s = 18.5) {
    sim::Scene s;
    s.sidewalk.centerline_gcs = {{-20, 0}, {20, 0}};
    s.curb.color = {0.48f, 0.48f, 0.47f};
    if (gap) s.curb.gaps_s_m.push_back({gap_start_s, gap_end_s});  // 24: over the whole window
    s.light.sun_elevation_deg = 50;
    s.light.sun_azimuth_deg = 200;
    s.light.sun_irradiance = 1.0;
    return s;
  }
  static vision::RgbView gray_street(bool gap, double gap_end_s = 24.0, double gap_start_s = 18.5, double heading_rad = 0.0) {
    sim::Scene s = gray_scene(gap, gap_end_s, gap_start_s);
    sim::World world(s);
    renderer_->render(world, {0, 0, heading_rad}, 10.0f, 4, rgb_);
    return {rgb_.data(), 1600, 1200, 4800};
  }
  // The trainer's samples (as in teaching; the evaluation learns so too): the 5x5 mean colours of the
  // grid's pixels that see only the curb (by the renderer's truth), learned, and the curb's brightness
  // over the sidewalk's (what separates a gray curb from the darker road).
  static vision::CurbParams learned() {
    sim::Scene s = gray_scene(false);
    sim::World world(s);
    sim::GroundTruth gt;
    renderer_->render(world, {0, 0, 0}, 10.0f, 5, rgb_, &gt);
    const auto cls = [&](int j) {
      return gt.mirror[static_cast<std::size_t>(j)] == 1 && gt.object[static_cast<std::size_t>(j)] < world.objects().size()
                 ? world.objects()[gt.object[static_cast<std::size_t>(j)]].cls
                 : sim::ObjectClass::sky;
    };
    std::vector<std::uint8_t> sample;
    double curb = 0, walk = 0;
    long n_curb = 0, n_walk = 0;
    for (int r = 0; r < grid_->rows(); ++r)
      for (int c = 0; c < grid_->cols(); ++c) {
        const std::int32_t i = grid_->pixel(r, c);
        if (i < 0) continue;
        const std::uint8_t* q = &rgb_[3 * static_cast<std::size_t>(i)];
        const double in = (q[0] + q[1] + q[2]) / 3.0;
        if (cls(i) == sim::ObjectClass::sidewalk) { walk += in; ++n_walk; }
        if (cls(i) != sim::ObjectClass::curb) continue;
        int sum[3] = {0, 0, 0};
        bool all = true;
        for (int dr = -2; dr <= 2 && all; ++dr)
          for (int dc = -2; dc <= 2 && all; ++dc) {
            const int j = i + dr * 1600 + dc;
            all = cls(j) == sim::ObjectClass::curb;
            for (int ch = 0; ch < 3; ++ch) sum[ch] += rgb_[3 * static_cast<std::size_t>(j) + ch];
          }
        if (!all) continue;
        for (int ch = 0; ch < 3; ++ch) sample.push_back(static_cast<std::uint8_t>(sum[ch] / 25));
        curb += in;
        ++n_curb;
      }
    vision::CurbParams cp;
    EXPECT_TRUE(vision::learn_hue_sat(sample, cp.color));
    EXPECT_TRUE(cp.color.any_hue) << "the curb was not learned as gray";
    if (n_curb > 0 && n_walk > 0 && walk > 0) {
      const double ratio = (curb / n_curb) / (walk / n_walk);
      cp.intensity_ratio_min = static_cast<float>(0.7 * ratio);
      cp.intensity_ratio_max = static_cast<float>(1.6 * ratio);
    }
    return cp;
  }
};

TEST_F(GrayCurb, IsFoundWithItsHeightSeen) {
  const vision::CurbParams cp = learned();
  const vision::RgbView img = gray_street(false);
  g_allocations = 0;
  g_counting = true;  // the height check included: no heap
  const vision::CurbResult r = vision::detect_curb(img, *grid_, cp, *scratch_);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  ASSERT_TRUE(r.status.found) << vision::to_string(r.status.reason) << " step share " << r.step_share;
  // In this light the gray boundary lies 5 cm out (the face's lower part reads like the sidewalk); the
  // evaluation measures the gray curb's distance error over many lights (median 5 mm).
  EXPECT_NEAR(r.distance_m, 1.0, 0.06);
  EXPECT_NEAR(r.heading_rad, 0.0, 0.02);
  EXPECT_GT(r.step_share, 0.5f);
}

TEST_F(GrayCurb, AGapIsNoCurbBecauseNothingStandsThere) {
  vision::CurbParams cp = learned();
  const vision::RgbView img = gray_street(true);
  const vision::CurbResult r = vision::detect_curb(img, *grid_, cp, *scratch_);
  EXPECT_FALSE(r.status.found) << "a line at " << r.distance_m << " m, step share " << r.step_share;
  EXPECT_EQ(r.status.reason, vision::Reason::too_few_points);
  // Without the height check the colour alone takes the sidewalk's edge (the curb's outer side,
  // 0.15 m farther) for a curb: the case the check is for.
  cp.step_min_share = 0;
  const vision::CurbResult colour_only = vision::detect_curb(img, *grid_, cp, *scratch_);
  ASSERT_TRUE(colour_only.status.found);
  EXPECT_NEAR(colour_only.distance_m, 1.15, 0.04);
}

// The dog beside a gap's end: the road seen through the gap over part of the window's rows, the curb
// again in the farther ones (and the same beside a gap's start). The line the colour draws along the gap's sidewalk edge holds most rows; the
// curb's rows beyond it are raised (its top), but they are not that line's rows: they must not vouch
// for it (stress variant 1018 took such a line, 0.15 m beyond the curb line, for the curb). Either no
// curb, or the curb where it is.
TEST_F(GrayCurb, AGapEndingInTheWindowDoesNotLendTheCurbsHeightToTheGapsEdge) {
  const vision::CurbParams cp = learned();
  for (const auto& [start_s, end_s] : {std::pair{18.5, 21.6}, {18.5, 21.9}, {18.5, 22.2}, {21.6, 30.0}, {21.9, 30.0}}) {
    const vision::RgbView img = gray_street(true, end_s, start_s);
    const vision::CurbResult r = vision::detect_curb(img, *grid_, cp, *scratch_);
    if (r.status.found) {
      EXPECT_NEAR(r.distance_m, 1.0, 0.05) << "gap " << start_s - 20 << " to " << end_s - 20 << " m ahead: step share " << r.step_share;
      EXPECT_NEAR(r.heading_rad, 0.0, 0.02);
    }
    std::printf("gap %.1f to %.1f m ahead: found %d at %.3f m, step share %.2f, inliers %d of %d\n", start_s - 20, end_s - 20, r.status.found, r.distance_m, r.step_share,
                r.inliers, r.points);
  }
}

// The dog following the curb up to a gap (a driveway) that starts in or before the window: in the gap
// the sidewalk runs on to the curb's outer side, 0.15 m beyond the curb line, flat, and the colour draws
// it as a line. Every stress teaching of session 20 took such lines for the curb for a few frames before
// the gap (1018's estimate turned 6.6 deg there). The line runs on over the
// few rows where the curb still stands (its top's outer edge, raised, on the same line), and the gap's
// rows see nothing beyond the line: the contrast test (a curb's inner line has the top's outer edge
// beyond it) refuses them; the sign test (flat ground shifts as often outward as inward) refuses the
// whole-window gaps the texture lets through (the evaluation's). Either no curb, or the curb where it
// is; with the two flat-ground tests off, the gap's edge is taken in some of the cases.
TEST_F(GrayCurb, TheGapsFlatEdgeBeforeAndInADrivewayIsNoCurb) {
  vision::CurbParams cp = learned();
  const vision::CurbParams with{};
  int taken_without = 0, cases = 0;
  for (double start_ahead_m : {0.0, 0.6, 1.0, 1.3})
    for (double heading_deg : {0.0, -2.0, -3.5, 2.0}) {
      const vision::RgbView img = gray_street(true, 30.0, 20.0 + start_ahead_m, heading_deg * std::numbers::pi / 180);
      cp.step_min_contrast_share = with.step_min_contrast_share;
      cp.step_max_outward_share = with.step_max_outward_share;
      const vision::CurbResult r = vision::detect_curb(img, *grid_, cp, *scratch_);
      // The curb line y = 1.0 seen from a dog at the origin turned by h: 1.0 m away, at heading -h.
      const double h = heading_deg * std::numbers::pi / 180;
      if (r.status.found) {
        EXPECT_NEAR(r.distance_m, 1.0, 0.05) << "gap from " << start_ahead_m << " m ahead, heading " << heading_deg << " deg: step share " << r.step_share;
        EXPECT_NEAR(r.heading_rad, -h, 0.02);
      }
      cp.step_min_contrast_share = 0.0;
      cp.step_max_outward_share = 1.0;
      const vision::CurbResult off = vision::detect_curb(img, *grid_, cp, *scratch_);
      taken_without += off.status.found && std::abs(off.distance_m - 1.0) > 0.1;
      ++cases;
      std::printf("gap from %.1f m ahead, heading %+.1f deg: found %d at %.3f m (step share %.2f); without the flat-ground tests %d at %.3f m\n", start_ahead_m, heading_deg,
                  r.status.found, r.distance_m, r.step_share, off.status.found, off.distance_m);
    }
  EXPECT_GT(taken_without, 0) << "of " << cases << " cases none needs the flat-ground tests: the test does not show what it is for";
}

// A building across the road, its shadow over the road, the curb and the sidewalk up to a line 0.3-0.5 m
// inside the curb (the evaluation's shadow bands, seed 2: two of its 67 gray curbs lost so), exposed for
// the shade (the sunlit sidewalk clips: no colour there). The shadowed sidewalk reads gray too, so the
// first gray run of each row is the shadow's edge, a flat line the height check refuses; the curb lies
// beyond it. Its rows are scanned again from where the shadowed sidewalk ends (its brightness changes at
// the curb's face): the curb where it is (holding 0.8 of the rows), or no curb; with no look beyond
// (looks_beyond_flat 0), no curb in most of the cases.
TEST_F(GrayCurb, AShadowsEdgeNearerThanTheCurbIsLookedPast) {
  vision::CurbParams cp = learned();
  const int looks = cp.looks_beyond_flat;
  int found = 0, found_without = 0, cases = 0;
  for (double edge_inside_m : {0.3, 0.4, 0.5})
    for (double heading_deg : {0.0, 4.0, -4.0}) {
      sim::Scene s = gray_scene(false);
      // Wall 4 m out (across the road), 3 m tall, the sun beyond it: the shadow reaches y = 4 - 3 / tan(e).
      s.walls.push_back({{-20, 4.0}, {20, 4.0}, 3.0});
      s.light.sun_azimuth_deg = 90;
      s.light.sun_elevation_deg = std::atan(3.0 / (3.0 + edge_inside_m)) * 180 / std::numbers::pi;
      sim::World world(s);
      const double h = heading_deg * std::numbers::pi / 180;
      renderer_->render(world, {0, 0, h}, 25.0f, 6, rgb_);
      const vision::RgbView img{rgb_.data(), 1600, 1200, 4800};
      cp.looks_beyond_flat = looks;
      const vision::CurbResult r = vision::detect_curb(img, *grid_, cp, *scratch_);
      if (r.status.found) {
        EXPECT_NEAR(r.distance_m, 1.0, 0.05) << "shadow edge " << edge_inside_m << " m inside, heading " << heading_deg << " deg: step share " << r.step_share;
        EXPECT_NEAR(r.heading_rad, -h, 0.02);
      }
      found += r.status.found;
      cp.looks_beyond_flat = 0;
      const vision::CurbResult off = vision::detect_curb(img, *grid_, cp, *scratch_);
      found_without += off.status.found && std::abs(off.distance_m - 1.0) < 0.05;
      ++cases;
      std::printf("shadow edge %.1f m inside the curb, heading %+.0f deg: found %d at %.3f m (step share %.2f, %d flat refused); with no look beyond %d at %.3f m\n",
                  edge_inside_m, heading_deg, r.status.found, r.distance_m, r.step_share, r.flat_refused, off.status.found, off.distance_m);
    }
  EXPECT_GT(found, found_without) << "of " << cases << " cases the look beyond finds no more curbs: the test does not show what it is for";
  EXPECT_GE(found, cases * 2 / 3);
}

// The dog close beside a gray curb (0.30-0.40 m, the near end of the range) under a high sun
// from across the road: the sidewalk and the curb's top in the sun, its face, toward the dog, in shade.
// The face is the first gray run of each row and reads 0.13 of the sunlit sidewalk, far below the
// brightness range learned in another light (the evaluation's seeds 2 and 3 lost such curbs, 0.30 and
// 0.34 m away; seeds 2-8 put 55 others 2-9 cm beyond their inner line, at the top). A run darker than
// the range whose lit top follows within the face's reach is the face: the curb within 1 cm; with
// face_reach 0 the top's outer edge or the road beyond, or no curb, in most of the cases.
TEST_F(GrayCurb, AFaceInShadeBesideTheDogIsTheCurbWhenItsLitTopFollows) {
  vision::CurbParams cp = learned();
  const double reach = 0.25;  // off in the firmware (CurbParams::face_reach): what it would do
  int found = 0, found_without = 0, cases = 0;
  for (double dist_m : {0.30, 0.33, 0.36, 0.40})
    for (double heading_deg : {0.0, 3.0, -3.0}) {
      sim::Scene s = gray_scene(false);
      s.light.sun_azimuth_deg = 90;  // from the road's side (+y): the face, toward -y, in shade
      s.light.sun_elevation_deg = 75;  // high: the curb's own shadow on the sidewalk 4 cm wide
      sim::World world(s);
      const double h = heading_deg * std::numbers::pi / 180;
      renderer_->render(world, {0, 1.0 - dist_m, h}, 12.0f, 7, rgb_);
      const vision::RgbView img{rgb_.data(), 1600, 1200, 4800};
      // The face's brightness over the sidewalk's, by lateral bands of the grid (square to the curb only
      // at heading 0).
      double ratio = -1;
      if (heading_deg == 0.0) {
        double face = 0, walk = 0;
        int n_face = 0, n_walk = 0;
        for_band(img, dist_m + 0.005, dist_m + 0.04, [&](const std::uint8_t* q) { face += (q[0] + q[1] + q[2]) / 3.0, ++n_face; });
        for_band(img, dist_m - 0.12, dist_m - 0.05, [&](const std::uint8_t* q) { walk += (q[0] + q[1] + q[2]) / 3.0, ++n_walk; });
        ratio = n_face && n_walk && walk > 0 ? (face / n_face) / (walk / n_walk) : 0.0;
        EXPECT_LT(ratio, cp.intensity_ratio_min) << "the face is not darker than the learned range: the case is not made";
      }
      cp.face_reach = reach;
      const vision::CurbResult r = vision::detect_curb(img, *grid_, cp, *scratch_);
      const bool on = r.status.found && std::abs(r.distance_m - dist_m) < 0.01 && std::abs(r.heading_rad + h) < 0.02;
      found += on;
      cp.face_reach = 0;
      const vision::CurbResult off = vision::detect_curb(img, *grid_, cp, *scratch_);
      found_without += off.status.found && std::abs(off.distance_m - dist_m) < 0.01 && std::abs(off.heading_rad + h) < 0.02;
      ++cases;
      std::printf("curb %.2f m away, heading %+.0f deg (face %.2f of the sidewalk, -1 not measured; learned from %.2f): found %d at %.3f m; with face_reach 0: %d at %.3f m\n",
                  dist_m, heading_deg, ratio, cp.intensity_ratio_min, r.status.found, r.distance_m, off.status.found, off.distance_m);
      // Whatever is found is the curb: not its top's outer edge, 0.15 m out.
      if (r.status.found) {
        EXPECT_NEAR(r.distance_m, dist_m, 0.02) << dist_m << " m, heading " << heading_deg << " deg";
      }
    }
  EXPECT_GT(found, found_without) << "of " << cases << " cases the face rule finds no more curbs: the test does not show what it is for";
  EXPECT_GE(found, cases * 3 / 4);
}

}  // namespace
}  // namespace gd
