// `guidedog eval perception`: renders the simulated dog at many poses and lights, runs every detector on
// the pixels alone, and compares what they found with the simulator's ground truth (one JSON object).
#include "eval_perception.hpp"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <stdexcept>

#include "omni_optics.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "sim_dog.hpp"
#include "vision/calibration_file.hpp"
#include "vision/curb_detector.hpp"
#include "vision/env_window.hpp"
#include "vision/exposure_control.hpp"
#include "vision/landmarks.hpp"
#include "vision/obstacle_detector.hpp"
#include "vision/pano_tables.hpp"
#include "vision/ray_table.hpp"
#include "world.hpp"

namespace gd::firmware {
namespace {
constexpr double kPi = 3.14159265358979323846;
using Vec2d = Eigen::Vector2d;

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}
nlohmann::json num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

// Everything the vision side owns, made once: calibration, tables, buffers.
struct VisionSide {
  vision::PanoCalibration cal;
  std::unique_ptr<vision::InversePanoTable> inv = std::make_unique<vision::InversePanoTable>();
  std::unique_ptr<vision::VehicleRayTable> rays = std::make_unique<vision::VehicleRayTable>();
  std::unique_ptr<vision::PerceptionBuffers> buf = std::make_unique<vision::PerceptionBuffers>();
  std::unique_ptr<vision::GroundMatchTable> gm = std::make_unique<vision::GroundMatchTable>();
  std::unique_ptr<vision::GroundMatchLut> lut = std::make_unique<vision::GroundMatchLut>();
  std::unique_ptr<vision::CurbGrid> grid = std::make_unique<vision::CurbGrid>();
  std::unique_ptr<vision::CurbScratch> curb_scratch = std::make_unique<vision::CurbScratch>();
};

// The simulated camera and world for one frame; the detectors only ever see `rgb`.
struct SimSide {
  sim::OmniOptics optics{sim::camera_spec_for_width(1600)};
  sim::Renderer renderer{optics, 77};
  std::vector<std::uint8_t> rgb = std::vector<std::uint8_t>(1600u * 1200u * 3u, 0);
  sim::GroundTruth gt;
  std::uint32_t frame = 0;
};

struct Lighting {
  double sun_elev_deg = 45, sun_azim_deg = 200, sun = 1.0, sky = 0.35;
  bool shadow_bands = false;
};

sim::Scene base_scene(const sim::Scene& like, std::mt19937_64& rng, Lighting& light) {
  sim::Scene s;
  s.name = "eval";
  s.sidewalk = like.sidewalk;
  s.sidewalk.centerline_gcs = {{-40, 0}, {40, 0}};
  s.sidewalk.curb_side = +1;
  s.curb = like.curb;
  s.curb.gaps_s_m.clear();
  s.road_color = like.road_color;
  s.verge_color = like.verge_color;
  s.walls.push_back({{-40, -4.5}, {40, -4.5}, 6.0, 0.3, {0.62f, 0.58f, 0.52f}});
  std::uniform_real_distribution<double> u(0, 1);
  light.sun_elev_deg = 15 + 60 * u(rng);
  light.sun_azim_deg = 360 * u(rng);
  light.sun = u(rng) < 0.3 ? 0.45 : 1.0;  // a cloud over the sun in 30 % of frames
  light.sky = 0.35 * (0.8 + 0.4 * u(rng));
  s.light.sun_elevation_deg = light.sun_elev_deg;
  s.light.sun_azimuth_deg = light.sun_azim_deg;
  s.light.sun_irradiance = light.sun;
  s.light.sky_irradiance = light.sky;
  s.seed = rng();
  return s;
}

// Shadow bands across a ground point: thin tall slabs toward the sun, far enough not to stand in the window.
void add_shadow_casters(sim::Scene& s, const Lighting& light, const Vec2d& target_gcs, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const double az = light.sun_azim_deg * kPi / 180, el = light.sun_elev_deg * kPi / 180;
  const int n = 1 + static_cast<int>(u(rng) * 3);
  for (int k = 0; k < n; ++k) {
    const double h = 1.0 + 2.5 * u(rng);  // the height on the slab whose shadow lands on the target
    const double l = std::clamp(h / std::tan(el), 2.5, 9.0);
    const Vec2d c = target_gcs + l * Vec2d(std::cos(az), std::sin(az)) + (u(rng) - 0.5) * 1.5 * Vec2d(-std::sin(az), std::cos(az));
    const double half = 0.15 + 0.35 * u(rng);
    const Vec2d t(-std::sin(az), std::cos(az));
    s.walls.push_back({{c.x() - half * t.x(), c.y() - half * t.y()}, {c.x() + half * t.x(), c.y() + half * t.y()}, 8.0, 0.2, {0.5f, 0.5f, 0.5f}});
  }
}

sim::Pose2 pose_of(double x, double y, double h) { return {x, y, h}; }
Vec2d to_global(const sim::Pose2& p, const Vec2d& v) {
  const double c = std::cos(p.heading_rad), s = std::sin(p.heading_rad);
  return {p.x_m + c * v.x() - s * v.y(), p.y_m + s * v.x() + c * v.y()};
}

sim::Roi roi_of(std::initializer_list<vision::PixelWindow> ws) {
  sim::Roi r{1 << 30, 1 << 30, 0, 0};
  for (const auto& w : ws) {
    if (w.width() <= 0) continue;
    r.col0 = std::min(r.col0, w.col0); r.row0 = std::min(r.row0, w.row0);
    r.col1 = std::max(r.col1, w.col1); r.row1 = std::max(r.row1, w.row1);
  }
  if (r.col1 <= r.col0) return {0, 0, 1, 1};
  return r;
}

// Alg 4.2 with the camera's 2-frame delay: renders the ROI at the exposure in effect until the window's
// intensity is within Thr_Y of the learned value. Returns the captured frames it took (-1: gave up).
struct ExposureRun { int frames = 0; bool settled = false; float exposure_ms = 8; };
ExposureRun settle_exposure(SimSide& ss, sim::World& world, const sim::Pose2& pose, const sim::Roi& roi, const vision::PixelWindow& win,
                            float start_ms, double target_y, double tol_y) {
  constexpr int kLatency = 2;
  constexpr float kMin = 0.05f, kMax = 100.0f;
  vision::ExposureController ctl(kMin, kMax, target_y, tol_y);
  ctl.start(start_ms);
  float pipe[kLatency + 1];
  for (float& p : pipe) p = start_ms;  // pipe[0]: in effect now
  ExposureRun out;
  for (int f = 0; f < 20; ++f) {
    const float e = pipe[0];
    ss.renderer.render(world, pose, e, ss.frame++, ss.rgb, nullptr, roi);
    ++out.frames;
    const vision::WindowIntensity w = vision::window_intensity({ss.rgb.data(), 1600, 1200, 4800}, win);
    const auto step = ctl.update(e, w);
    if (std::getenv("GUIDEDOG_EVAL_EXPOSURE_LOG"))
      std::fprintf(stderr, "  exposure frame %d: %.3f ms mean %.1f sat %.3f -> state %d request %.3f %s\n", f, e, w.mean_y, w.saturated_frac,
                   static_cast<int>(step.state), step.request_ms, step.reason);
    out.exposure_ms = e;
    if (step.state == vision::ExposureController::State::settled) { out.settled = true; return out; }
    if (step.state == vision::ExposureController::State::gave_up) {
      if (std::getenv("GUIDEDOG_EVAL_EXPOSURE_LOG"))
        std::fprintf(stderr, "exposure gave up after %d frames at %.2f ms: %s (mean %.1f, saturated %.3f)\n", out.frames, e, step.reason, w.mean_y,
                     w.saturated_frac);
      return out;
    }
    for (int k = 0; k < kLatency; ++k) pipe[k] = pipe[k + 1];
    if (step.state == vision::ExposureController::State::adjusting) pipe[kLatency] = step.request_ms;
  }
  return out;
}

// A landmark found farther than this from the truth, or an obstacle reported farther than this from
// its footprint, is not its detection (the mission's landmark fix gate is 0.08 m + 1 % of the distance
// driven, at most 0.6 m; an obstacle so far off is often something else, or where the rays of its top
// edge meet the ground): counted as missed, and apart as misplaced.
constexpr double kMisplacedM = 0.3;

struct Stats {
  int frames_with = 0, detected = 0, misplaced = 0, frames_without = 0, false_pos = 0;
  std::vector<double> err_m;  // every found one's
  void found(double err) {
    err_m.push_back(err);
    (err <= kMisplacedM ? detected : misplaced) += 1;
  }
  nlohmann::json json_landmark() const {
    return {{"frames", frames_with + frames_without},
            {"frames_with", frames_with},
            {"frames_without", frames_without},
            {"detection_rate", frames_with ? static_cast<double>(detected) / frames_with : NAN},
            {"misplaced_rate", frames_with ? static_cast<double>(misplaced) / frames_with : NAN},
            {"false_positive_rate", frames_without ? static_cast<double>(false_pos) / frames_without : NAN},
            {"error_median_m", num(median(err_m))},
            {"error_p95_m", num(percentile(err_m, 0.95))}};
  }
};

struct Evaluator {
  const EvalPerceptionOptions& opt;
  sim::Scene like;
  VisionSide vs;
  SimSide ss;
  std::mt19937_64 rng;
  double target_y = 100, tol_y = 8;  // the learned environment intensity and Thr_Y of every task window
  int exposure_max = 0, exposure_runs = 0, exposure_failures = 0;
  float last_exposure = 8.0f;
  std::uniform_real_distribution<double> u{0, 1};

