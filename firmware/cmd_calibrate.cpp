// `guidedog calibrate`: calibrate a real omni or fisheye camera from checkerboard images (OCamCalib model):
// corners detected by the project, then the model fitted; one JSON object on standard output.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <charconv>
#include <stdexcept>

#include "commands.hpp"
#include "vision/atomic_file.hpp"
#include "vision/checkerboard.hpp"
#include "vision/ocam_calibrate.hpp"

namespace gd::firmware {
namespace {

struct Options {
  std::string images, board, out;
  double square_mm = 0;
  int degree = 4;
};

int run(const Options& o) {
  namespace fs = std::filesystem;
  int cols = 0, rows = 0;
  {
    const std::size_t x = o.board.find('x');
    const char* b = o.board.data();
    const auto r1 = std::from_chars(b, b + (x == std::string::npos ? 0 : x), cols);
    const auto r2 = std::from_chars(b + x + 1, b + o.board.size(), rows);
    if (x == std::string::npos || r1.ec != std::errc() || r1.ptr != b + x || r2.ec != std::errc() || r2.ptr != b + o.board.size())
      throw std::runtime_error("--board must be COLSxROWS inner corners, e.g. 6x7");
  }
  if (cols < 2 || rows < 2 || cols * rows < 6) throw std::runtime_error("--board needs at least 2x3 inner corners");
  if (!(o.square_mm > 0)) throw std::runtime_error("--square-mm must be positive");
  if (!fs::is_directory(o.images)) throw std::runtime_error(o.images + ": not a folder of images");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(o.images)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (e.is_regular_file() && (ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp" || ext == ".tif" || ext == ".tiff"))
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error(o.images + ": no images (jpg, png, bmp, tif)");
  std::vector<vision::BoardView> views;
  nlohmann::json without = nlohmann::json::array(), unreadable = nlohmann::json::array();
  std::vector<std::string> methods;
  int width = 0, height = 0;
  for (const fs::path& f : files) {
    const cv::Mat bgr = cv::imread(f.string(), cv::IMREAD_COLOR);
    if (bgr.empty()) { unreadable.push_back(f.filename().string()); continue; }
    if (width == 0) { width = bgr.cols; height = bgr.rows; }
    if (bgr.cols != width || bgr.rows != height) { unreadable.push_back(f.filename().string() + " (other size)"); continue; }
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    const vision::CornerDetection d = vision::find_checkerboard({rgb.data, rgb.cols, rgb.rows, static_cast<int>(rgb.step)}, cols, rows);
    if (!d.found) { without.push_back(f.filename().string()); continue; }
    vision::BoardView v;
    v.name = f.filename().string();
    v.pixel = d.pixel;
    for (int k = 0; k < cols * rows; ++k) v.board_mm.emplace_back((k / cols) * o.square_mm, (k % cols) * o.square_mm);
    views.push_back(v);
    methods.push_back(d.method);
  }
  if (views.size() < 2) {
    std::fprintf(stderr, "guidedog calibrate: no usable images: a %dx%d board was found in %zu of %zu images (need 2)%s\n", cols, rows,
                 views.size(), files.size(), o.out.empty() ? "" : "; the calibration file is left unchanged");
    return 2;
  }
  const vision::OcamCalibration cal = vision::calibrate_ocam(views, width, height, o.degree);
  if (!cal.ok) {
    std::fprintf(stderr, "guidedog calibrate: %s\n", cal.reason.c_str());
    return 2;
  }
  nlohmann::json j;
  j["center_row_px"] = cal.model.center_row_px;
  j["center_col_px"] = cal.model.center_col_px;
  j["poly"] = std::vector<double>(cal.model.a.begin(), cal.model.a.begin() + cal.model.degree + 1);
  j["affine"] = {{"c", cal.model.c}, {"d", cal.model.d}, {"e", cal.model.e}};
  j["width_px"] = width;
  j["height_px"] = height;
  j["rms_px"] = cal.rms_px;
  j["images_used"] = views.size();
  j["images"] = nlohmann::json::array();
  for (std::size_t i = 0; i < views.size(); ++i)
    j["images"].push_back({{"file", views[i].name}, {"corners", views[i].pixel.size()}, {"rms_px", cal.view_rms_px[i]}, {"detector", methods[i]}});
  j["images_without_board"] = without;
  if (!unreadable.empty()) j["images_unreadable"] = unreadable;
  if (!o.out.empty()) {
    nlohmann::json file = j;
    file["format"] = "guidedog-ocam-calibration";
    file["version"] = 1;
    file["checksum"] = vision::fnv1a64_checksum(file.dump());
    const std::string err = vision::write_file_atomically(o.out, file.dump(2) + "\n");
    if (!err.empty()) {
      std::fprintf(stderr, "guidedog calibrate: %s\n", err.c_str());
      return 2;
    }
  }
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

}  // namespace

CommandFn add_calibrate_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("calibrate", "Calibrate a real omni or fisheye camera from checkerboard images (OCamCalib model)");
  sub->add_option("--images", o->images, "folder of checkerboard images")->required();
  sub->add_option("--board", o->board, "inner corners as COLSxROWS, e.g. 6x7")->required();
  sub->add_option("--square-mm", o->square_mm, "side of a board square, mm")->required();
  sub->add_option("--out", o->out, "also write the calibration to this file (atomically, versioned, with a checksum)");
  sub->add_option("--degree", o->degree, "degree of f(rho)")->capture_default_str();
  return [o]() { return run(*o); };
}

}  // namespace gd::firmware
