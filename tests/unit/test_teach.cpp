// The trainer's verbs: the plan file and console line parser (errors with their line), and the Teacher
// against a kinematic truth of its own (curb following to the trainer's stop, a landmark learned from
// several poses, a fixed obstacle, the route it saves).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mission/path_map.hpp"
#include "mission/teach.hpp"

namespace gd::mission {
namespace {

TEST(TeachPlan, ParsesVerbsAndRefusesBadLinesWithTheirNumber) {
  TeachPlan plan;
  std::string why;
  ASSERT_TRUE(parse_teach_plan("guidedog_teach 1\n# comment\nroute a_1\ncurb left\ncurb_colour 1.0\nfollow_curb 5 # to the hydrant\n"
                               "learn_hydrant 1.7 0.7\nobstacle_px 0.1 10 20 11 21 30 40 31 41\nsave\n",
                               plan, why))
      << why;
  ASSERT_EQ(plan.size(), 7u);
  EXPECT_EQ(plan[0].verb, TeachVerb::route);
  EXPECT_STREQ(plan[0].text.data(), "a_1");
  EXPECT_EQ(plan[3].verb, TeachVerb::follow_curb);
  EXPECT_DOUBLE_EQ(plan[3].v[0], 5);
  EXPECT_EQ(plan[3].line, 6);
  EXPECT_EQ(plan[5].pairs.size(), 2u);
  EXPECT_DOUBLE_EQ(plan[5].pairs[1].col_b_px, 31);

  struct Bad { const char* text; const char* says; };
  const Bad bad[] = {
      {"route x\nsave\n", "line 1: not a teach plan"},
      {"guidedog_teach 2\nsave\n", "version 2"},
      {"guidedog_teach 1\nfly 3\nsave\n", "line 2: unknown verb 'fly'"},
      {"guidedog_teach 1\nfollow_curb\nsave\n", "line 2: follow_curb: needs 1 numbers"},
      {"guidedog_teach 1\nfollow_curb -3\nsave\n", "line 2: follow_curb: must be positive"},
      {"guidedog_teach 1\nturn 9x\nsave\n", "line 2: turn: '9x' is not a number"},
      {"guidedog_teach 1\nfollow_curb 1e300\nsave\n", "line 2: follow_curb: '1e300' is out of range"},
      {"guidedog_teach 1\nobstacle_px 0.1 1 2 3 -2e6\nsave\n", "line 2: obstacle_px: '-2e6' is out of range"},
      {"guidedog_teach 1\ncurb up\nsave\n", "line 2: curb: left or right"},
      {"guidedog_teach 1\nobstacle_px 0.1 1 2 3\nsave\n", "line 2: obstacle_px"},
      {"guidedog_teach 1\nfollow_curb 3\n", "does not end with 'save'"},
      {"", "empty teach plan"},
  };
  for (const Bad& b : bad) {
    TeachPlan p;
    std::string w;
    EXPECT_FALSE(parse_teach_plan(b.text, p, w)) << b.text;
    EXPECT_NE(w.find(b.says), std::string::npos) << "got: " << w;
  }
}

// The dog's truth: a straight curb at y = 1.0; odometry 1 % long; a hydrant at (7.7, 0.72).
// Begins teaching into `route` with the plan's verbs queued (the plan must parse).
void queue_plan(Teacher& teacher, Route& route, const std::string& text) {
  TeachPlan plan;
  std::string why;
  ASSERT_TRUE(parse_teach_plan(text, plan, why)) << why;
  teacher.begin(route, 0);
  for (const auto& c : plan) ASSERT_TRUE(teacher.push(c));
}

struct Truth {
  Pose2 pose, odo;
  Vec2 hydrant{7.7, 0.72};
  double curb_until_x = 1e9;  // beyond this the curb is not seen (a bend ahead, a shadow's edge)
  double hide_lo_x = 1e9, hide_hi_x = 1e9;  // nor between these (a driveway, a corner in the window)
  bool wrong_line = false;    // every other curb reading is a line 1.86 m out in the vehicle frame (the
                              // window's far edge), wherever the dog is
  int stray_every = 0;        // every n-th curb reading 0.15 m nearer than the truth (inside the gate)
  mutable int curb_reads = 0;
  double wall_x = 1e9;        // a barrier across the sidewalk: the body's front (0.22 m ahead) stops there
  bool stalled = false;       // the base's stall flag: pushing against the barrier
  void step(const Command& c, double dt) {
    double ds = c.v_m_s * dt;
    const double dth = c.w_rad_s * dt;
    stalled = ds > 0 && pose.x_m + 0.22 + ds * std::cos(pose.heading_rad) > wall_x;
    if (stalled) ds = 0;  // the wheels stall: neither the dog nor its encoders move
    pose.x_m += ds * std::cos(pose.heading_rad + 0.5 * dth);
    pose.y_m += ds * std::sin(pose.heading_rad + 0.5 * dth);
    pose.heading_rad = wrap_angle(pose.heading_rad + dth);
    odo.x_m += 1.01 * ds * std::cos(odo.heading_rad + 0.5 * dth);
    odo.y_m += 1.01 * ds * std::sin(odo.heading_rad + 0.5 * dth);
    odo.heading_rad = wrap_angle(odo.heading_rad + dth);
  }
  PerceptionResult see(const PerceptionRequest& req) const {
    PerceptionResult r;
    r.exposure_settled = true;
    r.window_intensity = 100;
    if (req.learn_curb_colour) {
      r.colour_learned = true;
      r.curb_colour = {350, 15, 0.4f, 1.0f, false, 0, 1};
    }
    if (req.curb && pose.x_m < curb_until_x && (pose.x_m < hide_lo_x || pose.x_m > hide_hi_x)) {
      r.curb_found = true;
      r.curb_heading_rad = wrap_angle(-pose.heading_rad);
      r.curb_distance_m = 1.0 - pose.y_m;
      if (wrong_line && curb_reads++ % 2 == 0) {
        r.curb_heading_rad = 0;
        r.curb_distance_m = 1.86;
      }
      if (stray_every > 0 && ++curb_reads % stray_every == 0) r.curb_distance_m -= 0.15;
    }
    if (req.landmark == LandmarkKind::hydrant) {
      r.landmark_found = true;
      r.landmark_v = to_vehicle(pose, hydrant);
      r.omega_deg = 2;
      r.eta = 4;
      r.height_m = 0.7;
    }
    return r;
  }
};

// 20 Hz control, a frame every 5th tick, until the route is saved (at most 100 s).
void run_until_saved(Teacher& teacher, Truth& t) {
  for (int k = 0; k < 20 * 100 && !teacher.saved(); ++k) {
    PerceptionResult r;
    const bool fresh = k % 5 == 0;
    if (fresh) r = t.see(teacher.request());
    teacher.set_bumped(t.stalled);
    t.step(teacher.update(k * 50, t.odo, fresh ? &r : nullptr).cmd, 0.05);
  }
}

TEST(Teacher, FollowsTheCurbToTheStopLearnsAHydrantAndBuildsTheRoute) {
  TeachPlan plan;
  std::string why;
  ASSERT_TRUE(parse_teach_plan("guidedog_teach 1\nroute t\ncurb left\nsidewalk 2\ncurb_colour 1.0\nfollow_curb 6\nlearn_hydrant 1.7 0.7\n"
                               "obstacle_at 2 -0.6 0.3 0.1\nfollow_curb 4\ncalibrate_curb\nsave\n",
                               plan, why))
      << why;
  Route route;
  TeachConfig cfg;
  cfg.curb_node_spacing_m = 100;  // one node per trainer's stop here (the spacing has its own test)
  Teacher teacher(cfg, nullptr);
  teacher.begin(route, 0);
  for (const auto& c : plan) ASSERT_TRUE(teacher.push(c));
  Truth t;
  t.pose.y_m = 0.02;  // placed 2 cm off the line it will hold
  bool done = false;
  for (int k = 0; k < 20 * 300 && !done; ++k) {
    PerceptionResult r;
    const bool fresh = k % 5 == 0;
    if (fresh) r = t.see(teacher.request());
    const MissionTick mt = teacher.update(k * 50, t.odo, fresh ? &r : nullptr);
    if (mt.fire) {
      EXPECT_EQ(mt.trigger, Trigger::teach_done);
      done = true;
    }
    t.step(mt.cmd, 0.05);
  }
  ASSERT_TRUE(done);
  ASSERT_TRUE(teacher.saved());
  EXPECT_EQ(teacher.stats().errors, 0) << teacher.message();
  EXPECT_EQ(validate(route), "");
  // Nodes: start, curb following, localization + hydrant, fixed obstacle, curb following, curb calibration, end.
  ASSERT_EQ(route.nodes.size(), 8u);
  EXPECT_EQ(route.nodes[0].type, NodeType::terminal);
  EXPECT_NEAR(route.nodes[0].curb_distance_m, 0.98, 0.01);
  EXPECT_EQ(route.nodes[1].type, NodeType::curb_following);
  // The trainer's 6 m are odometry metres (1 % long): the stop is 6 / 1.01 m along in truth.
  EXPECT_NEAR(route.nodes[1].pose.x_m, 6.0, 0.05);
  EXPECT_EQ(route.nodes[2].type, NodeType::localization);
  EXPECT_EQ(route.nodes[3].type, NodeType::hydrant);
  // The landmark in the route (odometry) frame: where odometry put the dog plus what it saw.
  EXPECT_NEAR(route.nodes[3].pose.y_m, 0.72, 0.03);
  EXPECT_NEAR(route.nodes[3].pose.x_m, 7.7 * 1.01 - 0.01 * 1.7, 0.1);
  EXPECT_NEAR(route.nodes[3].params.height_min_m, 0.75 * 0.7, 1e-3);
  EXPECT_EQ(route.nodes[4].type, NodeType::fixed_obstacle);
  EXPECT_NEAR(route.nodes[4].radius_m, 0.4, 1e-6);
  EXPECT_EQ(route.nodes[6].type, NodeType::curb_calibration);
  EXPECT_EQ(route.nodes.back().type, NodeType::terminal);
  // The safe band from the distances it held; the room on the free side from the sidewalk's width.
  EXPECT_NEAR(route.dist1_m, 0.98 - 0.3, 0.03);
  EXPECT_NEAR(route.free_m, 2.0 - 0.98, 0.03);
  // It held the curb distance it started with.
  EXPECT_NEAR(t.pose.y_m, 0.02, 0.03);
}

TEST(Teacher, AFewStrayCurbReadingsMoveNeitherTheSafeBandNorTheFreeSpace) {
  // One reading in 60 is 0.15 m nearer (a driveway's edge taken for the curb passes the 0.25 m gate):
  // the band and the free space come from the readings' quantiles, so the strays do not set Dist1
  // (0.83 - 0.3 from the nearest one) nor halve the free space's error (2 - (0.83 + 0.98) / 2).
  Route route;
  Teacher teacher(TeachConfig{}, nullptr);
  queue_plan(teacher, route, "guidedog_teach 1\nroute t\ncurb left\nsidewalk 2\ncurb_colour 1.0\nfollow_curb 20\nsave\n");
  Truth t;
  t.pose.y_m = 0.02;
  t.stray_every = 60;
  run_until_saved(teacher, t);
  ASSERT_TRUE(teacher.saved()) << teacher.message();
  EXPECT_GE(teacher.stats().curb_detections, 150);
  EXPECT_NEAR(route.dist1_m, 0.98 - 0.3, 0.02);
  EXPECT_NEAR(route.dist2_m, 0.98 + 0.3, 0.02);
  EXPECT_NEAR(route.free_m, 2.0 - 0.98, 0.02);
}

TEST(Teacher, ALongCurbGetsANodeEveryFewMetresWithTheCurbWhereItWasSeen) {
  TeachPlan plan;
  std::string why;
  ASSERT_TRUE(parse_teach_plan("guidedog_teach 1\nroute t\ncurb left\ncurb_colour 1.0\nfollow_curb 10\nsave\n", plan, why)) << why;
  Route route;
  Teacher teacher({}, nullptr);  // 2.5 m spacing
  teacher.begin(route, 0);
  for (const auto& c : plan) ASSERT_TRUE(teacher.push(c));
  Truth t;
  run_until_saved(teacher, t);
  ASSERT_TRUE(teacher.saved());
  // start, nodes at 2.5, 5 and 7.5 m, the trainer's stop at 10 m, the end.
  ASSERT_EQ(route.nodes.size(), 6u);
  for (int i : {1, 2, 3}) {
    EXPECT_EQ(route.nodes[static_cast<std::size_t>(i)].type, NodeType::curb_following);
    EXPECT_NEAR(route.nodes[static_cast<std::size_t>(i)].pose.x_m, 2.5 * i * 1.01, 0.1);
    EXPECT_NEAR(route.nodes[static_cast<std::size_t>(i)].curb_distance_m, 1.0, 0.02);
  }
  EXPECT_NEAR(route.nodes[4].pose.x_m, 10.0, 0.05);
}

// Curb following stops and tells the trainer when the curb has been out of sight for 7 m, but not in
// the last 1.5 m before the trainer's stop (a bend there fills the window with the next curb's line).
TEST(Teacher, ACurbLostForAWhileStopsTheDogUnlessTheTrainersStopIsNear) {
  // Lost at 1 m, 7 m (odometry, 1 % long) before the trainer's stop at 10 m: stopped there with an
  // error; lost within 1.5 m of the stop: finishes on the last line.
  struct Case { double seen_until_x, stop_x; int errors; };
  const Case cases[] = {{1.0, 8.07, 1}, {1.8, 10.0, 0}, {1e9, 10.0, 0}};
  for (const Case& k : cases) {
    SCOPED_TRACE(k.seen_until_x);
    Route route;
    Teacher teacher({}, nullptr);
    queue_plan(teacher, route, "guidedog_teach 1\nroute t\ncurb left\ncurb_colour 1.0\nfollow_curb 10\nsave\n");
    Truth t;
    t.curb_until_x = k.seen_until_x;
    run_until_saved(teacher, t);
    ASSERT_TRUE(teacher.saved());
    EXPECT_EQ(teacher.stats().errors, k.errors);
    EXPECT_NEAR(t.odo.x_m, k.stop_x, 0.15);  // where it stopped, by its odometry
  }
}

TEST(Teacher, ADrivewayGapInTheCurbIsCrossedByOdometry) {
  // No curb from 3 to 7 m (a 4 m driveway, as in the stress scene), or to 9 m (the same seen through
  // the window, whose gap ends are refused too): the dog carries on across it on the line it holds and
  // finishes at the trainer's stop without an error; a 7.5 m gap is a lost curb.
  struct Case { double gap_to_x; int errors; };
  for (const Case& k : {Case{7.0, 0}, Case{9.0, 0}, Case{10.5, 1}}) {
    SCOPED_TRACE(k.gap_to_x);
    Route route;
    Teacher teacher({}, nullptr);
    queue_plan(teacher, route, "guidedog_teach 1\nroute t\ncurb left\ncurb_colour 1.0\nfollow_curb 12\nsave\n");
    Truth t;
    t.hide_lo_x = 3.0;
    t.hide_hi_x = k.gap_to_x;
    run_until_saved(teacher, t);
    ASSERT_TRUE(teacher.saved());
    EXPECT_EQ(teacher.stats().errors, k.errors);
    if (k.errors == 0) {
      EXPECT_NEAR(t.odo.x_m, 12.0, 0.15);
      EXPECT_NEAR(t.pose.y_m, 0.0, 0.05);  // still the trainer's distance from the curb after the gap
    }
  }
}

// A curb calibration where the window sees no complete curb segment (a corner, a driveway, a shadow's
// edge): the dog looks again 0.3 m on, twice, as the trainer would move it, and the node is where it
// found the curb; a curb hidden for longer than that is the trainer's error, the dog 0.6 m on at most.
TEST(Teacher, ACurbCalibrationWithNoCurbInViewLooksAgainALittleFurtherOn) {
  struct Case { double hidden_until_x; int errors; };
  for (const Case k : {Case{5.4, 0}, Case{6.5, 1}}) {
    SCOPED_TRACE(k.hidden_until_x);
    Route route;
    Teacher teacher({}, nullptr);
    queue_plan(teacher, route, "guidedog_teach 1\nroute t\ncurb left\ncurb_colour 1.0\nfollow_curb 5\ncalibrate_curb\nsave\n");
    Truth t;
    t.hide_lo_x = 4.9;
    t.hide_hi_x = k.hidden_until_x;
    run_until_saved(teacher, t);
    ASSERT_TRUE(teacher.saved());
    EXPECT_EQ(teacher.stats().errors, k.errors);
    EXPECT_EQ(teacher.stats().curb_nodes, 1 - k.errors);
    EXPECT_LT(t.pose.x_m, 5.0 + 2 * 0.3 + 0.1);  // no further than the two steps
    for (const Node& n : route.nodes)
      if (n.type == NodeType::curb_calibration) {
        EXPECT_GT(n.pose.x_m / 1.01, k.hidden_until_x);  // where the curb was seen (odometry reads 1 % long)
        EXPECT_NEAR(n.curb_distance_m, 1.0, 0.02);
      }
  }
}

// Taught along a curb in two follows; between them the dog was put 0.2 m off its line where odometry
// cannot see it (on the street: back from a landmark's poses with odometry's error). The second follow
// goes back to the distance the trainer set (where the dog stood when it learned the curb's colour, or
// the follow's second number), not to where it happened to stand.
TEST(Teacher, TheNextFollowReturnsToTheHeldDistanceAfterTheDogWasMovedOffIt) {
  struct Case {
    const char* second_follow;
    bool wrong_line;
    double end_curb_m;
  };
  const Case cases[] = {{"follow_curb 8", false, 1.0}, {"follow_curb 8 1.3", false, 1.3}, {"follow_curb 8", true, 1.0}};
  for (const Case& k : cases) {
    SCOPED_TRACE(std::string(k.second_follow) + (k.wrong_line ? ", a wrong line every other frame" : ""));
    TeachPlan plan;
    std::string why;
    ASSERT_TRUE(parse_teach_plan(std::string("guidedog_teach 1\nroute t\ncurb left\ncurb_colour 1.0\nfollow_curb 3\n") + k.second_follow + "\nsave\n", plan, why)) << why;
    Route route;
    TeachConfig cfg;
    cfg.curb_node_spacing_m = 100;
    Teacher teacher(cfg, nullptr);
    teacher.begin(route, 0);
    for (const auto& c : plan) ASSERT_TRUE(teacher.push(c));
    Truth t;
    bool moved = false;
    for (int k2 = 0; k2 < 20 * 100 && !teacher.saved(); ++k2) {
      if (!moved && route.nodes.size() == 2) {
        t.pose.y_m -= 0.2;
        t.wrong_line = k.wrong_line;
        moved = true;
      }
      PerceptionResult r;
      const bool fresh = k2 % 5 == 0;
      if (fresh) r = t.see(teacher.request());
      t.step(teacher.update(k2 * 50, t.odo, fresh ? &r : nullptr).cmd, 0.05);
    }
    ASSERT_TRUE(moved);
    ASSERT_TRUE(teacher.saved());
    EXPECT_EQ(teacher.stats().errors, 0) << teacher.message();
    EXPECT_NEAR(1.0 - t.pose.y_m, k.end_curb_m, 0.03);
  }
}

// Something across the sidewalk the trainer did not stop for: the base stalls against it. The verb
// stops with a message and the plan goes on (here to its save) instead of pushing for ever.
TEST(Teacher, AStallAgainstSomethingStopsTheVerbAndTellsTheTrainer) {
  Route route;
  Teacher teacher({}, nullptr);
  queue_plan(teacher, route, "guidedog_teach 1\nroute t\ncurb left\ncurb_colour 1.0\nfollow_curb 10\nsave\n");
  Truth t;
  t.wall_x = 5.0;
  run_until_saved(teacher, t);
  ASSERT_TRUE(teacher.saved()) << "still pushing: " << teacher.message();
  EXPECT_EQ(teacher.stats().errors, 1);
  EXPECT_LT(t.pose.x_m + 0.22, 5.0 + 1e-9);
  EXPECT_GT(t.pose.x_m, 4.0);
}

TEST(Teacher, FollowingTheCurbBeforeLearningItsColourIsAnErrorNotAMove) {
  Route route;
  Teacher teacher({}, nullptr);
  queue_plan(teacher, route, "guidedog_teach 1\nroute t\nfollow_curb 6\nsave\n");
  Truth t;
  double moved = 0;
  for (int k = 0; k < 200 && !teacher.saved(); ++k) {
    PerceptionResult r = t.see(teacher.request());
    const MissionTick mt = teacher.update(k * 50, t.odo, &r);
    moved += std::abs(mt.cmd.v_m_s);
    t.step(mt.cmd, 0.05);
  }
  EXPECT_TRUE(teacher.saved());
  EXPECT_EQ(teacher.stats().errors, 1);
  EXPECT_EQ(moved, 0.0);
  EXPECT_NE(std::string(teacher.message()).find("route 't'"), std::string::npos);
}

}  // namespace
}  // namespace gd::mission