  explicit Evaluator(const EvalPerceptionOptions& o) : opt(o), rng(o.seed) {
    like = sim::load_scene(sim::resolve_scene_path(o.scene));
  }

  void calibrate() {
    if (!opt.calibration.empty()) {
      const vision::FileStatus fs = vision::load_calibration_or_previous(opt.calibration, vs.cal);
      if (!fs.ok) throw std::runtime_error(fs.reason);
    } else {
      // The calibration site, as the trainer does it (guidedog pano-calibrate), in-process.
      const sim::Scene site = sim::load_scene(sim::resolve_scene_path("calibration"));
      sim::World world(site);
      ss.renderer.render(world, site.start_pose, 8.0f, ss.frame++, ss.rgb);
      std::vector<vision::KnownPoint> survey;
      for (std::size_t i = 0; i < site.markers.size(); ++i)
        survey.push_back({static_cast<int>(i), -1, -1, site.markers[i].x_m, site.markers[i].y_m, site.markers[i].z_m});
      const vision::CalibrationResult r = vision::calibrate_from_leds({ss.rgb.data(), 1600, 1200, 4800}, survey, {});
      if (!r.ok) throw std::runtime_error("calibration from the calibration site failed: " + r.reason);
      vs.cal = r.cal;
    }
    if (vs.cal.width_px != 1600 || vs.cal.height_px != 1200) throw std::runtime_error("the evaluation renders 1600x1200: the calibration is for another size");
    vs.inv->build(vs.cal);
    vs.rays->build(*vs.inv, vs.cal);
  }

  // Exposure for a task window: from a random start in the camera's range for a third of the frames
  // (a fresh start), else from the last frame's exposure (the dog moving on).
  void expose(sim::World& world, const sim::Pose2& pose, const sim::Roi& roi, const vision::PixelWindow& win, float& exposure) {
    const float start = u(rng) < 0.33 ? static_cast<float>(0.05 * std::pow(2000.0, u(rng))) : last_exposure;
    const ExposureRun run = settle_exposure(ss, world, pose, roi, win, start, target_y, tol_y);
    ++exposure_runs;
    if (!run.settled) ++exposure_failures;
    else exposure_max = std::max(exposure_max, run.frames);
    exposure = run.exposure_ms;
    last_exposure = exposure;
  }

