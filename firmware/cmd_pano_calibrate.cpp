// `guidedog pano-calibrate`: pano-mapping calibration of both mirrors from one image of a calibration site
// and the trainer's survey (LED marker positions, or image points paired with world points).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "commands.hpp"
#include "vision/calibration_file.hpp"
#include "vision/pano_calibration.hpp"

namespace gd::firmware {
namespace {

struct Options {
  std::string image, survey, out = "calibration.json";
  int degree_a = 5, degree_b = 5;
  double mount_height_m = 0.90, forward_m = -0.05, slant_deg = 35.0;
};

std::vector<vision::KnownPoint> read_points(const YAML::Node& list, const std::string& path, bool with_image) {
  std::vector<vision::KnownPoint> out;
  if (!list) return out;
  if (!list.IsSequence()) throw std::runtime_error(path + ":" + std::to_string(list.Mark().line + 1) + ": expected a list of points");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    auto where = [&](const YAML::Node& at) { return path + ":" + std::to_string(at.Mark().line + 1) + ": "; };
    const YAML::Node w = n["world"] ? n["world"] : n["pos"];
    if (!w || !w.IsSequence() || w.size() != 3) throw std::runtime_error(where(n) + "each point needs world: [x, y, z] in metres (vehicle frame)");
    vision::KnownPoint k;
    k.id = n["id"] ? n["id"].as<int>() : static_cast<int>(i);
    k.x_m = w[0].as<double>();
    k.y_m = w[1].as<double>();
    k.z_m = w[2].as<double>();
    if (with_image) {
      const YAML::Node im = n["image"];
      if (!im || !im.IsSequence() || im.size() != 2) throw std::runtime_error(where(n) + "each point needs image: [col, row] in pixels");
      k.col_px = im[0].as<double>();
      k.row_px = im[1].as<double>();
    }
    out.push_back(k);
  }
  return out;
}

int run(const Options& o) {
  const cv::Mat bgr = cv::imread(o.image, cv::IMREAD_COLOR);
  if (bgr.empty()) throw std::runtime_error(o.image + ": cannot read the image");
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  const vision::RgbView view{rgb.data, rgb.cols, rgb.rows, static_cast<int>(rgb.step)};
  YAML::Node root;
  try {
    root = YAML::LoadFile(o.survey);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(o.survey + ": cannot read the survey: " + e.what());
  }
  vision::CalibrationOptions opt;
  opt.degree_a = o.degree_a;
  opt.degree_b = o.degree_b;
  opt.mount.height_m = o.mount_height_m;
  opt.mount.forward_m = o.forward_m;
  opt.mount.slant_rad = o.slant_deg * M_PI / 180;
  vision::CalibrationResult res;
  if (root["guidedog_points"]) {
    // A trainer's points file: image points already paired with world points, per mirror.
    const auto pa = read_points(root["mirror_a"], o.survey, true), pb = read_points(root["mirror_b"], o.survey, true);
    res = vision::calibrate_from_points(vision::find_mirror_rings(view), rgb.cols, rgb.rows, pa, pb, opt);
  } else if (root["markers"]) {
    // A surveyed site of LED markers (a scene file's markers section has this form).
    res = vision::calibrate_from_leds(view, read_points(root["markers"], o.survey, false), opt);
  } else {
    throw std::runtime_error(o.survey + ": neither a points file (guidedog_points: 1) nor a marker survey (markers:)");
  }
  if (!res.ok) {
    std::fprintf(stderr, "guidedog pano-calibrate: refused: %s (%s left unchanged)\n", res.reason.c_str(), o.out.c_str());
    return 2;
  }
  const vision::FileStatus st = vision::save_calibration(o.out, res.cal);
  if (!st.ok) {
    std::fprintf(stderr, "guidedog pano-calibrate: %s\n", st.reason.c_str());
    return 2;
  }
  auto ids = [](const std::vector<int>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
    return s + "]";
  };
  std::printf("{\"center_col_px\": %.3f, \"center_row_px\": %.3f, \"rim_a_px\": %.2f, \"rim_b_px\": %.2f, "
              "\"mirror_a\": {\"points\": %d, \"rms_px\": %.3f, \"outliers\": %s}, "
              "\"mirror_b\": {\"points\": %d, \"rms_px\": %.3f, \"outliers\": %s}, \"file\": \"%s\"}\n",
              res.cal.center_col_px, res.cal.center_row_px, res.cal.rim_a_px, res.cal.rim_b_px, res.matched_a, res.cal.rms_a_px,
              ids(res.cal.outliers_a).c_str(), res.matched_b, res.cal.rms_b_px, ids(res.cal.outliers_b).c_str(), o.out.c_str());
  return 0;
}

}  // namespace

CommandFn add_pano_calibrate_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("pano-calibrate", "Pano-mapping calibration of both mirrors from an image of the calibration site");
  sub->add_option("--image", o->image, "omni-image of the calibration site (PNG/JPEG)")->required();
  sub->add_option("--survey", o->survey, "marker survey (markers: [{pos: [x,y,z]}]) or points file (guidedog_points: 1)")->required();
  sub->add_option("--out", o->out, "calibration file to write (atomically; the old one is kept as .prev)")->capture_default_str();
  sub->add_option("--degree-a", o->degree_a, "degree of Mirror A's radial function")->capture_default_str();
  sub->add_option("--degree-b", o->degree_b, "degree of Mirror B's radial function")->capture_default_str();
  sub->add_option("--mount-height", o->mount_height_m, "height of Mirror A's focus above the ground, m")->capture_default_str();
  sub->add_option("--mount-forward", o->forward_m, "Mirror A's focus ahead of the vehicle centre, m")->capture_default_str();
  sub->add_option("--slant", o->slant_deg, "slant of the optical axis, deg")->capture_default_str();
  return [o]() { return run(*o); };
}

}  // namespace gd::firmware
