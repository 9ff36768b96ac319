// Repeating a taught route (thesis Alg 4.3): node by node on the pose estimate, the curb correcting the
// heading and the distance to it (eq 4.1), landmarks the position (eq 4.2) with bounded retries, fixed
// obstacles and poles on the path planned around, what the detector finds in the way stepped around on
// the sidewalk (Fig 6.15) or waited for. Pure: time, odometry and perception results are arguments.
#pragma once
#include <initializer_list>
#include <span>
#include <cstdint>
#include <string>

#include "fixed_vector.hpp"
#include "guidance.hpp"
#include "mission_log.hpp"
#include "path_map.hpp"
#include "perception_link.hpp"

namespace gd::mission {

struct RepeatConfig {
  SteerParams steer;
  ArrivalParams arrival;
  double lookahead_m = 1.0;          // cross-track error is taken out over about this distance
  double half_width_m = 0.19;        // the base's body (Pioneer 3: 38 cm wide, 44 cm long)
  double half_length_m = 0.22;
  double corridor_margin_m = 0.25;   // an obstacle counts when it is this close to the body's path
  double obstacle_react_m = 1.9;     // ahead of the vehicle centre: plan a way around
  double obstacle_blocked_m = 1.1;   // this close while avoiding: stop and wait (the window starts at 0.8 m)
  double obstacle_radius_m = 0.3;    // the detector gives the nearest point; the body behind it is assumed this big
  double avoid_margin_m = 0.15;      // between the body and the obstacle while passing it
  double curb_band_margin_m = 0.08;  // stepping around toward the curb, the centre stays this far outside Dist1
                                     // (the issue allows 5 cm inside it; curb following's own error takes some)
  double touch_radius_m = 0.15;      // what a stall touched, around the body's front: kept clear of
  int seen_memory_ms = 15000;        // a touch this soon after the camera saw something near it is that thing
  double camera_blind_m = 1.0;       // nearer than this ahead the obstacle window cannot look (it starts at 0.8 m)
  double obstacle_window_far_m = 3.0, obstacle_window_half_m = 0.8;  // its far edge and half width (perception's)
  int standing_memory_ms = 30000;    // what was seen standing and is out of the window's sight since is forgotten
  double standing_range_tol_m = 0.1;  // ... and in sight, it is gone when the nearest thing reported is this much farther
  double curb_gain = 0.3;            // share of a curb innovation taken per frame while moving
  double curb_gate_heading_rad = 0.12, curb_gate_distance_m = 0.25;  // bigger innovations are not this curb
  double curb_window_far_m = 2.5;    // the curb window's far edge ahead (perception's CurbWindowSpec)
  double bend_rad = 0.1;             // a turn at a node bigger than this is a bend the curb window can see past
  double landmark_gate_m = 0.6;      // a landmark fix further than this from the estimate is refused
  // ... and one further than base + per_m x the distance driven since the last fix (more than odometry
  // drifts there) is looked at again from a turned pose: standing still, a wrong detection repeats in
  // every frame, so agreeing sightings alone do not prove it.
  double landmark_gate_base_m = 0.08;
  double landmark_gate_per_m = 0.01;
  int landmark_agree_n = 3;          // settled sightings of one look that must agree before a fix
  double landmark_agree_m = 0.05;    // ... within this of their median (a stray sighting is left out)
  int landmark_retries = 3;          // new poses to look from (§2.4.2) before going on blind
  int landmark_frames = 10;          // frames per look, exposure included
  // Something in the way with a localization node's look-from point this close ahead: look from here
  // first, before a detour takes the dog past the point (from beyond it the landmark is out of the
  // learned view).
  double look_early_m = 0.75;
  // A landmark look is aimed so that the landmark lies as far off the heading as the trainer saw it from
  // the look-from point, wherever the dog stands (false: the taught heading, as before session 22).
  bool aim_looks = true;
  int blocked_wait_ms = 3000;        // blocked: wait, then look again
  // A sighting in the way is confirmed by a second frame (standing meanwhile) before a detour is planned:
  // what moved between the two faster than this is a person or a vehicle, and the dog waits for it to
  // pass instead of stepping around where it was (a crossing pedestrian walks into a detour).
  double moving_m_s = 0.45;
  int sighting_pair_ms = 800;        // two sightings at most this far apart are compared
  double same_thing_m = 1.2;         // ... and at most this far apart are the same thing
  double travel_frame_rad = 0.35;     // turned more than this from the segment: its corridor is along the segment
  double appeared_close_m = 1.3;     // something standing first seen this close ahead (centre) and not known: wait once
  double back_align_rad = 0.15;      // stepping back: first turned to within this of the segment
  double step_back_m = 0.4;          // too near to look at again and no way around: back this far, then look
  double map_known_m = 0.35;         // a sighting this close to a hydrant, pole or fixed obstacle of the map is that
  // The base's sonar, nearer than the camera can look (its obstacle window starts 0.8 m ahead): an echo
  // inside the body's width this close ahead of its front stops the dog (a person who stepped in front
  // of it and waits there); farther, the speed is what the base can stop from before that.
  double near_stop_m = 0.25;
  double near_side_m = 0.05;         // the width looked at: the body's and this much more each side
  double face_touch_radius_m = 0.03;  // a point of a passed thing's face a persistent echo ranged
  double squeeze_margin_m = 0.08;     // body to a face the sonar ranged, when the usual margin leaves the sidewalk
  int near_persist_ms = 3000;        // a near stop this soon after the wait that followed the last one ...
  double near_same_m = 0.3;          // ... this close to it is the same thing, standing: stepped around
  // A touch a persistent echo left is forgotten when the sonar has ranged past it for this long with no
  // echo from it between (a person who stopped in front of the dog and walked on; stress variant 1011
  // kept one for the rest of the route beside its box and waited 271 times). A front transducer is read
  // every 0.32 s: 1 s is three readings or more. Only beams whose axis passes within
  // touch_clear_axis_frac of the half beam of the touch's centre, ranging at least touch_clear_beyond_m
  // past its far side, count: a touch the cone only grazes, or just behind the reading, says nothing.
  int touch_clear_ms = 1000;
  double touch_clear_axis_frac = 0.5;
  double touch_clear_beyond_m = 0.3;
  double passed_echo_tol_m = 0.2;    // an echo this close to the seen extent of what a detour passes is that
                                     // (its edges seen some cm narrow, an echo put up to r sin 12.5 deg off)
  double toward_curb_m_s = 0.25;     // the speed on a detour toward the curb (see the avoid phase)
  double base_decel_m_s2 = 0.3;      // the base's deceleration (ARCOS default; the firmware does not change it)
  double curb_seen_within_m = 1.0;   // a detour toward the curb only if a curb sighting was taken this recently (travelled)
  // The sidewalk's far edge (away from the curb) judged from the curb as last sighted, when that is at
  // most this far back (travelled): a straight curb's line carries on across a driveway gap, where the
  // taught curb line is poor, and a fresh sighting holds none of the estimate's error (stress variant
  // 1011 refused its passable box by 1 mm through the taught line). Farther back than
  // curb_seen_within_m, only where the taught path runs straight from the sighting to there (its
  // segments nearest both within this angle; the trainer's wobble is 1-2 deg, a corner 15 or more):
  // stress variant 1018's path turns 6.5 deg in its gap (the teaching's estimate turned there), so its
  // sighting 2.7 m back, which would pass its box, is not carried and it still waits.
  double curb_far_seen_within_m = 3.5;
  double curb_far_straight_rad = 0.09;
  double curb_node_reach_m = 4.0;    // a taught curb line describes the curb this far from its node
  int start_frames = 12;             // frames to confirm the start pose before telling the user
  bool use_landmarks = true;         // false: the same run without position fixes (for comparison)
};

enum class RepeatPhase : std::uint8_t { confirm_start, ready, drive, curb_calibration, localize, avoid, blocked, arrived };
const char* to_string(RepeatPhase p);
// Why the last detour plan took no way on one side (for the engineer's log; the user hears "blocked").
enum class DetourRefusal : std::uint8_t {
  none,           // a way was taken on this side, or it was not tried
  no_segment,     // no taught segment to plan along
  curb_barred,    // toward the curb: the curb was seen inside the band on this segment
  curb_unseen,    // toward the curb: the curb window has not seen the curb lately (a gap, a driveway)
  off_sidewalk,   // beside it on this side leaves the sidewalk (or the safe band)
  too_steep,      // toward the curb: the first leg steeper than 45 deg from this close (steps back)
  map_in_way,     // a hydrant, a pole or a fixed obstacle of the map is in the way
  no_way_back,    // the way back onto the route after it is not clear of the map
  seen_in_way,    // something touched, or seen standing apart from what is passed, is in the way
};
const char* to_string(DetourRefusal r);

struct RepeatStats {
  int landmark_fixes = 0, landmarks_missed = 0, landmark_rejected = 0;
  int obstacles_avoided = 0, blocked = 0, bumps = 0, moving_waits = 0, near_stops = 0, near_touches = 0, close_waits = 0;
  int curb_fixes = 0, curb_rejected = 0, curb_reacquired = 0, curb_calibrations = 0;
};

class Repeat {
 public:
  static constexpr std::size_t kMaxWaypoints = 2 * kMaxNodes;
  explicit Repeat(RepeatConfig cfg = {}) : cfg_(cfg) {}
  // Start-up: the waypoints of the route, with avoidance nodes around fixed obstacles and poles on the
  // taught path. False with the reason when the route cannot be repeated.
  bool begin(const Route& route, std::string& why);
  // The user's go once the start is confirmed: the first move.
  void go(std::int64_t now_ms);
  // True once the route has begun and not ended: a safe stop in the middle of it goes on with resume().
  bool underway() const { return phase_ != RepeatPhase::confirm_start && phase_ != RepeatPhase::ready && phase_ != RepeatPhase::arrived; }
  // The user's go after a safe stop in the middle of the route: the same waypoint, from the estimate
  // the dog still has; nothing moves before a new frame has looked at the way ahead. A landmark look
  // starts over, a wait for a blocked way starts again. t.fire names the state machine's trigger that
  // takes navigate to the phase the route is in (landmark: localize, obstacle: avoid).
  MissionTick resume(std::int64_t now_ms);
  // One control tick: the odometry now and, when a frame was processed since the last tick, its result.
  MissionTick update(std::int64_t now_ms, const Pose2& odometry, const PerceptionResult* fresh);
  const PerceptionRequest& request() const { return req_; }
  // The base reports its wheels stalled against something (a touch the camera did not see): stop, tell
  // the user, wait and look again, as when blocked.
  void set_bumped(bool stalled) { bumped_ = stalled; }
  // The front sonar's fresh echoes (vehicle frame, x ahead, y left), for the next tick.
  void set_near_echoes(std::span<const NearEcho> echoes) {
    near_.clear();
    for (const NearEcho& e : echoes)
      if (!near_.push_back(e)) break;
  }
  RepeatPhase phase() const { return phase_; }
  // Why this tick's detour plan found no way away from the curb and toward it (none: taken, not tried,
  // or no plan this tick).
  DetourRefusal refusal_away() const { return refused_away_; }
  DetourRefusal refusal_curb_side() const { return refused_curb_; }
  bool start_confirmed() const { return phase_ != RepeatPhase::confirm_start; }
  Pose2 estimate(const Pose2& odometry) const { return pe_.estimate(odometry); }
  const RepeatStats& stats() const { return stats_; }
  const MissionLog& log() const { return log_; }
  std::size_t waypoint_count() const { return wps_.size(); }

