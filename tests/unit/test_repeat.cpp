// The repeat (Alg 4.3) against a small kinematic truth of its own: the dog's true pose moves with the
// commands, the odometry drifts from it, and the perception results are computed from the true pose and
// the true curb, landmark and box. Asserted against that truth: arrival, the fixes, the retries, the
// avoidance side, the blocked wait and the start confirmation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "hal/pioneer/sonar_ring.hpp"
#include "mission/repeat.hpp"

namespace gd::mission {
namespace {

constexpr double kCurbY = 1.0;  // the inner curb line y = 1 (left of the path y = 0)
constexpr double kPi = 3.14159265358979323846;

// A route with the curb on the left, Dist2 1.3 m; its nodes added by add_node.
Route curb_left_route(const char* name, float free_m = 1.0f, float dist1 = 0.7f) {
  Route r;
  EXPECT_TRUE(r.set_name(name));
  r.curb_side = +1;
  r.dist1_m = dist1;
  r.dist2_m = 1.3f;
  r.free_m = free_m;
  return r;
}
// A node at pose, with a taught curb line parallel to its heading curb_m to the left (< 0: none).
void add_node(Route& r, NodeType t, const Pose2& pose, double curb_m) {
  Node n;
  n.type = t;
  n.pose = pose;
  if (curb_m >= 0) {
    n.curb_heading_rad = 0;
    n.curb_distance_m = static_cast<float>(curb_m);
  }
  n.params.env_intensity = 100;
  EXPECT_TRUE(r.nodes.push_back(n));
}

Route straight_route(bool with_landmark = true, float free_m = 1.0f, float dist1 = 0.7f) {
  Route r = curb_left_route("test", free_m, dist1);
  auto node = [&](NodeType t, double x, double y, double h = 0) {
    const bool curb = t == NodeType::terminal || t == NodeType::curb_following || t == NodeType::curb_calibration;
    add_node(r, t, {x, y, h}, curb ? kCurbY - y : -1);
  };
  node(NodeType::terminal, 0, 0);
  node(NodeType::curb_following, 10, 0);
  if (with_landmark) {
    node(NodeType::localization, 10, 0, 0.13);
    node(NodeType::hydrant, 11.7, 0.72);
    r.nodes.back().radius_m = 0.125f;
  }
  node(NodeType::curb_following, 20, 0);
  node(NodeType::terminal, 22, 0);
  return r;
}

// The sidewalk bends left by bend_rad at x = 10: curb following to the corner (curb nodes at 5 and 8.7 m,
// as a follow leaves them), then 12 m along the second leg, the curb 1 m to the left of both.
Route bent_route(double bend_rad) {
  Route r = curb_left_route("bent");
  auto node = [&](NodeType t, double x, double y, double h) { add_node(r, t, {x, y, h}, kCurbY); };
  node(NodeType::terminal, 0, 0, 0);
  node(NodeType::curb_following, 5, 0, 0);
  node(NodeType::curb_following, 8.7, 0, 0);  // a node every 2.5 m of the follow: the last is short of the corner
  node(NodeType::curb_following, 10, 0, 0);   // the trainer stopped at the corner, then turned
  for (const double s : {6.0, 12.0})
    node(s < 12 ? NodeType::curb_following : NodeType::terminal, 10 + s * std::cos(bend_rad), s * std::sin(bend_rad), bend_rad);
  return r;
}

// The straight route without a landmark, with one more node (a fixed obstacle, a hydrant) after node
// `after` (1: the 10 m node).
Route straight_route_with(const Node& extra, std::size_t after = 1, float free_m = 1.0f) {
  const Route route = straight_route(false, free_m);
  Route with;
  EXPECT_TRUE(with.set_name("x"));
  with.curb_side = route.curb_side;
  with.dist1_m = route.dist1_m;
  with.dist2_m = route.dist2_m;
  with.free_m = route.free_m;
  for (std::size_t i = 0; i < route.nodes.size(); ++i) {
    EXPECT_TRUE(with.nodes.push_back(route.nodes[i]));
    if (i == after) {
      EXPECT_TRUE(with.nodes.push_back(extra));
    }
  }
  return with;
}

// A fixed obstacle of the map at (x, y), kept r_m (its size and the trainer's avoidance distance).
Node fixed_obstacle_at(double x, double y, float r_m = 0.4f) {
  Node n;
  n.type = NodeType::fixed_obstacle;
  n.pose = {x, y, 0};
  n.radius_m = r_m;
  return n;
}
// Begins the repeat on `route`, which must be valid.
void start(Repeat& rep, const Route& route) {
  std::string why;
  ASSERT_TRUE(rep.begin(route, why)) << why;
}

struct Truth {
  Pose2 pose, odo;
  double scale_err = 0.005;        // odometry distance reads 0.5 % long (the wheel error)
  double drift_rad_per_m = 0.002;  // and turns 0.11 deg per metre it should not
  bool landmark_visible = true;
  // The landmark's view (0: seen from anywhere): only this far (centre) and within this of straight ahead,
  // as the landmark window that the teaching placed where the look-from pose sees it.
  double landmark_range_m = 0, landmark_half_view_rad = 0;
  int landmark_stray_every = 0;         // every k-th landmark sighting is a stray one, this far off (vehicle frame)
  Vec2 landmark_stray_v{0.25, 0.13};
  mutable int landmark_sightings = 0;  // counted by the (const) detector model
  bool box = false;
  Vec2 box_c{6.0, 0.0};
  double box_r = 0.25;
  Vec2 box_v{0.0, 0.0};  // m/s: a person walking
  double box_wide = 0;     // its lateral extent seen this much wider on each side (the nearest point true)
  // Or a rectangular box, x and y aligned with the route; the camera may see only its part left of
  // seen_y_min (a detector that missed the rest).
  bool rect = false;
  Vec2 rect_lo{6.0, -0.45}, rect_hi{6.4, 0.1};
  double seen_y_min = -1e9;
  double blind_m = 0.5;  // the obstacle window's near edge ahead (the real one starts at 0.8 m)
  double see_far_m = 3.0;  // ... and how far ahead the round box's centre is seen (a late sighting: less)
  bool camera_sees_box = true;  // false: only the sonar does (it stands where the camera cannot look)
  bool sonar = false;           // the front sonar ring ranges the round box
  std::vector<NearEcho> echoes_v;
  double curb_offset = 0;  // the curb somewhere else than taught (start confirmation)
  double false_curb_m = 0, false_from_x = 1e9, false_to_x = 1e9;  // sightings that much nearer there (not the curb)
  double gap_from_x = 1e9, gap_to_x = 1e9;  // the curb window's far part there: a gap in the curb (a driveway)
  // Or the sidewalk bends left by bend_rad at x = 10 (bent_route()): the curb beyond the bend is the
  // line 1 m left of the second leg, and the curb window (0.9-2.5 m ahead) sees it from 2 m before the
  // corner on.
  bool bent = false;
  double bend_rad = 25 * kPi / 180;
  double max_path_dev = 0;  // from the taught path (1 m right of the curb), bent sidewalk only
  Vec2 watch{1e9, 1e9};    // a point of the map (a fixed obstacle): the closest the vehicle centre came
  double min_watch = 1e9;
  double min_box_clear = 1e9, min_curb = 1e9;

