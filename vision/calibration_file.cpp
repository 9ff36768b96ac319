// Calibration file I/O: nlohmann JSON (sorted keys, so the checksum is over a canonical text), FNV-1a 64.
#include "calibration_file.hpp"

#include "atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <nlohmann/json.hpp>
#include <sstream>

#include "json_fields.hpp"

namespace gd::vision {
namespace {

using nlohmann::json;

// What a camera on a guide dog allows (the loader refuses a file outside these): the mount's height of
// Mirror A's focus above the ground, its offset along the body, its slant and the mirrors' baseline;
// a mirror model's radii (a polynomial's ends, px).
constexpr double kMaxMountHeight_m = 5, kMaxMountForward_m = 2, kMaxSlant_rad = std::numbers::pi / 2, kMaxBaseline_m = 1;
constexpr double kMaxModelRadius_px = 1e6;

json model_json(const RadialModel& m, double rms, const std::vector<int>& outliers) {
  json j;
  j["degree"] = m.degree;
  j["coef_px"] = std::vector<double>(m.coef.begin(), m.coef.begin() + m.degree + 1);
  j["alpha_mid_rad"] = m.alpha_mid_rad;
  j["alpha_half_rad"] = m.alpha_half_rad;
  j["alpha_lo_rad"] = m.alpha_lo_rad;
  j["alpha_hi_rad"] = m.alpha_hi_rad;
  j["rms_px"] = rms;
  j["outliers"] = outliers;
  return j;
}

using json_fields::field;
using json_fields::number;

void read_model(const json& j, RadialModel& m, double& rms, std::vector<int>& outliers) {
  const int deg = json_fields::whole(j, "degree", 1, kMaxRadialDegree);
  const json& c = field(j, "coef_px", json::value_t::array);
  if (static_cast<int>(c.size()) != deg + 1) throw std::runtime_error("coef_px must hold degree + 1 numbers");
  m.degree = deg;
  m.coef.fill(0);
  for (int k = 0; k <= deg; ++k) {
    if (!c[k].is_number()) throw std::runtime_error("coef_px holds a non-number");
    m.coef[k] = c[k].get<double>();
  }
  m.alpha_mid_rad = number(j, "alpha_mid_rad");
  m.alpha_half_rad = number(j, "alpha_half_rad");
  m.alpha_lo_rad = number(j, "alpha_lo_rad");
  m.alpha_hi_rad = number(j, "alpha_hi_rad");
  if (!(m.alpha_half_rad > 0) || !(m.alpha_hi_rad > m.alpha_lo_rad)) throw std::runtime_error("elevation range is empty");
  m.r_lo_px = m.radius_px(m.alpha_lo_rad);
  m.r_hi_px = m.radius_px(m.alpha_hi_rad);
  rms = number(j, "rms_px");
  outliers = json_fields::wholes(j, "outliers", 0, std::numeric_limits<int>::max());
}

}  // namespace

FileStatus save_calibration(const std::string& path, const PanoCalibration& cal) {
  json j;
  j["format"] = kCalibrationFormat;
  j["version"] = kCalibrationFileVersion;
  j["image"] = {{"width_px", cal.width_px}, {"height_px", cal.height_px}};
  j["center_px"] = {{"col", cal.center_col_px}, {"row", cal.center_row_px}};
  j["rims_px"] = {{"a", cal.rim_a_px}, {"b", cal.rim_b_px}};
  j["mount"] = {{"height_m", cal.mount.height_m}, {"forward_m", cal.mount.forward_m}, {"slant_rad", cal.mount.slant_rad},
                {"baseline_m", cal.mount.baseline_m}};
  j["mirror_a"] = model_json(cal.model_a, cal.rms_a_px, cal.outliers_a);
  j["mirror_b"] = model_json(cal.model_b, cal.rms_b_px, cal.outliers_b);
  j["checksum"] = fnv1a64_checksum(j.dump());
  const std::string err = write_file_atomically(path, j.dump(2) + "\n");
  if (!err.empty()) return {false, err};
  return {true, ""};
}

FileStatus load_calibration(const std::string& path, PanoCalibration& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return {false, path + ": cannot open"};
  std::stringstream ss;
  ss << f.rdbuf();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::parse_error& e) {
    return {false, path + ": not a complete JSON document (truncated or corrupt): " + e.what()};
  }
  try {
    if (!j.is_object() || !j.contains("format") || !j["format"].is_string() || j["format"] != kCalibrationFormat)
      return {false, path + ": not a guidedog calibration file"};
    if (const std::string why = json_fields::version_problem(j, kCalibrationFileVersion, "calibration"); !why.empty()) return {false, path + ": " + why};
    const std::string sum = field(j, "checksum", json::value_t::string).get<std::string>();
    json body = j;
    body.erase("checksum");
    if (fnv1a64_checksum(body.dump()) != sum) return {false, path + ": checksum mismatch: the file is corrupt"};
    PanoCalibration c;
    const json& im = field(j, "image", json::value_t::object);
    // Whole and within int; what is plausible is judged below with the rims.
    c.width_px = json_fields::whole(im, "width_px", -(1 << 30), 1 << 30);
    c.height_px = json_fields::whole(im, "height_px", -(1 << 30), 1 << 30);
    const json& ce = field(j, "center_px", json::value_t::object);
    c.center_col_px = number(ce, "col");
    c.center_row_px = number(ce, "row");
    const json& ri = field(j, "rims_px", json::value_t::object);
    c.rim_a_px = number(ri, "a");
    c.rim_b_px = number(ri, "b");
    const json& mo = field(j, "mount", json::value_t::object);
    c.mount.height_m = number(mo, "height_m");
    c.mount.forward_m = number(mo, "forward_m");
    c.mount.slant_rad = number(mo, "slant_rad");
    c.mount.baseline_m = number(mo, "baseline_m");
    read_model(field(j, "mirror_a", json::value_t::object), c.model_a, c.rms_a_px, c.outliers_a);
    read_model(field(j, "mirror_b", json::value_t::object), c.model_b, c.rms_b_px, c.outliers_b);
    if (c.width_px <= 0 || c.height_px <= 0 || !(c.rim_b_px > 0 && c.rim_a_px > c.rim_b_px))
      return {false, path + ": image size or mirror rims are not plausible"};
    // What a camera on a guide dog allows (a file another tool wrote, or a hand edit under a recomputed
    // checksum, can hold any number; the tables built from it cast pixel positions to int).
    if (!(c.center_col_px >= 0 && c.center_col_px <= c.width_px && c.center_row_px >= 0 && c.center_row_px <= c.height_px) ||
        !(c.rim_a_px <= std::hypot(c.width_px, c.height_px)))
      return {false, path + ": the mirrors' centre or rims lie outside the image"};
    if (!(c.mount.height_m > 0 && c.mount.height_m <= kMaxMountHeight_m && std::abs(c.mount.forward_m) <= kMaxMountForward_m &&
          std::abs(c.mount.slant_rad) <= kMaxSlant_rad && c.mount.baseline_m > 0 && c.mount.baseline_m <= kMaxBaseline_m))
      return {false, path + ": the camera's mount is not plausible (height 0-5 m, offset within 2 m, slant within 90 deg, baseline 0-1 m)"};
    for (const auto* m : {&c.model_a, &c.model_b})
      if (!(std::abs(m->alpha_lo_rad) <= std::numbers::pi && std::abs(m->alpha_hi_rad) <= std::numbers::pi && std::abs(m->alpha_mid_rad) <= std::numbers::pi && m->alpha_half_rad <= std::numbers::pi) ||
          !(std::isfinite(m->r_lo_px) && std::isfinite(m->r_hi_px) && std::abs(m->r_lo_px) <= kMaxModelRadius_px && std::abs(m->r_hi_px) <= kMaxModelRadius_px))
        return {false, path + ": a mirror's elevation range or radii are not plausible"};
    if (!(c.rms_a_px >= 0 && c.rms_b_px >= 0)) return {false, path + ": a negative fit residual"};
    out = c;
  } catch (const std::exception& e) {
    return {false, path + ": " + e.what()};
  }
  return {true, ""};
}

FileStatus load_calibration_or_previous(const std::string& path, PanoCalibration& out) {
  const FileStatus first = load_calibration(path, out);
  if (first.ok) return first;
  const FileStatus prev = load_calibration(path + ".prev", out);
  if (prev.ok) return {true, first.reason + "; using the previous calibration " + path + ".prev"};
  return {false, first.reason + "; and " + prev.reason};
}

}  // namespace gd::vision