 private:
  struct Waypoint {
    Vec2 pos;
    double heading_rad = 0;
    NodeType type = NodeType::blind;
    int node = -1;           // route node, -1 for an inserted avoidance node
    int curb_node = -1;      // the node whose learned curb line serves the segment ending here
    int landmark_node = -1;  // for a localization node: the landmark's node
    Vec2 path_a, path_b;     // the taught segment this one lies on (an inserted node's: the one it goes around on)
  };
  void next_waypoint(std::int64_t now_ms, MissionTick& t);
  Command follow_segment(const Pose2& est, const Vec2& a, const Vec2& b, double slow_near_end_m) const;
  void curb_update(std::int64_t now_ms, const Pose2& odo, const PerceptionResult& r, const Node& taught, double gain, bool reacquire = false);
  // Something in the way, in the route's frame: its nearest bottom point, the points of it farthest left
  // and right of the vehicle as seen, and its depth beyond the nearest point (not seen: assumed).
  struct InWay {
    Vec2 near, left, right;
    double depth_m = 0;
    bool measured = false;  // points of its face the sonar ranged from the body (not the camera's estimate)
  };
  InWay seen_in_way(const Pose2& est, const PerceptionResult& r) const;
  InWay touch_in_way(const Pose2& est, const Vec2& c, double r_m) const;
  bool obstacle_in_way(const Pose2& est, const PerceptionResult& r, double ahead_m) const;
  // A way around all of `obs` (one thing, or a touch with what the camera saw there).
  bool plan_detour(const Pose2& est, const InWay* obs, std::size_t n);
  bool plan_detour_around(const Pose2& est, const InWay* obs, std::size_t n);  // all of obs, nothing else seen
  double map_clearance(const Vec2& p0, const Vec2& p1, bool map_only = false) const;
  const Node* curb_node_near(const Vec2& p) const;          // null where no curb was taught near p
  double curb_room_m(const Node& n, const Vec2& p) const;  // from n's taught curb line to p, toward the sidewalk
  bool return_clear(const Vec2& post) const;  // the way back onto the route from a detour's last node
  // A point along the route ahead (along the plan's line a + t u no farther than along_max_m) from which
  // the leg to pre clears what the map and the sightings keep the dog from; false: none.
  bool route_leg_out(const Pose2& est, const Vec2& pre, double along_max_m, const Vec2& a, const Vec2& u, Vec2& mid) const;
  // The point of the route's line ahead_m beyond p's foot on the segment p lies along (at most its
  // waypoint j); off_m: p's distance from that line.
  Vec2 route_ahead(const Vec2& p, double ahead_m, std::size_t& j, double& off_m) const;
  Vec2 segment_start() const;
  bool bend_in_view(const Pose2& est) const;  // the route turns within the curb window's reach ahead
  bool seen_standing_near(const Pose2& est) const;  // see repeat.cpp
  bool beside_seen(std::initializer_list<Vec2> pts) const;  // any of them within 2 obstacle radii of what was seen last
  void enter_avoid(std::int64_t now_ms, const Pose2& est, MissionTick& t);  // the detour planned: cue and log it
  void set_request_for_drive();

