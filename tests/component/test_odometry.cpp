// Odometry drift of the simulated base against the UMBmark error model over 100 m runs.
#include <gtest/gtest.h>

#include <cmath>

#include "pioneer_sim.hpp"

namespace gd::sim {
namespace {

constexpr double kBase = 0.33;  // BaseParams::wheelbase_m

// Drives straight by equal encoder speeds until the odometry has covered `distance_m`, then stops.
void drive_straight(PioneerSim& r, std::int64_t& t, double distance_m, double v = 1.5) {
  r.command_velocity(v, 0);
  while (r.odometry_pose().x_m * std::cos(r.odometry_pose().heading_rad) < distance_m - 1.0) r.step_to(t += 20000);
  r.command_velocity(0, 0);
  while (r.velocity_m_s() != 0) r.step_to(t += 20000);
}

TEST(Odometry, UnequalWheelDiametersBendTheTruePathAsPredicted) {
  Odometry e;
  e.wheel_diameter_ratio = 1.004;  // E_d = D_R / D_L
  PioneerSim r(nullptr, BaseParams{}, e, 1, Pose2{});
  std::int64_t t = 0;
  drive_straight(r, t, 100);
  const double s = r.odometry_pose().x_m;  // odometry says: straight, s metres
  ASSERT_NEAR(r.odometry_pose().y_m, 0, 1e-9);
  // Model: the wheels turn equally, so the true path is an arc of length s and curvature
  // kappa = (D_R - D_L) / (D * b) = 2 (E_d - 1) / ((E_d + 1) b).
  const double kappa = 2 * (e.wheel_diameter_ratio - 1) / ((e.wheel_diameter_ratio + 1) * kBase);
  const double px = std::sin(kappa * s) / kappa, py = (1 - std::cos(kappa * s)) / kappa;
  const double predicted = std::hypot(px - s, py);
  const double measured = std::hypot(r.true_pose().x_m - s, r.true_pose().y_m);
  EXPECT_GT(predicted, 5.0);  // a real effect: metres after 100 m
  EXPECT_NEAR(measured, predicted, 0.2 * predicted);
  EXPECT_NEAR(r.true_pose().heading_rad, kappa * s, 0.2 * kappa * s);
}

TEST(Odometry, LargerWheelsOnTheDayCarryTheBaseFartherThanItsOdometrySays) {
  Odometry e;
  e.mean_diameter_ratio = 1.01;  // both wheels 1 % larger than the nominal (a tyre's pressure, the load)
  PioneerSim r(nullptr, BaseParams{}, e, 1, Pose2{});
  std::int64_t t = 0;
  drive_straight(r, t, 50);
  const double s = r.odometry_pose().x_m;
  EXPECT_GT(s, 49.0);
  // Straight (equal wheels) and 1 % farther than the odometry's s.
  EXPECT_NEAR(r.true_pose().x_m, 1.01 * s, 0.002 * s);
  EXPECT_NEAR(r.true_pose().y_m, 0.0, 1e-6);
}

TEST(Odometry, WrongWheelbaseTurnsTheSquareAsPredicted) {
  // UMBmark: a 25 m square (100 m) with 90 deg turns measured by odometry.
  Odometry e;
  e.wheelbase_ratio = 1.02;  // E_b = b_true / b_nominal: every true turn is 1/E_b of the odometry's
  PioneerSim r(nullptr, BaseParams{}, e, 1, Pose2{});
  std::int64_t t = 0;
  double px = 0, py = 0, pth = 0;  // prediction, composed leg by leg from the odometry's own readings
  Pose2 last = r.odometry_pose();
  double target = 0;
  for (int leg = 0; leg < 4; ++leg) {
    r.command_velocity(1.0, 0);
    auto dist = [&]() { return std::hypot(r.odometry_pose().x_m - last.x_m, r.odometry_pose().y_m - last.y_m); };
    while (dist() < 24.0) r.step_to(t += 10000);
    r.command_velocity(0, 0);
    while (r.velocity_m_s() != 0) r.step_to(t += 10000);
    const double leg_len = dist();
    px += leg_len * std::cos(pth);
    py += leg_len * std::sin(pth);
    const double th0 = r.odometry_pose().heading_rad;
    target += M_PI / 2;
    while (std::abs(std::remainder(target - r.odometry_pose().heading_rad, 2 * M_PI)) > 0.002) {
      r.command_velocity(0, std::clamp(2.0 * std::remainder(target - r.odometry_pose().heading_rad, 2 * M_PI), -0.6, 0.6));
      r.step_to(t += 10000);
    }
    r.command_velocity(0, 0);
    while (r.rotvel_rad_s() != 0) r.step_to(t += 10000);
    pth += std::remainder(r.odometry_pose().heading_rad - th0, 2 * M_PI) / e.wheelbase_ratio;
    last = r.odometry_pose();
  }
  const Pose2 odo = r.odometry_pose(), tru = r.true_pose();
  const double predicted = std::hypot(px - odo.x_m, py - odo.y_m);
  const double measured = std::hypot(tru.x_m - odo.x_m, tru.y_m - odo.y_m);
  EXPECT_GT(predicted, 1.0);
  EXPECT_NEAR(measured, predicted, 0.2 * predicted);
  EXPECT_NEAR(std::remainder(tru.heading_rad - odo.heading_rad, 2 * M_PI), std::remainder(pth - odo.heading_rad, 2 * M_PI),
              0.2 * std::abs(std::remainder(pth - odo.heading_rad, 2 * M_PI)));
}

TEST(Odometry, RandomSlipGrowsLikeTheRandomWalkModel) {
  // Each wheel's travelled distance gets an error of variance sigma^2 per metre. After L metres straight:
  //   var(heading) = 2 sigma^2 L / b^2,  var(lateral) = 2 sigma^2 L^3 / (3 b^2).
  Odometry e;
  e.slip_sigma_per_sqrt_m = 0.002;
  const double L = 100;
  const int runs = 400;
  double sh = 0, sy = 0;
  BaseParams p;
  p.physics_step_s = 0.02;
  p.accel_m_s2 = p.decel_m_s2 = 5.0;  // keep the runs short; accelerations do not enter the model
  for (int k = 0; k < runs; ++k) {
    PioneerSim r(nullptr, p, e, 1000 + static_cast<std::uint64_t>(k), Pose2{});
    std::int64_t t = 0;
    r.command_velocity(1.6, 0);
    while (r.odometry_pose().x_m < L) r.step_to(t += 20000);
    sh += r.true_pose().heading_rad * r.true_pose().heading_rad;
    sy += r.true_pose().y_m * r.true_pose().y_m;
  }
  const double s2 = e.slip_sigma_per_sqrt_m * e.slip_sigma_per_sqrt_m;
  const double var_h = 2 * s2 * L / (kBase * kBase), var_y = 2 * s2 * L * L * L / (3 * kBase * kBase);
  EXPECT_NEAR(sh / runs, var_h, 0.2 * var_h);
  EXPECT_NEAR(sy / runs, var_y, 0.2 * var_y);
  std::printf("heading var %.5f (model %.5f), lateral var %.3f (model %.3f)\n", sh / runs, var_h, sy / runs, var_y);
}

}  // namespace
}  // namespace gd::sim
