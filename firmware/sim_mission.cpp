// Simulator tools around teach and repeat; see sim_mission.hpp. These see the simulator's truth; the
// firmware (dog.cpp and what it runs) never does.
#include "sim_mission.hpp"

#include "box_passage.hpp"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "eval_summary.hpp"
#include "map_report.hpp"
#include "mission/localization.hpp"
#include "mission/repeat.hpp"
#include "mission/route_file.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "scene_variant.hpp"
#include "sim_dog.hpp"
#include "vision/calibration_file.hpp"
#include "world.hpp"

namespace gd::firmware {
namespace {
constexpr double kPi = 3.14159265358979323846;
namespace fs = std::filesystem;

nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  return nlohmann::json::parse(f);
}

struct TruthRow {
  double t = 0, x = 0, y = 0, h = 0, ox = 0, oy = 0, oh = 0;
  unsigned collisions = 0;
};
std::vector<TruthRow> read_truth(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  std::string line;
  std::getline(f, line);
  std::vector<TruthRow> out;
  while (std::getline(f, line)) {
    TruthRow r;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%u", &r.t, &r.x, &r.y, &r.h, &r.ox, &r.oy, &r.oh, &r.collisions) == 8) out.push_back(r);
  }
  return out;
}

// Distance from p to a polyline.
double to_polyline(const std::vector<cv::Point2d>& pl, const cv::Point2d& p) {
  double best = 1e18;
  for (std::size_t i = 1; i < pl.size(); ++i) {
    const cv::Point2d a = pl[i - 1], d = pl[i] - a;
    const double len2 = d.dot(d);
    const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, cv::norm(p - (a + t * d)));
  }
  return best;
}

sim::Scene scene_of(const std::string& name, std::uint64_t variant) {
  sim::Scene s = sim::load_scene(sim::resolve_scene_path(name));
  sim::vary_scene(s, variant);
  return s;
}

}  // namespace

vision::PanoCalibration calibrate_at_sim_site(int width_px) {
  const sim::Scene site = sim::load_scene(sim::resolve_scene_path("calibration"));
  sim::World world(site);
  sim::OmniOptics optics{sim::camera_spec_for_width(width_px)};
  sim::Renderer renderer{optics, 77};
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(optics.spec().width_px) * optics.spec().height_px * 3, 0);
  renderer.render(world, site.start_pose, 8.0f, 0, rgb);
  std::vector<vision::KnownPoint> survey;
  for (std::size_t i = 0; i < site.markers.size(); ++i)
    survey.push_back({static_cast<int>(i), -1, -1, site.markers[i].x_m, site.markers[i].y_m, site.markers[i].z_m});
  const vision::CalibrationResult r =
      vision::calibrate_from_leds({rgb.data(), optics.spec().width_px, optics.spec().height_px, optics.spec().width_px * 3}, survey, {});
  if (!r.ok) throw std::runtime_error("calibration at the simulated calibration site failed: " + r.reason);
  return r.cal;
}