  RepeatConfig cfg_;
  const Route* route_ = nullptr;
  FixedVector<Waypoint, kMaxWaypoints> wps_;
  FixedVector<Vec2, 4> detour_;
  struct MapObstacle { Vec2 c; double r = 0; };
  FixedVector<MapObstacle, kMaxNodes> map_obs_;
  struct Touch : MapObstacle {
    bool by_echo = false;              // a persistent echo left it (not a stall): forgotten when the sonar sees past it
    std::int64_t clear_since_ms = -1;  // the sonar ranging past it since then (-1: not)
  };
  // Where the body touched something the camera did not see, for the rest of the route: detours keep
  // clear of every one of them, and one ahead in the corridor is stepped around like a seen obstacle, so
  // that what the camera misses is touched a few times at most, not again and again. Full: the oldest goes.
  FixedVector<Touch, 24> touched_;
  static constexpr std::size_t kNoTouch = static_cast<std::size_t>(-1);
  std::size_t touched_next_ = 0, last_touch_ = kNoTouch;  // the latest touch (kNoTouch: none, or forgotten)
  static constexpr std::size_t kMaxTouchGroup = 8;  // the front ring's transducers
  FixedVector<std::size_t, kMaxTouchGroup> touch_group_;  // the touches of the last bump or persistent echo
  void remember_touch(const Pose2& est);
  void remember_touch_at(const Vec2& c, double r_m = 0, bool by_echo = false);  // 0: touch_radius_m
  // Forgets the echo-made touches the sonar has ranged past for touch_clear_ms, fixing the indices.
  void forget_touches_seen_past(const Pose2& est);
  void forget_touch(std::size_t i);
  bool touched_in_way(const Pose2& est, double ahead_m, InWay& nearest) const;
  // What the camera last saw in the way: a touch near it is the same thing, and the way around the
  // touch must go around all of it.
  InWay last_seen_;
  const InWay& remember_seen(const Pose2& est, const PerceptionResult& r, std::int64_t now_ms, bool moving);
  // What the camera saw standing in the way and has not looked at again since: a detour around one thing must
  // not run into another one seen a moment before (a box and a bin beside it, the second seen first
  // from the detour), and one within two obstacle radii of it is part of the same thing. Full: the oldest goes.
  struct SeenStanding {
    InWay w;
    std::int64_t t_ms = 0;
  };
  FixedVector<SeenStanding, 4> standing_;
  std::size_t standing_next_ = 0;
  std::int64_t now_ms_ = 0;
  FixedVector<Vec2, 3 * 4> keep_clear_;
  void forget_standing_not_seen(const Pose2& est, const PerceptionResult& r);  // while planning: the points of what was seen standing apart from it
  // 2 when `touch` is close to what the camera saw last (and recently): plan around both; else 1.
  std::size_t with_seen_near(const InWay& touch, const Pose2& est, std::int64_t now_ms) const;
  std::int64_t last_seen_ms_ = -1;
  bool last_seen_moving_ = false;    // the second look saw it move (a person): not remembered as standing
  Vec2 first_sight_;                 // the unconfirmed sighting in the way (route frame) and when
  std::int64_t first_sight_ms_ = -1;
  bool awaiting_second_ = false;
  bool look_early_ = false;  // this tick went from driving to a landmark's look for something in the way (brakes)
  std::size_t k_ = 0, detour_i_ = 0;
  RepeatPhase phase_ = RepeatPhase::confirm_start;
  PoseEstimate pe_;
  Pose2 odo_;
  PerceptionRequest req_;
  RepeatStats stats_;
  MissionLog log_;
  int frames_ = 0, found_ = 0, retry_ = 0;
  bool turning_ = false, look_first_ = false, bumped_ = false, avoiding_ = false, backing_off_ = false, stepping_back_ = false, stepped_back_ = false,
       stopped_on_detour_ = false;  // blocked on the way around something: it is still beside the dog
  FixedVector<NearEcho, 16> near_;  // sonar echoes, vehicle frame
  static constexpr int kArcSamples = 4;  // points of a cone's arc each side of its axis
  // From the body's front to the nearest echo inside its width (that echo in *nearest); 1e9: none.
  double near_gap_m(NearEcho* nearest = nullptr) const;
  Pose2 curb_fix_odo_;               // the odometry at the last curb sighting taken
  bool curb_fix_valid_ = false;
  // The last curb sighting itself, as a line in the odometry frame (a fix moves the estimate only by
  // its gain, so the estimate and the map may stay off across the sidewalk; odometry over a few metres
  // is not): the room a detour toward the curb leaves is checked against it too.
  Line2 sighted_curb_odo_;
  Pose2 sighted_at_odo_;
  bool sighted_curb_valid_ = false;
  double sighted_room_m(const Pose2& est, const Vec2& p) const;
  double sighted_room_m(const Pose2& est, const Vec2& p, double within_m) const;
  double far_room_m(const Pose2& est, const Node& cn, const Vec2& p) const;
  bool path_dir_near(const Vec2& q, double& dir_rad) const;  // the taught segment nearest q: its direction
  bool curb_seen_lately() const;
  MissionTick step(std::int64_t now_ms, const Pose2& odometry, const PerceptionResult* fresh);  // update() without the brake
  bool map_object_in_curb_window(const Pose2& est) const;  // a hydrant, pole or fixed obstacle where the curb window looks
  bool backing_keeps_band(const Pose2& est) const;  // a little further back is still outside Dist1 and on the sidewalk
  Pose2 travel_frame(const Pose2& est) const;  // at est, heading along the segment or detour leg being driven
  bool appeared_close(const Pose2& est, const Vec2& g, std::int64_t now_ms) const;  // see the drive phase
  Vec2 close_wait_at_;               // where the last thing that appeared close was waited for, and when
  std::int64_t close_wait_ms_ = -1;
  bool is_map_object(const Pose2& est, const Vec2& g) const;  // a sighting (route frame) of the map's hydrant, pole, fixed obstacle
  bool near_known(const Pose2& est, const Vec2& echo_v) const;  // an echo from the map's hydrant, pole, fixed obstacle
  Vec2 near_stop_at_;                // where the last near stop's echo was (route frame) and when
  std::int64_t near_stop_ms_ = -1;
  void stop_blocked(std::int64_t now_ms, const Pose2& est, MissionTick& t);  // a bump or a near echo: blocked, told
  // The curb seen inside Dist1 on a detour toward it: none toward it until the next waypoint.
  bool curb_barred_ = false, detour_toward_curb_ = false;
  bool too_steep_ = false;  // the last plan refused a way toward the curb only for its steep first leg
  DetourRefusal refused_away_ = DetourRefusal::none, refused_curb_ = DetourRefusal::none;  // the last plan's, per side
  double sidewalk_width_m_ = 0;  // from the curb line to the far edge (begin())
  Vec2 avoided_c_;
  double avoided_r_ = 0;
  // Its extent along and across the segment the detour was planned on (origin, direction), m.
  struct Extent {
    Vec2 a, u;
    double along_lo = 0, along_hi = 0, lat_lo = 0, lat_hi = 0;
    Vec2 local(const Vec2& g) const {  // a route-frame point as (along, across) the segment
      const Vec2 q{g.x - a.x, g.y - a.y};
      return {q.x * u.x + q.y * u.y, q.x * -u.y + q.y * u.x};
    }
  };
  Extent avoided_ext_;
  bool echo_of_passed(const Pose2& est, const NearEcho& e) const;  // an echo of what the detour goes around
  double extent_gap(const Pose2& est, const Vec2& p_v) const;       // from p to the passed thing's extent, m
  bool touch_group_measured_ = false;  // the last touch group is face points a persistent echo measured
  // What the detour being driven goes around (up to what plan_detour was given): still there when the
  // dog stops on the way for something else, and planned around again from there.
  static constexpr std::size_t kMaxAround = 12;  // things one detour goes around at most
  InWay avoided_obs_[kMaxAround];
  std::size_t avoided_n_ = 0;
  Pose2 backoff_from_;
  int rejected_run_ = 0;
  double last_rej_dth_ = 0, last_rej_dd_ = 0;
  // One look's settled landmark sightings, in the odometry frame (the dog may still roll while it looks).
  static constexpr std::size_t kMaxLookSightings = 16;
  FixedVector<Vec2, kMaxLookSightings> look_odo_;
  double driven_since_fix_m_ = 0;  // odometry path length since the last landmark fix (or the start)
  bool agreeing_sightings(Vec2& mean_odo) const;
  Vec2 detour_from_;
  std::int64_t phase_ms_ = 0;
};

}  // namespace gd::mission
