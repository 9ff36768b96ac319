// The firmware's vision task (firmware/perception.cpp) on rendered frames: what the mission's request
// carries reaches the detectors. Here the curb's colour, learned by the task itself as teaching does, is
// handed to the obstacle detector with a curb-following request, so that a brown box before the red curb
// is not grown into the curb (vision's own test: component.ObstacleStanding.ABrownBox...).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "firmware/perception.hpp"
#include "omni_optics.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "sim_dog.hpp"
#include "world.hpp"

#include "../box_ahead.hpp"
#include "../site_calibration.hpp"

namespace gd {
namespace {

TEST(PerceptionTask, TheCurbColourItLearnedKeepsTheObstacleGrowthOffTheCurb) {
  const sim::OmniOptics optics(sim::camera_spec_for_width(1600));
  sim::Renderer renderer(optics, 17);
  std::vector<std::uint8_t> rgb(1600u * 1200u * 3u, 0);
  const vision::CalibrationResult cal = test::calibrate_at_site(renderer, rgb);
  ASSERT_TRUE(cal.ok) << cal.reason;
  firmware::Perception task(cal.cal, +1, hal::ExposureRange{0.05f, 100.0f});
  sim::Scene street;
  street.sidewalk.centerline_gcs = {{-20, 0}, {20, 0}};  // the red curb 1 m to the left
  street.light.sun_elevation_deg = 40;
  street.light.sun_azimuth_deg = 150;
  std::uint32_t seq = 0;
  const auto frame = [&](const sim::Scene& s, const sim::Pose2& pose) {
    sim::World world(s);
    renderer.render(world, pose, 8.0f, seq, rgb);
    return hal::FrameView{rgb.data(), 1600, 1200, 4800, seq++, 0, 8.0f, 0};
  };
  float exposure_request_ms = 0;
  // Teaching: the trainer's curb-colour verb, the curb 1 m out.
  mission::PerceptionRequest learn;
  learn.manual_exposure_ms = 8;
  learn.learn_curb_colour = true;
  learn.curb_lateral_m = 1.0;
  mission::PerceptionResult learned;
  task.process(frame(street, {0, 0, 0}), learn, learned, exposure_request_ms);
  ASSERT_TRUE(learned.colour_learned);
  ASSERT_FALSE(learned.curb_colour.any_hue);
  mission::TaskParams curb_node;
  curb_node.colour = learned.curb_colour;

  // Repeating: turned 15 deg toward the curb, a brown box 1.45 m ahead (0.35 m wide, tall).
  const sim::Pose2 pose{0, 0.05, 15 * std::numbers::pi / 180};
  sim::Scene s = street;
  s.boxes.push_back(test::box_ahead(pose, 1.45, 0.3, 0.35, 0.35, {0.6f, 0.3f, 0.1f}));
  const hal::FrameView f = frame(s, pose);
  mission::PerceptionRequest drive;
  drive.manual_exposure_ms = 8;
  drive.obstacle = true;
  drive.curb_params = &curb_node;
  mission::PerceptionResult with, without;
  task.process(f, drive, with, exposure_request_ms);
  drive.curb_params = nullptr;  // a blind segment: no curb colour to keep off
  task.process(f, drive, without, exposure_request_ms);
  ASSERT_TRUE(with.obstacle_found);
  EXPECT_NEAR(with.obstacle_v.x, 1.45, 0.1);
  EXPECT_LT(with.obstacle_left_v.y, 0.175 + 0.15) << "reaches toward the curb";
  // perception.csv's clue to which cue found it: a brown box stands out of the stereo difference.
  EXPECT_GT(with.obstacle_seed_px, 0);
  EXPECT_GE(with.obstacle_standing_px, 0);
  EXPECT_GE(with.obstacle_edge_px, 0);
  // Without the curb's colour the growth takes the curb: the report is not where the box stands.
  ASSERT_TRUE(without.obstacle_found);
  EXPECT_TRUE(std::abs(without.obstacle_v.x - 1.45) > 0.3 || without.obstacle_left_v.y > 0.5)
      << "near (" << without.obstacle_v.x << ", " << without.obstacle_v.y << ") left " << without.obstacle_left_v.y;
  // The empty street: nothing found, no cue's pixels.
  mission::PerceptionResult empty;
  task.process(frame(street, pose), drive, empty, exposure_request_ms);
  EXPECT_FALSE(empty.obstacle_found);
  EXPECT_EQ(empty.obstacle_seed_px + empty.obstacle_standing_px + empty.obstacle_edge_px, 0);
}

}  // namespace
}  // namespace gd