std::string teach_plan_for_scene(const std::string& scene_name, std::uint64_t variant) {
  const sim::Scene s = scene_of(scene_name, variant);
  const double L = sim::route_length(s), half = 0.5 * s.sidewalk.width_m;
  const int side = s.sidewalk.curb_side;
  double s0 = 0, lat0 = 0;
  sim::to_route(s, {s.start_pose.x_m, s.start_pose.y_m}, s0, lat0);
  struct Stop {
    double s;
    int order;  // at one place: turns first, then the tasks
    std::string verb;
  };
  std::vector<Stop> stops;
  char buf[160];
  auto lm = [&](const sim::Vec2& p, const char* verb, double diameter) {
    double sl = 0, ll = 0;
    sim::to_route(s, p, sl, ll);
    const double ahead = 1.7;
    if (diameter > 0) std::snprintf(buf, sizeof buf, "%s %.2f %.2f %.2f", verb, ahead, ll - lat0, diameter);
    else std::snprintf(buf, sizeof buf, "%s %.2f %.2f", verb, ahead, ll - lat0);
    stops.push_back({std::max(s0 + 0.5, sl - ahead), 2, buf});
  };
  for (const auto& h : s.hydrants) lm(h.pos_gcs, "learn_hydrant", 0);
  for (const auto& p : s.poles) lm(p.pos_gcs, "learn_pole", p.diameter_m);
  for (const auto& c : s.sewers) {
    double so = 0, lo = 0;
    sim::to_route(s, c.pos_gcs, so, lo);
    if (c.handle_height_m < 0.03 || std::abs(lo) > half) continue;  // flush, or off the sidewalk
    std::snprintf(buf, sizeof buf, "obstacle_at 2.00 %.2f %.2f 0.10   # raised handles: measured with a tape", lo - lat0, 0.5 * c.diameter_m);
    stops.push_back({std::max(s0 + 0.5, so - 2.0), 3, buf});
  }
  {
    const auto& c = s.sidewalk.centerline_gcs;
    double acc = 0;
    for (std::size_t i = 1; i + 1 < c.size(); ++i) {
      acc += std::hypot(c[i].x - c[i - 1].x, c[i].y - c[i - 1].y);
      const double a0 = std::atan2(c[i].y - c[i - 1].y, c[i].x - c[i - 1].x), a1 = std::atan2(c[i + 1].y - c[i].y, c[i + 1].x - c[i].x);
      std::snprintf(buf, sizeof buf, "turn %.2f", std::remainder(a1 - a0, 2 * kPi) * 180 / kPi);
      stops.push_back({acc, 0, buf});
      stops.push_back({acc, 1, "calibrate_curb"});
    }
  }
  std::sort(stops.begin(), stops.end(), [](const Stop& a, const Stop& b) { return a.s < b.s || (a.s == b.s && a.order < b.order); });
  std::ostringstream out;
  out << "guidedog_teach 1\n";
  out << "# The trainer's plan for scene '" << s.name << "'" << (variant ? " variant " + std::to_string(variant) : std::string()) << " (guidedog teach-plan).\n";
  out << "route " << s.name << "\n";
  out << "curb " << (side > 0 ? "left" : "right") << "\n";
  std::snprintf(buf, sizeof buf, "sidewalk %.2f\ncurb_colour %.2f\n", s.sidewalk.width_m, half - side * lat0);
  out << buf;
  double at = s0;
  for (const Stop& st : stops) {
    if (st.s > L - 1.0) continue;
    if (st.s - at > 0.3) {
      std::snprintf(buf, sizeof buf, "follow_curb %.2f\n", st.s - at);
      out << buf;
      at = st.s;
    }
    out << st.verb << "\n";
  }
  std::snprintf(buf, sizeof buf, "follow_curb %.2f\nsave\n", L - 1.0 - at);
  out << buf;
  return out.str();
}

