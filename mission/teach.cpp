// The trainer's verbs and their execution (Alg 3.4); see teach.hpp.
#include "teach.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace gd::mission {
namespace {
constexpr double kDeg = 3.14159265358979323846 / 180;
constexpr double kMaxPlanNumber = 1e6;  // the largest magnitude a verb's number may have

struct VerbSpec {
  const char* name;
  TeachVerb verb;
  int min_numbers, max_numbers;
  bool text;
};
constexpr VerbSpec kVerbs[] = {
    {"route", TeachVerb::route, 0, 0, true},          {"curb", TeachVerb::curb_side, 0, 0, true},
    {"sidewalk", TeachVerb::sidewalk, 1, 1, false},    {"curb_colour", TeachVerb::curb_colour, 1, 1, false},
    {"follow_curb", TeachVerb::follow_curb, 1, 2, false}, {"drive", TeachVerb::drive, 1, 1, false},
    {"turn", TeachVerb::turn, 1, 1, false},            {"calibrate_curb", TeachVerb::calibrate_curb, 0, 0, false},
    {"learn_hydrant", TeachVerb::learn_hydrant, 2, 3, false}, {"learn_pole", TeachVerb::learn_pole, 2, 3, false},
    {"obstacle_at", TeachVerb::obstacle_at, 4, 4, false}, {"obstacle_px", TeachVerb::obstacle_px, 5, 4 * 8 + 1, false},
    {"exposure", TeachVerb::exposure, 1, 1, false},    {"snapshot", TeachVerb::snapshot, 0, 0, true},
    {"wait", TeachVerb::wait, 1, 1, false},            {"save", TeachVerb::save, 0, 0, false},
};

Vec2 pos_of(const Pose2& p) { return {p.x_m, p.y_m}; }
double median_of(FixedVector<double, 32>& v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

const char* teach_help() {
  return "route NAME                       name the route ([A-Za-z0-9_-], up to 31)\n"
         "curb left|right                  the curb's side along the route\n"
         "sidewalk WIDTH_M                 the sidewalk's width (the room for stepping around)\n"
         "curb_colour LATERAL_M            learn the curb's colour; the curb is this far from the dog's centre\n"
         "follow_curb DISTANCE_M [HOLD_M]  follow the curb and stop after this distance (a curb-following node),\n"
         "                                 this far from the curb (else as far as when its colour was learned)\n"
         "drive DISTANCE_M                 drive straight by hand (a blind node); negative: backwards\n"
         "turn DEG                         turn on the spot (positive: left)\n"
         "calibrate_curb                   a curb calibration node here\n"
         "learn_hydrant X_M Y_M            learn the hydrant near (X ahead, Y left) of the dog (Alg 3.2)\n"
         "learn_pole X_M Y_M [DIAMETER_M]  learn the light pole near (X, Y)\n"
         "obstacle_at X_M Y_M RADIUS_M CLEARANCE_M   a fixed obstacle measured from the dog\n"
         "obstacle_px CLEARANCE_M COL_A ROW_A COL_B ROW_B [...]  a fixed obstacle from points clicked in both mirrors (Alg 3.3)\n"
         "exposure MS                      set the exposure by hand (0: dynamic again)\n"
         "snapshot NAME                    save the omni-image as NAME.png (read pixel coordinates from it)\n"
         "wait SECONDS                     stand still\n"
         "save                             end the route here and save it\n";
}

namespace {
// The next blank-separated token of `rest` (empty at the end); `rest` moves past it.
std::string_view next_token(std::string_view& rest) {
  std::size_t b = 0;
  while (b < rest.size() && (rest[b] == ' ' || rest[b] == '\t' || rest[b] == '\r')) ++b;
  std::size_t e = b;
  while (e < rest.size() && rest[e] != ' ' && rest[e] != '\t' && rest[e] != '\r') ++e;
  const std::string_view tok = rest.substr(b, e - b);
  rest.remove_prefix(e);
  return tok;
}
template <typename... A>
bool fail(TeachWhy& why, const char* fmt, A... a) {
  std::snprintf(why.data(), why.size(), fmt, a...);
  return false;
}
int len(std::string_view v) { return static_cast<int>(std::min<std::size_t>(v.size(), 64)); }
}  // namespace

bool parse_teach_line(std::string_view line, TeachCommand& out, TeachWhy& why) {
  out = {};
  why[0] = '\0';
  std::string_view rest = line.substr(0, line.find('#'));
  const std::string_view verb = next_token(rest);
  if (verb.empty()) return true;  // blank or comment
  const VerbSpec* spec = nullptr;
  for (const VerbSpec& v : kVerbs)
    if (verb == v.name) spec = &v;
  if (!spec) return fail(why, "unknown verb '%.*s' (help lists them)", len(verb), verb.data());
  out.verb = spec->verb;
  if (spec->text) {
    const std::string_view t = next_token(rest);
    if (t.empty()) return fail(why, "%s: needs a name", spec->name);
    if (t.size() >= out.text.size()) return fail(why, "%s: name too long", spec->name);
    std::memcpy(out.text.data(), t.data(), t.size());
    out.text[t.size()] = '\0';
    if (spec->verb == TeachVerb::curb_side && t != "left" && t != "right") return fail(why, "curb: left or right");
  }
  std::array<double, 4 * 8 + 1> nums{};
  int n = 0;
  for (std::string_view tok = next_token(rest); !tok.empty(); tok = next_token(rest)) {
    // strtod needs a terminated string: a number longer than 31 characters is not one.
    std::array<char, 32> buf{};
    double x = 0;
    char* end = nullptr;
    if (tok.size() < buf.size()) {
      std::memcpy(buf.data(), tok.data(), tok.size());
      x = std::strtod(buf.data(), &end);
    }
    if (!end || end == buf.data() || *end != '\0' || !std::isfinite(x)) return fail(why, "%s: '%.*s' is not a number", spec->name, len(tok), tok.data());
    // No verb takes more (metres, degrees, pixels, milliseconds): beyond it a number is a slip of the
    // keyboard, not a place or a time to act on.
    if (!(std::abs(x) <= kMaxPlanNumber)) return fail(why, "%s: '%.*s' is out of range (at most %g)", spec->name, len(tok), tok.data(), kMaxPlanNumber);
    if (n >= spec->max_numbers) return fail(why, "%s: too many numbers", spec->name);
    nums[static_cast<std::size_t>(n++)] = x;
  }
  if (n < spec->min_numbers) return fail(why, "%s: needs %d numbers", spec->name, spec->min_numbers);
  out.count = n;
  if (spec->verb == TeachVerb::obstacle_px) {
    if ((n - 1) % 4 != 0) return fail(why, "obstacle_px: CLEARANCE then groups of COL_A ROW_A COL_B ROW_B");
    out.v[0] = nums[0];
    for (int i = 1; i + 3 < n + 1 && i < n; i += 4)
      (void)out.pairs.push_back({nums[static_cast<std::size_t>(i)], nums[static_cast<std::size_t>(i + 1)], nums[static_cast<std::size_t>(i + 2)],
                                 nums[static_cast<std::size_t>(i + 3)]});
  } else {
    for (int i = 0; i < n; ++i) out.v[static_cast<std::size_t>(i)] = nums[static_cast<std::size_t>(i)];
  }
  const bool positive = spec->verb == TeachVerb::sidewalk || spec->verb == TeachVerb::curb_colour || spec->verb == TeachVerb::follow_curb;
  if (positive && !(out.v[0] > 0)) return fail(why, "%s: must be positive", spec->name);
  if (spec->verb == TeachVerb::follow_curb && n > 1 && !(out.v[1] > 0.1 && out.v[1] < 5)) return fail(why, "follow_curb: the held distance is 0.1-5 m");
  if (spec->verb == TeachVerb::exposure && out.v[0] < 0) return fail(why, "exposure: 0 (dynamic) or a time in ms");
  return true;
}

bool parse_teach_plan(const std::string& text, TeachPlan& out, std::string& why) {
  out.clear();
  std::istringstream in(text);
  std::string line;
  int ln = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++ln;
    const std::string body = line.substr(0, line.find('#'));
    if (body.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (!header) {
      std::istringstream h(body);
      std::string magic;
      int version = 0;
      if (!(h >> magic >> version) || magic != "guidedog_teach") {
        why = "line " + std::to_string(ln) + ": not a teach plan (the first line must be 'guidedog_teach 1')";
        return false;
      }
      if (version != 1) {
        why = "line " + std::to_string(ln) + ": teach plan version " + std::to_string(version) + " is not 1";
        return false;
      }
      header = true;
      continue;
    }
    TeachCommand c;
    TeachWhy w{};
    if (!parse_teach_line(body, c, w)) {
      why = "line " + std::to_string(ln) + ": " + w.data();
      return false;
    }
    if (c.verb == TeachVerb::none) continue;
    c.line = ln;
    if (!out.push_back(c)) {
      why = "line " + std::to_string(ln) + ": more than " + std::to_string(kMaxTeachCommands) + " verbs";
      return false;
    }
  }
  if (!header) { why = "empty teach plan"; return false; }
  if (out.empty() || out.back().verb != TeachVerb::save) { why = "the plan does not end with 'save'"; return false; }
  return true;
}

void Teacher::say(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(msg_.data(), msg_.size(), fmt, ap);
  va_end(ap);
  ++msg_seq_;
}

void Teacher::begin(Route& route, std::int64_t now_ms) {
  route_ = &route;
  route.nodes.clear();
  Node start;
  start.type = NodeType::terminal;
  (void)route.nodes.push_back(start);
  queue_.clear();
  cur_ = 0;
  sub_ = frames_ = found_ = curb_retry_ = 0;
  sub_ms_ = now_ms;
  stats_ = {};
  log_ = {};
  saved_ = curb_learned_ = line_valid_ = false;
  curb_d_.clear();
  width_m_ = 0;
  req_ = {};
}

// A node at the odometry pose holding the followed curb line as seen from there.
Node Teacher::curb_node(NodeType type, const Pose2& odo) const {
  Node n;
  n.type = type;
  n.pose = odo;
  double th = 0, d = 0;
  measure_line(line_, odo, route_->curb_side, th, d);
  n.curb_heading_rad = static_cast<float>(th);
  n.curb_distance_m = static_cast<float>(d);
  n.params = curb_params_;
  return n;
}

bool Teacher::add_node(const Node& n, std::int64_t now_ms) {
  if (!route_->nodes.push_back(n)) return false;
  ++stats_.nodes;
  log_.add({EventKind::node_learned, now_ms, last_odo_, last_odo_, pos_of(n.pose), static_cast<int>(route_->nodes.size() - 1)});
  return true;
}

void Teacher::fail(std::int64_t now_ms, const char* what) {
  ++stats_.errors;
  // A verb from the console has no plan line.
  if (queue_[cur_].line > 0) say("line %d: %s", queue_[cur_].line, what);
  else say("%s", what);
  log_.add({EventKind::teach_error, now_ms, last_odo_, last_odo_, {}, queue_[cur_].line});
  finish_command();
}

void Teacher::finish_command() {
  ++cur_;
  sub_ = frames_ = found_ = curb_retry_ = 0;
  req_ = {};
  req_.manual_exposure_ms = manual_exposure_ms_;
}

void Teacher::curb_request() {
  req_ = {};
  req_.curb = true;
  req_.curb_params = &curb_params_;
  req_.target_intensity = curb_params_.env_intensity > 0 ? curb_params_.env_intensity : 100;
  req_.manual_exposure_ms = manual_exposure_ms_;
}

bool Teacher::turn_to(double heading, const Pose2& odo, Command& c) const {
  const double err = wrap_angle(heading - odo.heading_rad);
  if (std::abs(err) < 1.0 * kDeg) return true;
  c.w_rad_s = std::clamp(1.2 * err, -0.4, 0.4);
  if (std::abs(c.w_rad_s) < 0.05) c.w_rad_s = err > 0 ? 0.05 : -0.05;
  return false;
}

// follow: curb following with the trainer's stop (semi-automatic); else straight by hand (blind).
MissionTick Teacher::step_follow(std::int64_t now_ms, const Pose2& odo, const PerceptionResult* fresh, bool follow) {
  MissionTick t;
  const TeachCommand& c = queue_[cur_];
  const int side = route_->curb_side;
  if (sub_ == 0) {  // standing: the curb line to follow (a blind drive goes now)
    start_odo_ = odo;
    travelled_ = 0;
    last_seen_m_ = 0;
    next_node_m_ = cfg_.curb_node_spacing_m;
    last_odo_ = odo;
    hold_heading_ = odo.heading_rad;
    if (!follow) { sub_ = 1; return t; }
    if (!curb_learned_) { fail(now_ms, "follow_curb: learn the curb's colour first (curb_colour)"); return t; }
    if (c.count > 1) hold_m_ = c.v[1];
    curb_request();
    if (fresh) {
      ++frames_;
      // The line to follow from a reading that agrees with the line held so far or with the reading
      // before it: a single reading can be a wrong line (a hydrant's edge, the window's far edge), and
      // a line taken from it would gate the true curb out for the whole follow.
      bool agree = false;
      if (fresh->curb_found && fresh->exposure_settled) {
        double th = 0, d = 0;
        if (line_valid_) measure_line(line_, odo, side, th, d);
        agree = (line_valid_ && std::abs(wrap_angle(fresh->curb_heading_rad - th)) < cfg_.curb_gate_heading_rad &&
                 std::abs(fresh->curb_distance_m - d) < cfg_.curb_gate_distance_m) ||
                (have_prev_ && std::abs(wrap_angle(fresh->curb_heading_rad - prev_h_)) < cfg_.lock_heading_rad &&
                 std::abs(fresh->curb_distance_m - prev_d_) < cfg_.lock_distance_m);
        have_prev_ = true;
        prev_h_ = fresh->curb_heading_rad;
        prev_d_ = fresh->curb_distance_m;
      }
      if (agree) {
        line_ = line_from_measurement(odo, fresh->curb_heading_rad, fresh->curb_distance_m, side);
        if (hold_m_ <= 0) hold_m_ = fresh->curb_distance_m;
        d0_ = hold_m_;
        line_valid_ = true;
        have_prev_ = false;
        sub_ = 1;
      } else if (frames_ >= cfg_.frames_per_look) {
        // The curb out of sight here (a shadow's edge, a parked thing): the trainer's semi-automatic mode
        // goes on along the last curb line at the distance it held, and takes the curb again when it shows.
        if (!line_valid_) {
          fail(now_ms, "follow_curb: no curb in view where it was taught to be");
        } else {
          if (c.line > 0) say("line %d: follow_curb: the curb is not in view here; going on along the last curb line", c.line);
          else say("follow_curb: the curb is not in view here; going on along the last curb line");
          if (hold_m_ > 0) d0_ = hold_m_;
          have_prev_ = false;
          sub_ = 1;
        }
      }
    }
    return t;
  }
  travelled_ += std::hypot(odo.x_m - last_odo_.x_m, odo.y_m - last_odo_.y_m);
  last_odo_ = odo;
  const double dist = std::abs(c.v[0]), dir = c.v[0] < 0 ? -1.0 : 1.0;
  if (sub_ == 1) {
    if (follow && fresh && fresh->curb_found && fresh->exposure_settled) {
      double th = 0, d = 0;
      measure_line(line_, odo, side, th, d);
      if (std::abs(wrap_angle(fresh->curb_heading_rad - th)) < cfg_.curb_gate_heading_rad && std::abs(fresh->curb_distance_m - d) < cfg_.curb_gate_distance_m) {
        const Line2 m = line_from_measurement(odo, fresh->curb_heading_rad, fresh->curb_distance_m, side);
        line_.dir_rad = wrap_angle(line_.dir_rad + cfg_.curb_gain * wrap_angle(m.dir_rad - line_.dir_rad));
        line_.offset_m += cfg_.curb_gain * (m.offset_m - line_.offset_m);
        ++stats_.curb_detections;
        last_seen_m_ = travelled_;
        curb_d_.add(fresh->curb_distance_m);
      } else {
        ++stats_.curb_rejected;
      }
    }
    if (travelled_ >= dist) {
      sub_ = 2;
      sub_ms_ = now_ms;
      return t;
    }
    // Odometry alone turns away from the curb: a few metres without seeing it, and the dog stops and
    // tells the trainer instead of walking on blind.
    // Near the trainer's stop it finishes on the last line: a bend there fills the window with the next
    // curb's line (refused by the gate), and the last metre or so is where the trainer stopped it anyway.
    if (follow && travelled_ - last_seen_m_ > cfg_.max_unseen_m && dist - travelled_ > cfg_.finish_unseen_m) {
      fail(now_ms, "follow_curb: the curb has not been seen for a while; stopped (drive the dog back to it)");
      return t;
    }
    // Along a long curb, a node every few metres holds the curb line where it was seen: odometry turns
    // slowly away from the truth, so the line is only valid in the route's frame near where it was taken.
    if (follow && travelled_ >= next_node_m_ && dist - travelled_ > 0.5 * cfg_.curb_node_spacing_m) {
      next_node_m_ += cfg_.curb_node_spacing_m;
      if (!add_node(curb_node(NodeType::curb_following, odo), now_ms)) { fail(now_ms, "the route is full"); return t; }
    }
    double desired = hold_heading_;
    if (follow) {
      double th = 0, d = 0;
      measure_line(line_, odo, side, th, d);
      desired = line_.dir_rad + side * std::atan2(std::clamp(d - d0_, -cfg_.approach_m, cfg_.approach_m), cfg_.lookahead_m);
    }
    const double err = wrap_angle(desired - odo.heading_rad);
    t.cmd.w_rad_s = std::clamp(cfg_.steer.k_heading * err, -cfg_.steer.max_w_rad_s, cfg_.steer.max_w_rad_s);
    // Into the trainer's stop slowly, so that the dog stops where the distance ends.
    const double v = std::clamp(0.8 * (dist - travelled_), 0.06, cfg_.steer.cruise_m_s);
    t.cmd.v_m_s = dir * v * std::cos(err);
    if (dir < 0) t.cmd.w_rad_s = std::clamp(cfg_.steer.k_heading * err, -0.3, 0.3);
    return t;
  }
  // Stopped: the node once the base has come to rest.
  if (now_ms - sub_ms_ < 800) return t;
  Node n;
  if (follow) {
    n = curb_node(NodeType::curb_following, odo);
  } else {
    n.type = NodeType::blind;
    n.pose = odo;
  }
  if (!add_node(n, now_ms)) { fail(now_ms, "the route is full"); return t; }
  say("node %zu: %s at (%.2f, %.2f) m, %.1f deg%s", route_->nodes.size() - 1, to_string(n.type), n.pose.x_m, n.pose.y_m,
      n.pose.heading_rad / kDeg, follow ? ", curb followed" : "");
  finish_command();
  return t;
}

MissionTick Teacher::step_landmark(std::int64_t now_ms, const Pose2& odo, const PerceptionResult* fresh) {
  // Alg 3.2: several positions and orientations, several images at each; then back where the trainer stopped.
  // Four looks; two more, wider, when they gave fewer than three sightings.
  static constexpr double kTurn[] = {0.0, 8 * kDeg, -8 * kDeg, 0.0, 15 * kDeg, -15 * kDeg};
  static constexpr double kBack[] = {0.0, 0.0, 0.0, 0.3, 0.3, 0.3};
  constexpr int kLooks = 6;
  MissionTick t;
  const TeachCommand& c = queue_[cur_];
  const bool hydrant = c.verb == TeachVerb::learn_hydrant;
  const double radius = hydrant ? cfg_.hydrant_radius_m : 0.5 * (c.count >= 3 ? c.v[2] : 0.2);
  if (sub_ == 0) {
    start_odo_ = odo;
    lm_guess_ = to_parent(odo, {c.v[0], c.v[1]});
    look_ = 0;
    obs_.clear();
    omega_.clear(); eta_.clear(); height_.clear(); diam_.clear();
    sum_a_ = sum_b_ = 0;
    sub_ = 1;
    return t;
  }
  if (sub_ == 1) {  // to the look's pose: back up first, then turn
    const double back = std::hypot(odo.x_m - start_odo_.x_m, odo.y_m - start_odo_.y_m);
    if (back < kBack[look_] - 0.01) {
      const double err = wrap_angle(start_odo_.heading_rad - odo.heading_rad);
      t.cmd.v_m_s = -0.15;
      t.cmd.w_rad_s = std::clamp(1.0 * err, -0.2, 0.2);
      return t;
    }
    if (!turn_to(start_odo_.heading_rad + kTurn[look_], odo, t.cmd)) return t;
    sub_ = 2;
    sub_ms_ = now_ms;
    frames_ = found_ = 0;
    return t;
  }
  if (sub_ == 2) {
    if (now_ms - sub_ms_ < 400) return t;
    req_ = {};
    req_.landmark = hydrant ? LandmarkKind::hydrant : LandmarkKind::light_pole;
    req_.landmark_expected_v = to_vehicle(odo, lm_guess_);
    req_.landmark_radius_m = radius;
    req_.landmark_learning = true;
    req_.expose_landmark = true;
    req_.manual_exposure_ms = manual_exposure_ms_;
    if (!fresh) return t;
    ++frames_;
    if (fresh->landmark_found && fresh->exposure_settled) {
      (void)obs_.push_back({odo, fresh->landmark_v});
      (void)omega_.push_back(fresh->omega_deg);
      (void)eta_.push_back(fresh->eta);
      (void)height_.push_back(fresh->height_m);
      (void)diam_.push_back(fresh->diameter_m);
      const Vec2 g = to_parent(odo, fresh->landmark_v);
      sum_a_ += g.x;
      sum_b_ += g.y;
      lm_guess_ = {sum_a_ / static_cast<double>(obs_.size()), sum_b_ / static_cast<double>(obs_.size())};
      env_ = fresh->window_intensity;
      exposure_ = fresh->exposure_ms;
      ++found_;
    }
    if (found_ >= 2 || frames_ >= cfg_.frames_per_look) {
      ++look_;
      if (look_ < kLooks && (look_ < 4 || obs_.size() < 3)) { sub_ = 1; return t; }
      sub_ = 3;
    }
    return t;
  }
  if (sub_ == 3) {  // back to the trainer's stop
    req_ = {};
    if (!turn_to(start_odo_.heading_rad, odo, t.cmd)) return t;
    const double dx = start_odo_.x_m - odo.x_m, dy = start_odo_.y_m - odo.y_m;
    const double ahead = dx * std::cos(odo.heading_rad) + dy * std::sin(odo.heading_rad);
    if (ahead > 0.01) {
      t.cmd.v_m_s = 0.15;
      return t;
    }
    sub_ = 4;
    return t;
  }
  LearnedLandmark learned;
  std::string why;
  if (obs_.size() < 3 || !learn_landmark(obs_.span(), learned, why)) {
    fail(now_ms, hydrant ? "learn_hydrant: fewer than 3 sightings; move the dog and try again" : "learn_pole: fewer than 3 sightings; move the dog and try again");
    return t;
  }
  Node vp;
  vp.type = NodeType::localization;
  vp.pose = learned.vehicle_pose;
  Node lm;
  lm.type = hydrant ? NodeType::hydrant : NodeType::light_pole;
  lm.pose = {learned.position_gcs.x, learned.position_gcs.y, 0};
  lm.params.env_intensity = env_;
  lm.params.exposure_ms = exposure_;
  if (hydrant) {
    lm.radius_m = static_cast<float>(radius);
    const auto [om_lo, om_hi] = std::minmax_element(omega_.begin(), omega_.end());
    const auto [e_lo, e_hi] = std::minmax_element(eta_.begin(), eta_.end());
    // The contour ranges from a few sightings, widened: the repeat sees it from other poses and lights.
    lm.params.omega_min_deg = static_cast<float>(*om_lo - 15);
    lm.params.omega_max_deg = static_cast<float>(*om_hi + 15);
    lm.params.eta_min = static_cast<float>(*e_lo * 0.6);
    lm.params.eta_max = static_cast<float>(*e_hi * 1.7);
    const double h = median_of(height_);
    lm.params.height_min_m = static_cast<float>(0.75 * h);
    lm.params.height_max_m = static_cast<float>(1.25 * h);
  } else {
    const double d = c.count >= 3 ? c.v[2] : median_of(diam_);
    lm.radius_m = static_cast<float>(0.5 * d);
    lm.params.diameter_m = static_cast<float>(d);
  }
  if (!add_node(vp, now_ms) || !add_node(lm, now_ms)) { fail(now_ms, "the route is full"); return t; }
  ++stats_.landmarks;
  say("%s at (%.2f, %.2f) m from %d sightings (%d agreeing) at %d poses, spread %.3f m; look from (%.2f, %.2f) m, %.1f deg", hydrant ? "hydrant" : "light pole",
      lm.pose.x_m, lm.pose.y_m, learned.observations, learned.agreeing, learned.positions, learned.spread_m, vp.pose.x_m, vp.pose.y_m, vp.pose.heading_rad / kDeg);
  finish_command();
  return t;
}

MissionTick Teacher::update(std::int64_t now_ms, const Pose2& odo, const PerceptionResult* fresh) {
  MissionTick t;
  if (!route_ || saved_ || cur_ >= queue_.size()) {
    req_ = {};
    req_.manual_exposure_ms = manual_exposure_ms_;
    return t;
  }
  last_odo_ = sub_ == 0 ? odo : last_odo_;
  const bool stall_began = bumped_ && !was_bumped_;
  was_bumped_ = bumped_;
  if (stall_began) {
    fail(now_ms, "the base stalled against something; stopped (free the dog, then go on)");
    return t;  // standing for this tick; the next verb starts on the next
  }
  const TeachCommand& c = queue_[cur_];
  switch (c.verb) {
    case TeachVerb::none: finish_command(); break;
    case TeachVerb::route:
      if (!route_->set_name(c.text.data())) fail(now_ms, "route: bad name");
      else { say("route '%s'", c.text.data()); finish_command(); }
      break;
    case TeachVerb::curb_side:
      route_->curb_side = std::strcmp(c.text.data(), "left") == 0 ? +1 : -1;
      finish_command();
      break;
    case TeachVerb::sidewalk:
      width_m_ = c.v[0];
      finish_command();
      break;
    case TeachVerb::curb_colour: {
      // The colour from the strip just beyond the given distance, then the start node's curb.
      if (sub_ == 0) {
        req_ = {};
        req_.learn_curb_colour = true;
        req_.curb_lateral_m = c.v[0];
        req_.manual_exposure_ms = manual_exposure_ms_;
        if (!fresh) break;
        ++frames_;
        if (fresh->colour_learned && fresh->exposure_settled) {
          curb_params_.colour = fresh->curb_colour;
          curb_params_.curb_intensity_ratio_min = fresh->curb_ratio_min;
          curb_params_.curb_intensity_ratio_max = fresh->curb_ratio_max;
          curb_params_.env_intensity = fresh->window_intensity;
          curb_params_.exposure_ms = fresh->exposure_ms;
          curb_learned_ = true;
          sub_ = 1;
          frames_ = found_ = 0;
          sum_a_ = sum_b_ = 0;
        } else if (frames_ >= cfg_.frames_per_look) {
          fail(now_ms, "curb_colour: no curb colour where it was said to be");
        }
        break;
      }
      curb_request();
      if (!fresh) break;
      ++frames_;
      if (fresh->curb_found && fresh->exposure_settled) {
        sum_a_ += fresh->curb_heading_rad;
        sum_b_ += fresh->curb_distance_m;
        ++found_;
      }
      if (found_ >= 3) {
        Node& s = route_->nodes[0];
        s.curb_heading_rad = static_cast<float>(sum_a_ / found_);
        s.curb_distance_m = static_cast<float>(sum_b_ / found_);
        s.params = curb_params_;
        line_ = line_from_measurement(odo, s.curb_heading_rad, s.curb_distance_m, route_->curb_side);
        line_valid_ = true;
        d0_ = s.curb_distance_m;
        hold_m_ = s.curb_distance_m;
        curb_d_.add(s.curb_distance_m);
        say("curb colour: hue %.0f-%.0f deg%s, saturation %.2f-%.2f; the curb %.2f m away at %.1f deg", curb_params_.colour.h_min_deg,
            curb_params_.colour.h_max_deg, curb_params_.colour.any_hue ? " (any: gray)" : "", curb_params_.colour.s_min, curb_params_.colour.s_max,
            s.curb_distance_m, s.curb_heading_rad / kDeg);
        finish_command();
      } else if (frames_ >= cfg_.frames_per_look) {
        fail(now_ms, "curb_colour: the colour was learned but the curb line is not found with it");
      }
      break;
    }
    case TeachVerb::follow_curb: t = step_follow(now_ms, odo, fresh, true); break;
    case TeachVerb::drive: t = step_follow(now_ms, odo, fresh, false); break;
    case TeachVerb::turn:
      if (sub_ == 0) {
        hold_heading_ = wrap_angle(odo.heading_rad + c.v[0] * kDeg);
        sub_ = 1;
        line_valid_ = std::abs(c.v[0]) < 5;  // after a real turn the old curb line is another curb's
      }
      if (sub_ == 1 && turn_to(hold_heading_, odo, t.cmd)) { sub_ = 2; sub_ms_ = now_ms; }
      if (sub_ == 2 && now_ms - sub_ms_ >= 500) finish_command();
      break;
    case TeachVerb::calibrate_curb: {
      if (!curb_learned_) { fail(now_ms, "calibrate_curb: learn the curb's colour first (curb_colour)"); break; }
      if (sub_ == 1) {
        // A little further along the heading the trainer left it at, then look again (a corner's two
        // legs, a driveway, a shadow's edge in the window are all a few tens of centimetres long).
        if (std::hypot(odo.x_m - start_odo_.x_m, odo.y_m - start_odo_.y_m) < cfg_.curb_retry_step_m) {
          t.cmd.v_m_s = 0.15;
          t.cmd.w_rad_s = std::clamp(1.5 * wrap_angle(start_odo_.heading_rad - odo.heading_rad), -0.3, 0.3);
          break;
        }
        sub_ = frames_ = found_ = 0;
        break;
      }
      curb_request();
      if (!fresh) break;
      ++frames_;
      if (fresh->curb_found && fresh->exposure_settled) {
        sum_a_ = found_ ? sum_a_ + fresh->curb_heading_rad : fresh->curb_heading_rad;
        sum_b_ = found_ ? sum_b_ + fresh->curb_distance_m : fresh->curb_distance_m;
        ++found_;
      }
      if (found_ >= 3) {
        Node n;
        n.type = NodeType::curb_calibration;
        n.pose = odo;
        n.curb_heading_rad = static_cast<float>(sum_a_ / found_);
        n.curb_distance_m = static_cast<float>(sum_b_ / found_);
        n.params = curb_params_;
        if (!add_node(n, now_ms)) { fail(now_ms, "the route is full"); break; }
        ++stats_.curb_nodes;
        say("curb calibration node at (%.2f, %.2f) m: curb %.2f m, %.1f deg", odo.x_m, odo.y_m, n.curb_distance_m, n.curb_heading_rad / kDeg);
        finish_command();
      } else if (frames_ >= cfg_.frames_per_look) {
        if (curb_retry_ < cfg_.curb_retries) {
          ++curb_retry_;
          say("calibrate_curb: no complete curb segment in view; %.1f m on and looking again", cfg_.curb_retry_step_m);
          start_odo_ = odo;
          sub_ = 1;
        } else {
          fail(now_ms, "calibrate_curb: no complete curb segment in view");
        }
      }
      break;
    }
    case TeachVerb::learn_hydrant:
    case TeachVerb::learn_pole: t = step_landmark(now_ms, odo, fresh); break;
    case TeachVerb::obstacle_at: {
      Node n;
      n.type = NodeType::fixed_obstacle;
      const Vec2 g = to_parent(odo, {c.v[0], c.v[1]});
      n.pose = {g.x, g.y, 0};
      n.radius_m = static_cast<float>(c.v[2] + c.v[3]);
      if (!add_node(n, now_ms)) { fail(now_ms, "the route is full"); break; }
      ++stats_.fixed_obstacles;
      say("fixed obstacle at (%.2f, %.2f) m, kept %.2f m from its centre", g.x, g.y, n.radius_m);
      finish_command();
      break;
    }
    case TeachVerb::obstacle_px: {
      if (!cal_) { fail(now_ms, "obstacle_px: no calibration loaded"); break; }
      Vec2 g;
      std::string why;
      if (!fixed_obstacle_from_points(*cal_, odo, c.pairs.span(), g, why)) { fail(now_ms, "obstacle_px: the clicked points are not one obstacle"); break; }
      Node n;
      n.type = NodeType::fixed_obstacle;
      n.pose = {g.x, g.y, 0};
      n.radius_m = static_cast<float>(c.v[0]);
      if (!add_node(n, now_ms)) { fail(now_ms, "the route is full"); break; }
      ++stats_.fixed_obstacles;
      say("fixed obstacle from %zu point pairs at (%.2f, %.2f) m", c.pairs.size(), g.x, g.y);
      finish_command();
      break;
    }
    case TeachVerb::exposure:
      manual_exposure_ms_ = static_cast<float>(c.v[0]);
      finish_command();
      break;
    case TeachVerb::snapshot:
      req_ = {};
      req_.snapshot_name = c.text.data();
      req_.manual_exposure_ms = manual_exposure_ms_;
      if (fresh) finish_command();
      break;
    case TeachVerb::wait:
      if (sub_ == 0) { sub_ms_ = now_ms; sub_ = 1; }
      if (now_ms - sub_ms_ >= static_cast<std::int64_t>(c.v[0] * 1000)) finish_command();
      break;
    case TeachVerb::save: {
      Node n;
      n.type = NodeType::terminal;
      n.pose = odo;
      if (curb_learned_) {
        double th = 0, d = 0;
        measure_line(line_, odo, route_->curb_side, th, d);
        n.curb_heading_rad = static_cast<float>(th);
        n.curb_distance_m = d > 0 ? static_cast<float>(d) : 0.0f;
        n.params = curb_params_;
      }
      if (!add_node(n, now_ms)) { fail(now_ms, "the route is full"); break; }
      if (curb_d_.count() > 0) {
        // The free space beyond the path from the distance it kept most (repeat.cpp adds the nodes' mean
        // back to find the far edge), the band from the near and far quantiles.
        const double d_lo = curb_d_.quantile(cfg_.band_quantile), d_hi = curb_d_.quantile(1 - cfg_.band_quantile);
        route_->dist1_m = static_cast<float>(std::max(0.25, d_lo - cfg_.band_m));
        route_->dist2_m = static_cast<float>(d_hi + cfg_.band_m);
        if (width_m_ > 0) route_->free_m = static_cast<float>(std::max(0.0, width_m_ - curb_d_.quantile(0.5)));
      }
      saved_ = true;
      t.fire = true;
      t.trigger = Trigger::teach_done;
      say("route '%s': %zu nodes, %d landmarks, %d fixed obstacles, %d errors", route_->name.data(), route_->nodes.size(), stats_.landmarks,
          stats_.fixed_obstacles, stats_.errors);
      finish_command();
      break;
    }
  }
  return t;
}

}  // namespace gd::mission
