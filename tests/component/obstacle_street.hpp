// The obstacle detector's test street (component tests): the site-calibrated simulated camera, the
// detector's tables built from that calibration once per suite, and a straight sidewalk to put boxes,
// stripes and discs on. Include in one source file of a test executable (it brings the allocation
// counter, whose operators are definitions).
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "omni_optics.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "scene_variant.hpp"
#include "sim_dog.hpp"
#include "vision/color_kernels.hpp"
#include "vision/env_window.hpp"
#include "vision/obstacle_detector.hpp"
#include "vision/pano_calibration.hpp"
#include "vision/pano_tables.hpp"
#include "vision/ray_table.hpp"
#include "world.hpp"

#include "../site_calibration.hpp"

#include "../alloc_counter.hpp"
#include "../box_ahead.hpp"

namespace gd {

class ObstacleStanding : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    optics_ = std::make_unique<sim::OmniOptics>(sim::camera_spec_for_width(1600));
    renderer_ = std::make_unique<sim::Renderer>(*optics_, 17);
    rgb_.assign(1600u * 1200u * 3u, 0);
    const vision::CalibrationResult r = test::calibrate_at_site(*renderer_, rgb_);
    ASSERT_TRUE(r.ok) << r.reason;
    auto inv = std::make_unique<vision::InversePanoTable>();
    rays_ = std::make_unique<vision::VehicleRayTable>();
    buf_ = std::make_unique<vision::PerceptionBuffers>();
    auto gm = std::make_unique<vision::GroundMatchTable>();
    lut_ = std::make_unique<vision::GroundMatchLut>();
    inv->build(r.cal);
    rays_->build(*inv, r.cal);
    const vision::GroundRect rect;
    gm->reset(vision::obstacle_window(r.cal, rect.near_m, rect.far_ext_m, rect.half_width_m * rect.far_ext_m / rect.far_m));
    vision::build_geometric(r.cal, *gm);
    lut_->build(*gm, *rays_, rect);
  }
  static void TearDownTestSuite() {
    lut_.reset();
    buf_.reset();
    rays_.reset();
    renderer_.reset();
    optics_.reset();
  }
  // A straight sidewalk (red curb 1 m to the left), the dog at the origin looking along +x.
  static sim::Scene street() {
    sim::Scene s;
    s.sidewalk.centerline_gcs = {{-20, 0}, {20, 0}};
    s.light.sun_elevation_deg = 40;
    s.light.sun_azimuth_deg = 150;
    return s;
  }
  // Detects on img with p; the detector's own heap allocations land in `allocations`.
  static vision::ObstacleResult run(const vision::RgbView& img, const vision::ObstacleParams& p, long* allocations = nullptr) {
    g_allocations = 0;
    g_counting = true;
    const vision::ObstacleResult r = vision::detect_obstacle(img, *rays_, *lut_, p, *buf_);
    g_counting = false;
    if (allocations) *allocations = g_allocations.load();
    return r;
  }
  // Renders scene `s` from the origin into the shared frame buffer; the view is of it.
  static vision::RgbView render_scene(const sim::Scene& s) {
    sim::World world(s);
    renderer_->render(world, {0, 0, 0}, 8.0f, 2, rgb_);
    return {rgb_.data(), 1600, 1200, 4800};
  }
  // Detects on img with `without` (a rule off) and with the defaults (their allocations counted).
  struct WithAndWithout {
    vision::ObstacleResult without, with;
    long allocations = -1;
  };
  static WithAndWithout run_with_and_without(const vision::RgbView& img, const vision::ObstacleParams& without) {
    WithAndWithout out;
    out.without = run(img, without);
    out.with = run(img, vision::ObstacleParams{}, &out.allocations);
    return out;
  }
  // Renders the street, then detects with the standing-outline cue on or off.
  static vision::ObstacleResult detect(const sim::Scene& s, bool cue, long* allocations = nullptr) {
    sim::World world(s);
    renderer_->render(world, {0, 0, 0}, 8.0f, 2, rgb_);
    vision::ObstacleParams p;
    p.standing_cue = cue;
    return run({rgb_.data(), 1600, 1200, 4800}, p, allocations);
  }
  // The parallax cue on or off, and the standing cue's low form off: it finds the low coloured boxes
  // that the parallax tests are about by their sides (ObstacleLowStanding below).
  static vision::ObstacleParams with_parallax(bool on) {
    vision::ObstacleParams p;
    p.parallax_cue = on;
    p.standing_low = false;
    return p;
  }
  // Renders the street with one 0.4 x 0.4 m box whose near face is near_m ahead, from 0.15 m right to
  // 0.25 m left; the view is of the shared frame buffer.
  static vision::RgbView render_box(double near_m, double height_m, sim::Rgb colour, double sun_azimuth_deg = 150) {
    sim::Scene s = street();
    s.light.sun_azimuth_deg = sun_azimuth_deg;
    s.boxes.push_back(test::box_ahead({0, 0, 0}, near_m, 0.4, 0.4, height_m, colour, 0.05));
    return render_scene(s);
  }
  // The street with one box `b` and the sun `sun_el_deg` up at azimuth `sun_az_deg`; the view is of the
  // shared frame buffer.
  static vision::RgbView render_street_box(const sim::Box& b, double sun_el_deg, double sun_az_deg) {
    sim::Scene s = street();
    s.light.sun_elevation_deg = sun_el_deg;
    s.light.sun_azimuth_deg = sun_az_deg;
    s.boxes.push_back(b);
    return render_scene(s);
  }
  // The street with a flush sewer cover painted blue (0.6 m across, its chroma not the ground's), its
  // near edge ahead_m ahead and its centre lat_m left; the view is of the shared frame buffer.
  static vision::RgbView render_disc(double ahead_m, double lat_m) {
    sim::Scene s = street();
    sim::SewerCover sc;
    sc.pos_gcs = {ahead_m + 0.3, lat_m};
    sc.handle_height_m = 0.0;
    sc.color = {0.1f, 0.25f, 0.6f};
    s.sewers.push_back(sc);
    return render_scene(s);
  }
  static inline std::unique_ptr<sim::OmniOptics> optics_;
  static inline std::unique_ptr<sim::Renderer> renderer_;
  static inline std::vector<std::uint8_t> rgb_;
  static inline std::unique_ptr<vision::VehicleRayTable> rays_;
  static inline std::unique_ptr<vision::PerceptionBuffers> buf_;
  static inline std::unique_ptr<vision::GroundMatchLut> lut_;
};

}  // namespace gd
