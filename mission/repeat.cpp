// Alg 4.3 node by node; see repeat.hpp. All storage is fixed; nothing here allocates after begin().
#include "repeat.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <iterator>

namespace gd::mission {
namespace {
constexpr double kDeg = 3.14159265358979323846 / 180;

Vec2 pos_of(const Pose2& p) { return {p.x_m, p.y_m}; }
double dot(const Vec2& a, const Vec2& b) { return a.x * b.x + a.y * b.y; }
Vec2 sub(const Vec2& a, const Vec2& b) { return {a.x - b.x, a.y - b.y}; }
Vec2 add_scaled(const Vec2& a, const Vec2& d, double s) { return {a.x + d.x * s, a.y + d.y * s}; }
double norm(const Vec2& a) { return std::hypot(a.x, a.y); }
double bearing(const Vec2& from, const Vec2& to) { return std::atan2(to.y - from.y, to.x - from.x); }
bool is_vehicle_pose(NodeType t) { return static_cast<int>(t) <= static_cast<int>(NodeType::localization); }
}  // namespace

const char* to_string(RepeatPhase p) {
  switch (p) {
    case RepeatPhase::confirm_start: return "confirm_start";
    case RepeatPhase::ready: return "ready";
    case RepeatPhase::drive: return "drive";
    case RepeatPhase::curb_calibration: return "curb_calibration";
    case RepeatPhase::localize: return "localize";
    case RepeatPhase::avoid: return "avoid";
    case RepeatPhase::blocked: return "blocked";
    case RepeatPhase::arrived: return "arrived";
  }
  return "?";
}

const char* to_string(DetourRefusal r) {
  switch (r) {
    case DetourRefusal::none: return "none";
    case DetourRefusal::no_segment: return "no taught segment";
    case DetourRefusal::curb_barred: return "curb seen inside the band";
    case DetourRefusal::curb_unseen: return "curb not seen lately";
    case DetourRefusal::off_sidewalk: return "off the sidewalk";
    case DetourRefusal::too_steep: return "first leg too steep";
    case DetourRefusal::map_in_way: return "map obstacle in the way";
    case DetourRefusal::no_way_back: return "no clear way back";
    case DetourRefusal::seen_in_way: return "something seen in the way";
  }
  return "?";
}

bool Repeat::begin(const Route& route, std::string& why) {
  why = validate(route);
  if (!why.empty()) return false;
  route_ = &route;
  wps_.clear();
  detour_.clear();
  k_ = 0;
  phase_ = RepeatPhase::confirm_start;
  pe_.reset();
  stats_ = {};
  log_ = {};
  frames_ = found_ = retry_ = 0;
  const auto& n = route.nodes;
  // Obstacles the taught path must pass: fixed obstacles (their radius includes the avoidance distance)
  // and light poles.
  struct Obs { Vec2 c; double r; };
  FixedVector<Obs, kMaxNodes> obs;
  for (std::size_t i = 0; i < n.size(); ++i) {
    // A fixed obstacle's radius already holds the trainer's avoidance distance; a pole gets the margin.
    if (n[i].type == NodeType::fixed_obstacle) (void)obs.push_back({pos_of(n[i].pose), n[i].radius_m});
    if (n[i].type == NodeType::light_pole) (void)obs.push_back({pos_of(n[i].pose), n[i].radius_m + cfg_.avoid_margin_m});
  }
  map_obs_.clear();
  touched_.clear();
  touched_next_ = 0;
  last_touch_ = kNoTouch;
  touch_group_.clear();
  near_stop_ms_ = close_wait_ms_ = -1;
  curb_fix_valid_ = sighted_curb_valid_ = false;
  driven_since_fix_m_ = 0;
  last_seen_ms_ = -1;
  last_seen_moving_ = stepping_back_ = stepped_back_ = stopped_on_detour_ = curb_barred_ = false;
  first_sight_ms_ = -1;
  awaiting_second_ = false;
  avoided_n_ = 0;
  standing_.clear();
  standing_next_ = 0;
  for (std::size_t i = 0; i < n.size(); ++i)
    if (n[i].type == NodeType::fixed_obstacle || n[i].type == NodeType::light_pole || n[i].type == NodeType::hydrant)
      (void)map_obs_.push_back({pos_of(n[i].pose), n[i].radius_m});
  double last_curb_d = n[0].curb_distance_m > 0 ? n[0].curb_distance_m : route.dist2_m;
  // The sidewalk's width from the curb: the trainer's free space was taken beyond the mean distance the
  // path kept from the curb (teach.cpp), so that mean and it (a node's own distance varies by some cm).
  {
    double sum = 0;
    int k = 0;
    for (const Node& x : n)
      if (x.curb_distance_m > 0) { sum += x.curb_distance_m; ++k; }
    sidewalk_width_m_ = route.free_m + (k ? sum / k : route.dist2_m);
  }
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!is_vehicle_pose(n[i].type)) {
      if ((n[i].type == NodeType::light_pole || n[i].type == NodeType::hydrant) && !wps_.empty() &&
          wps_.back().type == NodeType::localization && wps_.back().landmark_node < 0)
        wps_.back().landmark_node = static_cast<int>(i);
      continue;
    }
    Waypoint w;
    w.pos = pos_of(n[i].pose);
    w.heading_rad = n[i].pose.heading_rad;
    w.type = n[i].type;
    w.node = static_cast<int>(i);
    const bool curb = (w.type == NodeType::curb_following || w.type == NodeType::curb_calibration) && n[i].curb_distance_m > 0;
    w.curb_node = curb ? static_cast<int>(i) : -1;
    // A localization node takes the curb line of the segment it lies on.
    if (w.type == NodeType::localization && !wps_.empty()) w.curb_node = wps_.back().curb_node;
    if (w.curb_node >= 0) last_curb_d = n[static_cast<std::size_t>(w.curb_node)].curb_distance_m;
    w.path_a = wps_.empty() ? w.pos : wps_.back().pos;
    w.path_b = w.pos;
    if (!wps_.empty()) {
      // Obstacles on the segment from the last waypoint, in order along it: a node before and after each,
      // beside it on the side that stays on the sidewalk.
      const Vec2 a = wps_.back().pos, b = w.pos, d = sub(b, a);
      const double len = norm(d);
      if (len > 1e-6) {
        const Vec2 u{d.x / len, d.y / len}, nn{-u.y, u.x};
        FixedVector<std::pair<double, std::size_t>, kMaxNodes> hits;
        for (std::size_t j = 0; j < obs.size(); ++j) {
          const Vec2 q = sub(obs[j].c, a);
          const double along = dot(q, u), lat = dot(q, nn);
          if (along > -obs[j].r && along < len + obs[j].r && std::abs(lat) < obs[j].r + cfg_.half_width_m)
            (void)hits.push_back({along, j});
        }
        std::sort(hits.begin(), hits.end());
        for (const auto& [along, j] : hits) {
          Vec2 beside;
          const double clearance = obs[j].r + cfg_.half_width_m;
          if (!avoidance_node(a, b, obs[j].c, clearance, cfg_.half_width_m, route.curb_side, last_curb_d - route.dist1_m - cfg_.curb_band_margin_m + cfg_.half_width_m,
                              route.free_m, beside)) {
            why = "a fixed obstacle or pole leaves no way past it on the sidewalk (node " + std::to_string(i) + ")";
            return false;
          }
          const double off = dot(sub(beside, a), nn);
          for (const double s : {along - obs[j].r - 0.6, along + obs[j].r + 0.6}) {
            Waypoint x;
            x.pos = add_scaled(add_scaled(a, u, std::clamp(s, 0.0, len)), nn, off);
            x.heading_rad = std::atan2(u.y, u.x);
            x.type = NodeType::blind;
            x.curb_node = w.curb_node;
            x.path_a = a;
            x.path_b = b;
            if (!wps_.push_back(x)) { why = "too many waypoints"; return false; }
          }
        }
      }
    }
    // A node where the last one is (the trainer's stop, then the landmark's pose or the route's end
    // there) is one waypoint: the later node's task, the earlier one's curb.
    if (wps_.size() > 1 && norm(sub(w.pos, wps_.back().pos)) < 0.1 &&
        (wps_.back().type == NodeType::curb_following || wps_.back().type == NodeType::blind)) {
      if (w.curb_node < 0) w.curb_node = wps_.back().curb_node;
      w.path_a = wps_.back().path_a;  // the segment that led here, not the point itself
      wps_.back() = w;
      continue;
    }
    if (!wps_.push_back(w)) { why = "too many waypoints"; return false; }
  }
  req_ = {};
  req_.curb = n[0].curb_distance_m > 0;
  req_.curb_params = &n[0].params;
  req_.target_intensity = n[0].params.env_intensity > 0 ? n[0].params.env_intensity : 100;
  return true;
}

void Repeat::go(std::int64_t now_ms) {
  if (phase_ != RepeatPhase::ready) return;
  phase_ = RepeatPhase::drive;
  phase_ms_ = now_ms;
  k_ = 1;
  set_request_for_drive();
}

MissionTick Repeat::resume(std::int64_t now_ms) {
  MissionTick t;
  if (!underway()) return t;
  phase_ms_ = now_ms;
  frames_ = found_ = 0;
  look_first_ = true;
  bumped_ = false;  // the base's stall flag is read again on the next tick
  const Pose2 est = pe_.estimate(odo_);
  log_.add({EventKind::resumed, now_ms, est, est, k_ < wps_.size() ? wps_[k_].pos : Vec2{}, k_ < wps_.size() ? wps_[k_].node : -1});
  switch (phase_) {
    case RepeatPhase::localize:
      turning_ = true;  // turn to the look direction again: the pose may have changed while stopped
      t.fire = true;
      t.trigger = Trigger::landmark;
      break;
    case RepeatPhase::avoid:
    case RepeatPhase::blocked:
      backing_off_ = false;
      t.fire = true;
      t.trigger = Trigger::obstacle;
      break;
    default:
      break;
  }
  return t;
}

Vec2 Repeat::segment_start() const { return k_ > 0 ? wps_[k_ - 1].pos : wps_[0].pos; }

const Node* Repeat::curb_node_near(const Vec2& p) const {
  // The taught curb node nearest to p: its line is the curb there (the curb bends at the route's bends).
  // None within reach: no curb was taught there (a blind segment).
  const Node* best = nullptr;
  double best_d = cfg_.curb_node_reach_m;
  for (const Node& n : route_->nodes) {
    if (n.curb_distance_m <= 0) continue;
    const double d = norm(sub(pos_of(n.pose), p));
    if (d < best_d) { best_d = d; best = &n; }
  }
  return best;
}