std::string mission_report(const ReportOptions& o) {
  const sim::Scene scene = scene_of(o.scene, o.variant);
  sim::World world(scene);
  const std::vector<TruthRow> taught = read_truth(o.teach_dir + "/truth.csv"), rep = read_truth(o.repeat_dir + "/truth.csv");
  const nlohmann::json m = read_json(o.repeat_dir + "/mission.json");
  if (taught.empty() || rep.empty()) throw std::runtime_error("an empty truth.csv");
  mission::Route route;
  const std::string route_file = m.value("route_file", std::string());
  const mission::RouteStatus rs = mission::load_route(route_file, route);
  if (!rs.ok) throw std::runtime_error(rs.reason);
  const sim::Pose2 start = scene.start_pose;
  auto to_gcs = [&](double x, double y) {
    const sim::Pose2 p = sim::compose(start, {x, y, 0});
    return cv::Point2d(p.x_m, p.y_m);
  };
  // The taught path as the dog truly drove it, while it moved.
  std::vector<cv::Point2d> tp;
  for (const TruthRow& r : taught)
    if (tp.empty() || cv::norm(cv::Point2d(r.x, r.y) - tp.back()) > 0.02) tp.emplace_back(r.x, r.y);
  // Route-frame points (the firmware's map and its estimate) into the world: the route frame is the
  // teaching's odometry, which turns away from the truth as it goes, so a point is placed through the pose
  // the firmware believed at that moment and the true pose at the same moment.
  auto truth_at = [](const std::vector<TruthRow>& rows, double t) {
    const TruthRow* best = &rows.front();
    for (const TruthRow& r : rows)
      if (r.t <= t) best = &r;
    return *best;
  };
  auto to_world = [&](const std::vector<TruthRow>& rows, double t, const nlohmann::json& est, double px, double py) {
    const mission::Pose2 e{est[0].get<double>(), est[1].get<double>(), est[2].get<double>()};
    const mission::Vec2 v = mission::to_vehicle(e, {px, py});
    const TruthRow q = truth_at(rows, t);
    const mission::Vec2 w = mission::to_parent({q.x, q.y, q.h}, v);
    return cv::Point2d(w.x, w.y);
  };
  // Obstacles the repeat stepped around: deviation there is the avoidance, reported apart.
  std::vector<cv::Point2d> avoided, fixes, detour_nodes;
  std::vector<double> fix_m;
  for (const auto& e : m.value("events", nlohmann::json::array())) {
    const std::string k = e["kind"];
    const double t = e["t_s"];
    if (k == "obstacle" || k == "blocked") avoided.push_back(to_world(rep, t, e["before"], e["point"][0], e["point"][1]));
    if (k == "avoidance_node") detour_nodes.push_back(to_world(rep, t, e["before"], e["point"][0], e["point"][1]));
    if (k == "position_fix" || k == "curb_fix") {
      const TruthRow q = truth_at(rep, t);
      fixes.emplace_back(q.x, q.y);
      fix_m.push_back(std::hypot(e["after"][0].get<double>() - e["before"][0].get<double>(), e["after"][1].get<double>() - e["before"][1].get<double>()));
    }
  }
  double sum2 = 0, sum2_all = 0, lat_max = 0, lat_max_all = 0, min_curb = 1e9;
  long n = 0, n_all = 0;
  const double half = 0.5 * scene.sidewalk.width_m;
  const int side = scene.sidewalk.curb_side;
  bool moved = false;
  for (std::size_t i = 0; i < rep.size(); ++i) {
    const cv::Point2d p(rep[i].x, rep[i].y);
    if (!moved && cv::norm(p - cv::Point2d(rep.front().x, rep.front().y)) < 0.05) continue;
    moved = true;
    const double d = to_polyline(tp, p);
    sum2_all += d * d;
    ++n_all;
    lat_max_all = std::max(lat_max_all, d);
    bool near_obstacle = false;
    for (const auto& a : avoided) near_obstacle |= cv::norm(p - a) < 2.5;
    if (!near_obstacle) {
      sum2 += d * d;
      ++n;
      lat_max = std::max(lat_max, d);
    }
    double sm = 0, lm = 0;
    world.route_coords(p.x, p.y, sm, lm);
    if (sm > 0.5 && sm < world.route_length_m() - 0.5) min_curb = std::min(min_curb, half - side * lm);
  }
  // Each box on the route judged by the truth against the repeat's own rules (its default config): is
  // there a way past it on the sidewalk for the body with the passing margin, no further from the
  // taught path than the learned free space on the side away from the curb, or toward the curb no
  // nearer to it than Dist1 and the band margin? A run that ends waiting at a box without one did what
  // the issue asks of a blocked sidewalk; the evaluation counts it apart.
  nlohmann::json boxes = nlohmann::json::array();
  bool blocked_without_passage = false;
  {
    const mission::RepeatConfig rules;
    // Ended waiting: blocked, or between two blocked waits (standing for the second look, the last event
    // still the wait), and not arrived.
    const nlohmann::json evs = m.value("events", nlohmann::json::array());
    const std::string last_kind = evs.empty() ? std::string() : evs.back().value("kind", std::string());
    const std::string final_state = m.value("final_state", std::string());
    const bool ended_waiting = (m["repeat"].value("phase", std::string()) == "blocked" || last_kind == "blocked" || last_kind == "obstacle") &&
                               !final_state.empty() && final_state != "arrived";
    double end_s = 0, end_l = 0;
    world.route_coords(rep.back().x, rep.back().y, end_s, end_l);
    // What the map keeps the dog clear of, by the truth: raised sewer covers with the plan's avoidance
    // distance (teach_plan_for_scene's 0.10 m), hydrants, poles. A way past a box through one of them is
    // no way (stress variant 1017: a box 0.8 m past a sewer cover).
    std::vector<PassageKeep> keep;
    auto add_keep = [&](const sim::Vec2& p, double r) {
      double sm = 0, lm = 0;
      world.route_coords(p.x, p.y, sm, lm);
      keep.push_back({sm, side * lm, r});
    };
    for (const auto& c : scene.sewers)
      if (c.handle_height_m >= 0.03) add_keep(c.pos_gcs, 0.5 * c.diameter_m + 0.10);
    for (const auto& h : scene.hydrants) add_keep(h.pos_gcs, 0.5 * h.body_diameter_m);
    for (const auto& p : scene.poles) add_keep(p.pos_gcs, 0.5 * p.diameter_m);
    for (const sim::Box& b : scene.boxes) {
      double lo = 1e9, hi = -1e9, s_lo = 1e9, s_hi = -1e9;
      for (const double cx : {-0.5, 0.5})
        for (const double cy : {-0.5, 0.5}) {
          const double x = b.pos_gcs.x + cx * b.length_m * std::cos(b.yaw_rad) - cy * b.width_m * std::sin(b.yaw_rad);
          const double y = b.pos_gcs.y + cx * b.length_m * std::sin(b.yaw_rad) + cy * b.width_m * std::cos(b.yaw_rad);
          double sm = 0, lm = 0;
          world.route_coords(x, y, sm, lm);
          lo = std::min(lo, side * lm);  // lateral toward the curb positive
          hi = std::max(hi, side * lm);
          s_lo = std::min(s_lo, sm);
          s_hi = std::max(s_hi, sm);
        }
      // Where the taught path ran there (toward the curb positive).
      double path_l = 0, best = 1e9;
      for (const cv::Point2d& q : tp) {
        double sm = 0, lm = 0;
        world.route_coords(q.x, q.y, sm, lm);
        if (std::abs(sm - s_lo) < best) { best = std::abs(sm - s_lo); path_l = side * lm; }
      }
      PassageQuery pq;
      pq.s_lo_m = s_lo, pq.s_hi_m = s_hi, pq.l_lo_m = lo, pq.l_hi_m = hi, pq.path_l_m = path_l;
      pq.half_sidewalk_m = half, pq.dist1_m = route.dist1_m, pq.free_m = route.free_m;
      pq.keep = keep;
      pq.curb_gaps_s_m = scene.curb.gaps_s_m;
      const PassageVerdict pv = box_passage(pq, rules);
      const bool passage = pv.any();
      boxes.push_back({{"s_m", s_lo}, {"lateral_m", {lo, hi}}, {"path_lateral_m", path_l}, {"passage", passage}, {"away", pv.away},
                       {"toward", pv.toward}, {"away_margin_m", pv.away_margin_m}, {"toward_margin_m", pv.toward_margin_m}});
      // Waiting in front of it at the end (within 2.5 m before it).
      const bool waiting = ended_waiting && end_s < s_lo && end_s > s_lo - 2.5;
      blocked_without_passage |= waiting && !passage;
    }
  }
  const TruthRow& end = rep.back();
  const TruthRow& taught_end = taught.back();
  nlohmann::json s;
  s["boxes"] = boxes;
  s["blocked_without_passage"] = blocked_without_passage;
  s["arrived"] = m.value("final_state", std::string()) == "arrived";
  s["arrival_error_m"] = std::hypot(end.x - taught_end.x, end.y - taught_end.y);
  s["lateral_rms_m"] = n ? std::sqrt(sum2 / n) : NAN;
  s["lateral_max_m"] = lat_max;
  s["lateral_rms_all_m"] = n_all ? std::sqrt(sum2_all / n_all) : NAN;
  s["lateral_max_all_m"] = lat_max_all;
  s["collisions"] = end.collisions;
  // What was touched, where along the route and when (the sim's collisions.csv; absent from older runs).
  {
    nlohmann::json with = nlohmann::json::array();
    std::ifstream f(o.repeat_dir + "/collisions.csv");
    std::string line;
    std::getline(f, line);
    while (std::getline(f, line)) {
      double t = 0, x = 0, y = 0, h = 0;
      char what[32] = {};
      int index = -1;
      if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%31[^,],%d", &t, &x, &y, &h, what, &index) != 6) continue;
      double sm = 0, lm = 0;
      world.route_coords(x, y, sm, lm);
      with.push_back({{"t_s", t}, {"x_m", x}, {"y_m", y}, {"s_m", sm}, {"object", what}, {"index", index}});
    }
    s["collisions_with"] = with;
  }
  s["min_curb_distance_m"] = min_curb < 1e8 ? min_curb : NAN;
  s["dist1_m"] = route.dist1_m;
  s["landmark_fixes"] = m["repeat"].value("landmark_fixes", 0);
  s["landmarks_missed"] = m["repeat"].value("landmarks_missed", 0);
  s["obstacles_avoided"] = m["repeat"].value("obstacles_avoided", 0);
  s["blocked"] = m["repeat"].value("blocked", 0);
  s["overruns"] = m["loop"].value("overruns", 0L);
  s["worst_cycle_ms"] = m["loop"].value("worst_cycle_ms", 0.0);
  s["odometry_end_error_m"] = std::hypot(end.ox - end.x, end.oy - end.y);
  s["time_s"] = end.t;
  s["fault"] = m.value("fault", std::string());
  s["scene"] = o.scene;
  s["variant"] = o.variant;
  s["use_landmarks"] = m.value("use_landmarks", true);
  fs::create_directories(o.out_dir);
  {
    std::ofstream f(fs::path(o.out_dir) / "summary.json");
    f << s.dump(2) << "\n";
  }
  // The map: the scene, the taught path (yellow), its nodes as the map holds them, landmarks (magenta),
  // fixed obstacles (orange), the true repeated path (green), the odometry alone (red), the estimate
  // (blue), each correction (cyan), each avoidance (white nodes, red cross at the obstacle).
  sim::MapCanvas c = sim::draw_scene(world);
  cv::Mat& img = c.img;
  auto P = [&](const cv::Point2d& q) { return c.px(q.x, q.y); };
  auto poly = [&](const std::vector<cv::Point2d>& pts, const cv::Scalar& col, int th) {
    std::vector<cv::Point> v;
    for (const auto& q : pts) v.push_back(P(q));
    if (v.size() > 1) cv::polylines(img, v, false, col, th, cv::LINE_AA);
  };
  poly(tp, {0, 220, 255}, 5);
  std::vector<cv::Point2d> rp, op;
  for (const TruthRow& r : rep) {
    rp.emplace_back(r.x, r.y);
    op.emplace_back(r.ox, r.oy);
  }
  poly(op, {40, 40, 230}, 2);
  poly(rp, {40, 200, 40}, 2);
  // The map's nodes where the teaching put them in the world (through the pose it learned each from).
  std::vector<cv::Point2d> node_world(route.nodes.size());
  for (std::size_t i = 0; i < route.nodes.size(); ++i) node_world[i] = to_gcs(route.nodes[i].pose.x_m, route.nodes[i].pose.y_m);
  if (fs::exists(o.teach_dir + "/mission.json")) {
    const nlohmann::json tm = read_json(o.teach_dir + "/mission.json");
    for (const auto& e : tm.value("events", nlohmann::json::array())) {
      if (e["kind"] != "node_learned") continue;
      const int i = e["node"];
      if (i >= 0 && static_cast<std::size_t>(i) < route.nodes.size())
        node_world[static_cast<std::size_t>(i)] = to_world(taught, e["t_s"], e["before"], route.nodes[static_cast<std::size_t>(i)].pose.x_m,
                                                           route.nodes[static_cast<std::size_t>(i)].pose.y_m);
    }
  }
  for (std::size_t i = 0; i < route.nodes.size(); ++i) {
    const mission::Node& nd = route.nodes[i];
    const cv::Point q = P(node_world[i]);
    const int r = std::max(3, static_cast<int>(nd.radius_m * c.scale));
    if (nd.type == mission::NodeType::hydrant || nd.type == mission::NodeType::light_pole) cv::circle(img, q, r + 3, {255, 0, 255}, 2, cv::LINE_AA);
    else if (nd.type == mission::NodeType::fixed_obstacle) cv::circle(img, q, r, {0, 140, 255}, 2, cv::LINE_AA);
    else cv::circle(img, q, 3, {0, 220, 255}, cv::FILLED, cv::LINE_AA);
  }
  for (std::size_t i = 0; i < fixes.size(); ++i)
    cv::circle(img, P(fixes[i]), std::max(3, static_cast<int>(fix_m[i] * c.scale)), {255, 255, 0}, 2, cv::LINE_AA);
  for (const auto& q : detour_nodes) cv::circle(img, P(q), 4, {255, 255, 255}, cv::FILLED, cv::LINE_AA);
  for (const auto& q : avoided) cv::drawMarker(img, P(q), {0, 0, 255}, cv::MARKER_CROSS, 12, 2);
  const int H = img.rows, W = img.cols;
  cv::rectangle(img, cv::Point(0, H - 60), cv::Point(W, H), {30, 30, 30}, cv::FILLED);
  cv::putText(img, "yellow: taught path (true)  green: repeated (true)  red: odometry alone  cyan circles: position fixes (radius: the fix)",
              {10, H - 38}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {240, 240, 240}, 1, cv::LINE_AA);
  char line[256];
  std::snprintf(line, sizeof line, "magenta: landmarks  orange: fixed obstacles  white: avoidance nodes  red x: obstacles  | arrival %.3f m  lateral rms %.3f m  collisions %u",
                s["arrival_error_m"].get<double>(), n ? std::sqrt(sum2 / n) : 0.0, end.collisions);
  cv::putText(img, line, {10, H - 14}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {240, 240, 240}, 1, cv::LINE_AA);
  const std::string png = (fs::path(o.out_dir) / o.map_name).string();
  if (!cv::imwrite(png, img)) throw std::runtime_error(png + ": cannot write");
  return s.dump();
}