  void render(sim::World& world, const sim::Pose2& pose, float exposure, const sim::Roi& roi) {
    ss.renderer.render(world, pose, exposure, ss.frame++, ss.rgb, nullptr, roi);
  }
  vision::RgbView view() const { return {ss.rgb.data(), 1600, 1200, 4800}; }
  // GUIDEDOG_EVAL_DUMP=<kind>:<frame>[,<frame>...] writes each such frame's render region as eval_<kind>_<frame>.png, and
  // the whole frame as raw RGB (1600 x 1200 x 3 bytes, row-major; outside the region: earlier frames'
  // pixels) in eval_<kind>_<frame>.rgb, for a probe to run a detector on; for the obstacle detector also
  // eval_obstacle_<frame>_marked.png (dump_marked).
  static bool dump_wanted(const char* kind, int k) {
    const char* env = std::getenv("GUIDEDOG_EVAL_DUMP");
    if (!env) return false;
    const std::string e(env), prefix = std::string(kind) + ":";
    if (e.rfind(prefix, 0) != 0) return false;
    for (std::size_t at = prefix.size(); at < e.size();) {
      const std::size_t comma = std::min(e.find(',', at), e.size());
      if (e.substr(at, comma - at) == std::to_string(k)) return true;
      at = comma + 1;
    }
    return false;
  }
  void dump(const char* kind, int k, const sim::Roi& roi) const {
    if (!dump_wanted(kind, k)) return;
    cv::Mat img(1200, 1600, CV_8UC3, const_cast<std::uint8_t*>(ss.rgb.data()));
    cv::Mat bgr;
    cv::cvtColor(img(cv::Rect(roi.col0, roi.row0, std::min(1600, roi.col1) - roi.col0, std::min(1200, roi.row1) - roi.row0)), bgr, cv::COLOR_RGB2BGR);
    const std::string base = std::string("eval_") + kind + "_" + std::to_string(k);
    cv::imwrite(base + ".png", bgr);
    if (FILE* f = std::fopen((base + ".rgb").c_str(), "wb")) {
      std::fwrite(ss.rgb.data(), 1, ss.rgb.size(), f);
      std::fclose(f);
    }
  }
  // What the obstacle detector marked in this frame (its labels, non-zero after detect_obstacle) painted
  // red over Mirror A's obstacle window, and the point it reported as a white cross: where a cue ran
  // along a seam or stopped at a top edge shows at a glance (how session 29's two rules were found).
  void dump_marked(int k, const vision::PixelWindow& w, const vision::PerceptionBuffers& buf, const vision::ObstacleResult& r,
                   const vision::VehicleRayTable& rays) const {
    if (!dump_wanted("obstacle", k)) return;
    cv::Mat out(w.height(), w.width(), CV_8UC3);
    for (int row = 0; row < w.height(); ++row)
      for (int c = 0; c < w.width(); ++c) {
        const std::uint8_t* q = &ss.rgb[(static_cast<std::size_t>(w.row0 + row) * 1600 + static_cast<std::size_t>(w.col0 + c)) * 3];
        const bool m = buf.labels[static_cast<std::size_t>(row) * vision::PerceptionBuffers::kStride + c] != 0;
        out.at<cv::Vec3b>(row, c) = m ? cv::Vec3b(q[2] / 2, q[1] / 2, 255) : cv::Vec3b(q[2], q[1], q[0]);
      }
    if (r.status.found) {
      // The reported point back into the image through the ray table: the window pixel whose ground point
      // is nearest to it (a search, fine for a dump).
      int best_c = -1, best_r = -1;
      double best = 1e9;
      for (int row = 0; row < w.height(); ++row)
        for (int c = 0; c < w.width(); ++c) {
          Eigen::Vector2d g;
          if (!rays.ground_point(rays.index(w.col0 + c, w.row0 + row), g)) continue;
          const double d = (g - r.nearest_v).squaredNorm();
          if (d < best) best = d, best_c = c, best_r = row;
        }
      if (best_c >= 0) cv::drawMarker(out, {best_c, best_r}, cv::Scalar(255, 255, 255), cv::MARKER_CROSS, 15, 1);
    }
    cv::imwrite("eval_obstacle_" + std::to_string(k) + "_marked.png", out);
  }

  // A landmark somewhere 1-3 m from the dog where both mirrors see it from 0.1 to 1.2 m high (Mirror A
  // does not see behind the dog: its axis is slanted forward). Visibility is checked on the calibrated
  // projection, the way the map's windows are made.
  void landmark_pose(sim::Pose2& pose, Vec2d& lm_v, double radius_m) {
    // Where hydrants and light poles stand: on the sidewalk (the curb at +width/2, the verge beyond
    // -width/2), not on the road behind the curb, where the curb hides a hydrant's base from the camera
    // (those frames gave every range error above 12 cm before this).
    const double y_max = 0.5 * like.sidewalk.width_m - radius_m;
    for (int tries = 0; tries < 100000; ++tries) {
      if (tries % 200 == 0) pose = pose_of(-5 + 10 * u(rng), -0.6 + 1.2 * u(rng), (u(rng) - 0.5) * 0.6 + (u(rng) < 0.5 ? kPi : 0.0));
      const double d = 1.0 + 2.0 * u(rng);
      const double b = (20 + 100 * u(rng)) * kPi / 180 * (u(rng) < 0.5 ? -1 : 1);
      lm_v = {d * std::cos(b), d * std::sin(b)};
      if (std::abs(to_global(pose, lm_v).y()) <= y_max && seen_by_both(lm_v, radius_m)) return;
    }
    throw std::runtime_error("no landmark position seen by both mirrors");
  }
  bool seen_by_both(const Vec2d& c, double radius_m) {
    for (double z : {0.1, 1.2})
      for (double side : {-1.0, 1.0}) {
        const Vec2d dir = c.normalized();
        const Vec2d p = c + side * radius_m * Vec2d(-dir.y(), dir.x());
        for (vision::Mirror m : {vision::Mirror::a, vision::Mirror::b}) {
          Eigen::Vector3d q = vision::vehicle_to_mirror(vs.cal.mount, {p.x(), p.y(), z});
          if (m == vision::Mirror::b) q -= vision::focus_b_m(vs.cal.mount);
          double col = 0, row = 0;
          if (!vs.cal.ray_to_pixel(m, std::atan2(q.z(), std::hypot(q.x(), q.y())), std::atan2(q.y(), q.x()), col, row)) return false;
        }
      }
    return true;
  }
  Vec2d map_error() {
    const double r = 0.25 * std::sqrt(u(rng)), a = 2 * kPi * u(rng);
    return {r * std::cos(a), r * std::sin(a)};
  }