double Repeat::curb_room_m(const Node& n, const Vec2& p) const {
  const Line2 l = line_from_measurement(n.pose, n.curb_heading_rad, n.curb_distance_m, route_->curb_side);
  double th = 0, d = 0;
  measure_line(l, Pose2{p.x, p.y, 0}, route_->curb_side, th, d);
  return d;
}

void Repeat::set_request_for_drive() {
  req_ = {};
  req_.obstacle = true;
  if (k_ < wps_.size() && wps_[k_].curb_node >= 0) {
    const Node& cn = route_->nodes[static_cast<std::size_t>(wps_[k_].curb_node)];
    req_.curb = true;
    req_.curb_params = &cn.params;
    req_.target_intensity = cn.params.env_intensity > 0 ? cn.params.env_intensity : 100;
    req_.thr_y = cn.params.thr_y;
  }
}

Command Repeat::follow_segment(const Pose2& est, const Vec2& a, const Vec2& b, double slow_end_m) const {
  const Vec2 d = sub(b, a);
  const double len = norm(d);
  if (len < 1e-6) return steer_to(est, b, cfg_.steer);
  const Vec2 u{d.x / len, d.y / len}, nn{-u.y, u.x}, q = sub(pos_of(est), a);
  const double along = dot(q, u), lat = dot(q, nn);
  const double desired = std::atan2(u.y, u.x) - std::atan2(lat, cfg_.lookahead_m);
  const double err = wrap_angle(desired - est.heading_rad);
  Command c;
  c.w_rad_s = std::clamp(cfg_.steer.k_heading * err, -cfg_.steer.max_w_rad_s, cfg_.steer.max_w_rad_s);
  if (std::abs(err) > cfg_.steer.turn_in_place_rad) return c;  // turn toward the next node first
  double v = cfg_.steer.cruise_m_s;
  if (slow_end_m > 0) v = std::min(v, std::max(cfg_.steer.slow_m_s, (len - along) / slow_end_m * cfg_.steer.cruise_m_s));
  c.v_m_s = v * std::cos(err);
  return c;
}

void Repeat::curb_update(std::int64_t now_ms, const Pose2& odo, const PerceptionResult& r, const Node& taught, double gain, bool reacquire) {
  const int side = route_->curb_side;
  sighted_curb_odo_ = line_from_measurement(odo, r.curb_heading_rad, r.curb_distance_m, side);
  sighted_at_odo_ = odo;
  sighted_curb_valid_ = true;
  const Line2 lt = line_from_measurement(taught.pose, taught.curb_heading_rad, taught.curb_distance_m, side);
  const Pose2 est = pe_.estimate(odo);
  double th_p = 0, d_p = 0;
  measure_line(lt, est, side, th_p, d_p);
  const double dth = wrap_angle(r.curb_heading_rad - th_p), dd = r.curb_distance_m - d_p;
  if (std::abs(dth) > cfg_.curb_gate_heading_rad || std::abs(dd) > cfg_.curb_gate_distance_m) {
    ++stats_.curb_rejected;
    // Refused as far from the estimate; but when several refused sightings in a row agree with each
    // other, it is the estimate that is wrong (it drifted while the curb was out of sight): take them.
    const bool agrees = rejected_run_ > 0 && std::abs(wrap_angle(dth - last_rej_dth_)) < 0.035 && std::abs(dd - last_rej_dd_) < 0.06;
    rejected_run_ = agrees ? rejected_run_ + 1 : 1;
    last_rej_dth_ = dth;
    last_rej_dd_ = dd;
    // Never at the start (that is the check that this is the route's start) nor at a calibration node.
    if (!reacquire || rejected_run_ < 3 || std::abs(dth) > 0.5 || std::abs(dd) > 0.8) return;
    gain = 1.0;
    ++stats_.curb_reacquired;
  }
  rejected_run_ = 0;
  // Eq 4.1: the curb's direction is the taught one, so the heading is off by the angle difference; the
  // distance to it moves the estimate across the line.
  const Vec2 nn{-std::sin(lt.dir_rad), std::cos(lt.dir_rad)};
  Pose2 fixed = est;
  fixed.heading_rad = wrap_angle(est.heading_rad - gain * dth);
  fixed.x_m += nn.x * (-side * dd * gain);
  fixed.y_m += nn.y * (-side * dd * gain);
  pe_.set(odo, fixed);
  ++stats_.curb_fixes;
  curb_fix_odo_ = odo;
  curb_fix_valid_ = true;
  if (gain >= 0.99) log_.add({EventKind::curb_fix, now_ms, est, fixed, {}, taught.type == NodeType::terminal ? 0 : -1});
}

Repeat::InWay Repeat::seen_in_way(const Pose2& est, const PerceptionResult& r) const {
  // The detector sees the front of it; what lies behind is assumed as deep as the assumed obstacle.
  return {to_parent(est, r.obstacle_v), to_parent(est, r.obstacle_left_v), to_parent(est, r.obstacle_right_v), 2 * cfg_.obstacle_radius_m};
}

Repeat::InWay Repeat::touch_in_way(const Pose2& est, const Vec2& c, double r_m) const {
  const Vec2 v = to_vehicle(est, c);
  return {to_parent(est, {v.x - r_m, v.y}), to_parent(est, {v.x, v.y + r_m}), to_parent(est, {v.x, v.y - r_m}), 2 * r_m};
}

bool Repeat::obstacle_in_way(const Pose2& est, const PerceptionResult& r, double ahead_m) const {
  if (!r.obstacle_found) return false;
  // In the way when it is ahead and its lateral extent, not only its nearest point, reaches the corridor.
  const double reach = cfg_.half_width_m + cfg_.corridor_margin_m;
  // The corridor lies along where the dog is about to go: turned well away from it (stopped halfway
  // into a detour's turn), the vehicle frame's corridor sweeps the side the detour went to, and what
  // stepped there (a person stepping aside) blocked the dog forever from going back to its path.
  const Pose2 f = travel_frame(est);
  const Vec2 pn = to_vehicle(f, to_parent(est, r.obstacle_v));
  const double yl = to_vehicle(f, to_parent(est, r.obstacle_left_v)).y, yr = to_vehicle(f, to_parent(est, r.obstacle_right_v)).y;
  const double y_lo = std::min({pn.y, yl, yr}), y_hi = std::max({pn.y, yl, yr});
  if (pn.x <= 0 || pn.x > ahead_m || y_lo > reach || y_hi < -reach) return false;
  // A hydrant, pole or fixed obstacle of the map: the waypoints already pass it as taught (default
  // variant 1018 waited 13 minutes in front of the hydrant beside its path, seen a little wide). Not
  // when its nearest point lies in the body's own band: the path passes the map's object beside the
  // body, so that is something else standing by it (stress variant 1014 drove into a person who stood
  // just past the sewer cover, taken for the cover).
  if (std::abs(pn.y) >= cfg_.half_width_m && is_map_object(est, to_parent(est, r.obstacle_v))) return false;
  // The obstacle being stepped around is seen again and again, from its side and its corner, while the
  // dog passes it: that is not a new obstacle. Outside the detour (after a wait for something else, or
  // on the way back) it is in the way again and must be planned around again. Its nearest point on or
  // near its seen extent (within the edges' error, as for the sonar's echoes of it) is it, wherever it
  // falls (default variant 1014 stopped for good on its detour for its box's corner seen 0.12 m inside
  // the band, 0.17 m from the extent, and waited at a box passable by 3.3 cm). Farther from the extent
  // but near it (its centre's circle widened by 0.45 m), only outside the body's band: the detour passes
  // the obstacle beside the body, so that is something else standing just beyond it (people across the
  // sidewalk 0.35 m past a box, 0.42 m from its seen extent, were taken for the box and driven into:
  // unit.Repeat.PeopleWhoStoodBehindABox...).
  if (avoiding_ && phase_ == RepeatPhase::avoid) {
    if (extent_gap(est, r.obstacle_v) < cfg_.passed_echo_tol_m) return false;
    const Vec2 g = to_parent(est, r.obstacle_v);
    if (std::abs(pn.y) >= cfg_.half_width_m && norm(sub(g, avoided_c_)) < avoided_r_ + 0.45) return false;
  }
  return true;
}

Pose2 Repeat::travel_frame(const Pose2& est) const {
  Vec2 from, to;
  if (phase_ == RepeatPhase::avoid && detour_i_ < detour_.size()) {
    from = detour_i_ == 0 ? detour_from_ : detour_[detour_i_ - 1];
    to = detour_[detour_i_];
  } else if (phase_ == RepeatPhase::drive && k_ < wps_.size()) {
    from = segment_start();
    to = wps_[k_].pos;
  } else {
    return est;
  }
  const Vec2 d = sub(to, from);
  if (norm(d) < 1e-6) return est;
  const double dir = std::atan2(d.y, d.x);
  // Nearly along it (the common case): the vehicle frame, as the camera's window is.
  if (std::abs(wrap_angle(est.heading_rad - dir)) < cfg_.travel_frame_rad) return est;
  return {est.x_m, est.y_m, dir};
}

void Repeat::remember_touch(const Pose2& est) {
  // The body's front, where a stall against something the camera missed most likely touched it.
  touch_group_.clear();
  touch_group_measured_ = false;
  remember_touch_at(to_parent(est, {cfg_.half_length_m + 0.05, 0.0}));
}

void Repeat::remember_touch_at(const Vec2& c, double r_m, bool by_echo) {
  const Touch m{{c, r_m > 0 ? r_m : cfg_.touch_radius_m}, by_echo, -1};
  if (!touched_.full()) {
    last_touch_ = touched_.size();
    (void)touched_.push_back(m);
  } else {
    last_touch_ = touched_next_++ % touched_.size();
    touched_[last_touch_] = m;
  }
  (void)touch_group_.push_back(last_touch_);
}

bool Repeat::touched_in_way(const Pose2& est, double ahead_m, InWay& nearest) const {
  bool found = false;
  double best_x = 0;
  for (const MapObstacle& m : touched_) {
    const Vec2 v = to_vehicle(est, m.c);
    if (v.x <= 0 || v.x - m.r > ahead_m || std::abs(v.y) > cfg_.half_width_m + m.r + cfg_.avoid_margin_m) continue;
    if (found && v.x - m.r >= best_x) continue;
    nearest = touch_in_way(est, m.c, m.r);
    best_x = v.x - m.r;
    found = true;
  }
  return found;
}