namespace {

struct EvalMissionOptions {
  std::string scene = "default";
  int runs = 20;
  std::uint64_t seed = 1;
  int first = 1;  // the first variation's number: variants seed * 1000 + first .. + first + runs - 1
  bool no_landmarks = false;
  double odometry_scale = 1.0;
  int jobs = 2;
  int width_px = 1600;
  std::string out_dir = "out/eval_mission";
  bool keep = false;
  double wheel_scale = 1.0;  // the repeat only: the wheels' diameter on the day against the teaching's
  bool only_taught = false;  // worlds whose teaching failed before count as failed, not taught again
};

std::string self_exe() {
  std::array<char, 4096> buf{};
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) throw std::runtime_error("cannot find the guidedog binary");
  return std::string(buf.data(), static_cast<std::size_t>(n));
}

int eval_mission(const EvalMissionOptions& o) {
  if (o.runs < 1) throw std::runtime_error("--runs must be at least 1");
  if (o.first < 1 || o.first + o.runs - 1 > 999) throw std::runtime_error("--first and --runs must keep the variations within 1..999");
  fs::create_directories(o.out_dir);
  const std::string exe = self_exe();
  const std::string cal_path = (fs::path(o.out_dir) / "calibration.json").string();
  {
    const vision::FileStatus st = vision::save_calibration(cal_path, calibrate_at_sim_site(o.width_px));
    if (!st.ok) throw std::runtime_error(st.reason);
  }
  std::vector<nlohmann::json> results(static_cast<std::size_t>(o.runs));
  std::vector<int> codes(static_cast<std::size_t>(o.runs), -1);
  std::atomic<int> next{0};
  std::mutex print;
  auto worker = [&]() {
    for (;;) {
      const int i = next++;
      if (i >= o.runs) return;
      const std::uint64_t variant = o.seed * 1000 + static_cast<std::uint64_t>(o.first + i);
      // One folder per world (scene, variant, odometry errors): a second evaluation of the same worlds
      // (--no-landmarks) repeats the route taught the first time instead of teaching it again.
      char scale[32];
      std::snprintf(scale, sizeof scale, "%g", o.odometry_scale);
      const fs::path d = fs::path(o.out_dir) / (o.scene + "_" + std::to_string(variant) + "_x" + scale);
      fs::create_directories(d);
      {
        std::ofstream f(d / "teach.plan");
        f << teach_plan_for_scene(o.scene, variant);
      }
      const std::string common = " --scene " + o.scene + " --variant " + std::to_string(variant) + " --width " + std::to_string(o.width_px) +
                                 " --calibration " + cal_path + " --state-dir " + (d / "state").string() + " --quiet";
      char wheel[32];
      std::snprintf(wheel, sizeof wheel, "%g", o.wheel_scale);
      const std::string rep_dir =
          (d / ((o.no_landmarks ? std::string("repeat_no_landmarks") : std::string("repeat")) + (o.wheel_scale != 1.0 ? std::string("_w") + wheel : std::string()))).string();
      std::string teach = exe + " teach" + common + " --no-dynamic --plan " + (d / "teach.plan").string() + " --out " + (d / "teach").string();
      std::string rep = exe + " run" + common + " --auto-go --route " + o.scene + " --out " + rep_dir;
      if (o.no_landmarks) rep += " --no-landmarks";
      if (o.wheel_scale != 1.0) rep += std::string(" --wheel-scale ") + wheel;
      if (o.odometry_scale != 1.0) {
        teach += std::string(" --odometry-scale ") + scale;
        rep += std::string(" --odometry-scale ") + scale;
      }
      teach += " > " + (d / "teach.log").string() + " 2>&1";
      rep += " > " + rep_dir + ".log 2>&1";
      // taught.ok marks a teaching that ended without an error (a failed one is taught again).
      const bool taught = fs::exists(d / "taught.ok");
      int rc = taught ? 0 : o.only_taught ? 100 : std::system(teach.c_str());
      if (rc == 0 && !taught) std::ofstream(d / "taught.ok") << "ok\n";
      int rr = -1;
      // A world already repeated (an interrupted or earlier evaluation in the same folder) is only
      // reported again: the runs are kept, the report is recomputed.
      if (rc == 0) rr = fs::exists(fs::path(rep_dir) / "mission.json") ? 0 : std::system(rep.c_str());
      nlohmann::json s;
      if (rc == 0 && WIFEXITED(rr)) {
        try {
          ReportOptions ro;
          ro.scene = o.scene;
          ro.variant = variant;
          ro.teach_dir = (d / "teach").string();
          ro.repeat_dir = rep_dir;
          ro.out_dir = rep_dir;
          s = nlohmann::json::parse(mission_report(ro));
        } catch (const std::exception& e) {
          s["error"] = e.what();
        }
      } else {
        s["error"] = rc != 0 ? "teaching failed (see teach.log)" : "the repeat did not run (see repeat.log)";
      }
      codes[static_cast<std::size_t>(i)] = rc != 0 ? 100 + (WIFEXITED(rc) ? WEXITSTATUS(rc) : 99) : (WIFEXITED(rr) ? WEXITSTATUS(rr) : 99);
      results[static_cast<std::size_t>(i)] = s;
      std::lock_guard<std::mutex> lk(print);
      std::fprintf(stderr, "eval mission: run %d (variant %llu): exit %d %s\n", i, static_cast<unsigned long long>(variant), codes[static_cast<std::size_t>(i)],
                   s.dump().c_str());
    }
  };
  std::vector<std::thread> pool;
  for (int k = 0; k < std::max(1, o.jobs); ++k) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  nlohmann::json out = summarize_mission_runs(results);
  out["runs"] = o.runs;
  out["scene"] = o.scene;
  out["seed"] = o.seed;
  out["first"] = o.first;
  out["use_landmarks"] = !o.no_landmarks;
  out["odometry_error_scale"] = o.odometry_scale;
  out["wheel_scale"] = o.wheel_scale;
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

}  // namespace

