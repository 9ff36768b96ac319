// The sonar ring end to end: the simulated Pioneer ranges its 16 transducers in the world and sends them
// in its SIPs; the firmware's link (termios, a real pseudo-terminal) reads them into the base state.
// Asserted against the world's geometry: a box ahead, a person beside, the curb near it.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "empty_street.hpp"
#include "hal/linux/serial_termios.hpp"
#include "hal/pioneer/arcos_base_link.hpp"
#include "hal/pioneer/sonar_ring.hpp"
#include "pioneer_sim.hpp"
#include "pty_robot.hpp"
#include "scene.hpp"
#include "world.hpp"

namespace gd {
namespace {

struct Ring {
  std::array<hal::SonarRange, hal::kMaxSonars> sonar{};
  bool skipped = false;
};

// The robot at (5, y) heading along the street, the link polled for a second of simulated time.
Ring read_ring(const sim::World* world, double y_m = 0.0) {
  Ring out;
  sim::PioneerSim robot(world, sim::BaseParams{}, sim::Odometry{}, 1, sim::Pose2{5.0, y_m, 0.0});
  sim::PtyRobot pty(robot);
  if (pty.open() != hal::Status::ok) {
    out.skipped = true;
    return out;
  }
  hal::TermiosSerialPort port(pty.device_path(), 9600);
  hal::ArcosBaseLink link(port);
  for (std::int64_t now = 0; now < 1000000;) {
    for (int i = 0; i < 4; ++i) {
      now += 5000;
      pty.service(now);
    }
    link.poll(now);
  }
  EXPECT_TRUE(link.state().connected);
  out.sonar = link.state().sonar;
  return out;
}

TEST(Sonar, TheRingSeesABoxAheadAndAPersonBeside) {
  sim::Scene s = empty_street();
  sim::Box box;
  box.pos_gcs = {5.0 + 1.2 + 0.2, 0.0};  // its near face 1.2 m ahead of the centre
  box.length_m = 0.4;
  box.width_m = 0.6;
  box.height_m = 0.4;
  s.boxes.push_back(box);
  sim::Pedestrian p;
  p.path_gcs = {{5.1, -0.7}, {5.1, -0.7}};  // standing 0.7 m to the right
  p.diameter_m = 0.45;
  s.pedestrians.push_back(p);
  const sim::World world(s);
  const Ring r = read_ring(&world);
  if (r.skipped) GTEST_SKIP() << "no pseudo-terminals on this machine";
  for (int i = 0; i < hal::kMaxSonars; ++i) EXPECT_GE(r.sonar[static_cast<std::size_t>(i)].at_us, 0) << "sonar " << i;
  // Sonars 3 and 4 (+-10 deg) see the face; their cones reach across the axis, so the nearest echo is
  // the face's distance from the transducer, 1.2 - 0.166 m, within the cone's sampling.
  for (const int i : {3, 4}) EXPECT_NEAR(r.sonar[static_cast<std::size_t>(i)].range_m, 1.2 - 0.166, 0.01) << "sonar " << i;
  // Sonar 7 (-90 deg, at y -0.136): the person's near side, 0.7 - 0.225 - 0.136 m, give or take the
  // cone (it also reaches the body's curve farther along).
  EXPECT_NEAR(r.sonar[7].range_m, 0.7 - 0.225 - 0.136, 0.02);
  // Sonar 0 (+90 deg): nothing nearer than the curb's face, 1 m left of the centre line, less the mount
  // (whether its lowest rays reach the 14 cm face that far is a matter of millimetres).
  EXPECT_GT(r.sonar[0].range_m, 1.0 - 0.136 - 0.01);
  // Behind the robot the street is empty for more than the sonar's reach.
  for (const int i : {11, 12}) EXPECT_NEAR(r.sonar[static_cast<std::size_t>(i)].range_m, arcos::kSonarMaxRangeM, 1e-9) << "sonar " << i;
}

TEST(Sonar, NearTheCurbTheSideTransducerSeesItsFace) {
  const sim::World world(empty_street());
  const Ring r = read_ring(&world, 0.5);
  if (r.skipped) GTEST_SKIP() << "no pseudo-terminals on this machine";
  // 0.5 - 0.136 m across to the face; the cone's lowest ray (12.5 deg down from 0.19 m) meets it 0.11 m
  // up, at that distance over cos(12.5 deg).
  EXPECT_NEAR(r.sonar[0].range_m, (0.5 - 0.136) / std::cos(12.5 * 3.14159265358979323846 / 180), 0.01);
  EXPECT_NEAR(r.sonar[7].range_m, arcos::kSonarMaxRangeM, 1e-9);  // the far side: the sidewalk, then the verge
}

TEST(Sonar, WithoutAWorldEveryTransducerReportsNothingInReach) {
  const Ring r = read_ring(nullptr);
  if (r.skipped) GTEST_SKIP() << "no pseudo-terminals on this machine";
  for (int i = 0; i < hal::kMaxSonars; ++i) EXPECT_NEAR(r.sonar[static_cast<std::size_t>(i)].range_m, arcos::kSonarMaxRangeM, 1e-9) << "sonar " << i;
}

}  // namespace
}  // namespace gd