const Repeat::InWay& Repeat::remember_seen(const Pose2& est, const PerceptionResult& r, std::int64_t now_ms, bool moving) {
  last_seen_ = seen_in_way(est, r);
  last_seen_ms_ = now_ms;
  last_seen_moving_ = moving;
  stepped_back_ = false;
  if (!moving) {
    // The same thing seen again (its nearest point within 0.3 m) replaces its older sighting.
    std::size_t slot = standing_.size();
    for (std::size_t i = 0; i < standing_.size(); ++i)
      if (norm(sub(standing_[i].w.near, last_seen_.near)) < 0.3) slot = i;
    if (slot < standing_.size()) standing_[slot] = {last_seen_, now_ms};
    else if (!standing_.full()) (void)standing_.push_back({last_seen_, now_ms});
    else standing_[standing_next_++ % standing_.size()] = {last_seen_, now_ms};
  }
  return last_seen_;
}

void Repeat::forget_standing_not_seen(const Pose2& est, const PerceptionResult& r) {
  // The detector reports the nearest thing in its window: one remembered well inside the window with
  // nothing reported, or only something farther, is not there any more (a person walked on). Behind
  // something nearer, or outside the window, the camera cannot tell: forgotten standing_memory_ms after it was
  // last seen, so that a wait ends in a new try instead of lasting for ever for something that may have
  // gone (the try's own look stops it if it has not). Not kept fresh while hidden: a person who had
  // stopped beside a box and walked on stayed "behind" the box for ever and closed the way past it
  // (stress variant 1011 waited so to the time limit). Passed by 2 m: forgotten.
  const double seen_range_m = r.obstacle_found ? norm(r.obstacle_v) : 1e9;
  for (std::size_t i = 0; i < standing_.size();) {
    const Vec2 v = to_vehicle(est, standing_[i].w.near);
    const bool in_window = v.x > cfg_.camera_blind_m && v.x < cfg_.obstacle_window_far_m - 0.2 && std::abs(v.y) < cfg_.obstacle_window_half_m - 0.1;
    const bool hidden = seen_range_m <= norm(v) + cfg_.standing_range_tol_m;
    const bool gone = in_window && !hidden;
    if (gone || v.x < -2.0 || now_ms_ - standing_[i].t_ms > cfg_.standing_memory_ms) {
      standing_[i] = standing_.back();
      standing_.pop_back();
    } else {
      ++i;
    }
  }
}

void Repeat::forget_touches_seen_past(const Pose2& est) {
  for (std::size_t i = 0; i < touched_.size();) {
    Touch& m = touched_[i];
    if (!m.by_echo) { ++i; continue; }
    const Vec2 c = to_vehicle(est, m.c);
    bool past = false, ranged = false;
    for (const NearEcho& e : near_) {
      const Vec2 rel = sub(c, e.from_v), axis = sub(e.at_v, e.from_v);
      const double d = norm(rel), range = norm(axis);
      if (d < 1e-6 || range < 1e-6) continue;
      const double off = std::acos(std::clamp(dot(rel, axis) / (d * range), -1.0, 1.0));
      // An echo anywhere in the cone from about where it is, or nearer: it is there, or hidden.
      if (e.echoed && off <= e.half_beam_rad && range <= d + m.r + cfg_.touch_clear_beyond_m) ranged = true;
      else if (off <= cfg_.touch_clear_axis_frac * e.half_beam_rad && range >= d + m.r + cfg_.touch_clear_beyond_m) past = true;
    }
    // Ranged: the clock starts again. Neither (no beam's axis near it, out of the ring's view): as it was.
    if (ranged || !past) {
      if (ranged) m.clear_since_ms = -1;
      ++i;
      continue;
    }
    if (m.clear_since_ms < 0) m.clear_since_ms = now_ms_;
    if (now_ms_ - m.clear_since_ms >= cfg_.touch_clear_ms) forget_touch(i);  // the last one moved to i
    else ++i;
  }
}

void Repeat::forget_touch(std::size_t i) {
  assert(i < touched_.size());
  const std::size_t last = touched_.size() - 1;
  touched_[i] = touched_[last];
  touched_.pop_back();
  FixedVector<std::size_t, kMaxTouchGroup> group;
  for (const std::size_t j : touch_group_)
    if (j != i) (void)group.push_back(j == last ? i : j);
  touch_group_ = group;
  if (last_touch_ == i) last_touch_ = kNoTouch;
  else if (last_touch_ == last) last_touch_ = i;
}

std::size_t Repeat::with_seen_near(const InWay& touch, const Pose2& est, std::int64_t now_ms) const {
  // The camera cannot see what is nearer than its window's start (0.8 m), so a touch is often the part
  // of something it saw a moment before from further away: then both are one thing. What it saw is
  // forgotten after a while (a pedestrian walks on), but not while it stands where the camera cannot
  // look again.
  if (last_seen_ms_ < 0) return 1;
  const bool unseeable = to_vehicle(est, last_seen_.near).x < cfg_.camera_blind_m;
  if (now_ms - last_seen_ms_ > cfg_.seen_memory_ms && !unseeable) return 1;
  return beside_seen({touch.near, touch.left, touch.right}) ? 2 : 1;
}

bool Repeat::beside_seen(std::initializer_list<Vec2> pts) const {
  double gap = 1e9;
  for (const Vec2& p : pts)
    for (const Vec2& q : {last_seen_.near, last_seen_.left, last_seen_.right}) gap = std::min(gap, norm(sub(p, q)));
  return gap < 2 * cfg_.obstacle_radius_m;
}

void Repeat::enter_avoid(std::int64_t now_ms, const Pose2& est, MissionTick& t) {
  phase_ = RepeatPhase::avoid;
  t.cue = Cue::obstacle_avoiding;
  for (const Vec2& p : detour_) log_.add({EventKind::avoidance_node, now_ms, est, est, p, -1});
}