void add_mission_tools(CLI::App& app, CLI::App* eval, std::vector<std::pair<CLI::App*, CommandFn>>& out) {
  {
    auto dir = std::make_shared<std::string>("state");
    auto width = std::make_shared<int>(1600);
    CLI::App* sub = app.add_subcommand("sim-calibrate", "sim: the trainer's calibration session at the simulated calibration site (writes STATE_DIR/calibration.json)");
    sub->add_option("--state-dir", *dir, "the dog's state directory")->capture_default_str();
    sub->add_option("--width", *width, "camera width in pixels")->capture_default_str();
    out.emplace_back(sub, [dir, width]() {
      fs::create_directories(*dir);
      const std::string path = *dir + "/calibration.json";
      const vision::FileStatus st = vision::save_calibration(path, calibrate_at_sim_site(*width));
      if (!st.ok) throw std::runtime_error(st.reason);
      std::printf("sim-calibrate: wrote %s\n", path.c_str());
      return 0;
    });
  }
  {
    auto scene = std::make_shared<std::string>("default");
    auto variant = std::make_shared<std::uint64_t>(0);
    CLI::App* sub = app.add_subcommand("teach-plan", "sim: print the teach plan a trainer writes for a scene (its stops and tasks)");
    sub->add_option("--scene", *scene, "scene name or path")->capture_default_str();
    sub->add_option("--variant", *variant, "a seeded variation of the scene")->capture_default_str();
    out.emplace_back(sub, [scene, variant]() {
      std::printf("%s", teach_plan_for_scene(*scene, *variant).c_str());
      return 0;
    });
  }
  {
    auto o = std::make_shared<ReportOptions>();
    CLI::App* sub = app.add_subcommand("report", "sim: compare a repeat with its teaching against the truth: OUT/summary.json and the map");
    sub->add_option("--scene", o->scene, "scene of both runs")->capture_default_str();
    sub->add_option("--variant", o->variant, "its variant")->capture_default_str();
    sub->add_option("--teach", o->teach_dir, "output folder of guidedog teach")->capture_default_str();
    sub->add_option("--repeat", o->repeat_dir, "output folder of guidedog run")->capture_default_str();
    sub->add_option("--out", o->out_dir, "where summary.json and the map go")->capture_default_str();
    out.emplace_back(sub, [o]() {
      std::printf("%s\n", nlohmann::json::parse(mission_report(*o)).dump(2).c_str());
      return 0;
    });
  }
  {
    auto o = std::make_shared<EvalMissionOptions>();
    CLI::App* sub = eval->add_subcommand("mission", "teach and repeat N seeded variations of a scene's world; one JSON object");
    sub->add_option("--scene", o->scene, "scene")->capture_default_str();
    sub->add_option("--runs", o->runs, "seeded variations")->capture_default_str();
    sub->add_option("--seed", o->seed, "seed of the variations")->capture_default_str();
    sub->add_option("--first", o->first, "the first variation (an evaluation split in parts: --first 9 --runs 12 is the last 12 of 20)")->capture_default_str();
    sub->add_flag("--no-landmarks", o->no_landmarks, "repeat without position fixes from landmarks");
    sub->add_option("--odometry-scale", o->odometry_scale, "odometry errors times this (2: twice the issue's)")->capture_default_str();
    sub->add_option("--jobs", o->jobs, "runs at once")->capture_default_str();
    sub->add_option("--wheel-scale", o->wheel_scale, "the repeat's wheels' true diameter over the nominal (taught at 1: a tyre's pressure or load on the day)")->capture_default_str();
    sub->add_flag("--only-taught", o->only_taught, "repeat only the worlds an earlier evaluation in --out taught (others count as failed)");
    sub->add_option("--width", o->width_px, "camera width")->capture_default_str();
    sub->add_option("--out", o->out_dir, "work folder (one sub-folder per run)")->capture_default_str();
    out.emplace_back(sub, [o]() { return eval_mission(*o); });
  }
}

}  // namespace gd::firmware
