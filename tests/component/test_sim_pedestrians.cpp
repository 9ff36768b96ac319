// The simulated pedestrians' manners, against the world's own geometry: they walk their path, wait for
// a dog standing in their way, step aside and pass, and turn back when even that leaves no room.
#include <gtest/gtest.h>

#include <cmath>

#include "empty_street.hpp"
#include "scene.hpp"
#include "world.hpp"

namespace gd {
namespace {

// The body (first prim) of the only pedestrian.
const sim::Prim& body(const sim::World& w) {
  for (const sim::Prim& p : w.prims())
    if (w.object_info(p.object_id).cls == sim::ObjectClass::pedestrian) return p;
  ADD_FAILURE() << "no pedestrian in the world";
  return w.prims().front();
}

// A person walking along the street from x = 2 to x = 12 at 1.2 m/s toward a dog standing at x = 6 on
// its line; at move_at_s the dog moves to (ahead_m, aside_m) from where the person is then (into its
// way again). Stepped at 10 Hz for t_end_s. Returns the nearest the person's centre came to the dog's,
// its distance at the end and the longest it stayed within 1.5 m of the dog.
struct Walk { double nearest_m = 1e9, end_dist_m = 0, end_x = 0, end_y = 0, longest_near_s = 0; };
Walk walk_toward_dog(double t_end_s, double move_at_s = 1e9, double ahead_m = 0.0, double aside_m = 0.0) {
  sim::Scene s = empty_street();
  sim::Pedestrian p;
  p.path_gcs = {{2.0, 0.0}, {12.0, 0.0}};
  s.pedestrians.push_back(p);
  sim::World w(s);
  Walk out;
  double rx = 6.0, ry = 0.0;
  bool moved = false;
  double near_s = 0;
  for (double t = 0; t <= t_end_s + 1e-9; t += 0.1) {
    if (t >= move_at_s && !moved) {
      rx = body(w).cx + ahead_m;
      ry = body(w).cy + aside_m;
      moved = true;
    }
    w.set_robot_pose(sim::Pose2{rx, ry, 0.0}, sim::Vec3{0.1, 0, 0.9}, sim::Vec3{0.1, 0, 1.0});
    w.set_time(t);
    const sim::Prim& b = body(w);
    out.nearest_m = std::min(out.nearest_m, std::hypot(b.cx - rx, b.cy - ry));
    out.end_x = b.cx;
    out.end_y = b.cy;
    out.end_dist_m = std::hypot(b.cx - rx, b.cy - ry);
    near_s = out.end_dist_m < 1.5 ? near_s + 0.1 : 0.0;
    out.longest_near_s = std::max(out.longest_near_s, near_s);
  }
  return out;
}

// Its reach: half its 0.45 m body and 0.5 m; it backs off when closer than that less 0.1 m.
constexpr double kReachM = 0.5 * 0.45 + 0.5;

TEST(SimPedestrians, KeptWaitingByADogOnItsLineItStepsAsideAndPasses) {
  const Walk w = walk_toward_dog(20.0);
  EXPECT_GT(w.nearest_m, kReachM - 0.15);
  // Past the dog: 20 s at 1.2 m/s from x = 2 is beyond x = 12 and on the way back, or past x = 6.
  EXPECT_GT(w.end_dist_m, 1.5) << "at (" << w.end_x << ", " << w.end_y << ")";
}

TEST(SimPedestrians, BlockedAgainAfterSteppingAsideItTurnsBackInsteadOfWaitingForever) {
  // While the person steps aside (to +y, away from a dog on its line) the dog moves 0.8 m ahead of it
  // and 0.1 m toward that side: stepped aside by its most (0.9 m), its next step is still within reach,
  // and the person walks back the way it came (to come again later: its path is walked back and forth).
  const Walk w = walk_toward_dog(60.0, 5.0, 0.8, 0.1);
  EXPECT_GT(w.nearest_m, kReachM - 0.15);
  // The approach, 8 s of waiting and stepping aside, the walk back out of 1.5 m (13.5 s); without
  // turning back it stays for the rest of the minute.
  EXPECT_LT(w.longest_near_s, 20.0) << "at (" << w.end_x << ", " << w.end_y << ") at the end";
}

}  // namespace
}  // namespace gd