double Repeat::map_clearance(const Vec2& p0, const Vec2& p1, bool map_only) const {
  // The smallest gap between the body swept along p0 -> p1 and the map's obstacles (hydrants, poles,
  // fixed obstacles with their avoidance distance); unless map_only, also what was touched and what
  // was seen standing apart from what the plan passes.
  double best = 1e9;
  const Vec2 d = sub(p1, p0);
  const double len2 = dot(d, d);
  auto gap = [&](const MapObstacle& m) {
    const double t = len2 > 0 ? std::clamp(dot(sub(m.c, p0), d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, norm(sub(m.c, add_scaled(p0, d, t))) - m.r - cfg_.half_width_m);
  };
  for (const MapObstacle& m : map_obs_) gap(m);
  if (map_only) return best;
  for (const MapObstacle& m : touched_) gap(m);
  for (const Vec2& p : keep_clear_) gap({p, 0.0});
  return best;
}

Vec2 Repeat::route_ahead(const Vec2& p, double ahead_m, std::size_t& j, double& off_m) const {
  // The segment is the one p lies along: a detour may pass the current waypoint (it then counts as
  // reached at once), and the way back is onto the next segment.
  j = k_;
  Vec2 a = segment_start();
  for (;;) {
    const Vec2 d = sub(wps_[j].pos, a);
    const double len = norm(d);
    const double along = len > 1e-6 ? dot(sub(p, a), d) / len : 0.0;
    if (along < len || j + 1 >= wps_.size()) {
      off_m = len > 1e-6 ? std::abs(d.x * (p.y - a.y) - d.y * (p.x - a.x)) / len : norm(sub(p, a));
      const double at = std::clamp(along + ahead_m, 0.0, len);
      return len > 1e-6 ? add_scaled(a, d, at / len) : wps_[j].pos;
    }
    a = wps_[j].pos;
    ++j;
  }
}

bool Repeat::return_clear(const Vec2& post) const {
  // After the post node the dog steers back onto the route's line, converging within about the
  // lookahead: the legs to the point of the line that far ahead and on to its waypoint must clear the
  // map.
  std::size_t j = 0;
  double off_m = 0;
  const Vec2 join = route_ahead(post, cfg_.lookahead_m + 0.5, j, off_m);
  return map_clearance(post, join) >= 0.05 && map_clearance(join, wps_[j].pos) >= 0.05;
}

// What the dog stopped for, seen standing still, now too near to be looked at again (the obstacle window
// starts 0.8 m ahead, and after turning toward a detour the thing may be beside the body): it is still
// there, and driving on because the camera no longer sees it runs into it (default variant 1012, after a
// blocked wait 0.65 m from a box). Ahead along the segment and within the camera's blind reach.
bool Repeat::appeared_close(const Pose2& est, const Vec2& g, std::int64_t now_ms) const {
  if (to_vehicle(est, g).x > cfg_.appeared_close_m) return false;
  if (close_wait_ms_ >= 0 && now_ms - close_wait_ms_ <= cfg_.seen_memory_ms && norm(sub(g, close_wait_at_)) < cfg_.same_thing_m) return false;
  const double same_m = 2 * cfg_.obstacle_radius_m;
  if (last_seen_ms_ >= 0 && now_ms - last_seen_ms_ <= cfg_.seen_memory_ms) {
    for (const Vec2& q : {last_seen_.near, last_seen_.left, last_seen_.right})
      if (norm(sub(g, q)) < same_m) return false;
  }
  for (const SeenStanding& st : standing_)
    for (const Vec2& q : {st.w.near, st.w.left, st.w.right})
      if (norm(sub(g, q)) < same_m) return false;
  for (const MapObstacle& m : touched_)
    if (norm(sub(g, m.c)) < m.r + same_m) return false;
  return true;
}

bool Repeat::seen_standing_near(const Pose2& est) const {
  if (last_seen_ms_ < 0 || last_seen_moving_ || stepped_back_) return false;
  const Vec2 a = segment_start(), d = sub(wps_[k_].pos, a);
  const double len = norm(d);
  if (len < 1e-6) return false;
  const Vec2 u{d.x / len, d.y / len}, pos = pos_of(est);
  bool near = false;
  for (const Vec2& p : {last_seen_.near, last_seen_.left, last_seen_.right}) {
    const double along = dot(sub(p, pos), u);
    near |= along > -cfg_.half_length_m && norm(sub(p, pos)) < cfg_.camera_blind_m + 0.3;
  }
  return near;
}

bool Repeat::map_object_in_curb_window(const Pose2& est) const {
  // The window looks 0.9-2.5 m ahead on the curb side, out to the curb and a little past it.
  const int side = route_->curb_side;
  for (const MapObstacle& m : map_obs_) {
    const Vec2 v = to_vehicle(est, m.c);
    const double across = side * v.y;
    if (v.x + m.r > 0.4 && v.x - m.r < cfg_.curb_window_far_m + 0.5 && across + m.r > -0.3 && across - m.r < route_->dist2_m + 0.5) return true;
  }
  return false;
}

bool Repeat::bend_in_view(const Pose2& est) const {
  // Along the waypoints ahead as far as the curb window reaches (and half a metre more): a turn at any
  // of them (the last curb node before a corner is often a metre or two short of it).
  const double reach = cfg_.curb_window_far_m + 0.5;
  Vec2 from = pos_of(est);
  double dist = 0, dir = 0;
  bool have_dir = false;
  for (std::size_t j = k_; j < wps_.size() && dist < reach; ++j) {
    const Vec2 leg = sub(wps_[j].pos, j == k_ ? segment_start() : wps_[j - 1].pos);
    if (norm(leg) > 1e-3) {
      const double d = std::atan2(leg.y, leg.x);
      if (have_dir && std::abs(wrap_angle(d - dir)) > cfg_.bend_rad) return true;
      dir = d;
      have_dir = true;
    }
    dist += norm(sub(wps_[j].pos, from));
    from = wps_[j].pos;
  }
  return false;
}

bool Repeat::plan_detour(const Pose2& est, const InWay* given, std::size_t n_given) {
  assert(n_given > 0);
  // What was seen standing lately: beside what is in the way, part of it; apart from it, kept clear of.
  InWay obs[kMaxAround];
  n_given = std::min(n_given, kMaxAround - decltype(standing_)::kCapacity);
  std::copy(given, given + n_given, obs);
  std::size_t n = n_given;
  keep_clear_.clear();
  for (const SeenStanding& s : standing_) {
    double gap = 1e9;
    for (std::size_t i = 0; i < n_given; ++i)
      for (const Vec2& p : {given[i].near, given[i].left, given[i].right})
        for (const Vec2& q : {s.w.near, s.w.left, s.w.right}) gap = std::min(gap, norm(sub(p, q)));
    if (gap < 2 * cfg_.obstacle_radius_m) obs[n++] = s.w;
    else
      for (const Vec2& q : {s.w.near, s.w.left, s.w.right}) (void)keep_clear_.push_back(q);
  }
  const bool ok = plan_detour_around(est, obs, n);
  keep_clear_.clear();
  return ok;
}

bool Repeat::route_leg_out(const Pose2& est, const Vec2& pre, double along_max_m, const Vec2& a, const Vec2& u, Vec2& mid) const {
  // Walks the route's nodes from the foot of the dog's position on its current segment, in 0.1 m steps:
  // the first point whose leg to pre clears the map, what was touched and what was seen standing by the
  // usual 5 cm. The leg there along the route needs only what the route itself keeps (the dog drives it
  // anyway): the route may pass a fixed obstacle's circle, which holds the trainer's avoidance distance,
  // closer than 5 cm (stress variant 2005's by -5.2 cm where one taught segment ends beside the cover);
  // a straight leg that cut a corner of the route nearer than the route passes is refused.
  const Vec2 here = pos_of(est);
  Vec2 s0 = segment_start();
  std::size_t j = k_;
  double t = 0;  // along the segment s0 -> wps_[j]
  Vec2 last = s0;  // the walk's last point on the route: first the foot of here
  {
    const Vec2 d = sub(wps_[j].pos, s0);
    const double len = norm(d);
    if (len > 1e-6) {
      t = std::clamp(dot(sub(here, s0), d) / len, 0.0, len);
      last = add_scaled(s0, d, t / len);
    }
  }
  double route_clear = map_clearance(here, last);
  for (int step = 1; step <= 40; ++step) {
    double go = 0.1;
    Vec2 p{};
    for (;;) {
      const Vec2 d = sub(wps_[j].pos, s0);
      const double len = norm(d);
      if (t + go <= len || j + 1 >= wps_.size()) {
        t = std::min(len, t + go);
        p = len > 1e-6 ? add_scaled(s0, d, t / len) : wps_[j].pos;
        break;
      }
      go -= len - t;
      route_clear = std::min(route_clear, map_clearance(last, wps_[j].pos));
      last = s0 = wps_[j].pos;
      ++j;
      t = 0;
    }
    route_clear = std::min(route_clear, map_clearance(last, p));
    last = p;
    if (dot(sub(p, a), u) > along_max_m) return false;
    if (map_clearance(here, p) >= std::min(0.05, route_clear) - 0.005 && map_clearance(p, pre) >= 0.05) {
      mid = p;
      return true;
    }
  }
  return false;
}

bool Repeat::plan_detour_around(const Pose2& est, const InWay* obs, std::size_t n) {
  assert(n > 0);
  too_steep_ = false;
  refused_away_ = refused_curb_ = DetourRefusal::no_segment;
  // Planned along the taught segment it stands on (the pass line parallel to the taught path, offsets
  // from it): the current one, or the next when it lies beyond the current one's end. Along a way
  // around a fixed obstacle (offset, and angled back at its end) or along the current segment extended
  // past a turn at its waypoint, the pass line leaves the sidewalk (stress variant 1019 waited so at its
  // box after the sewer cover).
  std::size_t ks = k_;
  Vec2 a = wps_[ks].path_a, b = wps_[ks].path_b, u, nn;
  bool taught_frame = true;  // offsets are from the taught path (not at the route's first waypoint)
  if (norm(sub(b, a)) < 1e-6) {
    taught_frame = false;
    a = segment_start();
    b = wps_[k_].pos;
  }
  double len = 0, along_lo = 0, along_hi = 0, lat_lo = 0, lat_hi = 0;
  auto extent = [&]() {
    const Vec2 d = sub(b, a);
    len = norm(d);
    if (len < 1e-6) return false;
    u = {d.x / len, d.y / len};
    nn = {-u.y, u.x};
    // The extent of it all along and across the segment.
    along_lo = lat_lo = 1e9;
    along_hi = lat_hi = -1e9;
    for (std::size_t i = 0; i < n; ++i) {
      double near_along = 1e9;
      for (const Vec2& p : {obs[i].near, obs[i].left, obs[i].right}) {
        const double al = dot(sub(p, a), u), la = dot(sub(p, a), nn);
        near_along = std::min(near_along, al);
        lat_lo = std::min(lat_lo, la);
        lat_hi = std::max(lat_hi, la);
      }
      along_lo = std::min(along_lo, near_along);
      along_hi = std::max(along_hi, near_along + obs[i].depth_m);
    }
    return true;
  };
  if (!extent()) return false;
  if (along_lo > len && k_ + 1 < wps_.size() && norm(sub(wps_[k_ + 1].path_b, wps_[k_ + 1].path_a)) > 1e-6) {
    ks = k_ + 1;
    a = wps_[ks].path_a;
    b = wps_[ks].path_b;
    if (!extent()) return false;
  }
  const int side = route_->curb_side;
  const double along_p = dot(sub(pos_of(est), a), u);
  // Fig 6.15: beside it on the side away from the curb unless that leaves the sidewalk, else toward the
  // curb if the safe band allows; and neither way may touch what the map knows (a hydrant, a pole).
  // Both limits are distances from the taught curb line, not offsets from this segment: the segment
  // may itself be a way around a fixed obstacle, already toward the curb (stress variant 1017 planned
  // its detour 0.49 m from the curb so, beside a sewer cover, and rubbed along the curb 19 times).
  const double away = -side;
  const double room_min = route_->dist1_m + cfg_.curb_band_margin_m;
  // With points of its face the sonar ranged from the body (no camera edge error, none of the pose's):
  // the margin may shrink to squeeze_margin_m where the usual one would leave the sidewalk.
  bool measured = false;
  for (std::size_t i = 0; i < n; ++i) measured = measured || obs[i].measured;
  constexpr int kSqueezeSteps = 4;
  refused_away_ = refused_curb_ = DetourRefusal::none;
  for (const double dir : {away, static_cast<double>(side)}) {
    DetourRefusal& refused = dir == side ? refused_curb_ : refused_away_;
    if (dir == side && curb_barred_) { refused = DetourRefusal::curb_barred; continue; }
    // Toward the curb only where the curb window has just seen it: the guard that stops the dog inside
    // Dist1 needs sightings, and where the curb has a gap (a driveway) nothing would stop it short of the
    // road (stress variant 1018 stepped toward the road so in the driveway gap).
    if (dir == side && !curb_seen_lately()) { refused = DetourRefusal::curb_unseen; continue; }
    bool found = false;
    Vec2 pre, post;
    const double pre_along = std::max(along_p + 0.3, along_lo - 0.6);
    for (int q = 0; q <= (measured ? kSqueezeSteps : 0) && !found; ++q) {
      const double margin = cfg_.avoid_margin_m - (cfg_.avoid_margin_m - cfg_.squeeze_margin_m) * q / kSqueezeSteps;
      const double off = (dir > 0 ? lat_hi : lat_lo) + dir * (cfg_.half_width_m + margin);
      pre = add_scaled(add_scaled(a, u, pre_along), nn, off);
      post = add_scaled(add_scaled(a, u, along_hi + 0.6), nn, off);
      // Away from the curb, the taught path also has the trainer's free space beyond it (the far edge from
      // the curb line rests on a mean distance and a curb line drawn metres from its node: a few cm too
      // little refused stress variant 1004's passable box). Measured from the taught segment, also on a
      // way around a fixed obstacle, which is itself offset toward the curb (stress variant 1019 waited so
      // at its box after the sewer cover): the frame is that segment's, so the offset is from it.
      const bool path_room = dir == away && taught_frame && dir * off <= route_->free_m - cfg_.half_width_m;
      bool on_sidewalk = true;
      // Toward the curb also against the curb as last seen: the estimate may be off across the sidewalk
      // by more than the band's margin (stress variant 1018 planned a way that the map put at least
      // 0.67 m from the curb; the curb seen a moment before put it 0.55 m away, and the dog came 5 cm
      // inside Dist1 there).
      if (dir == side)
        for (const Vec2& p : {pre, post}) on_sidewalk = on_sidewalk && sighted_room_m(est, p) >= room_min;
      for (const Vec2& p : {pre, post}) {
        if (const Node* cn = curb_node_near(p)) {
          const double room = curb_room_m(*cn, p);
          const double far_room = dir == away ? far_room_m(est, *cn, p) : room;
          on_sidewalk = on_sidewalk && room >= room_min && (path_room || far_room <= sidewalk_width_m_ - cfg_.half_width_m);
        } else {
          // No curb taught near (a blind crossing): the band does not bind; the sidewalk's width from the path.
          on_sidewalk = on_sidewalk && dir * off <= (dir == away ? route_->free_m - cfg_.half_width_m : route_->dist2_m - room_min);
        }
      }
      if (!on_sidewalk) continue;
      found = true;
      // Toward the curb, the first leg no steeper than 45 deg: a sharp turn that close to the band swings
      // the body past it (stress variants 1009 and 1010 came to Dist1 - 5 cm from a leg 0.3 m ahead and
      // 0.6 m across). Too close for that: step back and plan again from there.
      if (dir == side && pre_along - along_p < std::abs(off - dot(sub(pos_of(est), a), nn))) {
        too_steep_ = true;
        found = false;
        break;
      }
    }
    if (!found) {
      refused = too_steep_ && dir == side ? DetourRefusal::too_steep : DetourRefusal::off_sidewalk;
      continue;
    }
    // The leg out from where it stands may cross what the map keeps it clear of where a leg out from
    // a little farther along the route does not: a fixed obstacle the route itself is just passing
    // (stress variant 2005 stopped beside its sewer cover for a box 1.7 m on, whose way past on the far
    // side from the curb the truth's rule finds by 4 cm; the leg out cut the cover's circle by 0.19 m
    // and the dog waited for good). Then first along the route's own nodes to a point from which the
    // leg out is clear, at least 0.2 m before the way past begins (a leg out of up to about 60 deg: away
    // from the curb the dog turns in place onto it; toward the curb, legs steeper than 45 deg are refused).
    bool via = false;
    Vec2 mid{};
    if (dir == away && map_clearance(pre, post) >= 0.05 && map_clearance(pos_of(est), pre) < 0.05)
      via = route_leg_out(est, pre, dot(sub(pre, a), u) - 0.2, a, u, mid);
    if ((!via && map_clearance(pos_of(est), pre) < 0.05) || map_clearance(pre, post) < 0.05) {
      const bool map = (!via && map_clearance(pos_of(est), pre, true) < 0.05) || map_clearance(pre, post, true) < 0.05;
      refused = map ? DetourRefusal::map_in_way : DetourRefusal::seen_in_way;
      continue;
    }
    // The gradual way back may pass a map obstacle beside the route just beyond (default variant 1004 at
    // twice the odometry errors waited at a box passable by 11 cm: the taught raised handles 2.2 m past
    // it, 0.66 m beside the path, which the path itself clears by 7 cm). Then a third node on the route's
    // line, 45 deg back from post (no steeper than the leg out), and the way on from there.
    bool rejoin = false;
    Vec2 back;
    if (!return_clear(post)) {
      std::size_t j = 0;
      double post_off_m = 0, back_off_m = 0;
      (void)route_ahead(post, 0, j, post_off_m);
      back = route_ahead(post, post_off_m, j, back_off_m);
      rejoin = map_clearance(post, back) >= 0.05 && return_clear(back);
      if (!rejoin) { refused = DetourRefusal::no_way_back; continue; }
    }
    detour_.clear();
    if (via) (void)detour_.push_back(mid);
    (void)detour_.push_back(pre);
    (void)detour_.push_back(post);
    if (rejoin) (void)detour_.push_back(back);
    detour_i_ = 0;
    detour_from_ = pos_of(est);
    avoiding_ = true;
    detour_toward_curb_ = dir == side;
    const double mid_along = 0.5 * (along_lo + along_hi), mid_lat = 0.5 * (lat_lo + lat_hi);
    avoided_c_ = add_scaled(add_scaled(a, u, mid_along), nn, mid_lat);
    avoided_r_ = 0.5 * std::hypot(along_hi - along_lo, lat_hi - lat_lo);
    avoided_ext_ = {a, u, along_lo, along_hi, lat_lo, lat_hi};
    avoided_n_ = std::min(n, std::size(avoided_obs_));
    std::copy(obs, obs + avoided_n_, avoided_obs_);
    return true;
  }
  return false;
}

void Repeat::next_waypoint(std::int64_t now_ms, MissionTick& t) {
  const Waypoint& w = wps_[k_];
  const Pose2 est = pe_.estimate(odo_);
  log_.add({EventKind::node_reached, now_ms, est, est, w.pos, w.node});
  phase_ms_ = now_ms;
  curb_barred_ = false;
  frames_ = found_ = 0;
  if (k_ + 1 == wps_.size()) {
    phase_ = RepeatPhase::arrived;
    t.fire = true;
    t.trigger = Trigger::arrived;
    t.cue = Cue::arrived;
    log_.add({EventKind::arrived, now_ms, est, est, w.pos, w.node});
    req_ = {};
    return;
  }
  if (w.type == NodeType::curb_calibration && w.curb_node >= 0) {
    phase_ = RepeatPhase::curb_calibration;
    req_ = {};
    req_.curb = true;
    req_.curb_params = &route_->nodes[static_cast<std::size_t>(w.curb_node)].params;
    req_.target_intensity = req_.curb_params->env_intensity > 0 ? req_.curb_params->env_intensity : 100;
    return;
  }
  if (w.type == NodeType::localization && w.landmark_node >= 0 && cfg_.use_landmarks) {
    phase_ = RepeatPhase::localize;
    retry_ = 0;
    turning_ = true;
    t.fire = true;
    t.trigger = Trigger::landmark;
    return;
  }
  ++k_;
  set_request_for_drive();
}

MissionTick Repeat::update(std::int64_t now_ms, const Pose2& odometry, const PerceptionResult* fresh) {
  // Every stop from motion for something in the way (seen, echoed, touched, the curb inside Dist1) brakes.
  const bool moving = phase_ == RepeatPhase::drive || phase_ == RepeatPhase::avoid;
  refused_away_ = refused_curb_ = DetourRefusal::none;  // what this tick's plan (if any) refuses
  MissionTick t = step(now_ms, odometry, fresh);
  t.brake = moving && (phase_ == RepeatPhase::blocked || (phase_ == RepeatPhase::localize && look_early_));
  look_early_ = false;
  return t;
}

MissionTick Repeat::step(std::int64_t now_ms, const Pose2& odometry, const PerceptionResult* fresh) {
  MissionTick t;
  // The distance driven (not the displacement: the odometry's along-track error grows with it); a jump
  // of a metre in one tick is no drive (the first tick after start-up).
  if (const double step_m = std::hypot(odometry.x_m - odo_.x_m, odometry.y_m - odo_.y_m); step_m < 1.0) driven_since_fix_m_ += step_m;
  odo_ = odometry;
  now_ms_ = now_ms;
  if (!route_) return t;
  const Pose2 est = pe_.estimate(odometry);
  const Node& start = route_->nodes[0];
  if (avoiding_ && to_vehicle(est, avoided_c_).x < -(cfg_.obstacle_radius_m + 0.5)) avoiding_ = false;  // passed it
  if (fresh && req_.obstacle) forget_standing_not_seen(est, *fresh);
  forget_touches_seen_past(est);
  if (bumped_ && (phase_ == RepeatPhase::drive || phase_ == RepeatPhase::avoid || phase_ == RepeatPhase::localize)) {
    backoff_from_ = odometry;
    backing_off_ = true;  // off the thing it touched first, then around it (or wait)
    remember_touch(est);
    ++stats_.bumps;
    stop_blocked(now_ms, est, t);
    return t;
  }
  // Something right in front, where the camera cannot look: stop, tell the user, wait and look again.
  NearEcho echo;
  if ((phase_ == RepeatPhase::drive || phase_ == RepeatPhase::avoid) && near_gap_m(&echo) < cfg_.near_stop_m) {
    const Vec2 echo_v = echo.at_v;
    ++stats_.near_stops;
    // Still there after the wait, where it was: it stands where the camera cannot look (stress variant
    // 1018 stood 272 times in front of a box so). Remembered like a touch, just beyond the echo (the
    // echo is its near face), and the dog backs off and steps around it as around a touch.
    const Vec2 g = to_parent(est, echo_v);
    const bool persists = near_stop_ms_ >= 0 && now_ms - near_stop_ms_ <= cfg_.blocked_wait_ms + cfg_.near_persist_ms &&
                          norm(sub(g, near_stop_at_)) < cfg_.near_same_m;
    near_stop_at_ = g;
    near_stop_ms_ = now_ms;
    if (persists) {
      // Each transducer that ranges it near the nearest echo gives a point of its face: its extent
      // across the path, which one touch at the nearest point would not cover (1018's box is 0.65 m wide).
      // On a detour the echoes are of what it passes, whose seen extent says where in each cone the
      // reflector is: the arc's point nearest that extent, a point of its face (default variants 1006 and
      // 1014 stopped so beside turned boxes, a corner 2 cm inside, or just beside, the band: a touch
      // circle around the axis point asked for 0.2 m more room than the sidewalk had).
      touch_group_.clear();
      const bool on_detour = phase_ == RepeatPhase::avoid && avoiding_;
      touch_group_measured_ = on_detour;
      for (const NearEcho& e : near_) {
        if (touch_group_.full()) break;
        if (!e.echoed) continue;
        const Vec2 p = e.at_v;
        const double d = norm(p);
        if (norm(sub(p, echo_v)) > cfg_.near_same_m + cfg_.touch_radius_m || d <= 0 || near_known(est, p)) continue;
        if (on_detour) {
          Vec2 best = p;
          double best_gap = 1e9;
          for (int k = -kArcSamples; k <= kArcSamples; ++k) {
            const Vec2 q = e.arc(static_cast<double>(k) / kArcSamples);
            const double gap = extent_gap(est, q);
            if (gap < best_gap) { best_gap = gap; best = q; }
          }
          const Vec2 ray = sub(best, e.from_v);
          const double rn = std::max(1e-6, norm(ray)), r = cfg_.face_touch_radius_m;
          remember_touch_at(to_parent(est, {best.x + ray.x / rn * r, best.y + ray.y / rn * r}), r, true);
        } else {
          remember_touch_at(to_parent(est, {p.x + p.x / d * cfg_.touch_radius_m, p.y + p.y / d * cfg_.touch_radius_m}), 0, true);
        }
      }
      backoff_from_ = odometry;
      backing_off_ = true;
      ++stats_.near_touches;
    }
    stop_blocked(now_ms, est, t);
    return t;
  }
  switch (phase_) {
    case RepeatPhase::confirm_start: {
      // "Ready" only once the start pose is confirmed: the curb where the trainer's start saw it.
      if (start.curb_distance_m <= 0) {
        phase_ = RepeatPhase::ready;
        log_.add({EventKind::start_confirmed, now_ms, est, est, {}, 0});
        break;
      }
      if (fresh) {
        ++frames_;
        if (fresh->curb_found && fresh->exposure_settled) {
          const int before = stats_.curb_fixes;
          curb_update(now_ms, odometry, *fresh, start, 1.0);
          if (stats_.curb_fixes > before) ++found_;
        }
        if (found_ >= 2) {
          phase_ = RepeatPhase::ready;
          const Pose2 e2 = pe_.estimate(odometry);
          log_.add({EventKind::start_confirmed, now_ms, e2, e2, {}, 0});
        } else if (frames_ >= cfg_.start_frames) {
          t.cue = Cue::landmark_missed;  // not where the route starts: tell the user, keep looking, do not move
          frames_ = 0;
        }
      }
      break;
    }
    case RepeatPhase::ready:
    case RepeatPhase::arrived: break;
    case RepeatPhase::drive: {
      const Waypoint& w = wps_[k_];
      if (fresh && w.curb_node >= 0 && fresh->curb_found && fresh->exposure_settled) {
        // Re-acquiring a curb the estimate has lost only while heading along the segment (turned away,
        // the window sees other edges: a wall's foot, the verge), and not where the window reaches past
        // a bend at the segment's end: there it sees the next leg's curb, turned by the bend, in a row of
        // agreeing sightings just like a lost curb (default variant 1003 took a 28 deg "fix" so).
        const Vec2 sd = sub(w.pos, segment_start());
        const double seg_dir = std::atan2(sd.y, sd.x);
        const bool along = std::abs(wrap_angle(est.heading_rad - seg_dir)) < 0.26;
        // Nor on a way around a fixed obstacle (inserted nodes at either end): the flat thing it goes
        // around lies in or near the window, and agreeing sightings of its edge are not the curb (stress
        // variant 1007 took one for a 0.54 m "fix" beside the sewer cover and drove onto the cover).
        const bool taught_segment = w.node >= 0 && (k_ == 0 || wps_[k_ - 1].node >= 0);
        // Nor with a hydrant, pole or fixed obstacle of the map in the curb window: its edge in front of
        // the curb gives agreeing sightings of a line that is not the curb (stress variant 1007 took one
        // beside its hydrant for a 0.48 m "fix", walked half a metre off its path and onto the sewer cover).
        curb_update(now_ms, odometry, *fresh, route_->nodes[static_cast<std::size_t>(w.curb_node)], cfg_.curb_gain,
                    along && taught_segment && !bend_in_view(est) && !map_object_in_curb_window(est));
      }
      const Pose2 e = pe_.estimate(odometry);
      // In the way: what the camera sees, or a place touched earlier that it did not see (the nearer).
      InWay ow{}, tw{};
      bool in_way = false, moving = false;
      const bool sighted_in_way = fresh && obstacle_in_way(e, *fresh, cfg_.obstacle_react_m);
      // Stopping for it just before a landmark's look-from point: look from here first. A detour around it
      // rejoins the path beyond the point, the node counts as reached there (Fig 4.1 b), and from there
      // the landmark is beside or behind the dog (stress variant 1018 stepped around a person 0.57 m
      // before its hydrant's look-from point, reached the node 1.3 m past it and missed the hydrant).
      if (sighted_in_way && w.type == NodeType::localization && w.landmark_node >= 0 && cfg_.use_landmarks &&
          norm(sub(w.pos, pos_of(e))) < cfg_.look_early_m) {
        look_early_ = true;
        next_waypoint(now_ms, t);
        break;
      }
      if (sighted_in_way) {
        // First sighting: stand and look once more. Then it is the same thing if it is near where it
        // was, and moving if it got there faster than a box's sightings wander.
        const Vec2 g = to_parent(e, fresh->obstacle_v);
        const std::int64_t dt_ms = now_ms - first_sight_ms_;
        const bool paired = first_sight_ms_ >= 0 && dt_ms > 0 && dt_ms <= cfg_.sighting_pair_ms && norm(sub(g, first_sight_)) < cfg_.same_thing_m;
        if (!paired) {
          first_sight_ = g;
          first_sight_ms_ = now_ms;
          awaiting_second_ = true;
          break;  // standing (the command stays zero) until the next frame
        }
        moving = norm(sub(g, first_sight_)) * 1000.0 / static_cast<double>(dt_ms) > cfg_.moving_m_s;
        first_sight_ = g;
        first_sight_ms_ = now_ms;
        awaiting_second_ = false;
        // Standing, but it appeared close ahead where nothing was known: a person who walked up and
        // stopped for the dog (while it stood at a landmark, or behind a bend) more often than a box.
        // Wait once and look again; people step aside then, and a detour planned at once runs into the
        // side they step to (stress variant 1005). Not remembered as standing until it is still there.
        if (!moving && appeared_close(e, g, now_ms)) {
          close_wait_at_ = g;
          close_wait_ms_ = now_ms;
          log_.add({EventKind::obstacle, now_ms, e, e, g, -1});
          phase_ = RepeatPhase::blocked;
          phase_ms_ = now_ms;
          stopped_on_detour_ = false;
          ++stats_.blocked;
          ++stats_.close_waits;
          t.fire = true;
          t.trigger = Trigger::obstacle;
          t.cue = Cue::blocked_waiting;
          log_.add({EventKind::blocked, now_ms, e, e, g, -1, static_cast<std::uint8_t>(refused_away_), static_cast<std::uint8_t>(refused_curb_)});
          break;
        }
        ow = remember_seen(e, *fresh, now_ms, moving);
        in_way = true;
      } else if (awaiting_second_) {
        if (!fresh) break;  // still standing for the second look
        awaiting_second_ = false;  // looked again, nothing in the way: on
      }
      bool touch_first = false;
      if (touched_in_way(e, cfg_.obstacle_react_m, tw) && (!in_way || to_vehicle(e, tw.near).x < to_vehicle(e, ow.near).x)) {
        ow = tw;
        in_way = touch_first = true;
      }
      if (in_way) {
        const Vec2 og = ow.near;
        log_.add({EventKind::obstacle, now_ms, e, e, og, -1});
        t.fire = true;
        t.trigger = Trigger::obstacle;
        phase_ms_ = now_ms;
        InWay around[2] = {ow, last_seen_};
        const std::size_t n = touch_first ? with_seen_near(ow, e, now_ms) : 1;
        if (!touch_first && moving) {
          // A person or a vehicle: wait for it to pass, then look again.
          phase_ = RepeatPhase::blocked;
          stopped_on_detour_ = false;
          ++stats_.blocked;
          ++stats_.moving_waits;
          t.cue = Cue::blocked_waiting;
          log_.add({EventKind::blocked, now_ms, e, e, og, -1, static_cast<std::uint8_t>(refused_away_), static_cast<std::uint8_t>(refused_curb_)});
        } else if (plan_detour(e, around, n)) {
          enter_avoid(now_ms, e, t);
        } else {
          phase_ = RepeatPhase::blocked;
          stopped_on_detour_ = false;
          ++stats_.blocked;
          t.cue = Cue::blocked_waiting;
          log_.add({EventKind::blocked, now_ms, e, e, og, -1, static_cast<std::uint8_t>(refused_away_), static_cast<std::uint8_t>(refused_curb_)});
          if (too_steep_) {  // a way toward the curb from a step back
            backoff_from_ = odometry;
            stepping_back_ = true;
          }
        }
        break;
      }
      // Blocked a moment ago: no move before a new frame has looked at the way ahead.
      if (look_first_ && !fresh) break;
      look_first_ = false;
      ArrivalParams ap = cfg_.arrival;
      if (k_ + 1 == wps_.size()) ap.thr1_m = ap.thr2_m = 0.02;  // the end of the route: all the way
      if (arrived(pos_of(e), segment_start(), w.pos, ap)) {
        next_waypoint(now_ms, t);
        break;
      }
      // Slow down into a node where the dog stops or turns.
      double slow = 0;
      if (k_ + 1 == wps_.size() || w.type == NodeType::curb_calibration || w.type == NodeType::localization) slow = 1.0;
      else {
        const Vec2 d1 = sub(w.pos, segment_start()), d2 = sub(wps_[k_ + 1].pos, w.pos);
        if (std::abs(wrap_angle(std::atan2(d2.y, d2.x) - std::atan2(d1.y, d1.x))) > 20 * kDeg) slow = 1.0;
      }
      t.cmd = follow_segment(e, segment_start(), w.pos, slow);
      if (k_ + 1 == wps_.size()) {
        // Creep into the end so that the base stops on it (it decelerates at its own rate).
        const double left = std::hypot(w.pos.x - e.x_m, w.pos.y - e.y_m);
        t.cmd.v_m_s = std::min(t.cmd.v_m_s, std::max(0.05, 0.8 * left));
      }
      break;
    }
    case RepeatPhase::avoid: {
      const Waypoint& w = wps_[k_];
      if (fresh && w.curb_node >= 0 && fresh->curb_found && fresh->exposure_settled)
        curb_update(now_ms, odometry, *fresh, route_->nodes[static_cast<std::size_t>(w.curb_node)], cfg_.curb_gain);
      const Pose2 e = pe_.estimate(odometry);
      // The curb seen inside Dist1 on a detour toward it: the plan was made on an estimate that was off
      // across the sidewalk. Stop there rather than step nearer to the road. (On a detour away from the
      // curb such a sighting is something else: stopping for it made stress variant 1005 re-plan from a
      // drifting memory until it drove into the box.)
      const bool too_near_curb = fresh && fresh->curb_found && w.curb_node >= 0 && detour_toward_curb_ && fresh->curb_distance_m < route_->dist1_m;
      if (too_near_curb) {
        // The estimate (or the map) is off across the sidewalk by more than the band's margin, and a fix
        // the gate refuses cannot say which: no way around toward the curb from here until the next
        // waypoint; away from it, or wait.
        curb_barred_ = true;
        stopped_on_detour_ = true;
        phase_ = RepeatPhase::blocked;
        phase_ms_ = now_ms;
        ++stats_.blocked;
        t.cue = Cue::blocked_waiting;
        log_.add({EventKind::blocked, now_ms, e, e, pos_of(e), -1, static_cast<std::uint8_t>(refused_away_), static_cast<std::uint8_t>(refused_curb_)});
        break;
      }
      if (fresh && obstacle_in_way(e, *fresh, cfg_.obstacle_blocked_m)) {
        (void)remember_seen(e, *fresh, now_ms, false);
        stopped_on_detour_ = true;
        phase_ = RepeatPhase::blocked;
        phase_ms_ = now_ms;
        ++stats_.blocked;
        t.cue = Cue::blocked_waiting;
        log_.add({EventKind::blocked, now_ms, e, e, to_parent(e, fresh->obstacle_v), -1, static_cast<std::uint8_t>(refused_away_), static_cast<std::uint8_t>(refused_curb_)});
        break;
      }
      const Vec2 from = detour_i_ == 0 ? detour_from_ : detour_[detour_i_ - 1];
      if (arrived(pos_of(e), from, detour_[detour_i_], cfg_.arrival)) {
        if (++detour_i_ >= detour_.size()) {
          ++stats_.obstacles_avoided;
          phase_ = RepeatPhase::drive;
          t.fire = true;
          t.trigger = Trigger::avoided;
          set_request_for_drive();
        }
        break;
      }
      // Slowly into a detour's nodes (it turns at each): the base ramps down at 0.3 m/s^2 and a turn
      // in place from cruise speed overshoots the leg by a body's width.
      t.cmd = follow_segment(e, from, detour_[detour_i_], 0.6);
      // Toward the curb slowly: the base decelerates at 0.3 m/s^2, so a stop for the curb seen inside
      // Dist1 from 0.5 m/s rolls 0.42 m on (stress variant 1009 rolled 0.4 m past its stop so, to 4.3 cm
      // inside Dist1); from 0.25 m/s it rolls 0.1 m.
      if (detour_toward_curb_) t.cmd.v_m_s = std::min(t.cmd.v_m_s, cfg_.toward_curb_m_s);
      break;
    }
    case RepeatPhase::blocked: {
      if (stepping_back_) {
        if (std::hypot(odometry.x_m - backoff_from_.x_m, odometry.y_m - backoff_from_.y_m) < cfg_.step_back_m && now_ms - phase_ms_ < 9000) {
          // Straight back along the path: turned toward a detour, backing would carry the dog across the
          // sidewalk, step after step (stress variant 1018 backed onto the road in a driveway gap so).
          const Pose2 e = pe_.estimate(odometry);
          const Vec2 sd = sub(wps_[k_].pos, segment_start());
          const double err = norm(sd) > 1e-6 ? wrap_angle(std::atan2(sd.y, sd.x) - e.heading_rad) : 0.0;
          if (std::abs(err) > cfg_.back_align_rad) {
            t.cmd.w_rad_s = std::clamp(cfg_.steer.k_heading * err, -cfg_.steer.max_w_rad_s, cfg_.steer.max_w_rad_s);
            backoff_from_ = odometry;  // the step counts from where the turn ends
            break;
          }
          if (backing_keeps_band(e)) {
            t.cmd.v_m_s = -0.1;
            break;
          }
        }
        stepping_back_ = false;
        stepped_back_ = true;  // the next look from here decides (what was seen stays for joining a touch)
        phase_ms_ = now_ms - cfg_.blocked_wait_ms;
      }
      if (backing_off_) {
        if (std::hypot(odometry.x_m - backoff_from_.x_m, odometry.y_m - backoff_from_.y_m) < 0.25 && now_ms - phase_ms_ < 5000 &&
            backing_keeps_band(pe_.estimate(odometry))) {
          t.cmd.v_m_s = -0.1;
          break;
        }
        backing_off_ = false;
        phase_ms_ = now_ms;
        // What it touched is just ahead of where the body was: step around that as around anything seen.
        const Pose2 e = pe_.estimate(odometry);
        // What it touched is where it was remembered; what the camera saw in the way a moment ago close
        // to it is the same thing (the touch found the part the camera missed): around both.
        // A persistent echo left several touches (one per transducer that ranged it): around all.
        InWay around[kMaxTouchGroup + 1];
        std::size_t n = 0;
        for (const std::size_t i : touch_group_) {
          around[n] = touch_in_way(e, touched_[i].c, touched_[i].r);
          around[n++].measured = touch_group_measured_;
        }
        if (n > 0 && with_seen_near(around[0], e, now_ms) == 2) around[n++] = last_seen_;
        if (k_ < wps_.size() && n > 0 && plan_detour(e, around, n)) {
          enter_avoid(now_ms, e, t);
          break;
        }
        // Only a way toward the curb, too steep from this close: step back and plan from there, as for a
        // sighting (stress variant 1004 stood 700 s in front of its box so, a near stop every 3 s).
        if (too_steep_) {
          backoff_from_ = odometry;
          stepping_back_ = true;
          break;
        }
      }
      // Stopped; after the wait, look again from here (the detector decides whether the way is clear),
      // unless what stopped it stands where the camera cannot look again, or the dog stopped on a detour
      // around something that is still beside it: then around all of it from memory, or wait on.
      const bool standing_near = k_ < wps_.size() && seen_standing_near(pe_.estimate(odometry));
      const bool on_detour = k_ < wps_.size() && stopped_on_detour_ && avoiding_ && avoided_n_ > 0;
      if (now_ms - phase_ms_ >= cfg_.blocked_wait_ms && (standing_near || on_detour)) {
        const Pose2 e = pe_.estimate(odometry);
        InWay around[kMaxAround];
        std::size_t n = 0;
        if (on_detour)
          for (std::size_t i = 0; i < avoided_n_ && n + 2 < kMaxAround; ++i) around[n++] = avoided_obs_[i];
        if (standing_near) around[n++] = last_seen_;
        // With the last touch if it was beside what was seen (the part the camera missed).
        if (last_touch_ != kNoTouch && standing_near) {
          const MapObstacle& touch = touched_[last_touch_];
          if (beside_seen({touch.c})) around[n++] = touch_in_way(e, touch.c, touch.r);
        }
        phase_ms_ = now_ms;
        stopped_on_detour_ = false;  // once: from here on the camera and what it remembers decide
        if (plan_detour(e, around, n)) {
          enter_avoid(now_ms, e, t);
        } else {
          // No way around from here: step back until the camera can look at it again, then look.
          ++stats_.blocked;
          t.cue = Cue::blocked_waiting;
          log_.add({EventKind::blocked, now_ms, e, e, last_seen_.near, -1, static_cast<std::uint8_t>(refused_away_), static_cast<std::uint8_t>(refused_curb_)});
          backoff_from_ = odometry;
          stepping_back_ = true;
        }
        break;
      }
      if (now_ms - phase_ms_ >= cfg_.blocked_wait_ms) {
        phase_ = RepeatPhase::drive;
        look_first_ = true;
        detour_.clear();
        t.fire = true;
        t.trigger = Trigger::avoided;
        set_request_for_drive();
      }
      break;
    }
    case RepeatPhase::curb_calibration: {
      const Waypoint& w = wps_[k_];
      if (fresh) {
        ++frames_;
        if (fresh->curb_found && fresh->exposure_settled) {
          const int before = stats_.curb_fixes;
          curb_update(now_ms, odometry, *fresh, route_->nodes[static_cast<std::size_t>(w.curb_node)], found_ == 0 ? 1.0 : 0.5);
          found_ += stats_.curb_fixes > before;
        }
      }
      if (found_ >= 2 || frames_ >= 10) {
        stats_.curb_calibrations += found_ > 0;
        ++k_;
        phase_ = RepeatPhase::drive;
        set_request_for_drive();
      }
      break;
    }
    case RepeatPhase::localize: {
      const Waypoint& w = wps_[k_];
      const Node& lm = route_->nodes[static_cast<std::size_t>(w.landmark_node)];
      static constexpr double kLook[] = {0.0, 10 * kDeg, -10 * kDeg, 20 * kDeg, -20 * kDeg};
      bool done = false, retry = false;
      if (turning_) {
        // Aimed so that the landmark lies where the trainer saw it from the look-from point (its bearing
        // off the taught heading), from wherever the dog stands: the taught heading itself at that point,
        // but a look from elsewhere (the end of a detour around something at the look-from point) with
        // the taught heading put stress variant 1006's hydrant 74 deg off it, beside the dog, and every
        // turned look missed it.
        const Vec2 lm_pos = pos_of(lm.pose);
        const double taught_off = wrap_angle(bearing(w.pos, lm_pos) - w.heading_rad);
        const double aim = cfg_.aim_looks && norm(sub(lm_pos, pos_of(est))) > 0.3 ? wrap_angle(bearing(pos_of(est), lm_pos) - taught_off) : w.heading_rad;
        const double look = wrap_angle(aim + kLook[std::min<std::size_t>(static_cast<std::size_t>(retry_), 4)]);
        const double err = wrap_angle(look - est.heading_rad);
        if (std::abs(err) < 1.5 * kDeg) {
          turning_ = false;
          frames_ = found_ = 0;
          look_odo_.clear();
        } else {
          t.cmd.w_rad_s = std::clamp(1.2 * err, -0.4, 0.4);
          if (std::abs(t.cmd.w_rad_s) < 0.05) t.cmd.w_rad_s = err > 0 ? 0.05 : -0.05;
        }
        req_ = {};
        break;
      }
      req_ = {};
      req_.landmark = lm.type == NodeType::hydrant ? LandmarkKind::hydrant : LandmarkKind::light_pole;
      req_.landmark_expected_v = to_vehicle(est, pos_of(lm.pose));
      req_.landmark_radius_m = lm.radius_m;
      req_.landmark_params = &lm.params;
      req_.expose_landmark = true;
      req_.target_intensity = lm.params.env_intensity > 0 ? lm.params.env_intensity : 100;
      req_.thr_y = lm.params.thr_y;
      if (fresh) {
        ++frames_;
        if (fresh->landmark_found && fresh->exposure_settled) {
          if (!look_odo_.full()) (void)look_odo_.push_back(to_parent(odometry, fresh->landmark_v));
          ++found_;
        }
        // Several sightings that agree, not the mean of the first two: one stray sighting of two moved
        // default variant 1020's last fix 13 cm along the route (arrived 11.9 cm off; 2.9 cm without fixes).
        Vec2 l_odo;
        if (agreeing_sightings(l_odo)) {
          const Vec2 l = to_vehicle(odometry, l_odo);
          const Vec2 p = position_from_landmark(pos_of(lm.pose), l, est.heading_rad);  // eq 4.2
          const double gate_m = std::min(cfg_.landmark_gate_m, cfg_.landmark_gate_base_m + cfg_.landmark_gate_per_m * driven_since_fix_m_);
          if (norm(sub(p, pos_of(est))) <= gate_m) {
            driven_since_fix_m_ = 0;
            Pose2 fixed = est;
            fixed.x_m = p.x;
            fixed.y_m = p.y;
            pe_.set(odometry, fixed);
            ++stats_.landmark_fixes;
            log_.add({EventKind::position_fix, now_ms, est, fixed, pos_of(lm.pose), w.landmark_node});
            done = true;
          } else {
            ++stats_.landmark_rejected;
            retry = true;
          }
        } else if (frames_ >= cfg_.landmark_frames) {
          retry = true;
        }
      }
      if (retry) {
        if (++retry_ > cfg_.landmark_retries) {
          ++stats_.landmarks_missed;
          t.cue = Cue::landmark_missed;
          log_.add({EventKind::landmark_missed, now_ms, est, est, pos_of(lm.pose), w.landmark_node});
          done = true;
        } else {
          turning_ = true;
        }
      }
      if (done) {
        t.fire = true;
        t.trigger = Trigger::localized;
        ++k_;
        phase_ = RepeatPhase::drive;
        set_request_for_drive();
      }
      break;
    }
  }
  // No faster than the base can stop from before an echo ahead comes within the stop distance.
  if ((phase_ == RepeatPhase::drive || phase_ == RepeatPhase::avoid) && t.cmd.v_m_s > 0) {
    const double room = std::max(0.0, near_gap_m() - cfg_.near_stop_m);
    t.cmd.v_m_s = std::min(t.cmd.v_m_s, std::sqrt(2 * cfg_.base_decel_m_s2 * room));
  }
  return t;
}

void Repeat::stop_blocked(std::int64_t now_ms, const Pose2& est, MissionTick& t) {
  // From driving, the state machine goes to avoid; from a detour it stays there.
  const bool was_driving = phase_ == RepeatPhase::drive;
  stopped_on_detour_ = phase_ == RepeatPhase::avoid;
  phase_ = RepeatPhase::blocked;
  phase_ms_ = now_ms;
  ++stats_.blocked;
  t.cue = Cue::blocked_waiting;
  if (was_driving) {
    t.fire = true;
    t.trigger = Trigger::obstacle;
  }
  log_.add({EventKind::blocked, now_ms, est, est, pos_of(est), -1, static_cast<std::uint8_t>(refused_away_), static_cast<std::uint8_t>(refused_curb_)});
}

bool Repeat::backing_keeps_band(const Pose2& est) const {
  // The body's centre a little further back stays outside Dist1 (where a curb was taught near), and the
  // body on the sidewalk: already beyond its far edge, backing may not carry it further out. (Step
  // after step back at a slight angle, stress variant 1001 crept 0.35 m across, off the far edge.)
  const Vec2 behind = to_parent(est, {-0.1, 0.0});
  const Node* cn = curb_node_near(behind);
  if (!cn) return true;
  const double room_behind = curb_room_m(*cn, behind);
  const double far_m = sidewalk_width_m_ - cfg_.half_width_m;
  return room_behind >= route_->dist1_m && (room_behind <= far_m || room_behind <= curb_room_m(*cn, pos_of(est)));
}

double Repeat::sighted_room_m(const Pose2& est, const Vec2& p) const { return sighted_room_m(est, p, cfg_.curb_seen_within_m); }

double Repeat::sighted_room_m(const Pose2& est, const Vec2& p, double within_m) const {
  if (!sighted_curb_valid_ || std::hypot(odo_.x_m - sighted_at_odo_.x_m, odo_.y_m - sighted_at_odo_.y_m) > within_m) return 1e9;
  // p relative to the dog now, then into the odometry frame where the sighting's line lies.
  const Vec2 q = to_parent(odo_, to_vehicle(est, p));
  double th = 0, d = 0;
  measure_line(sighted_curb_odo_, Pose2{q.x, q.y, 0}, route_->curb_side, th, d);
  return d;
}

double Repeat::far_room_m(const Pose2& est, const Node& cn, const Vec2& p) const {
  // The room from the curb as sighted (the sidewalk's far edge is a width from it), where the sighting
  // may be carried to p; else from the taught curb line, through the pose estimate.
  const double fresh = sighted_room_m(est, p);
  if (fresh < 1e8) return fresh;
  const double older = sighted_room_m(est, p, cfg_.curb_far_seen_within_m);
  double dir_at = 0, dir_p = 0;
  if (older < 1e8 && path_dir_near(pos_of(pe_.estimate(sighted_at_odo_)), dir_at) && path_dir_near(p, dir_p) &&
      std::abs(wrap_angle(dir_p - dir_at)) <= cfg_.curb_far_straight_rad)
    return older;
  return curb_room_m(cn, p);
}

bool Repeat::path_dir_near(const Vec2& q, double& dir_rad) const {
  double best = 1e9;
  for (const Waypoint& w : wps_) {
    const Vec2 d = sub(w.path_b, w.path_a);
    const double len2 = dot(d, d);
    if (len2 < 1e-12) continue;
    const double f = std::clamp(dot(sub(q, w.path_a), d) / len2, 0.0, 1.0);
    const double dist = norm(sub(q, add_scaled(w.path_a, d, f)));
    if (dist < best) {
      best = dist;
      dir_rad = std::atan2(d.y, d.x);
    }
  }
  return best < 1e8;
}

bool Repeat::agreeing_sightings(Vec2& mean_odo) const {
  if (look_odo_.size() < static_cast<std::size_t>(cfg_.landmark_agree_n)) return false;
  Vec2 m;
  if (agreeing_mean(std::span<const Vec2>(look_odo_.begin(), look_odo_.size()), cfg_.landmark_agree_m, m) < cfg_.landmark_agree_n) return false;
  mean_odo = m;
  return true;
}

bool Repeat::curb_seen_lately() const {
  return curb_fix_valid_ && std::hypot(odo_.x_m - curb_fix_odo_.x_m, odo_.y_m - curb_fix_odo_.y_m) <= cfg_.curb_seen_within_m;
}

bool Repeat::is_map_object(const Pose2& est, const Vec2& g) const {
  // Near a hydrant, pole or fixed obstacle of the map, and where its face toward the dog is: what
  // stands beside it or behind it (a person waiting by a sewer cover) is near its centre but not there.
  for (const MapObstacle& m : map_obs_) {
    const Vec2 to_dog = sub(pos_of(est), m.c);
    const double d = norm(to_dog);
    const Vec2 face = d > m.r ? add_scaled(m.c, to_dog, m.r / d) : m.c;
    if (norm(sub(g, m.c)) < m.r + cfg_.map_known_m && norm(sub(g, face)) < cfg_.map_known_m) return true;
  }
  return false;
}

bool Repeat::near_known(const Pose2& est, const Vec2& echo_v) const { return is_map_object(est, to_parent(est, echo_v)); }

double Repeat::extent_gap(const Pose2& est, const Vec2& p_v) const {
  const Extent& x = avoided_ext_;
  const Vec2 l = x.local(to_parent(est, p_v));
  const double al = l.x, la = l.y;
  return std::hypot(std::max({0.0, x.along_lo - al, al - x.along_hi}), std::max({0.0, x.lat_lo - la, la - x.lat_hi}));
}

bool Repeat::echo_of_passed(const Pose2& est, const NearEcho& e) const {
  // On a detour, beside the body, where the thing it goes around was seen (within the detector's usual
  // error of its edges): the oblique sonars range its face while the body passes it, and the axis their
  // echo is put on crosses the band in front. Inside the body's own width it is in the way all the same.
  // The axis point decides, not the cone: a 30 deg cone whose arc reaches beside the body also holds
  // points inside the band's edge, and a turned box's corner stood there (default variant 1006 drove
  // into it, 2 cm inside, when any point of the arc beside the body let the echo pass).
  // Within the extent widened by the tolerance on each side (a box: the speed cap of echoes near its
  // corners follows from this test too).
  const Vec2& p = e.at_v;
  if (phase_ != RepeatPhase::avoid || !avoiding_ || std::abs(p.y) < cfg_.half_width_m) return false;
  const Extent& x = avoided_ext_;
  const Vec2 l = x.local(to_parent(est, p));
  const double al = l.x, la = l.y, tol = cfg_.passed_echo_tol_m;
  return al > x.along_lo - tol && al < x.along_hi + tol && la > x.lat_lo - tol && la < x.lat_hi + tol;
}

double Repeat::near_gap_m(NearEcho* nearest) const {
  // On the last leg, what stands beyond the route's end (a door, a wall) is where the dog stops anyway.
  double beyond_m = 1e9;
  if (route_ && k_ + 1 == wps_.size() && phase_ == RepeatPhase::drive) beyond_m = norm(sub(wps_[k_].pos, pos_of(pe_.estimate(odo_)))) + cfg_.half_length_m + 0.05;
  // The map's own hydrants, poles and fixed obstacles are the plan's to pass (it keeps clear of them;
  // turning onto a detour past one brings it in front for a moment): the sonar is for what the map and
  // the camera do not know. Stress variant 1012 stood 286 times in front of its hydrant so.
  const Pose2 est = route_ ? pe_.estimate(odo_) : Pose2{};
  double gap = 1e9;
  for (const NearEcho& e : near_) {
    if (!e.echoed) continue;
    const Vec2& p = e.at_v;
    if (p.x > 0 && p.x < beyond_m && std::abs(p.y) < cfg_.half_width_m + cfg_.near_side_m && !near_known(est, p) && !echo_of_passed(est, e) &&
        p.x - cfg_.half_length_m < gap) {
      gap = p.x - cfg_.half_length_m;
      if (nearest) *nearest = e;
    }
  }
  return gap;
}

}  // namespace gd::mission