  double accel_m_s2 = 0.3;  // the base reaches the commanded speed at this rate (ARCOS's default); 0: at once
  double v_now = 0;
  void step(const Command& c, double dt, bool brake = false) {
    v_now = accel_m_s2 > 0 ? v_now + std::clamp(c.v_m_s - v_now, -accel_m_s2 * dt, accel_m_s2 * dt) : c.v_m_s;
    if (brake) v_now = 0;  // the base's ESTOP
    const double ds = v_now * dt, dth = c.w_rad_s * dt;
    box_c.x += box_v.x * dt;
    box_c.y += box_v.y * dt;
    pose.x_m += ds * std::cos(pose.heading_rad + 0.5 * dth);
    pose.y_m += ds * std::sin(pose.heading_rad + 0.5 * dth);
    pose.heading_rad = wrap_angle(pose.heading_rad + dth);
    const double ds_o = ds * (1 + scale_err), dth_o = dth + drift_rad_per_m * std::abs(ds);
    odo.x_m += ds_o * std::cos(odo.heading_rad + 0.5 * dth_o);
    odo.y_m += ds_o * std::sin(odo.heading_rad + 0.5 * dth_o);
    odo.heading_rad = wrap_angle(odo.heading_rad + dth_o);
    if (box) min_box_clear = std::min(min_box_clear, std::hypot(pose.x_m - box_c.x, pose.y_m - box_c.y) - box_r);
    if (rect) min_box_clear = std::min(min_box_clear, rect_gap(pose));
    min_watch = std::min(min_watch, std::hypot(pose.x_m - watch.x, pose.y_m - watch.y));
    if (bent) max_path_dev = std::max(max_path_dev, std::abs(kCurbY - curb_dist(beside_leg())));
    min_curb = std::min(min_curb, bent ? curb_dist(beside_leg()) : kCurbY + curb_offset - pose.y_m);
  }
  // From the vehicle centre to the bent sidewalk's curb line `leg` (1: y = 1; 2: beyond the bend).
  double curb_dist(int leg) const {
    if (leg == 1) return kCurbY - pose.y_m;
    const Vec2 u{std::cos(bend_rad), std::sin(bend_rad)}, nn{-u.y, u.x};
    return kCurbY - ((pose.x_m - 10) * nn.x + pose.y_m * nn.y);
  }
  int beside_leg() const {  // past the corner's bisector: the second leg
    const Vec2 b{std::cos(0.5 * bend_rad), std::sin(0.5 * bend_rad)};
    return (pose.x_m - 10) * b.x + pose.y_m * b.y > 0 ? 2 : 1;
  }
  int leg_seen() const { return pose.x_m > 8.0 || beside_leg() == 2 ? 2 : 1; }
  double rect_gap(const Pose2& p) const {  // from the vehicle centre to the rectangle
    const double dx = std::max({rect_lo.x - p.x_m, 0.0, p.x_m - rect_hi.x}), dy = std::max({rect_lo.y - p.y_m, 0.0, p.y_m - rect_hi.y});
    return std::hypot(dx, dy);
  }
  PerceptionResult see(const PerceptionRequest& req, std::uint32_t frame) const {
    PerceptionResult r;
    r.frame = frame;
    r.exposure_settled = true;
    const double window_mid_x = pose.x_m + 1.7;  // the curb window looks 0.9-2.5 m ahead
    if (req.curb && !(window_mid_x > gap_from_x && window_mid_x < gap_to_x)) {
      r.curb_found = true;
      r.curb_heading_rad = wrap_angle(-pose.heading_rad);
      r.curb_distance_m = kCurbY + curb_offset - pose.y_m;
      if (pose.x_m > false_from_x && pose.x_m < false_to_x) r.curb_distance_m -= false_curb_m;
      if (bent && leg_seen() == 2) {
        r.curb_heading_rad = wrap_angle(bend_rad - pose.heading_rad);
        r.curb_distance_m = curb_dist(2);
      }
    }
    const Vec2 lm_v = to_vehicle(pose, {11.7, 0.72});
    const bool in_view = landmark_range_m <= 0 || (std::hypot(lm_v.x, lm_v.y) < landmark_range_m && lm_v.x > 0.6 &&
                                                   std::abs(std::atan2(lm_v.y, lm_v.x)) < landmark_half_view_rad);
    if (req.landmark != LandmarkKind::none && landmark_visible && in_view) {
      r.landmark_found = true;
      r.landmark_v = lm_v;
      if (landmark_stray_every > 0 && ++landmark_sightings % landmark_stray_every == 0) r.landmark_v = {r.landmark_v.x + landmark_stray_v.x, r.landmark_v.y + landmark_stray_v.y};
    }
    if (req.obstacle && box && camera_sees_box) {
      const Vec2 c = to_vehicle(pose, box_c);
      const double d = std::hypot(c.x, c.y);
      if (c.x > blind_m && c.x < see_far_m && std::abs(c.y) < 0.8 + box_r) {
        r.obstacle_found = true;
        r.obstacle_v = {c.x - box_r * c.x / d, c.y - box_r * c.y / d};
        // The bottom points farthest left and right, as far as the window (+-0.8 m) reaches.
        r.obstacle_left_v = {c.x, std::min(c.y + box_r + box_wide, 0.8)};
        r.obstacle_right_v = {c.x, std::max(c.y - box_r - box_wide, -0.8)};
      }
    }
    if (req.obstacle && rect) {
      const Vec2 near{std::clamp(pose.x_m, rect_lo.x, rect_hi.x), std::clamp(pose.y_m, std::max(rect_lo.y, seen_y_min), rect_hi.y)};
      const Vec2 nv = to_vehicle(pose, near);
      // Both in view: the detector reports the nearer.
      const bool nearer = !r.obstacle_found || std::hypot(nv.x, nv.y) < std::hypot(r.obstacle_v.x, r.obstacle_v.y);
      if (nv.x > blind_m && nv.x < 3.0 && std::abs(nv.y) < 0.8 && nearer) {
        r.obstacle_found = true;
        r.obstacle_v = nv;
        const Vec2 lv = to_vehicle(pose, {rect_lo.x, rect_hi.y}), rv = to_vehicle(pose, {rect_lo.x, std::max(rect_lo.y, seen_y_min)});
        r.obstacle_left_v = {lv.x, std::min(lv.y, 0.8)};
        r.obstacle_right_v = {rv.x, std::max(rv.y, -0.8)};
      }
    }
    return r;
  }
};

// The front array's readings of the round box: a transducer whose cone reaches it ranges its nearest
// surface; the point is on the axis, as the firmware makes it. The others range nothing out to the
// ring's maximum, passed on as such (as the firmware does).
void sonar_echoes(Truth& t) {
  t.echoes_v.clear();
  if (!t.sonar) return;
  for (int i = 0; i < arcos::kFrontSonars; ++i) {
    const arcos::SonarMount& m = arcos::kP3dxSonars[static_cast<std::size_t>(i)];
    const Vec2 c = to_vehicle(t.pose, t.box_c);
    const double dx = c.x - m.x_m, dy = c.y - m.y_m, d = std::hypot(dx, dy);
    const double off = std::abs(wrap_angle(std::atan2(dy, dx) - m.heading_deg * kPi / 180));
    const bool echo = t.box && d > t.box_r && d - t.box_r < arcos::kSonarMaxRangeM &&
                      off - std::asin(std::min(1.0, t.box_r / d)) <= arcos::kSonarHalfBeamDeg * kPi / 180;
    Vec2 p;
    arcos::sonar_point(m, echo ? d - t.box_r : arcos::kSonarMaxRangeM, p.x, p.y);
    t.echoes_v.push_back({p, {m.x_m, m.y_m}, arcos::kSonarHalfBeamDeg * kPi / 180, echo});
  }
}

// A round thing at c (a person, r 0.225 m) that the front sonar ranges; the camera sees it or not.
Truth sonar_thing(const Vec2& c, double r_m, bool camera_sees) {
  Truth t;
  t.box = true;
  t.sonar = true;
  t.camera_sees_box = camera_sees;
  t.box_r = r_m;
  t.box_c = c;
  return t;
}

struct RunResult {
  int ticks = 0, missed_cues = 0, avoid_cues = 0, blocked_cues = 0;
  bool arrived = false;
};

// 20 Hz control, a frame every 5th tick (4 Hz), up to max_s.
// `world` (if given) changes the truth before each tick (a person starting to walk).
RunResult drive(Repeat& rep, Truth& t, double max_s = 200, bool go = true, const std::function<void(Truth&)>& world = {}) {
  RunResult out;
  std::uint32_t frame = 0;
  for (int k = 0; k < static_cast<int>(max_s * 20); ++k) {
    const std::int64_t now = k * 50;
    if (world) world(t);
    sonar_echoes(t);
    rep.set_near_echoes(t.echoes_v);
    PerceptionResult r;
    const bool fresh = k % 5 == 0;
    if (fresh) r = t.see(rep.request(), frame++);
    const MissionTick mt = rep.update(now, t.odo, fresh ? &r : nullptr);
    out.missed_cues += mt.cue == Cue::landmark_missed;
    out.avoid_cues += mt.cue == Cue::obstacle_avoiding;
    out.blocked_cues += mt.cue == Cue::blocked_waiting;
    if (go && rep.phase() == RepeatPhase::ready) rep.go(now);
    if (rep.phase() == RepeatPhase::arrived) { out.arrived = true; break; }
    t.step(mt.cmd, 0.05, mt.brake);
    ++out.ticks;
  }
  return out;
}

// A repeat begun on the straight route without a landmark, with a box in the truth (the test places it).
struct BoxRun {
  RepeatConfig cfg;
  Route route = straight_route(false);
  Repeat rep{cfg};
  Truth t;
  BoxRun() {
    start(rep, route);
    t.box = true;
  }
  BoxRun(const BoxRun&) = delete;  // rep points into route
  BoxRun& operator=(const BoxRun&) = delete;
};

TEST(Repeat, ArrivesAtTheTaughtEndDespiteOdometryErrorsAndFixesItsPosition) {
  const Route route = straight_route();
  Repeat rep;
  start(rep, route);
  Truth t;
  const RunResult r = drive(rep, t);
  ASSERT_TRUE(r.arrived);
  EXPECT_LT(std::hypot(t.pose.x_m - 22, t.pose.y_m), 0.10);
  EXPECT_EQ(rep.stats().landmark_fixes, 1);
  EXPECT_GT(rep.stats().curb_fixes, 20);
  EXPECT_GT(t.min_curb, route.dist1_m - 0.05);
  // Odometry alone (0.5 % long, turning 0.11 deg per metre) ends far from where the dog is.
  EXPECT_GT(std::hypot(t.odo.x_m - t.pose.x_m, t.odo.y_m - t.pose.y_m), 0.3);
}

// Every second sighting of the hydrant is a stray one, 0.25 m farther and 0.13 m aside (a person passing
// behind it, a reflection): the fix takes the sightings that agree, not the mean of the first two. Against
// the fix without strays: the rule of the first two (agree_n 2, any spread) moves it by half the offset.
TEST(Repeat, AStrayLandmarkSightingDoesNotMoveTheFix) {
  const Route route = straight_route();
  const auto fixed_at = [&](int stray_every, int agree_n, double agree_m) {
    RepeatConfig cfg;
    cfg.landmark_agree_n = agree_n;
    cfg.landmark_agree_m = agree_m;
    Repeat rep(cfg);
    start(rep, route);
    Truth t;
    t.landmark_stray_every = stray_every;
    EXPECT_TRUE(drive(rep, t).arrived);
    EXPECT_EQ(rep.stats().landmark_fixes, 1);
    for (const MissionEvent& e : rep.log().events)
      if (e.kind == EventKind::position_fix) return Vec2{e.after.x_m, e.after.y_m};
    return Vec2{1e9, 1e9};
  };
  const RepeatConfig defaults;
  const Vec2 clean = fixed_at(0, defaults.landmark_agree_n, defaults.landmark_agree_m);
  const Vec2 agreeing = fixed_at(2, defaults.landmark_agree_n, defaults.landmark_agree_m);
  const Vec2 first_two = fixed_at(2, 2, 1e9);
  EXPECT_LT(std::hypot(agreeing.x - clean.x, agreeing.y - clean.y), 0.01);
  EXPECT_GT(std::hypot(first_two.x - clean.x, first_two.y - clean.y), 0.1);
}

// Every sighting of the hydrant is off by the same 0.25 m along and 0.13 m aside (a wrong detection that
// repeats in every frame while the dog stands): more than odometry drifts over the 12 m to it, so it is
// looked at again from turned poses and then reported missed, not taken. With the gate as wide as the
// old one (0.6 m), it is taken.
TEST(Repeat, AFixFurtherThanTheOdometryDriftsIsLookedAtAgainNotTaken) {
  const Route route = straight_route();
  struct Case {
    double gate_per_m;
    int fixes, missed;
  };
  for (const Case c : {Case{RepeatConfig{}.landmark_gate_per_m, 0, 1}, Case{1.0, 1, 0}}) {
    SCOPED_TRACE(c.gate_per_m);
    RepeatConfig cfg;
    cfg.landmark_gate_per_m = c.gate_per_m;
    Repeat rep(cfg);
    start(rep, route);
    Truth t;
    t.landmark_stray_every = 1;
    ASSERT_TRUE(drive(rep, t).arrived);
    EXPECT_EQ(rep.stats().landmark_fixes, c.fixes);
    EXPECT_EQ(rep.stats().landmarks_missed, c.missed);
  }
}

TEST(Repeat, WithoutLandmarksTheAlongTrackErrorOfOdometryRemains) {
  const Route route = straight_route();
  RepeatConfig cfg;
  cfg.use_landmarks = false;
  Repeat rep(cfg);
  start(rep, route);
  Truth t;
  t.scale_err = 0.02;
  ASSERT_TRUE(drive(rep, t).arrived);
  EXPECT_EQ(rep.stats().landmark_fixes, 0);
  // The curb holds the lateral error; along the curb the 2 % remain: about 0.43 m short.
  EXPECT_GT(std::hypot(t.pose.x_m - 22, t.pose.y_m), 0.3);
  EXPECT_LT(std::abs(t.pose.y_m), 0.05);
}

TEST(Repeat, AMissedLandmarkIsLookedForAgainThenTheUserIsToldAndTheDogGoesOn) {
  const Route route = straight_route();
  Repeat rep;
  start(rep, route);
  Truth t;
  t.landmark_visible = false;
  const RunResult r = drive(rep, t);
  ASSERT_TRUE(r.arrived);
  EXPECT_EQ(rep.stats().landmarks_missed, 1);
  EXPECT_EQ(r.missed_cues, 1);
  int missed_events = 0;
  for (const MissionEvent& e : rep.log().events) missed_events += e.kind == EventKind::landmark_missed;
  EXPECT_EQ(missed_events, 1);
}

// A box on the path 1 m beyond the look-from point of the route's hydrant (at x = 10, the hydrant 1.8 m
// ahead-left of it), and the hydrant seen only from near there (within 2.8 m, 30 deg of straight ahead):
// a detour around the box rejoins the path past the point, from where the hydrant is behind the dog.
// It looks first from where it stops for the box; with look_early_m = 0 it misses the hydrant.
TEST(Repeat, SomethingInTheWayJustBeforeALandmarksLookFromPointIsLookedPastFirst) {
  for (const double early_m : {RepeatConfig{}.look_early_m, 0.0}) {
    SCOPED_TRACE(early_m);
    RepeatConfig cfg;
    cfg.look_early_m = early_m;
    cfg.aim_looks = false;  // the look from past the box with the taught heading (the next test aims it)
    const Route route = straight_route();
    Repeat rep(cfg);
    start(rep, route);
    Truth t;
    t.landmark_range_m = 2.8;
    t.landmark_half_view_rad = 30 * kPi / 180;
    t.box = true;
    t.box_c = {11.25, 0.0};
    const RunResult r = drive(rep, t);
    ASSERT_TRUE(r.arrived);
    EXPECT_EQ(rep.stats().obstacles_avoided, 1);
    EXPECT_GT(t.min_box_clear, 0.19 + 0.05);
    EXPECT_EQ(rep.stats().landmark_fixes, early_m > 0 ? 1 : 0);
    EXPECT_EQ(rep.stats().landmarks_missed, early_m > 0 ? 0 : 1);
  }
}

// The look from past a detour (the look-from point lay on it, and the look did not come early) with the
// taught heading: the hydrant lies far off it, beside the dog, outside every turned look (stress variant
// 1006 so missed its hydrant at 74 deg). Aimed so that the hydrant lies where the trainer saw it, the
// look finds it and fixes the position.
TEST(Repeat, ALookFromPastADetourIsAimedWhereTheTrainerSawTheLandmark) {
  for (const bool aim : {true, false}) {
    SCOPED_TRACE(aim);
    RepeatConfig cfg;
    cfg.look_early_m = 0;
    cfg.aim_looks = aim;
    const Route route = straight_route();
    Repeat rep(cfg);
    start(rep, route);
    Truth t;
    t.landmark_range_m = 2.8;
    t.landmark_half_view_rad = 20 * kPi / 180;
    t.box = true;
    t.box_c = {9.9, 0.0};
    const RunResult r = drive(rep, t);
    ASSERT_TRUE(r.arrived);
    EXPECT_EQ(rep.stats().obstacles_avoided, 1);
    EXPECT_EQ(rep.stats().landmark_fixes, aim ? 1 : 0);
    EXPECT_EQ(rep.stats().landmarks_missed, aim ? 0 : 1);
  }
}

TEST(Repeat, ABoxOnThePathIsPassedOnTheSideAwayFromTheCurb) {
  const Route route = straight_route(false);
  Repeat rep;
  start(rep, route);
  Truth t;
  t.box = true;
  double min_y = 0;
  std::uint32_t frame = 0;
  bool arrived = false;
  int avoid_cues = 0;
  for (int k = 0; k < 200 * 20 && !arrived; ++k) {
    PerceptionResult r;
    const bool fresh = k % 5 == 0;
    if (fresh) r = t.see(rep.request(), frame++);
    const MissionTick mt = rep.update(k * 50, t.odo, fresh ? &r : nullptr);
    avoid_cues += mt.cue == Cue::obstacle_avoiding;
    if (rep.phase() == RepeatPhase::ready) rep.go(k * 50);
    arrived = rep.phase() == RepeatPhase::arrived;
    t.step(mt.cmd, 0.05, mt.brake);
    if (std::abs(t.pose.x_m - 6.0) < 0.5) min_y = std::min(min_y, t.pose.y_m);
  }
  ASSERT_TRUE(arrived);
  EXPECT_EQ(rep.stats().obstacles_avoided, 1);
  EXPECT_GE(avoid_cues, 1);
  EXPECT_LT(min_y, -0.4);                 // beside the box, on the right (the curb is on the left)
  EXPECT_GT(t.min_box_clear, 0.19 + 0.05);  // the body (half width 0.19 m) never touched it
  EXPECT_LT(std::hypot(t.pose.x_m - 22, t.pose.y_m), 0.25);  // no landmark on this route: 0.5 % of 22 m and the detour
}

// A box seen 8 cm narrower than it is on the side the dog passes: the detour passes 7 cm from it, and
// the oblique front sonars range its face beside the body (an echo is put on a transducer's axis, which
// for the 30 deg ones lands inside the band in front). That is the box being passed, where it was
// seen: no stop for it (stress variant 1001 stopped beside its box, backed off and never passed it).
// Something the detour did not know about still stops the dog (SomeoneStandingRightInFront...).
TEST(Repeat, TheSonarsEchoOfTheBoxBeingPassedIsNotANearStop) {
  BoxRun run;
  const RepeatConfig& cfg = run.cfg;
  Repeat& rep = run.rep;
  Truth& t = run.t;
  t.sonar = true;
  t.box_wide = -0.08;
  const RunResult r = drive(rep, t, 120);
  EXPECT_TRUE(r.arrived);
  EXPECT_EQ(rep.stats().obstacles_avoided, 1);
  EXPECT_EQ(rep.stats().near_stops, 0);
  EXPECT_GT(t.min_box_clear, cfg.half_width_m + 0.03);  // passed it, not touched
}

// A box whose side reaches 2 cm into the pass line's body band although the camera saw it 17 cm
// narrower (default variant 1006: a box turned 15 deg, its far corner toward the pass line). The sonar
// stops the dog beside it, and the echoes that persist are points of its face: each the point of its
// cone's arc nearest what was seen there, not a touch circle around the axis point. The usual margin
// (0.15 m) from that face leaves the sidewalk (free space 0.72 m beyond the path); from a face the sonar
// ranged it may shrink to squeeze_margin_m, and the dog passes without touching it. Kept at 0.15 m, the
// dog waits there.
TEST(Repeat, APassLineTooCloseToTheBoxIsWidenedByItsFaceTheSonarRangedWithinTheSidewalk) {
  for (const bool squeeze : {true, false}) {
    SCOPED_TRACE(squeeze ? "squeezed" : "usual margin only");
    RepeatConfig cfg;
    cfg.blocked_wait_ms = 2000;
    if (!squeeze) cfg.squeeze_margin_m = cfg.avoid_margin_m;
    const Route route = straight_route(false, 0.72f);
    Repeat rep(cfg);
    start(rep, route);
    Truth t;
    t.box = true;
    t.sonar = true;
    t.box_wide = -0.17;
    const RunResult r = drive(rep, t, 150);
    EXPECT_EQ(r.arrived, squeeze);
    EXPECT_GE(rep.stats().near_stops, 1);  // it did stop beside the box
    EXPECT_GT(t.min_box_clear, cfg.half_width_m) << "touched the box";
    if (squeeze) {
      EXPECT_LT(std::hypot(t.pose.x_m - 22, t.pose.y_m), 0.25);
    } else {
      EXPECT_GE(r.blocked_cues, 2);
    }
  }
}

TEST(Repeat, NoRoomOnTheSidewalkMeansStopWaitAndLookAgain) {
  const Route route = straight_route(false, 0.2f, 0.95f);  // a narrow sidewalk and the curb right there
  RepeatConfig cfg;
  cfg.blocked_wait_ms = 2000;
  Repeat rep(cfg);
  start(rep, route);
  Truth t;
  t.box = true;
  const RunResult r = drive(rep, t, 60);
  EXPECT_FALSE(r.arrived);
  EXPECT_GE(r.blocked_cues, 2);  // blocked, waited, looked again: still blocked
  EXPECT_GE(rep.stats().blocked, 2);
  EXPECT_EQ(rep.stats().obstacles_avoided, 0);
  EXPECT_GT(t.min_box_clear, 0.5);  // stopped well before it
  // The log says why, per side: away from the curb the sidewalk ends (0.2 m free), toward it the curb
  // is right there (0.95 m sidewalk, the band leaves no room).
  int blocked_events = 0;
  for (const MissionEvent& e : rep.log().events) {
    if (e.kind != EventKind::blocked) continue;
    ++blocked_events;
    EXPECT_EQ(static_cast<DetourRefusal>(e.refused_away), DetourRefusal::off_sidewalk) << to_string(static_cast<DetourRefusal>(e.refused_away));
    EXPECT_NE(static_cast<DetourRefusal>(e.refused_curb_side), DetourRefusal::none) << to_string(static_cast<DetourRefusal>(e.refused_curb_side));
  }
  EXPECT_GE(blocked_events, 2);
}

// No room on the side away from the curb (free space 0.2 m): the way around goes toward the curb only
// if the centre stays the band margin outside Dist1 (0.45 m + 0.08 m here); the issue allows 5 cm inside
// Dist1 and curb following's own error takes some of it (default variant 1011 passed a box at Dist1
// exactly and came 0.476 m from the curb, 8 mm inside the limit). A box 4 cm further toward the curb
// than that leaves no passage: the dog waits.
TEST(Repeat, AWayAroundTowardTheCurbKeepsTheBandMarginOutsideDist1) {
  const RepeatConfig cfg;
  struct Case {
    double need_off_m;  // how far toward the curb the centre must go to pass the box with the margin
    bool passes;
  };
  const double lim = kCurbY - 0.45 - cfg.curb_band_margin_m;
  for (const Case c : {Case{lim - 0.04, true}, Case{lim + 0.04, false}}) {
    const Route route = straight_route(false, 0.2f, 0.45f);
    Repeat rep(cfg);
    start(rep, route);
    Truth t;
    t.box = true;
    t.box_c = {6.0, c.need_off_m - cfg.half_width_m - cfg.avoid_margin_m - t.box_r};
    const RunResult r = drive(rep, t, 90);
    EXPECT_EQ(r.arrived, c.passes) << "needed " << c.need_off_m << " m toward the curb";
    EXPECT_GT(t.min_curb, 0.45 + 0.02) << "needed " << c.need_off_m << " m toward the curb";
    EXPECT_GT(t.min_box_clear, cfg.half_width_m + 0.05);
    if (!c.passes) {
      EXPECT_GE(r.blocked_cues, 1);
    }
  }
}

// The same band beside a fixed obstacle: the taught path steps toward the curb around a sewer cover
// (right of the path, the sidewalk narrow on the right), and a box stands on that avoidance segment.
// The band is the distance from the taught curb line, not an offset from the segment the dog is on
// (which is already 0.29 m toward the curb): stress variant 1017 planned its detour from such a segment
// 0.49 m from the curb (Dist1 0.53 m) and rubbed along the curb. A table: the box leaves the band's room
// (the dog goes around and arrives) or 4 cm less (it waits, never nearer the curb than the band).
TEST(Repeat, AWayAroundOnAnAvoidanceSegmentKeepsTheBandFromTheCurbItself) {
  const RepeatConfig cfg;
  const Node cover = fixed_obstacle_at(15, -0.3);
  const double dist1 = 0.45, lim = kCurbY - dist1 - cfg.curb_band_margin_m;  // the centre's limit, y
  struct Case {
    double box_hi_y;  // the box's edge toward the curb
    bool passes;
  };
  for (const Case c : {Case{lim - cfg.half_width_m - cfg.avoid_margin_m - 0.04, true}, Case{lim - cfg.half_width_m - cfg.avoid_margin_m + 0.04, false}}) {
    Route with = straight_route_with(cover);
    with.dist1_m = static_cast<float>(dist1);
    with.free_m = 0.2f;
    Repeat rep(cfg);
    start(rep, with);
    ASSERT_EQ(rep.waypoint_count(), 4u + 2u);  // the cover's avoidance nodes, toward the curb
    Truth t;
    t.box = true;
    t.box_c = {15.9, c.box_hi_y - t.box_r};
    t.watch = {cover.pose.x_m, cover.pose.y_m};
    const RunResult r = drive(rep, t, 120);
    EXPECT_EQ(r.arrived, c.passes) << "box edge at y " << c.box_hi_y;
    EXPECT_GT(t.min_curb, dist1 + cfg.curb_band_margin_m - 0.03) << "box edge at y " << c.box_hi_y;
    EXPECT_GT(t.min_box_clear, cfg.half_width_m + 0.05);
    EXPECT_GT(t.min_watch - cfg.half_width_m, 0.3 + 0.05) << "the body went over the cover";
    if (!c.passes) {
      EXPECT_GE(r.blocked_cues, 1);
    }
  }
}

// On a detour toward the curb the camera sees the curb inside Dist1: the estimate was off across the
// sidewalk (here the curb juts out 0.3 m from x = 11 on, beyond what a curb fix takes while stepping
// around). The dog stops there and waits rather than step nearer to the road.
TEST(Repeat, TheCurbSeenInsideTheBandOnADetourStopsTheDog) {
  const RepeatConfig cfg;
  const Route route = straight_route(false, 0.2f, 0.45f);
  Repeat rep(cfg);
  start(rep, route);
  Truth t;
  t.box = true;
  t.box_c = {13.0, 0.40 - cfg.half_width_m - cfg.avoid_margin_m - t.box_r};  // passed at y 0.40 (allowed: 0.47)
  const RunResult r = drive(rep, t, 60, true, [](Truth& w) { w.curb_offset = w.pose.x_m > 11.0 ? -0.3 : 0.0; });
  EXPECT_FALSE(r.arrived);
  EXPECT_GE(r.blocked_cues, 1);
  EXPECT_GT(t.min_curb, 0.45 - 0.05);  // the limit: Dist1 minus 5 cm
  EXPECT_GT(t.min_box_clear, cfg.half_width_m + 0.05);
}

// Where the curb has a gap (a driveway), a way around a box toward the curb is refused: the guard that
// stops a detour inside Dist1 needs curb sightings, and in the gap nothing would stop it short of the
// road (stress variant 1018 stepped toward the road so). The same box beside a curb that is seen is
// passed on the curb side. The far side has no room (free space 0.2 m).
TEST(Repeat, NoDetourTowardTheCurbWhereTheCurbHasAGap) {
  const RepeatConfig cfg;
  for (const bool gap : {false, true}) {
    const Route route = straight_route(false, 0.2f, 0.45f);
    Repeat rep(cfg);
    start(rep, route);
    Truth t;
    t.box = true;
    t.box_c = {8.0, 0.40 - cfg.half_width_m - cfg.avoid_margin_m - t.box_r};  // passed at y 0.40 (allowed: 0.47)
    if (gap) {
      t.gap_from_x = 5.0;
      t.gap_to_x = 10.5;
    }
    double max_y = -1;
    const RunResult r = drive(rep, t, 80, true, [&](Truth& w) { max_y = std::max(max_y, w.pose.y_m); });
    EXPECT_EQ(r.arrived, !gap) << (gap ? "gap" : "curb seen");
    EXPECT_EQ(rep.stats().obstacles_avoided >= 1, !gap) << (gap ? "gap" : "curb seen");
    if (gap) {
      EXPECT_GE(r.blocked_cues, 1);
      EXPECT_LT(max_y, 0.1) << "stepped toward the curb in the gap";
    }
    EXPECT_GT(t.min_box_clear, cfg.half_width_m + 0.05) << (gap ? "gap" : "curb seen");
  }
}

// A box seen late (missed until close ahead), with a way around only toward the curb: the first leg of that way would
// be steep (0.3 m ahead, 0.4 m across), and a sharp turn that close to the band swings the body past it
// (stress variants 1009 and 1010 came to Dist1 - 5 cm so). The dog steps back and goes around from
// there, its first leg no steeper than 45 deg.
TEST(Repeat, AWayTowardTheCurbFromTooCloseIsTakenFromAStepBack) {
  const RepeatConfig cfg;
  const Route route = straight_route(false, 0.2f, 0.45f);
  Repeat rep(cfg);
  start(rep, route);
  Truth t;
  t.box = true;
  t.see_far_m = 1.05;  // missed until its near face is 0.8 m ahead of the centre; then seen as usual
  t.box_c = {8.0, 0.40 - cfg.half_width_m - cfg.avoid_margin_m - t.box_r};
  double steepest_rad = 0;
  Pose2 last = t.pose;
  const RunResult r = drive(rep, t, 120, true, [&](Truth& w) {
    if (w.box_c.x - w.pose.x_m < 1.05) w.see_far_m = 3.0;
    const double dx = w.pose.x_m - last.x_m, dy = w.pose.y_m - last.y_m;
    if (dx > 0 && std::hypot(dx, dy) > 1e-4) steepest_rad = std::max(steepest_rad, std::abs(std::atan2(dy, dx)));
    last = w.pose;
  });
  EXPECT_TRUE(r.arrived);
  EXPECT_EQ(rep.stats().obstacles_avoided, 1);
  EXPECT_LT(steepest_rad, 45 * kPi / 180);  // without the step back: 49 deg
  EXPECT_GT(t.min_box_clear, cfg.half_width_m + 0.05);
  EXPECT_GT(t.min_curb, 0.45 + cfg.curb_band_margin_m - 0.02);
}

// A person steps in front of the dog where the camera cannot look (its obstacle window starts 0.8 m
// ahead) and waits there: the front sonar stops the dog short of them, the user is told, and once the
// person has stepped aside the dog goes on and arrives. A table: the camera blind to them the whole way
// (only the sonar), or seeing them too (then it may also step around them): never a touch.
TEST(Repeat, SomeoneStandingRightInFrontIsSeenByTheSonarAndWaitedFor) {
  const RepeatConfig cfg;
  for (const bool camera : {false, true}) {
    const Route route = straight_route(false);
    Repeat rep(cfg);
    start(rep, route);
    Truth t = sonar_thing({1e3, 0}, 0.225, camera);  // not there yet
    int stood_ms = 0;
    bool stepped_in = false;
    const RunResult r = drive(rep, t, 120, true, [&](Truth& w) {
      // 0.5 m ahead of the dog's front once it is past x = 5; steps aside after standing there 4 s.
      if (!stepped_in && w.pose.x_m > 5.0) {
        w.box_c = {w.pose.x_m + cfg.half_length_m + 0.5 + w.box_r, w.pose.y_m};
        stepped_in = true;
      }
      if (stepped_in && (stood_ms += 50) > 4000) w.box_c.y = -1.5;
    });
    EXPECT_TRUE(r.arrived) << (camera ? "camera and sonar" : "sonar only");
    if (!camera) {
      EXPECT_GE(rep.stats().near_stops, 1);
      EXPECT_GE(r.blocked_cues, 1);
    }
    EXPECT_GT(t.min_box_clear, cfg.half_length_m + 0.1) << (camera ? "camera and sonar" : "sonar only");
  }
}

// Something stands right in front of the dog where the camera cannot look (stress variant 1018: a box
// the camera lost from sight on a detour) and stays there. The sonar stops the dog; when the echo is
// still there after the wait, the dog remembers it like a touch, backs off and steps around it, instead
// of stopping in front of it again and again (1018 stood 272 times so). A table of places across the
// path; never a touch.
TEST(Repeat, SomethingStandingRightInFrontIsSteppedAroundAfterTheWait) {
  const RepeatConfig cfg;
  for (const double y : {0.0, -0.12, 0.12}) {
    const Route route = straight_route(false);
    Repeat rep(cfg);
    start(rep, route);
    Truth t = sonar_thing({8.0, y}, 0.2, false);
    const RunResult r = drive(rep, t, 150);
    EXPECT_TRUE(r.arrived) << "box at y " << y;
    EXPECT_GE(rep.stats().near_stops, 2) << "box at y " << y;
    EXPECT_LE(rep.stats().near_stops, 4) << "box at y " << y;
    EXPECT_GE(rep.stats().obstacles_avoided, 1) << "box at y " << y;
    EXPECT_GT(t.min_box_clear, cfg.half_width_m + 0.05) << "box at y " << y;
  }
}

// A person stops in front of the dog where the camera cannot look (0.2 m from its front) and stays
// through the wait, so the persistent echo leaves touches and the dog backs off; meanwhile they walk
// off the sidewalk. The sonar then ranges past where they stood: the touches are forgotten and the dog
// goes on along its path. Kept for the rest of the route, they are stepped around where nothing is (and
// in stress variant 1011 they closed the only way past a box beside them: 271 waits). A table of how
// soon in the back-off (2.5 s) the person leaves; one still there when it ends is stepped around.
TEST(Repeat, WhereAPersonStoodAndWalkedOffIsForgottenOnceTheSonarRangesPastIt) {
  struct Out {
    bool arrived = false;
    int near_touches = 0;
    double max_dev_m = 0;  // the body centre's farthest from the path (y = 0) near where the person stood
  };
  const auto run = [](int clear_ms, double leave_after_s) {
    RepeatConfig cfg;
    cfg.touch_clear_ms = clear_ms;
    const Route route = straight_route(false);
    Repeat rep(cfg);
    start(rep, route);
    Truth t = sonar_thing({8.0, 0.0}, 0.225, false);
    Out o;
    double since_touch_s = -1;
    o.arrived = drive(rep, t, 150, true, [&](Truth& w) {
      if (since_touch_s < 0 && rep.stats().near_touches > 0) since_touch_s = 0;
      if (since_touch_s >= 0) since_touch_s += 0.05;
      // Off the sidewalk away from the curb (y = 1), then standing there.
      w.box_v = since_touch_s > leave_after_s && w.box_c.y > -2.5 ? Vec2{0, -1.0} : Vec2{0, 0};
      if (w.pose.x_m > 5.5 && w.pose.x_m < 10) o.max_dev_m = std::max(o.max_dev_m, std::abs(w.pose.y_m));
    }).arrived;
    o.near_touches = rep.stats().near_touches;
    return o;
  };
  const RepeatConfig cfg;
  for (const double leave_s : {0.0, 0.5, 1.0}) {
    SCOPED_TRACE(testing::Message() << "leaves " << leave_s << " s after the touch");
    const Out with = run(cfg.touch_clear_ms, leave_s);
    EXPECT_TRUE(with.arrived);
    EXPECT_EQ(with.near_touches, 1);
    EXPECT_LT(with.max_dev_m, 0.1) << "stepped around where the person had stood";
    const Out without = run(1000000000, leave_s);
    EXPECT_EQ(without.near_touches, 1);
    EXPECT_GT(without.max_dev_m, 0.3) << "kept to the path without the rule: the test no longer tests it";
  }
}

// A person walks up to the dog while its camera does not look (it stood at a landmark) and stops in
// front of it; after a moment they step aside, away from the curb, and walk past. A detour planned at
// once goes to that same side (the curb is on the other) and into them (stress variant 1005). Something
// standing that appears close where nothing was known is waited for once, then looked at again.
TEST(Repeat, APersonWhoStopsCloseInFrontIsWaitedForNotSteppedAround) {
  BoxRun run;
  const RepeatConfig& cfg = run.cfg;
  Repeat& rep = run.rep;
  Truth& t = run.t;
  t.box_r = 0.225;
  t.camera_sees_box = false;
  t.blind_m = 0.8;  // the real obstacle window's near edge
  t.box_c = {1e3, 0};
  double stood_s = -1;
  const RunResult r = drive(rep, t, 120, true, [&](Truth& w) {
    if (stood_s < 0 && w.pose.x_m > 6.0) {  // its near face 0.75 m in front of the dog's centre
      w.box_c = {w.pose.x_m + 0.75 + w.box_r, w.pose.y_m};
      w.camera_sees_box = true;
      stood_s = 0;
    }
    if (stood_s < 0) return;
    stood_s += 0.05;
    if (stood_s > 1.5 && w.box_c.y > -0.6) w.box_v = {0, -1.0};  // aside, away from the curb
    else if (stood_s > 1.5) w.box_v = {-1.2, 0};                   // and past the dog
    else w.box_v = {0, 0};
    if (w.box_c.x < -5) w.box_v = {0, 0};
  });
  EXPECT_TRUE(r.arrived);
  EXPECT_GE(rep.stats().close_waits, 1);
  EXPECT_GT(t.min_box_clear, cfg.half_width_m + 0.05);  // without the wait: -0.02 (a collision)
}

// The far edge of the sidewalk is the trainer's width from the curb line, not a node's own distance
// plus the free space: the taught path wanders a few cm (here one node 0.1 m nearer the curb, just
// before a box), and a detour away from the curb that fits the sidewalk by 2 cm was refused so (stress
// variant 1004 waited at the scene's box to the time limit). The box leaves 0.57 m to the far edge
// (free space 0.9 m beyond the path): the dog passes it and keeps its body on the sidewalk.
TEST(Repeat, TheSidewalksFarEdgeIsTheTrainersWidthFromTheCurb) {
  const RepeatConfig cfg;
  Node wiggle = straight_route(false).nodes[1];
  wiggle.pose = {5.0, 0.1, 0};
  wiggle.curb_distance_m = static_cast<float>(kCurbY - 0.1);
  const Route with = straight_route_with(wiggle, 0, 0.9f);
  Repeat rep(cfg);
  start(rep, with);
  Truth t;
  t.box = true;
  t.box_c = {6.2, -0.33 + t.box_r};  // its right edge 0.33 m right of the path: passed 0.67 m right
  double min_y = 0;
  const RunResult r = drive(rep, t, 120, true, [&](Truth& w) { min_y = std::min(min_y, w.pose.y_m); });
  EXPECT_TRUE(r.arrived);
  EXPECT_EQ(rep.stats().obstacles_avoided, 1);
  EXPECT_GT(t.min_box_clear, cfg.half_width_m + 0.05);
  EXPECT_GT(min_y - cfg.half_width_m, -0.9 - 0.03);  // the body on the sidewalk (its far edge y -0.9)
}

// The same far edge on a way around a fixed obstacle: the map's sewer cover on the path puts two nodes
// 0.24 m toward the curb, and a box 2.5 m further leaves room only away from the curb, 0.70 m from the
// taught path (its right edge 0.36 m right of it; the sidewalk's far edge 0.9 m). Measured from the way
// around, which is already toward the curb, or from a curb line 10 cm nearer (the trainer's wiggle),
// that room was refused (stress variant 1019 waited so at its box after the cover).
TEST(Repeat, AWayAroundAfterAFixedObstacleHasTheTrainersFreeSpaceFromTheTaughtPath) {
  const RepeatConfig cfg;
  Route r;
  ASSERT_TRUE(r.set_name("cover"));
  r.curb_side = +1;
  r.dist1_m = 0.5f;
  r.dist2_m = 1.3f;
  r.free_m = 0.9f;
  auto node = [&](NodeType type, double x, double y, float radius = 0) {
    Node n;
    n.type = type;
    n.pose = {x, y, 0};
    n.radius_m = radius;
    if (type != NodeType::fixed_obstacle) n.curb_distance_m = static_cast<float>(kCurbY - y);
    n.params.env_intensity = 100;
    ASSERT_TRUE(r.nodes.push_back(n));
  };
  node(NodeType::terminal, 0, 0);
  node(NodeType::curb_following, 1.5, 0.1);  // the trainer's wiggle toward the curb
  node(NodeType::curb_following, 2.5, 0);
  node(NodeType::fixed_obstacle, 4.0, -0.35, 0.4f);
  node(NodeType::curb_following, 10, 0);
  node(NodeType::terminal, 12, 0);
  Repeat rep(cfg);
  start(rep, r);
  ASSERT_EQ(rep.waypoint_count(), 5u + 2u);
  Truth t;
  t.box = true;
  t.box_c = {6.5, -0.36 + t.box_r};
  t.watch = {4.0, -0.35};
  double min_y = 0;
  const RunResult res = drive(rep, t, 120, true, [&](Truth& w) { min_y = std::min(min_y, w.pose.y_m); });
  EXPECT_TRUE(res.arrived);
  EXPECT_EQ(rep.stats().obstacles_avoided, 1);
  EXPECT_GT(t.min_box_clear, cfg.half_width_m + 0.05);
  EXPECT_GT(t.min_watch - cfg.half_width_m, 0.3 + 0.05) << "the body went over the cover";
  EXPECT_GT(min_y - cfg.half_width_m, -0.9 - 0.03);  // the body on the sidewalk
}

// Drives the straight route with `extra` on the map past curb sightings `false_m` nearer than the curb
// from from_x to to_x: arrived, the worst lateral estimate error from 12 to 18 m, re-acquisitions, and
// the closest the centre came to `extra`.
struct FalseCurbRun {
  bool arrived = false;
  double worst_lat_err = 0, min_watch = 1e9;
  int reacquired = 0;
};
FalseCurbRun drive_past_false_curb(const Node& extra, double false_m, double from_x, double to_x) {
  const Route with = straight_route_with(extra);
  Repeat rep;
  start(rep, with);
  Truth t;
  t.false_curb_m = false_m;
  t.false_from_x = from_x;
  t.false_to_x = to_x;
  t.watch = {extra.pose.x_m, extra.pose.y_m};
  FalseCurbRun out;
  const RunResult r = drive(rep, t, 120, true, [&](Truth& w) {
    if (w.pose.x_m > 12 && w.pose.x_m < 18) out.worst_lat_err = std::max(out.worst_lat_err, std::abs(rep.estimate(w.odo).y_m - w.pose.y_m));
  });
  out.arrived = r.arrived;
  out.min_watch = t.min_watch;
  out.reacquired = rep.stats().curb_reacquired;
  return out;
}

// On the way around a fixed obstacle (a sewer cover beside the path) the curb window's sightings agree
// with each other and not with the estimate: the edge of something flat near the cover, not the curb.
// They are not taken as a lost curb found again there (stress variant 1007 took such a "fix", 0.54 m,
// and drove onto the cover); past the cover the curb is followed as before.
TEST(Repeat, AgreeingCurbSightingsOnAWayAroundAFixedObstacleAreNotAReacquiredCurb) {
  const Node cover = fixed_obstacle_at(15, -0.4);
  const FalseCurbRun r = drive_past_false_curb(cover, 0.5, 13.5, 16.5);
  EXPECT_TRUE(r.arrived);
  EXPECT_LT(r.worst_lat_err, 0.15);
  EXPECT_GT(r.min_watch - 0.19, 0.4 - 0.03);  // the body kept (nearly) the avoidance distance
  EXPECT_EQ(r.reacquired, 0);
}

// A hydrant of the map stands in front of the curb, in the curb window: its edge gives sightings that
// agree with each other and not with the estimate (0.48 m nearer than the curb). They are not a lost
// curb found again (stress variant 1007 took such a "fix" and walked half a metre off its path, onto
// the sewer cover).
TEST(Repeat, AgreeingCurbSightingsBesideTheMapsHydrantAreNotAReacquiredCurb) {
  Node hydrant;
  hydrant.type = NodeType::hydrant;
  hydrant.pose = {14.5, 0.72, 0};
  hydrant.radius_m = 0.125f;
  // The sightings while the hydrant is in the window (0.9-2.5 m ahead).
  const FalseCurbRun r = drive_past_false_curb(hydrant, 0.48, 14.5 - 2.5, 14.5 - 0.8);
  EXPECT_TRUE(r.arrived);
  EXPECT_LT(r.worst_lat_err, 0.15);
  EXPECT_EQ(r.reacquired, 0);
}

// The sonar is for what the map and the camera do not know: an echo from the map's own hydrant in front
// (a detour turning past it) does not stop the dog; the same echo where the map has nothing does.
TEST(Repeat, AnEchoFromTheMapsOwnHydrantIsNotANearStop) {
  Node hydrant;
  hydrant.type = NodeType::hydrant;
  hydrant.pose = {0.8, 0.0, 0};
  hydrant.radius_m = 0.125f;
  for (const bool on_map : {true, false}) {
    const Route with = on_map ? straight_route_with(hydrant, 0) : straight_route(false);
    Repeat rep;
    start(rep, with);
    Truth t;
    t.accel_m_s2 = 0;  // at speed after a second: the hydrant's near side 0.23 m from the front
    (void)drive(rep, t, 1.0, true);  // start confirmed by the curb, then the go
    ASSERT_EQ(rep.phase(), RepeatPhase::drive);
    const Vec2 echo_v = to_vehicle(t.pose, {0.8 - 0.125, 0.0});  // the hydrant's near side, 0.23 m from the front
    const NearEcho echo{echo_v, {0.166, 0.0}, 0.0};
    rep.set_near_echoes(std::span<const NearEcho>(&echo, 1));
    (void)rep.update(2000, t.odo, nullptr);
    EXPECT_EQ(rep.phase() == RepeatPhase::blocked, !on_map) << (on_map ? "the map's hydrant" : "something unknown");
    EXPECT_EQ(rep.stats().near_stops, on_map ? 0 : 1);
  }
}

// Nearing a bend, the curb window sees the next leg's curb, turned by the bend: refused by the gate,
// and in a row of agreeing refusals like a curb the estimate had lost. Taken as a re-acquisition it
// turned the estimate by the bend's angle and the dog drove into the curb (default variant 1003: a
// 28 deg "fix" 1.5 m before the corner, then 3 collisions). Re-acquiring waits until the bend is past.
TEST(Repeat, TheNextLegsCurbSeenBeforeABendIsNotTakenForALostCurb) {
  const Route route = bent_route(25 * kPi / 180);
  Repeat rep;
  start(rep, route);
  Truth t;
  t.bent = true;
  const RunResult r = drive(rep, t, 120);
  EXPECT_TRUE(r.arrived);
  EXPECT_GT(t.min_curb, 0.7 - 0.05);
  EXPECT_LT(t.max_path_dev, 0.08) << "cut the corner: the estimate turned before the bend";
  const Vec2 end{10 + 12 * std::cos(t.bend_rad), 12 * std::sin(t.bend_rad)};
  EXPECT_LT(std::hypot(t.pose.x_m - end.x, t.pose.y_m - end.y), 0.25);
}

// Past a corner the curb sighted before it does not give the far edge: the sidewalk bends left by 25
// deg at x = 10, the curb window sees nothing from 1.7 m before x = 9 to x = 14 (a driveway at the
// corner), and a box 0.6 m in radius stands on the second leg 2.5 m past the corner. Around it away
// from the curb the body would pass 0.13 m beyond the sidewalk's far edge (the trainer's 1 m of free
// space from the path); the first leg's curb line, carried across the corner, lies 0.15-0.25 m from
// that way and would call it room. The dog waits instead; with the path's straightness not checked it
// steps off the sidewalk (the check's reason to be).
TEST(Repeat, TheCurbSightedBeforeACornerDoesNotGiveTheFarEdgeBeyondIt) {
  struct Out {
    bool arrived = false;
    double max_curb_m = 0;  // the body centre's farthest from the curb of the leg it is beside
  };
  const auto run = [](double straight_rad) {
    const Route route = bent_route(25 * kPi / 180);
    RepeatConfig cfg;
    cfg.curb_far_straight_rad = straight_rad;
    cfg.blocked_wait_ms = 3000;
    Repeat rep(cfg);
    start(rep, route);
    Truth t;
    t.bent = true;
    t.gap_from_x = 9.0;
    t.gap_to_x = 14.0;
    t.box = true;
    t.box_r = 0.6;
    t.box_c = {10 + 2.5 * std::cos(t.bend_rad), 2.5 * std::sin(t.bend_rad)};
    Out o;
    o.arrived = drive(rep, t, 90, true, [&](Truth& w) { o.max_curb_m = std::max(o.max_curb_m, w.curb_dist(w.beside_leg())); }).arrived;
    return o;
  };
  const double far_edge_m = kCurbY + 1.0;  // the curb distance of the sidewalk's far edge (free space 1 m)
  const RepeatConfig cfg;
  const Out with = run(cfg.curb_far_straight_rad);
  EXPECT_FALSE(with.arrived);
  EXPECT_LT(with.max_curb_m + cfg.half_width_m, far_edge_m + 0.03) << "the body left the sidewalk";
  const Out without = run(10.0);
  EXPECT_GT(without.max_curb_m + cfg.half_width_m, far_edge_m + 0.05) << "stayed on the sidewalk without the check: the test no longer tests it";
}

// A person crosses the sidewalk in front of the dog toward the side away from the curb, where a detour
// would go (default variant 1017 stepped around a crossing pedestrian into its way). Two sightings a
// frame apart show it moving: the dog waits for it to pass, then goes on.
TEST(Repeat, APersonCrossingInFrontIsWaitedForNotSteppedAround) {
  struct Case {
    double speed_m_s, start_x_m;  // how fast, and where the dog is when the person starts crossing
  };
  // (0.6 m/s, 4.7 m) walks into the detour planned from one sighting: the body touched the person.
  for (const Case c : {Case{0.6, 3.5}, Case{0.6, 4.7}, Case{1.1, 3.5}, Case{1.1, 4.7}, Case{1.4, 4.3}}) {
    SCOPED_TRACE(testing::Message() << c.speed_m_s << " m/s from x = " << c.start_x_m);
    const Route route = straight_route(false);
    Repeat rep;
    start(rep, route);
    Truth t;
    t.box = true;
    t.box_c = {6.0, 1.4};  // on the curb's side, waiting to cross
    bool crossing = false;
    const RunResult r = drive(rep, t, 120, true, [&](Truth& w) {
      if (!crossing && w.pose.x_m > c.start_x_m) {
        crossing = true;
        w.box_v = {0.0, -c.speed_m_s};
      }
      if (w.box_c.y < -3.0) w.box_v = {0.0, 0.0};  // across, and off the sidewalk
    });
    EXPECT_TRUE(r.arrived);
    EXPECT_GT(t.min_box_clear, 0.19 + 0.05) << "the body came this close to the person";
    EXPECT_GE(rep.stats().moving_waits, 1);
    EXPECT_LT(std::hypot(t.pose.x_m - 22, t.pose.y_m), 0.25);
  }
}

// The route's hydrant beside the path, seen wider than it is (its extent reaching 0.45 m further toward
// the path, into the corridor): it is the map's hydrant, which the taught path passes, not an obstacle to step
// around or to wait for (default variant 1018 waited 13 minutes in front of it).
TEST(Repeat, TheMapsOwnHydrantSeenBesideThePathIsNotAnObstacle) {
  const Route route = straight_route(true);
  Repeat rep;
  start(rep, route);
  Truth t;
  t.box = true;
  t.box_c = {11.7, 0.72};
  t.box_r = 0.125;
  t.box_wide = 0.45;  // as the detector may see it: its extent 0.15 m from the path
  const RunResult r = drive(rep, t, 200);
  EXPECT_TRUE(r.arrived);
  EXPECT_EQ(rep.stats().obstacles_avoided, 0);
  EXPECT_EQ(rep.stats().blocked, 0);
  EXPECT_LT(std::hypot(t.pose.x_m - 22, t.pose.y_m), 0.1);
}

TEST(Repeat, NothingMovesUntilTheStartPoseIsConfirmed) {
  const Route route = straight_route();
  Repeat rep;
  start(rep, route);
  Truth t;
  t.curb_offset = 0.45;  // the curb is not where the route starts: this is not the start
  const RunResult r = drive(rep, t, 10);
  EXPECT_FALSE(rep.start_confirmed());
  EXPECT_EQ(rep.phase(), RepeatPhase::confirm_start);
  EXPECT_GE(r.missed_cues, 1);
  EXPECT_NEAR(t.pose.x_m, 0, 1e-9);
  EXPECT_NEAR(t.pose.heading_rad, 0, 1e-9);
}

TEST(Repeat, AFixedObstacleOnTheTaughtPathGetsAvoidanceNodesAtStartUp) {
  const Node obs = fixed_obstacle_at(15, -0.4);  // 0.3 m and the trainer's 0.1 m avoidance distance
  const Route with = straight_route_with(obs);
  Repeat rep;
  std::string why;
  ASSERT_TRUE(rep.begin(with, why)) << why;
  EXPECT_EQ(rep.waypoint_count(), 4u + 2u);
  Truth t;
  t.watch = {15, -0.4};
  const RunResult r = drive(rep, t);
  EXPECT_TRUE(r.arrived);
  EXPECT_GT(t.min_watch - 0.19, 0.4 - 0.03);  // the body kept (nearly) the avoidance distance
  EXPECT_LT(std::hypot(t.pose.x_m - 22, t.pose.y_m), 0.25);
}

// A box just before a waypoint and a fixed obstacle (a sewer cover's raised handles, 0.3 m, kept 0.4 m)
// 0.7 m right of the path 1.3 m after it: the detour to the right ends past the waypoint, and the way back
// onto the next segment runs over the cover. The plan must check that way back (default variant 1011
// bumped into the cover so); it steps around on the curb side if the band allows, else it waits.
TEST(Repeat, TheWayBackFromADetourPastAWaypointKeepsClearOfTheMap) {
  const Node cover = fixed_obstacle_at(11.3, -0.7);
  const Route with = straight_route_with(cover);
  Repeat rep;
  std::string why;
  ASSERT_TRUE(rep.begin(with, why)) << why;
  Truth t;
  t.box = true;
  t.box_c = {9.6, 0.0};
  t.watch = {cover.pose.x_m, cover.pose.y_m};
  (void)drive(rep, t, 90);
  EXPECT_GT(t.min_box_clear, 0.19 + 0.05);
  EXPECT_GT(t.min_watch - 0.19, 0.3 + 0.05) << "the body went over the cover";
}

// A box on the path and, 1.5 m beyond it, a fixed obstacle of the map (raised handles, kept 0.4 m) 0.66 m
// right of the path, which the taught path passes by 7 cm. Toward the curb the band is too narrow; to the
// right there is room, but the gradual way back from the detour's last node (converging over the
// lookahead) runs through the handles' distance. The dog steps back onto the path before them and passes
// them as taught (default variant 1004 at twice the odometry errors waited so at a box passable by 11 cm).
// The end of a run past a box beside a map obstacle watched by t.watch: arrived after one detour, the
// body clear of the box by 5 cm, kept keep_m from the obstacle's centre (its circle, the route's own
// clearance allowed), outside Dist1 - 5 cm, and at the end within the odometry's error.
void expect_passed_beside(const Repeat& rep, const RunResult& r, const Truth& t, double keep_m, const char* what) {
  EXPECT_TRUE(r.arrived);
  EXPECT_EQ(rep.stats().obstacles_avoided, 1);
  EXPECT_GT(t.min_box_clear, 0.19 + 0.05) << "the body came this close to the box";
  EXPECT_GT(t.min_watch - 0.19, keep_m) << "the body went into the " << what << "'s avoidance distance";
  EXPECT_GT(t.min_curb, 0.7 - 0.05);
  EXPECT_LT(std::hypot(t.pose.x_m - 22, t.pose.y_m), 0.25);
}

TEST(Repeat, ADetourRejoinsThePathBeforeAMapObstacleBesideIt) {
  const Node handles = fixed_obstacle_at(14.0, -0.66);
  const Route with = straight_route_with(handles);
  Repeat rep;
  start(rep, with);
  EXPECT_EQ(rep.waypoint_count(), 4u) << "the taught path passes the handles: no avoidance nodes of their own";
  Truth t;
  t.box = true;
  t.box_c = {12.0, 0.0};
  t.watch = {handles.pose.x_m, handles.pose.y_m};
  const RunResult r = drive(rep, t, 120);
  expect_passed_beside(rep, r, t, 0.4 - 0.03, "handles");
}

// A box 1.9 m ahead where the dog passes a fixed obstacle of the map beside its path (a sewer cover on
// the side away from the curb, which the path passes 3 cm outside its circle). The way past the box is
// on the cover's side, beyond the cover; the straight leg out from where the dog sees the box cuts the
// cover's circle by 0.1 m. The dog first goes on along its path past the cover, then out (stress variant
// 2005 waited for good beside its cover for a box the truth's rule finds passable by 4 cm).
TEST(Repeat, AWayPastABoxJustBeyondAFixedObstacleLeavesThePathPastTheObstacle) {
  const Node cover = fixed_obstacle_at(13.0, -0.62);  // 0.3 m and the trainer's 0.1 m: no avoidance nodes
  const Route with = straight_route_with(cover);
  Repeat rep;
  start(rep, with);
  EXPECT_EQ(rep.waypoint_count(), 4u);
  Truth t;
  t.rect = true;
  t.rect_lo = {14.6, -0.1};
  t.rect_hi = {15.0, 0.45};  // toward the curb no room (the band); away, beside the cover's side
  t.watch = {cover.pose.x_m, cover.pose.y_m};
  const RunResult r = drive(rep, t, 120);
  expect_passed_beside(rep, r, t, 0.4 - 0.02, "cover");
}

// A person stands just past a fixed obstacle of the map (a sewer cover beside the path), half in the
// dog's way. Seen within the map-known distance of the cover, it was taken for the cover, which the
// taught path passes, and the dog drove into them (stress variant 1014, twice). The cover's own nearest
// point cannot lie in the body's band along the path (the trainer drove past it): what does is something
// else. Here no way around stays on the sidewalk (the band toward the curb is too narrow): the dog waits.
TEST(Repeat, SomeoneStandingBesideAFixedObstacleOfTheMapIsNotTakenForIt) {
  const Node cover = fixed_obstacle_at(15.0, -0.62);  // 0.3 m and the trainer's 0.1 m: the path passes it without avoidance nodes
  const Route with = straight_route_with(cover);
  Repeat rep;
  start(rep, with);
  EXPECT_EQ(rep.waypoint_count(), 4u);
  Truth t;
  t.box = true;
  t.box_r = 0.225;
  t.blind_m = 0.8;  // the real obstacle window's near edge
  t.box_c = {15.4, -0.3};  // 0.51 m from the cover's centre; its nearest point 0.08 m right of the path
  t.watch = {cover.pose.x_m, cover.pose.y_m};
  const RunResult r = drive(rep, t, 60);
  EXPECT_FALSE(r.arrived);
  EXPECT_GE(rep.stats().blocked, 1);
  EXPECT_GT(t.min_box_clear, 0.19 + 0.05) << "the body came this close to the person";
  EXPECT_GT(t.min_watch - 0.19, 0.3 + 0.05) << "the body went over the cover";
}

TEST(Repeat, ARouteThatCannotBeRepeatedIsRefusedWithAReason) {
  Route r = straight_route();
  r.nodes.pop_back();  // no terminal node at the end
  Repeat rep;
  std::string why;
  EXPECT_FALSE(rep.begin(r, why));
  EXPECT_FALSE(why.empty());
}

}  // namespace
}  // namespace gd::mission

