// The per-frame vision work of the loop; see perception.hpp.
#include "perception.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "vision/color_kernels.hpp"
#include "vision/ground_matching.hpp"

namespace gd::firmware {

namespace {
// A learned colour of the map as the detectors take it.
vision::HueSatRange hue_sat_range(const mission::ColourParams& c) { return {c.h_min_deg, c.h_max_deg, c.s_min, c.s_max, c.any_hue}; }
}  // namespace

Perception::Perception(const vision::PanoCalibration& cal, int curb_side, hal::ExposureRange range)
    : cal_(cal), side_(curb_side >= 0 ? 1 : -1), range_(range), ctl_(range.min_ms, range.max_ms, 100, 8) {
  if (cal.width_px > vision::kMaxImageWidth || cal.height_px > vision::kMaxImageHeight)
    throw std::runtime_error("the calibration's image is larger than the tables hold");
  inv_ = std::make_unique<vision::InversePanoTable>();
  rays_ = std::make_unique<vision::VehicleRayTable>();
  buf_ = std::make_unique<vision::PerceptionBuffers>();
  gm_ = std::make_unique<vision::GroundMatchTable>();
  lut_ = std::make_unique<vision::GroundMatchLut>();
  grid_ = std::make_unique<vision::CurbGrid>();
  scratch_ = std::make_unique<vision::CurbScratch>();
  samples_ = std::make_unique<std::array<std::uint8_t, 3 * 8192>>();
  inv_->build(cal_);
  rays_->build(*inv_, cal_);
  const vision::GroundRect rect;
  gm_->reset(vision::obstacle_window(cal_, rect.near_m, rect.far_ext_m, rect.half_width_m * rect.far_ext_m / rect.far_m));
  vision::build_geometric(cal_, *gm_);
  lut_->build(*gm_, *rays_, rect);
  build_curb_side();
  debug_ = std::getenv("GUIDEDOG_VISION_DEBUG") != nullptr;
}

void Perception::set_curb_side(int curb_side) {
  const int side = curb_side >= 0 ? 1 : -1;
  if (side == side_) return;
  side_ = side;
  build_curb_side();
}

void Perception::build_curb_side() {
  // The curb grid and the ground window lie on the curb's side (fixed tables: rebuilt in place).
  vision::CurbWindowSpec spec;
  spec.side = side_;
  grid_->build(cal_, spec);
  ground_win_ = side_ > 0 ? vision::ground_window(cal_, spec.x0_m, spec.x1_m, spec.lat0_m, spec.lat1_m)
                          : vision::ground_window(cal_, spec.x0_m, spec.x1_m, -spec.lat1_m, -spec.lat0_m);
  ground_win_ = vision::clip_window(ground_win_, cal_.width_px, cal_.height_px);
}

// The trainer says how far the curb is; its colour is what lies just beyond that on the ground grid
// (the curb's face and top), the sidewalk's brightness what lies well inside.
void Perception::learn_curb_colour(const vision::RgbView& img, double lateral_m, mission::PerceptionResult& out) {
  const vision::CurbWindowSpec& s = grid_->spec();
  std::size_t n = 0;
  double sum_c = 0, sum_s = 0;
  long n_c = 0, n_s = 0;
  auto box_mean = [&](std::int32_t p, int rgb[3]) {
    const int col = p % img.width_px, row = p / img.width_px;
    if (col < 2 || row < 2 || col + 2 >= img.width_px || row + 2 >= img.height_px) return false;
    rgb[0] = rgb[1] = rgb[2] = 0;
    for (int dr = -2; dr <= 2; ++dr)
      for (int dc = -2; dc <= 2; ++dc) {
        const std::uint8_t* q = img.at(col + dc, row + dr);
        rgb[0] += q[0]; rgb[1] += q[1]; rgb[2] += q[2];
      }
    for (int k = 0; k < 3; ++k) rgb[k] /= 25;
    return true;
  };
  for (int r = 0; r < grid_->rows(); ++r) {
    const double x = s.x0_m + r * s.dx_m;
    if (x < 1.2 || x > 2.2) continue;
    for (int c = 0; c < grid_->cols(); ++c) {
      const double lat = s.lat0_m + c * s.dlat_m;
      const std::int32_t p = grid_->pixel(r, c);
      if (p < 0) continue;
      int rgb[3];
      if (lat > lateral_m + 0.03 && lat < lateral_m + 0.25 && n + 3 <= samples_->size()) {
        if (!box_mean(p, rgb)) continue;
        for (int k = 0; k < 3; ++k) (*samples_)[n++] = static_cast<std::uint8_t>(rgb[k]);
        sum_c += rgb[0] + rgb[1] + rgb[2];
        ++n_c;
      } else if (lat > 0.3 && lat < lateral_m - 0.15) {
        if (!box_mean(p, rgb)) continue;
        sum_s += rgb[0] + rgb[1] + rgb[2];
        ++n_s;
      }
    }
  }
  vision::HueSatRange hs;
  if (n < 3 * 40 || !vision::learn_hue_sat(std::span<const std::uint8_t>(samples_->data(), n), hs, 12.0, 0.01)) return;
  out.colour_learned = true;
  out.curb_colour = {hs.h_min_deg, hs.h_max_deg, hs.s_min, hs.s_max, hs.any_hue, 0, 1};
  if (hs.any_hue && n_c > 0 && n_s > 0 && sum_s > 0) {
    // A gray curb: only its brightness over the sidewalk's tells it from the road through a gap.
    const double ratio = (sum_c / n_c) / (sum_s / n_s);
    out.curb_ratio_min = static_cast<float>(0.7 * ratio);
    out.curb_ratio_max = static_cast<float>(1.6 * ratio);
  }
}

void Perception::process(const hal::FrameView& f, const mission::PerceptionRequest& req, mission::PerceptionResult& out, float& exposure_request_ms) {
  ++n_.frames;
  exposure_request_ms = 0;
  out = {};
  out.frame = f.sequence;
  out.t_ms = f.timestamp_us / 1000;
  out.exposure_ms = f.exposure_ms;
  const vision::RgbView img{f.rgb, f.width_px, f.height_px, f.stride_bytes};
  // The landmark's windows, from where the map puts it (widened by the pose's uncertainty).
  vision::EnvWindow lwin;
  const bool hydrant = req.landmark == mission::LandmarkKind::hydrant;
  if (req.landmark != mission::LandmarkKind::none) {
    const Eigen::Vector2d c(req.landmark_expected_v.x, req.landmark_expected_v.y);
    lwin = hydrant ? vision::cylinder_window(cal_, c, req.landmark_radius_m + 0.35, 0.0, 0.8)
                   : vision::cylinder_window(cal_, c, req.landmark_radius_m + 0.35, 0.15, 1.6);
  }
  // Dynamic exposure on the request's window (Alg 4.2), or the trainer's fixed one.
  const vision::PixelWindow ewin = req.expose_landmark && lwin.a.width() > 0 ? lwin.a : ground_win_;
  const vision::WindowIntensity wi = vision::window_intensity(img, ewin);
  out.window_intensity = static_cast<float>(wi.mean_y);
  if (req.manual_exposure_ms > 0) {
    out.exposure_settled = true;
    if (std::abs(f.exposure_ms - req.manual_exposure_ms) > 1e-3f) exposure_request_ms = req.manual_exposure_ms;
    settled_ = false;
  } else {
    if (req.expose_landmark != ctl_landmark_ || req.target_intensity != ctl_target_ || req.thr_y != ctl_tol_) {
      ctl_ = vision::ExposureController(range_.min_ms, range_.max_ms, req.target_intensity, req.thr_y);
      ctl_.start(f.exposure_ms);
      ctl_landmark_ = req.expose_landmark;
      ctl_target_ = req.target_intensity;
      ctl_tol_ = req.thr_y;
      settled_ = false;
    }
    if (settled_ && std::abs(wi.mean_y - req.target_intensity) > 2.0 * req.thr_y) {
      settled_ = false;  // the light changed (a cloud, shade): adjust again
      ctl_.start(f.exposure_ms);
    }
    if (!settled_) {
      const vision::ExposureController::Step st = ctl_.update(f.exposure_ms, wi);
      if (st.state == vision::ExposureController::State::settled) settled_ = true;
      else if (st.state == vision::ExposureController::State::adjusting) {
        exposure_request_ms = st.request_ms;
        ++n_.exposure_changes;
      } else if (st.state == vision::ExposureController::State::gave_up) {
        ++n_.exposure_gave_up;
        ctl_.start(f.exposure_ms);
      }
    }
    out.exposure_settled = settled_;
  }
  if (req.learn_curb_colour) learn_curb_colour(img, req.curb_lateral_m, out);
  if (req.curb && req.curb_params) {
    vision::CurbParams cp;
    cp.color = hue_sat_range(req.curb_params->colour);
    cp.intensity_ratio_min = req.curb_params->curb_intensity_ratio_min;
    cp.intensity_ratio_max = req.curb_params->curb_intensity_ratio_max;
    const vision::CurbResult r = vision::detect_curb(img, *grid_, cp, *scratch_);
    out.curb_found = r.status.found;
    out.curb_heading_rad = r.heading_rad;
    out.curb_distance_m = r.distance_m;
    n_.curb_found += r.status.found;
    if (debug_)
      std::fprintf(stderr, "vision: frame %u curb found %d %s distance %.3f m heading %.2f deg points %d inliers %d rms %.3f s_bound %.2f step %.2f flat refused %d exposure %.2f ms window %.1f settled %d\n",
                   f.sequence, r.status.found, vision::to_string(r.status.reason), r.distance_m, r.heading_rad * 57.29578, r.points, r.inliers, r.rms_m, r.s_bound, r.step_share, r.flat_refused,
                   f.exposure_ms, out.window_intensity, out.exposure_settled);
  }
  if (req.obstacle) {
    vision::ObstacleParams op;
    // The route's curb colour, kept out of the hue growth (none without curb parameters: any hue).
    if (req.curb_params) op.curb_colour = hue_sat_range(req.curb_params->colour);
    const vision::ObstacleResult r = vision::detect_obstacle(img, *rays_, *lut_, op, *buf_);
    out.obstacle_found = r.status.found;
    out.obstacle_v = {r.nearest_v.x(), r.nearest_v.y()};
    out.obstacle_left_v = {r.left_v.x(), r.left_v.y()};
    out.obstacle_right_v = {r.right_v.x(), r.right_v.y()};
    out.obstacle_seed_px = r.seed_area;
    out.obstacle_standing_px = r.standing_area;
    out.obstacle_edge_px = r.edge_area;
    n_.obstacle_found += r.status.found;
    if (debug_)
      std::fprintf(stderr, "vision: frame %u obstacle found %d %s near (%.2f, %.2f) left %.2f right %.2f seeds %d standing %d area %d hue %.0f sat %.2f\n", f.sequence,
                   r.status.found, vision::to_string(r.status.reason), r.nearest_v.x(), r.nearest_v.y(), r.left_v.y(), r.right_v.y(), r.seed_area,
                   r.standing_area, r.area, r.hue_deg, r.sat);
  }
  if (req.landmark != mission::LandmarkKind::none && lwin.a.width() > 0 && lwin.b.width() > 0) {
    ++n_.landmark_looks;
    const mission::TaskParams* tp = req.landmark_params;
    if (hydrant) {
      vision::HydrantParams hp;
      hp.radius_m = req.landmark_radius_m;
      if (!req.landmark_learning && tp) {
        hp.omega_min_deg = tp->omega_min_deg;
        hp.omega_max_deg = tp->omega_max_deg;
        hp.eta_min = tp->eta_min;
        hp.eta_max = tp->eta_max;
        hp.height_min_m = tp->height_min_m;
        hp.height_max_m = tp->height_max_m;
      } else {
        hp.omega_min_deg = -90; hp.omega_max_deg = 90; hp.eta_min = 0; hp.eta_max = 1e9;
      }
      const vision::HydrantResult r = vision::detect_hydrant(img, *rays_, lwin, hp, *buf_);
      out.landmark_found = r.status.found;
      out.landmark_v = {r.center_v.x(), r.center_v.y()};
      out.omega_deg = r.omega_deg;
      out.eta = r.eta;
      out.height_m = r.height_m;
      out.landmark_reason = vision::to_string(r.status.reason);
    } else {
      vision::PoleParams pp;
      pp.diameter_m = 2 * req.landmark_radius_m;
      if (req.landmark_learning) pp.diameter_tol_m = 0.08;  // the trainer's tape is rough; learned here
      const double dist = std::hypot(req.landmark_expected_v.x - rays_->focus_v[1].x(), req.landmark_expected_v.y - rays_->focus_v[1].y());
      pp.range_min_m = std::max(0.4, dist - 0.6);
      pp.range_max_m = dist + 0.6;
      const vision::PoleResult r = vision::detect_pole(img, *rays_, lwin, pp, *buf_);
      out.landmark_found = r.status.found;
      out.landmark_v = {r.center_v.x(), r.center_v.y()};
      out.diameter_m = r.diameter_m;
      out.landmark_reason = vision::to_string(r.status.reason);
    }
    n_.landmark_found += out.landmark_found;
    if (debug_)
      std::fprintf(stderr, "vision: frame %u %s expected (%.2f, %.2f) found %d (%.3f, %.3f) %s exposure %.2f ms window %.1f settled %d\n", f.sequence,
                   hydrant ? "hydrant" : "pole", req.landmark_expected_v.x, req.landmark_expected_v.y, out.landmark_found, out.landmark_v.x,
                   out.landmark_v.y, out.landmark_reason, f.exposure_ms, out.window_intensity, out.exposure_settled);
  }
}

}  // namespace gd::firmware