  Stats eval_poles() {
    Stats st;
    vision::PoleParams pp;
    const sim::LightPole proto = like.poles.empty() ? sim::LightPole{} : like.poles.front();
    pp.diameter_m = proto.diameter_m;
    for (int k = 0; k < 2 * opt.frames; ++k) {
      const bool with = k % 2 == 0;
      Lighting light;
      sim::Scene s = base_scene(like, rng, light);
      sim::Pose2 pose;
      Vec2d lm_v;
      landmark_pose(pose, lm_v, 0.5 * proto.diameter_m);
      const Vec2d lm_g = to_global(pose, lm_v);
      if (with) {
        sim::LightPole p = proto;
        p.pos_gcs = {lm_g.x(), lm_g.y()};
        s.poles.push_back(p);
      }
      if (u(rng) < 0.5) add_shadow_casters(s, light, lm_g, rng);
      sim::World world(s);
      const Vec2d expected_v = lm_v + map_error();
      const vision::EnvWindow win = vision::cylinder_window(vs.cal, expected_v, 0.5 * pp.diameter_m + 0.35, 0.15, 1.6);
      const double dist = (expected_v - vs.rays->focus_v[1].head<2>()).norm();
      pp.range_min_m = std::max(0.4, dist - 0.6);
      pp.range_max_m = dist + 0.6;
      const sim::Roi roi = roi_of({win.a, win.b});
      float e = 8;
      expose(world, pose, roi, win.a, e);
      render(world, pose, e, roi);
      const vision::PoleResult r = vision::detect_pole(view(), *vs.rays, win, pp, *vs.buf);
      dump("pole", k, roi);
      if (with) {
        ++st.frames_with;
        if (r.status.found) st.found((r.center_v - lm_v).norm());
      } else {
        ++st.frames_without;
        st.false_pos += r.status.found;
      }
      if (opt.verbose && with) {
        for (int m = 1; m <= 2; ++m) {
          const Vec2d f = vs.rays->focus_v[m].head<2>(), dv = lm_v - f;
          const double pc = std::atan2(dv.y(), dv.x()), hw = std::asin(0.5 * pp.diameter_m / dv.norm());
          const double* got = m == 1 ? r.bearing_a_rad : r.bearing_b_rad;
          std::fprintf(stderr, "   mirror %d: truth %.3f %.3f got %.3f %.3f deg\n", m, (pc - hw) * 180 / kPi, (pc + hw) * 180 / kPi, got[0] * 180 / kPi,
                       got[1] * 180 / kPi);
        }
      }
      if (opt.verbose)
        std::fprintf(stderr, "pole %d with=%d d=%.2f b=%.0f found=%d reason=%s err=%.3f diam=%.3f exp=%.2f winA=%dx%d winB=%dx%d\n", k, with,
                     lm_v.norm(), std::atan2(lm_v.y(), lm_v.x()) * 180 / kPi, r.status.found, vision::to_string(r.status.reason),
                     with ? (r.center_v - lm_v).norm() : 0.0, r.diameter_m, e, win.a.width(), win.a.height(), win.b.width(), win.b.height());
    }
    return st;
  }

  // The trainer's colour sample: pixels of one object class in a frame where it is known to be.
  // box: average each sample over its 5x5 neighbourhood (all of the class), as the curb detector sees it.
  bool sample_colour(sim::World& world, const sim::Pose2& pose, float exposure, sim::ObjectClass cls, const vision::PixelWindow& w,
                     vision::HueSatRange& out, bool box = false) {
    ss.renderer.render(world, pose, exposure, ss.frame++, ss.rgb, &ss.gt);
    std::vector<std::uint8_t> px;
    for (int r = w.row0; r < w.row1; ++r)
      for (int c = w.col0; c < w.col1; ++c) {
        const int i = r * 1600 + c;
        auto is = [&](int j) {
          return ss.gt.mirror[j] == 1 && ss.gt.object[j] < world.objects().size() && world.objects()[ss.gt.object[j]].cls == cls;
        };
        if (!is(i)) continue;
        if (!box) {
          px.insert(px.end(), ss.rgb.begin() + 3 * i, ss.rgb.begin() + 3 * i + 3);
          continue;
        }
        if (r < 2 || c < 2 || r + 2 >= 1200 || c + 2 >= 1600) continue;
        int sum[3] = {0, 0, 0};
        bool all = true;
        for (int dr = -2; dr <= 2 && all; ++dr)
          for (int dc = -2; dc <= 2; ++dc) {
            const int j = i + dr * 1600 + dc;
            if (!is(j)) { all = false; break; }
            for (int ch = 0; ch < 3; ++ch) sum[ch] += ss.rgb[3 * j + ch];
          }
        if (!all) continue;
        for (int ch = 0; ch < 3; ++ch) px.push_back(static_cast<std::uint8_t>(sum[ch] / 25));
      }
    return vision::learn_hue_sat(px, out, 12.0, 0.01);
  }

  Stats eval_hydrants(nlohmann::json& learned) {
    Stats st;
    vision::HydrantParams hp;
    const sim::Hydrant proto = like.hydrants.empty() ? sim::Hydrant{} : like.hydrants.front();
    hp.radius_m = 0.5 * proto.body_diameter_m;
    // Teaching (Alg 3.2 of §3.4.2): colour from a sample, then contour ranges from detections at several
    // poses with wide ranges, as the trainer moves the dog around the hydrant.
    {
      Lighting light;
      sim::Scene s = base_scene(like, rng, light);
      s.light.sun_elevation_deg = 50;
      s.light.sun_irradiance = 1.0;
      const sim::Pose2 pose{0, 0, 0};
      s.hydrants.push_back(proto);
      s.hydrants.back().pos_gcs = {1.8, 0.6};
      sim::World world(s);
      const vision::EnvWindow win = vision::cylinder_window(vs.cal, {1.8, 0.6}, 0.5, 0.0, 0.8);
      float e = 8;
      expose(world, pose, roi_of({win.a}), win.a, e);
      if (!sample_colour(world, pose, e, sim::ObjectClass::hydrant, win.a, hp.color)) throw std::runtime_error("hydrant colour sample too small");
      hp.s0 = std::max(0.05f, hp.color.s_min - 0.25f);
      hp.s1 = std::min(0.98f, hp.color.s_min + 0.3f);
      double om_lo = 1e9, om_hi = -1e9, eta_lo = 1e9, eta_hi = -1e9;
      vision::HydrantParams wide = hp;
      wide.omega_min_deg = -90; wide.omega_max_deg = 90; wide.eta_min = 0; wide.eta_max = 1e9;
      int ok = 0;
      std::vector<double> heights;
      for (int k = 0; k < 16; ++k) {
        const double d = 1.0 + 2.0 * k / 15.0, b = (30 + 120 * u(rng)) * kPi / 180 * (k % 2 ? 1 : -1);
        sim::Scene s2 = s;
        s2.hydrants.back().pos_gcs = {d * std::cos(b), d * std::sin(b)};
        sim::World w2(s2);
        const vision::EnvWindow w = vision::cylinder_window(vs.cal, {d * std::cos(b), d * std::sin(b)}, 0.3, 0.0, 0.8);
        render(w2, pose, e, roi_of({w.a, w.b}));
        const vision::HydrantResult r = vision::detect_hydrant(view(), *vs.rays, w, wide, *vs.buf);
        if (!r.status.found) continue;
        ++ok;
        om_lo = std::min(om_lo, r.omega_deg); om_hi = std::max(om_hi, r.omega_deg);
        eta_lo = std::min(eta_lo, r.eta); eta_hi = std::max(eta_hi, r.eta);
        heights.push_back(r.height_m);
      }
      if (ok < 4) throw std::runtime_error("hydrant teaching: too few detections to learn the contour");
      hp.omega_min_deg = om_lo - 10; hp.omega_max_deg = om_hi + 10;
      hp.eta_min = eta_lo * 0.7; hp.eta_max = eta_hi * 1.4;
      const double h_med = median(heights);
      hp.height_min_m = 0.75 * h_med;
      hp.height_max_m = 1.25 * h_med;
      learned = {{"h_min_deg", hp.color.h_min_deg}, {"h_max_deg", hp.color.h_max_deg}, {"s_min", hp.color.s_min}, {"s_max", hp.color.s_max},
                 {"s0", hp.s0}, {"s1", hp.s1}, {"omega_deg", {hp.omega_min_deg, hp.omega_max_deg}}, {"eta", {hp.eta_min, hp.eta_max}},
                 {"height_m", {hp.height_min_m, hp.height_max_m}}};
    }
    for (int k = 0; k < 2 * opt.frames; ++k) {
      const bool with = k % 2 == 0;
      Lighting light;
      sim::Scene s = base_scene(like, rng, light);
      sim::Pose2 pose;
      Vec2d lm_v;
      landmark_pose(pose, lm_v, hp.radius_m + 0.06);
      const Vec2d lm_g = to_global(pose, lm_v);
      if (with) {
        s.hydrants.push_back(proto);
        s.hydrants.back().pos_gcs = {lm_g.x(), lm_g.y()};
      }
      if (u(rng) < 0.5) add_shadow_casters(s, light, lm_g, rng);
      sim::World world(s);
      const Vec2d expected_v = lm_v + map_error();
      const vision::EnvWindow win = vision::cylinder_window(vs.cal, expected_v, hp.radius_m + 0.35, 0.0, 0.8);
      const sim::Roi roi = roi_of({win.a, win.b});
      float e = 8;
      expose(world, pose, roi, win.a, e);
      render(world, pose, e, roi);
      dump("hydrant", k, roi);
      const vision::HydrantResult r = vision::detect_hydrant(view(), *vs.rays, win, hp, *vs.buf);
      if (with) {
        ++st.frames_with;
        if (r.status.found) st.found((r.center_v - lm_v).norm());
      } else {
        ++st.frames_without;
        st.false_pos += r.status.found;
      }
      if (opt.verbose)
        std::fprintf(stderr, "hydrant %d with=%d d=%.2f y_gcs=%.2f found=%d reason=%s err=%.3f (range %+.3f, across %+.3f) omega=%.1f eta=%.2f s=%.2f height=%.2f\n",
                     k, with, lm_v.norm(), lm_g.y(), r.status.found, vision::to_string(r.status.reason), with ? (r.center_v - lm_v).norm() : 0.0,
                     with ? r.center_v.norm() - lm_v.norm() : 0.0,
                     with ? lm_v.norm() * std::remainder(std::atan2(r.center_v.y(), r.center_v.x()) - std::atan2(lm_v.y(), lm_v.x()), 2 * M_PI) : 0.0,
                     r.omega_deg, r.eta, r.s_min_used, r.height_m);
    }
    return st;
  }