namespace gd::mission {
namespace {

// Something the camera never sees (see() does not report it): the base stalls against it, does not move
// into it, and says so. `touches(pose)` is true where the body would overlap it.
struct UnseenRun {
  bool arrived = false;
  int touch_episodes = 0, blocked_cues = 0, avoid_cues = 0;
  double max_x = 0;
};
template <class Touches>
UnseenRun drive_into_unseen(Repeat& rep, Truth& t, double max_s, Touches touches) {
  UnseenRun out;
  bool was_touching = false;
  std::uint32_t frame = 0;
  for (int k = 0; k < static_cast<int>(max_s * 20) && !out.arrived; ++k) {
    PerceptionResult r;
    const bool fresh = k % 5 == 0;
    if (fresh) r = t.see(rep.request(), frame++);
    const MissionTick mt = rep.update(k * 50, t.odo, fresh ? &r : nullptr);
    out.blocked_cues += mt.cue == Cue::blocked_waiting;
    out.avoid_cues += mt.cue == Cue::obstacle_avoiding;
    if (rep.phase() == RepeatPhase::ready) rep.go(k * 50);
    out.arrived = rep.phase() == RepeatPhase::arrived;
    Truth next = t;
    next.step(mt.cmd, 0.05, mt.brake);
    const bool touching = touches(next.pose) && mt.cmd.v_m_s > 0;
    out.touch_episodes += touching && !was_touching;
    was_touching = touching;
    rep.set_bumped(touching);
    if (!touching) t = next;
    out.max_x = std::max(out.max_x, t.pose.x_m);
  }
  return out;
}
auto round_box(Vec2 c, double r) {
  return [c, r](const Pose2& p) { return std::hypot(p.x_m - c.x, p.y_m - c.y) < r + 0.22; };
}

TEST(Repeat, ABumpIntoSomethingTheCameraMissedBacksOffAndGoesAroundIt) {
  const Route route = straight_route(false);
  Repeat rep;
  start(rep, route);
  Truth t;
  const UnseenRun u = drive_into_unseen(rep, t, 200, round_box({6.0, 0.0}, 0.2));
  ASSERT_TRUE(u.arrived);
  EXPECT_GE(rep.stats().bumps, 1);
  EXPECT_LE(rep.stats().bumps, 3);  // around it after the first touch, not into it again and again
  EXPECT_LT(std::hypot(t.pose.x_m - 22, t.pose.y_m), 0.25);
}

// Stepping around a box, the dog meets a second thing standing beside its detour (a bin) and stops
// within 1.1 m of it. When the wait is over, the box it was stepping around stands beside it, too near
// for the obstacle window (from 0.8 m) to see, and the detector, reporting only the nearest thing,
// shows the bin, not the box: driving on toward the waypoint, or around the bin alone (toward the
// curb), runs into the box (default variant 1012 drove into a box 0.65 m away after a blocked wait).
// Both are still there: with no room around both on this sidewalk, the dog waits, telling the user.
// When the bin is taken away, the camera sees its place empty, and the dog steps around the box.
TEST(Repeat, WhatWasSteppedAroundIsStillThereAfterAWaitForSomethingElse) {
  const Route route = straight_route(false);
  struct Case {
    double bin_gone_s;  // when the bin is taken away (never: 1e9)
    bool arrives;
  };
  for (const Case c : {Case{1e9, false}, Case{30.0, true}}) {
    SCOPED_TRACE(c.bin_gone_s);
    Repeat rep;
    start(rep, route);
    Truth t;
    t.blind_m = 0.8;
    t.box = true;  // (6, 0), 0.25 m: stepped around on the right, the side away from the curb
    t.rect = true;
    t.rect_lo = {5.3, -0.95};  // the bin beside that detour: no room to pass right of both
    t.rect_hi = {5.5, -0.75};
    int tick = 0;
    double min_x_after_first_stop = 1e9, first_stop_x = 0;
    const RunResult r = drive(rep, t, 120, true, [&](Truth& w) {
      if (++tick * 0.05 > c.bin_gone_s) w.rect_lo = w.rect_hi = {100, 100};
      if (rep.phase() == RepeatPhase::blocked && first_stop_x == 0) first_stop_x = w.pose.x_m;
      if (first_stop_x != 0) min_x_after_first_stop = std::min(min_x_after_first_stop, w.pose.x_m);
    });
    EXPECT_EQ(r.arrived, c.arrives);
    EXPECT_GE(r.blocked_cues, c.arrives ? 1 : 3);
    // The log says the bin refused the way to the right, not the map (this route has no map obstacle).
    int seen_refusals = 0, map_refusals = 0;
    for (const MissionEvent& e : rep.log().events)
      if (e.kind == EventKind::blocked)
        for (const std::uint8_t why : {e.refused_away, e.refused_curb_side}) {
          seen_refusals += static_cast<DetourRefusal>(why) == DetourRefusal::seen_in_way;
          map_refusals += static_cast<DetourRefusal>(why) == DetourRefusal::map_in_way;
        }
    EXPECT_EQ(map_refusals, 0);
    if (!c.arrives) {
      EXPECT_GE(seen_refusals, 1);
    }
    EXPECT_GT(t.min_box_clear, 0.22 + 0.05) << "came within 5 cm of the box or the bin";
    EXPECT_GT(t.min_curb, 0.7 - 0.05);
    // It may step back to look again, not again and again.
    EXPECT_GT(min_x_after_first_stop, first_stop_x - 1.0);
  }
}

// People stand across the sidewalk 2.6 m ahead: no way past them, the dog waits before them, telling
// the user. The camera then sees a box 0.6 m in front of them (it had missed it, as in deep shade) and
// the people walk on. From where the dog waits the box stands nearer than their place, and the
// detector, which reports the nearest thing, shows the box: the camera cannot tell that the place
// behind it is empty. They are forgotten a while after they were last seen, and the dog steps around
// the box and arrives (stress variant 1011 kept a person "hidden behind" its box for ever and waited
// to the time limit). While they stay, the dog, forgetting them, tries the way past the box, sees them
// again in its body's band and stops: the box's own sightings from its side are not taken for them
// (without that rule it drove into them). Never within 5 cm of the box or of them.
TEST(Repeat, PeopleWhoStoodBehindABoxAndWalkedOnAreForgotten) {
  const Route route = straight_route(false);
  struct Case {
    double gone_s;  // when the people walk on (never: 1e9)
    bool arrives;
  };
  for (const Case c : {Case{1e9, false}, Case{40.0, true}}) {
    SCOPED_TRACE(c.gone_s);
    Repeat rep;
    start(rep, route);
    Truth t;
    t.blind_m = 0.8;
    t.box = true;  // (6, 0), 0.25 m
    t.camera_sees_box = false;
    t.rect = true;  // the people, across the sidewalk from the curb's band to its far edge
    t.rect_lo = {6.6, -1.0};
    t.rect_hi = {6.9, 0.5};
    int tick = 0;
    const RunResult r = drive(rep, t, 200, true, [&](Truth& w) {
      const double now_s = ++tick * 0.05;
      if (now_s > 20.0) w.camera_sees_box = true;
      if (now_s > c.gone_s) w.rect_lo = w.rect_hi = {100, 100};
    });
    EXPECT_EQ(r.arrived, c.arrives);
    EXPECT_GE(r.blocked_cues, 1);
    EXPECT_GT(t.min_box_clear, 0.22 + 0.05) << "came within 5 cm of the box or the people";
    EXPECT_GT(t.min_curb, 0.7 - 0.05);
  }
}

// A box wider than its nearest point shows (0.55 m across, its nearest point straight ahead): passed by
// its seen edge with the margin, on the side away from the curb. Planned from the nearest point and an
// assumed 0.3 m radius, the body would have brushed its right edge.
TEST(Repeat, AWideBoxIsPassedByItsSeenEdgeNotByItsNearestPoint) {
  const Route route = straight_route(false);
  Repeat rep;
  start(rep, route);
  Truth t;
  t.rect = true;
  const UnseenRun u = drive_into_unseen(rep, t, 200, [&t](const Pose2& p) { return t.rect_gap(p) < 0.22; });
  ASSERT_TRUE(u.arrived);
  EXPECT_EQ(u.touch_episodes, 0);
  EXPECT_EQ(rep.stats().obstacles_avoided, 1);
  EXPECT_GT(t.min_box_clear, 0.19 + 0.10);  // the body's half width and most of the 0.15 m margin
  EXPECT_GT(t.min_curb, 0.7 - 0.05);
}

// The camera saw only the left part of a box that reaches 0.45 m to the right: the dog steps right,
// touches the part it did not see, and from then on plans around the touch together with what it saw,
// so it finds no way on the sidewalk (the right passage is too narrow, the left one too close to the
// curb) and waits, telling the user, instead of trying the same passage again.
TEST(Repeat, ATouchBesideWhatTheCameraSawJoinsItAndNoSecondTryGoesThroughTheSamePlace) {
  const Route route = straight_route(false, 0.8f);
  RepeatConfig cfg;
  cfg.blocked_wait_ms = 3000;
  Repeat rep(cfg);
  start(rep, route);
  Truth t;
  t.rect = true;
  t.seen_y_min = -0.1;
  const UnseenRun u = drive_into_unseen(rep, t, 120, [&t](const Pose2& p) { return t.rect_gap(p) < 0.22; });
  EXPECT_FALSE(u.arrived);
  EXPECT_GE(u.touch_episodes, 1);
  EXPECT_LE(u.touch_episodes, 2);
  EXPECT_EQ(u.avoid_cues, 1) << "planned a way around the touch alone, through what the camera saw";
  EXPECT_GE(u.blocked_cues, 3);
  EXPECT_GT(t.min_curb, 0.7 - 0.05);
}

// Across the whole sidewalk, never seen (a low, sidewalk-coloured barrier): the dog may touch it, but it
// must remember where, stop trying to go through or around it and wait, telling the user; touching it
// again and again is what the blind user would feel as walking into it.
TEST(Repeat, AnUnseenBarrierAcrossTheSidewalkIsTouchedAFewTimesAtMostThenTheDogWaits) {
  const Route route = straight_route(false);
  RepeatConfig cfg;
  cfg.blocked_wait_ms = 3000;
  Repeat rep(cfg);
  start(rep, route);
  Truth t;
  const double wall_x = 6.0;
  const UnseenRun u = drive_into_unseen(rep, t, 240, [wall_x](const Pose2& p) { return p.x_m + 0.22 > wall_x && p.x_m < wall_x + 0.1; });
  EXPECT_FALSE(u.arrived) << "went through the barrier";
  EXPECT_GE(u.touch_episodes, 1);
  EXPECT_LE(u.touch_episodes, 4) << "touched the barrier again and again";
  EXPECT_LT(u.max_x, wall_x);
  EXPECT_GE(u.blocked_cues, 3);        // waiting, and telling the user so, again and again
  EXPECT_GT(t.min_curb, 0.7 - 0.05);  // never toward the road to get past it
}

// A large box the camera misses, toward the curb, with room beside it: around it after a touch or two.
TEST(Repeat, AnUnseenBoxBesideTheCurbIsPassedAfterATouchOrTwo) {
  const Route route = straight_route(false);
  Repeat rep;
  start(rep, route);
  Truth t;
  const UnseenRun u = drive_into_unseen(rep, t, 240, round_box({6.0, 0.35}, 0.35));
  EXPECT_TRUE(u.arrived);
  EXPECT_LE(u.touch_episodes, 3);
  EXPECT_LT(std::hypot(t.pose.x_m - 22, t.pose.y_m), 0.25);
}

// A driveway gap (no curb in the window from 1.7 m before x = 5.8 on: the last sighting is 1.2 m back
// where the dog plans) and the trainer's curb line at the node beyond it 0.2 m too far (the truth's curb
// is y = 1 throughout): a box in the gap leaves room away from the curb only by the curb as sighted
// before the gap (the pass line 0.165 m inside the trainer's width from it, 0.025 m beyond the free
// space from the path). By the taught line it is off the sidewalk (stress variant 1018 waited so at its
// passable box in the driveway: the taught line in the gap turned 6.6 deg, the sighting 2.7 m back
// right, but there the taught path turns 6.5 deg in the gap too, so the sighting is not carried and it
// still waits). Without the sighted far edge, or with fresh sightings only, the dog waits.
struct GapRun {
  static Route route() {
    Route r = curb_left_route("gap", 0.9f);
    auto node = [&](NodeType ty, double x, double d) { add_node(r, ty, {x, 0, 0}, d); };
    node(NodeType::terminal, 0, kCurbY);
    node(NodeType::curb_following, 5, kCurbY);
    node(NodeType::curb_following, 9, kCurbY + 0.2);  // taught beyond the gap: 0.2 m too far
    node(NodeType::terminal, 12, kCurbY);
    return r;
  }
  double min_y = 0;
  RunResult run(const RepeatConfig& cfg, Truth& t) {
    const Route r = route();
    Repeat rep(cfg);
    start(rep, r);
    t.gap_from_x = 5.8;
    t.gap_to_x = 10.7;
    t.rect = true;
    t.rect_lo = {7.2, -0.395};
    t.rect_hi = {7.6, 0.2};
    return drive(rep, t, 120, true, [&](Truth& w) { min_y = std::min(min_y, w.pose.y_m); });
  }
};

TEST(Repeat, InADrivewayGapTheFarEdgeIsFromTheCurbAsSightedBeforeIt) {
  const RepeatConfig cfg;
  // The trainer's width from the curb: the free space beyond the mean taught distance (1.05 m).
  const double far_edge_y = kCurbY - (0.9 + (4 * kCurbY + 0.2) / 4);
  {
    GapRun g;
    Truth t;
    const RunResult r = g.run(cfg, t);
    EXPECT_TRUE(r.arrived);
    EXPECT_GT(t.min_box_clear, cfg.half_width_m + 0.1);
    // On the sidewalk but for the step's overshoot (the 3 cm the test of the far edge allows above).
    EXPECT_GT(g.min_y - cfg.half_width_m, far_edge_y - 0.03) << "the body left the sidewalk";
  }
  {
    RepeatConfig off = cfg;
    off.curb_far_seen_within_m = 0;  // the far edge from the taught curb line alone
    off.curb_seen_within_m = 0;
    off.blocked_wait_ms = 3000;
    GapRun g;
    Truth t;
    const RunResult r = g.run(off, t);
    EXPECT_FALSE(r.arrived) << "passed by the taught line: the test no longer tests the sighted far edge";
    EXPECT_GE(r.blocked_cues, 2);
  }
  {
    RepeatConfig fresh_only = cfg;
    fresh_only.curb_far_straight_rad = -1;  // a sighting older than curb_seen_within_m is never carried
    fresh_only.blocked_wait_ms = 3000;
    GapRun g;
    Truth t;
    EXPECT_FALSE(g.run(fresh_only, t).arrived) << "the sighting was fresh: the test no longer tests carrying an older one";
  }
}

}  // namespace
}  // namespace gd::mission