  // A found curb line farther than these from the true one is not the curb's detection (counted apart
  // as misplaced; its errors stay in the medians).
  static constexpr double kCurbMisplacedM = 0.10, kCurbMisplacedDeg = 5.0;
  nlohmann::json eval_curb() {
    vision::CurbWindowSpec spec;  // left side, 0.9-2.5 m ahead, 0.15-1.9 m out
    vs.grid->build(vs.cal, spec);
    vision::PixelWindow gwin = vision::ground_window(vs.cal, spec.x0_m, spec.x1_m, spec.lat0_m, spec.lat1_m);
    // Mirror B's view of the grid too: the gray curb's height check compares the two mirrors.
    const sim::Roi roi = roi_of({gwin, vs.grid->window_b()});
    struct Colour { const char* name; sim::Rgb rgb; };
    const Colour colours[] = {{"red", like.curb.color}, {"gray", {0.48f, 0.48f, 0.47f}}, {"yellow", {0.75f, 0.62f, 0.08f}}};
    nlohmann::json by;
    std::vector<double> all_h, all_d;
    int all_vis = 0, all_det = 0, all_misplaced = 0, gap_frames = 0, gap_false = 0;
    const double edge_y = 0.5 * like.sidewalk.width_m;  // inner face of the curb, GCS (centre line y = 0)
    for (const Colour& col : colours) {
      vision::CurbParams cp;
      cp.face_reach = opt.curb_face_reach;
      // Teaching: the trainer points at the curb once in good light.
      {
        Lighting light;
        sim::Scene s = base_scene(like, rng, light);
        s.curb.color = col.rgb;
        s.light.sun_elevation_deg = 55;
        s.light.sun_irradiance = 1.0;
        sim::World world(s);
        const sim::Pose2 pose{0, 0, 0};
        float e = 8;
        expose(world, pose, roi, gwin, e);
        if (!sample_colour(world, pose, e, sim::ObjectClass::curb, gwin, cp.color, true)) throw std::runtime_error("curb colour sample too small");
        // And its brightness over the sidewalk's, from the same frame (the trainer's two samples).
        double sum_c = 0, sum_s = 0;
        long n_c = 0, n_s = 0;
        for (int r = gwin.row0; r < gwin.row1; ++r)
          for (int c = gwin.col0; c < gwin.col1; ++c) {
            const int i = r * 1600 + c;
            if (ss.gt.mirror[i] != 1 || ss.gt.object[i] >= world.objects().size()) continue;
            const sim::ObjectClass cls = world.objects()[ss.gt.object[i]].cls;
            const double in = ss.rgb[3 * i] + ss.rgb[3 * i + 1] + ss.rgb[3 * i + 2];
            if (cls == sim::ObjectClass::curb) { sum_c += in; ++n_c; }
            if (cls == sim::ObjectClass::sidewalk) { sum_s += in; ++n_s; }
          }
        // Only for a gray curb (no hue to tell it from the road); the ratio moves with the sun on the
        // curb's face, hence the wide range.
        if (cp.color.any_hue && n_c > 0 && n_s > 0 && sum_s > 0) {
          const double ratio = (sum_c / n_c) / (sum_s / n_s);
          cp.intensity_ratio_min = static_cast<float>(0.7 * ratio);
          cp.intensity_ratio_max = static_cast<float>(1.6 * ratio);
        }
      }
      std::vector<double> herr, derr;
      int vis = 0, det = 0, c_gap = 0, c_gap_false = 0, c_misplaced = 0;
      const int n = std::max(1, opt.frames / 3 + (opt.frames % 3 ? 1 : 0));
      for (int k = 0; k < n + n / 4; ++k) {
        const bool gap = k >= n;  // the last quarter: the curb has a gap over the whole window
        Lighting light;
        sim::Scene s = base_scene(like, rng, light);
        s.curb.color = col.rgb;
        // Vehicle centre to the inner curb line 0.3-1.5 m, heading +-10 deg to it, the line inside the
        // window's lateral range over its whole length (else the curb is not "visible" to this task).
        double dist = 0, head = 0;
        for (int tries = 0; tries < 1000; ++tries) {
          dist = 0.3 + 1.2 * u(rng);
          head = (u(rng) - 0.5) * 20 * kPi / 180;
          const double lat_near = (dist - spec.x0_m * std::sin(head)) / std::cos(head), lat_far = (dist - spec.x1_m * std::sin(head)) / std::cos(head);
          if (std::min(lat_near, lat_far) > spec.lat0_m + 0.05 && std::max(lat_near, lat_far) < spec.lat1_m - 0.05) break;
        }
        const sim::Pose2 pose{-5 + 10 * u(rng), edge_y - dist, head};
        if (gap) s.curb.gaps_s_m.push_back({pose.x_m + 40 - 1.0, pose.x_m + 40 + 4.5});
        if (u(rng) < 0.5) add_shadow_casters(s, light, to_global(pose, {1.6, 0.8}), rng);
        sim::World world(s);
        float e = 8;
        expose(world, pose, roi, gwin, e);
        render(world, pose, e, roi);
        const vision::CurbResult r = vision::detect_curb(view(), *vs.grid, cp, *vs.curb_scratch);
        dump((std::string("curb_") + col.name).c_str(), k, roi);
        // Truth: the line y_G = edge_y in the vehicle frame.
        const double true_heading = -pose.heading_rad;
        const double true_dist = edge_y - pose.y_m;
        if (gap) {
          ++gap_frames;
          gap_false += r.status.found;
          ++c_gap;
          c_gap_false += r.status.found;
        } else {
          ++vis;
          if (r.status.found) {
            const double eh = std::abs(std::remainder(r.heading_rad - true_heading, kPi)) * 180 / kPi, ed = std::abs(r.distance_m - true_dist);
            herr.push_back(eh);
            derr.push_back(ed);
            // A line far off the curb is another line (a gap's edge, a shadow's): not the curb found.
            const bool placed = ed <= kCurbMisplacedM && eh <= kCurbMisplacedDeg;
            det += placed;
            c_misplaced += !placed;
          }
        }
        // The errors only for a line found (a result not found holds zeros, which read as minus the truth).
        if (opt.verbose && r.status.found)
          std::fprintf(stderr, "curb %s %d gap=%d found=1 reason=%s truth %.2f m %.1f deg dh=%.2f deg dd=%.3f m pts=%d inl=%d bound=%.3f step=%.2f flat_refused=%d\n", col.name,
                       k, gap, vision::to_string(r.status.reason), true_dist, true_heading * 180 / kPi, (r.heading_rad - true_heading) * 180 / kPi,
                       r.distance_m - true_dist, r.points, r.inliers, r.s_bound, r.step_share, r.flat_refused);
        else if (opt.verbose)
          std::fprintf(stderr, "curb %s %d gap=%d found=0 reason=%s truth %.2f m %.1f deg pts=%d inl=%d flat_refused=%d\n", col.name, k, gap,
                       vision::to_string(r.status.reason), true_dist, true_heading * 180 / kPi, r.points, r.inliers, r.flat_refused);
      }
      by[col.name] = {{"frames", vis},
                      {"detection_rate", vis ? static_cast<double>(det) / vis : NAN},
                      {"misplaced_rate", vis ? static_cast<double>(c_misplaced) / vis : NAN},
                      {"heading_error_median_deg", num(median(herr))},
                      {"distance_error_median_m", num(median(derr))},
                      {"gap_frames", c_gap},
                      {"gap_false_detection_rate", c_gap ? static_cast<double>(c_gap_false) / c_gap : NAN},
                      {"learned", {{"h_min_deg", cp.color.h_min_deg}, {"h_max_deg", cp.color.h_max_deg}, {"any_hue", cp.color.any_hue},
                                   {"s_min", cp.color.s_min}, {"s_max", cp.color.s_max},
                                   {"intensity_ratio", {cp.intensity_ratio_min, cp.intensity_ratio_max}}}}};
      all_vis += vis;
      all_det += det;
      all_misplaced += c_misplaced;
      all_h.insert(all_h.end(), herr.begin(), herr.end());
      all_d.insert(all_d.end(), derr.begin(), derr.end());
    }
    return {{"frames", all_vis},
            {"detection_rate", all_vis ? static_cast<double>(all_det) / all_vis : NAN},
            {"misplaced_rate", all_vis ? static_cast<double>(all_misplaced) / all_vis : NAN},
            {"heading_error_median_deg", num(median(all_h))},
            {"distance_error_median_m", num(median(all_d))},
            {"gap_frames", gap_frames},
            {"gap_false_detection_rate", gap_frames ? static_cast<double>(gap_false) / gap_frames : NAN},
            {"by_colour", by}};
  }

  nlohmann::json eval_obstacles() {
    // The obstacle window of thesis §6.2: 0.8-3 m ahead, 1.6 m wide; the ground matching table built
    // from the calibration once.
    const vision::GroundRect rect{0.8, 3.0, 0.8};
    const vision::PixelWindow ow = vision::obstacle_window(vs.cal, rect.near_m, rect.far_ext_m, rect.half_width_m * rect.far_ext_m / rect.far_m);
    vs.gm->reset(ow);
    vision::build_geometric(vs.cal, *vs.gm);
    vs.lut->build(*vs.gm, *vs.rays, rect);
    // Mirror B's part of the window, for the render ROI.
    vision::PixelWindow bw{1 << 30, 1 << 30, 0, 0};
    for (int r = ow.row0; r < ow.row1; r += 4)
      for (int c = ow.col0; c < ow.col1; c += 4) {
        double bc = 0, br = 0;
        if (!vs.gm->lookup(c, r, bc, br)) continue;
        bw.col0 = std::min(bw.col0, static_cast<int>(bc) - 2); bw.row0 = std::min(bw.row0, static_cast<int>(br) - 2);
        bw.col1 = std::max(bw.col1, static_cast<int>(bc) + 3); bw.row1 = std::max(bw.row1, static_cast<int>(br) + 3);
      }
    const sim::Roi roi = roi_of({ow, bw});
    vision::ObstacleParams op;
    op.parallax_cue = opt.obstacle_parallax;
    op.edge_cue = !opt.obstacle_no_edges;
    op.standing_low = opt.obstacle_standing_low;
    // The route's curb colour, learned as teaching does (the curb evaluation's sample), which the hue
    // growth keeps off. From a copy of the random stream and with the frame counter put back, so that
    // the obstacle frames are those of an evaluation without it.
    if (!opt.obstacle_no_curb_colour) {
      auto rng_copy = rng;
      const std::uint32_t frame = ss.frame;
      Lighting light;
      sim::Scene s = base_scene(like, rng_copy, light);
      s.light.sun_elevation_deg = 55;
      s.light.sun_irradiance = 1.0;
      sim::World world(s);
      const vision::CurbWindowSpec spec;
      const vision::PixelWindow gwin = vision::ground_window(vs.cal, spec.x0_m, spec.x1_m, spec.lat0_m, spec.lat1_m);
      const float e = settle_exposure(ss, world, {0, 0, 0}, roi_of({gwin}), gwin, 8, target_y, tol_y).exposure_ms;
      if (!sample_colour(world, {0, 0, 0}, e, sim::ObjectClass::curb, gwin, op.curb_colour, true)) throw std::runtime_error("curb colour sample too small");
      ss.frame = frame;
    }
    int with = 0, det = 0, without = 0, fa = 0, shadow_frames = 0, shadow_fa = 0;
    std::array<int, 4> bin_with{}, bin_det{};
    std::vector<double> err, ext_err, side_wide;
    int narrow = 0, misplaced = 0, found = 0, too_far = 0;
    const sim::Rgb palette[] = {{0.1f, 0.25f, 0.6f}, {0.6f, 0.3f, 0.1f}, {0.15f, 0.45f, 0.15f}, {0.7f, 0.7f, 0.65f}, {0.08f, 0.08f, 0.09f}, {0.55f, 0.1f, 0.4f}};
    for (int k = 0; k < 2 * opt.frames; ++k) {
      const bool has = k % 2 == 0;
      Lighting light;
      sim::Scene s = base_scene(like, rng, light);
      const sim::Pose2 pose{-5 + 10 * u(rng), -0.15 + 0.3 * u(rng), (u(rng) - 0.5) * 20 * kPi / 180};
      Vec2d truth_v(0, 0);
      // The footprint in the vehicle frame: the error is the reported point's distance from it.
      bool is_box = false;
      double height_m = 0;
      int colour_index = -1;
      Vec2d fp_lo(0, 0), fp_hi(0, 0), fp_c(0, 0);
      double fp_r = 0;
      if (has) {
        // A box or a bin whose nearest point is 0.5-2.5 m ahead, within the window's width.
        const double near = 0.5 + 2.0 * u(rng), lat = (u(rng) - 0.5) * 0.8;
        colour_index = static_cast<int>(u(rng) * 6) % 6;
        const sim::Rgb col = palette[colour_index];
        if (u(rng) < 0.6) {
          sim::Box b;
          b.length_m = 0.2 + 0.4 * u(rng);
          b.width_m = 0.2 + 0.5 * u(rng);
          b.height_m = 0.1 + 0.7 * u(rng);
          height_m = b.height_m;
          b.color = col;
          b.yaw_rad = pose.heading_rad;  // square to the dog: the nearest face is at `near`
          b.pos_gcs = {0, 0};
          const Vec2d c = to_global(pose, {near + 0.5 * b.length_m, lat});
          b.pos_gcs = {c.x(), c.y()};
          s.boxes.push_back(b);
          truth_v = {near, lat};
          is_box = true;
          fp_lo = {near, lat - 0.5 * b.width_m};
          fp_hi = {near + b.length_m, lat + 0.5 * b.width_m};
        } else {
          sim::Bin b;
          b.diameter_m = 0.3 + 0.3 * u(rng);
          b.height_m = 0.1 + 0.8 * u(rng);
          height_m = b.height_m;
          b.color = col;
          const Vec2d c_v(near + 0.5 * b.diameter_m, lat);
          const Vec2d c = to_global(pose, c_v);
          b.pos_gcs = {c.x(), c.y()};
          s.bins.push_back(b);
          truth_v = c_v - 0.5 * b.diameter_m * c_v.normalized();  // nearest point of the circle to the vehicle centre
          fp_c = c_v;
          fp_r = 0.5 * b.diameter_m;
        }
      } else {
        // Flat things that must not count: painted stripes and a flush sewer cover, now and then.
        if (u(rng) < 0.4) {
          const Vec2d a = to_global(pose, {0.9 + 1.8 * u(rng), -1.0}), b = to_global(pose, {0.9 + 1.8 * u(rng), 1.0});
          s.markings.push_back({{a.x(), a.y()}, {b.x(), b.y()}, 0.1 + 0.2 * u(rng), {0.85f, 0.8f, 0.2f}});
        }
        if (u(rng) < 0.2) {
          const Vec2d c = to_global(pose, {1.2 + 1.4 * u(rng), (u(rng) - 0.5) * 0.6});
          sim::SewerCover sc;
          sc.pos_gcs = {c.x(), c.y()};
          sc.handle_height_m = 0.0;  // flush: the raised-handle kind is a fixed obstacle learned by hand
          s.sewers.push_back(sc);
        }
      }
      const bool shadows = u(rng) < 0.6;
      if (shadows) add_shadow_casters(s, light, to_global(pose, {1.8, 0.0}), rng);
      sim::World world(s);
      float e = 8;
      expose(world, pose, roi, ow, e);
      render(world, pose, e, roi);
      const vision::ObstacleResult r = vision::detect_obstacle(view(), *vs.rays, *vs.lut, op, *vs.buf);
      dump("obstacle", k, roi);
      dump_marked(k, vs.lut->window(), *vs.buf, r, *vs.rays);
      if (opt.verbose && k == 0)
        std::fprintf(stderr, "obstacle window A %d,%d-%d,%d B %d,%d-%d,%d lut %d entries\n", ow.col0, ow.row0, ow.col1, ow.row1, bw.col0, bw.row0, bw.col1,
                     bw.row1, vs.lut->entries());
      double e_fp = 0;  // the found point's distance from the footprint (the verbose line's err)
      if (has) {
        ++with;
        const int bin = std::clamp(static_cast<int>((truth_v.x() - 0.5) / 0.5), 0, 3);  // 0.5-1, 1-1.5, 1.5-2, 2-2.5 m ahead
        ++bin_with[bin];
        if (r.status.found) {
          const Vec2d q = r.nearest_v;
          // Distance to the footprint's outline (a point inside, on the top face, is as wrong as its depth).
          if (is_box) {
            const bool inside = q.x() > fp_lo.x() && q.x() < fp_hi.x() && q.y() > fp_lo.y() && q.y() < fp_hi.y();
            e_fp = inside ? std::min({q.x() - fp_lo.x(), fp_hi.x() - q.x(), q.y() - fp_lo.y(), fp_hi.y() - q.y()})
                          : (q.cwiseMax(fp_lo).cwiseMin(fp_hi) - q).norm();
          } else {
            e_fp = std::abs((q - fp_c).norm() - fp_r);
          }
          err.push_back(e_fp);
          // Found, but more than kMisplacedM from the footprint (something else, often farther than the
          // obstacle itself: the dog would drive on toward it): counted as a miss and apart.
          const bool placed = e_fp <= kMisplacedM;
          det += placed;
          bin_det[bin] += placed;
          misplaced += !placed;
          // Placed on the footprint, but on its far side: more than kMisplacedM farther ahead than its
          // nearest point (the footprint distance does not see it; the dog would think it has more room).
          // Only where that point lies in the window (nearer, the window's edge is as near as it can say).
          too_far += placed && truth_v.x() >= vision::GroundRect{}.near_m && q.x() - truth_v.x() > kMisplacedM;
          // How far across the way it reaches: the footprint's lateral extent inside the corridor against the
          // bottom points farthest left and right. Narrower than the truth is the dangerous direction.
          const double half = 0.8;
          const double t_lo = std::max(-half, is_box ? fp_lo.y() : fp_c.y() - fp_r), t_hi = std::min(half, is_box ? fp_hi.y() : fp_c.y() + fp_r);
          const double under = std::max(r.right_v.y() - t_lo, t_hi - r.left_v.y());
          ext_err.push_back(std::max(std::abs(r.right_v.y() - t_lo), std::abs(r.left_v.y() - t_hi)));
          // Each side that lies inside the window: how much wider than the truth (negative: narrower), so
          // that a bias of the edges shows apart from their scatter.
          if (t_lo > -half + 0.05) side_wide.push_back(t_lo - r.right_v.y());
          if (t_hi < half - 0.05) side_wide.push_back(r.left_v.y() - t_hi);
          narrow += under > 0.05;
          ++found;
        }
      } else {
        ++without;
        fa += r.status.found;
        if (shadows) { ++shadow_frames; shadow_fa += r.status.found; }
      }
      if (opt.verbose)
        std::fprintf(stderr, "obstacle %d has=%d found=%d reason=%s err=%.3f seeds=%d standing=%d edge=%d area=%d near=(%.2f %.2f) truth=(%.2f %.2f) y %.2f..%.2f truth %.2f..%.2f h=%.2f %s colour=%d\n", k,
                     has, r.status.found, vision::to_string(r.status.reason), e_fp, r.seed_area, r.standing_area, r.edge_area, r.area,
                     r.nearest_v.x(), r.nearest_v.y(), truth_v.x(), truth_v.y(), r.right_v.y(), r.left_v.y(),
                     is_box ? fp_lo.y() : fp_c.y() - fp_r, is_box ? fp_hi.y() : fp_c.y() + fp_r, height_m, is_box ? "box" : "bin", colour_index);
    }
    return {{"frames", with + without},
            {"frames_with", with},
            {"frames_without", without},
            {"detection_rate", with ? static_cast<double>(det) / with : NAN},
            {"misplaced_rate", with ? static_cast<double>(misplaced) / with : NAN},
            {"placed_too_far_rate", with ? static_cast<double>(too_far) / with : NAN},
            {"false_alarm_rate", without ? static_cast<double>(fa) / without : NAN},
            {"shadow_frames_without", shadow_frames},
            {"shadow_false_alarm_rate", shadow_frames ? static_cast<double>(shadow_fa) / shadow_frames : NAN},
            {"error_median_m", num(median(err))},
            {"extent_error_median_m", num(median(ext_err))},
            {"extent_error_p95_m", num(percentile(ext_err, 0.95))},
            {"extent_narrow_rate", found ? static_cast<double>(narrow) / found : NAN},
            {"side_wider_median_m", num(median(side_wide))},
            {"side_wider_p05_m", num(percentile(side_wide, 0.05))},
            {"detection_rate_by_distance", {{"0.5-1.0_m", bin_with[0] ? static_cast<double>(bin_det[0]) / bin_with[0] : NAN},
                                            {"1.0-1.5_m", bin_with[1] ? static_cast<double>(bin_det[1]) / bin_with[1] : NAN},
                                            {"1.5-2.0_m", bin_with[2] ? static_cast<double>(bin_det[2]) / bin_with[2] : NAN},
                                            {"2.0-2.5_m", bin_with[3] ? static_cast<double>(bin_det[3]) / bin_with[3] : NAN}}}};
  }
};
}  // namespace

int eval_perception(const EvalPerceptionOptions& o) {
  if (o.frames < 1) throw std::runtime_error("--frames must be at least 1");
  Evaluator ev(o);
  ev.calibrate();
  nlohmann::json out;
  nlohmann::json learned;
  const bool all = o.only.empty();
  if (all || o.only == "light_pole") out["light_pole"] = ev.eval_poles().json_landmark();
  if (all || o.only == "hydrant") {
    out["hydrant"] = ev.eval_hydrants(learned).json_landmark();
    out["hydrant"]["learned"] = learned;
  }
  if (all || o.only == "curb") out["curb"] = ev.eval_curb();
  if (all || o.only == "obstacle") out["obstacle"] = ev.eval_obstacles();
  out["exposure"] = {{"frames_to_converge_max", ev.exposure_max}, {"runs", ev.exposure_runs}, {"gave_up", ev.exposure_failures},
                     {"latency_frames", 2}, {"target_y", ev.target_y}, {"thr_y", ev.tol_y}};
  out["frames"] = {{"light_pole", out.contains("light_pole") ? out["light_pole"]["frames"] : nlohmann::json(0)},
                   {"hydrant", out.contains("hydrant") ? out["hydrant"]["frames"] : nlohmann::json(0)},
                   {"curb", out.contains("curb") ? out["curb"]["frames"] : nlohmann::json(0)},
                   {"obstacle", out.contains("obstacle") ? out["obstacle"]["frames"] : nlohmann::json(0)}};
  out["scene"] = o.scene;
  out["seed"] = o.seed;
  out["obstacle_parallax"] = o.obstacle_parallax;
  out["curb_face_reach"] = o.curb_face_reach;
  out["obstacle_edges"] = !o.obstacle_no_edges;
  out["obstacle_standing_low"] = o.obstacle_standing_low;
  out["obstacle_curb_colour"] = !o.obstacle_no_curb_colour;
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

}  // namespace gd::firmware
