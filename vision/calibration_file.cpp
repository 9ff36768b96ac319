// Calibration file I/O: nlohmann JSON (sorted keys, so the checksum is over a canonical text), FNV-1a 64.
#include "calibration_file.hpp"

#include "atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace gd::vision {
namespace {

using nlohmann::json;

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

// Throws std::runtime_error naming the field.
const json& field(const json& j, const char* key, json::value_t type) {
  if (!j.is_object() || !j.contains(key)) throw std::runtime_error(std::string("missing field '") + key + "'");
  const json& v = j.at(key);
  const bool number_ok = type == json::value_t::number_float && v.is_number();
  if (!number_ok && v.type() != type) throw std::runtime_error(std::string("field '") + key + "' has the wrong type");
  return v;
}
double num(const json& j, const char* key) { return field(j, key, json::value_t::number_float).get<double>(); }

void read_model(const json& j, RadialModel& m, double& rms, std::vector<int>& outliers) {
  const int deg = static_cast<int>(num(j, "degree"));
  if (deg < 1 || deg > kMaxRadialDegree) throw std::runtime_error("degree " + std::to_string(deg) + " out of range");
  const json& c = field(j, "coef_px", json::value_t::array);
  if (static_cast<int>(c.size()) != deg + 1) throw std::runtime_error("coef_px must hold degree + 1 numbers");
  m.degree = deg;
  m.coef.fill(0);
  for (int k = 0; k <= deg; ++k) {
    if (!c[k].is_number()) throw std::runtime_error("coef_px holds a non-number");
    m.coef[k] = c[k].get<double>();
  }
  m.alpha_mid_rad = num(j, "alpha_mid_rad");
  m.alpha_half_rad = num(j, "alpha_half_rad");
  m.alpha_lo_rad = num(j, "alpha_lo_rad");
  m.alpha_hi_rad = num(j, "alpha_hi_rad");
  if (!(m.alpha_half_rad > 0) || !(m.alpha_hi_rad > m.alpha_lo_rad)) throw std::runtime_error("elevation range is empty");
  m.r_lo_px = m.radius_px(m.alpha_lo_rad);
  m.r_hi_px = m.radius_px(m.alpha_hi_rad);
  rms = num(j, "rms_px");
  outliers = field(j, "outliers", json::value_t::array).get<std::vector<int>>();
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
    const int version = static_cast<int>(num(j, "version"));
    if (version > kCalibrationFileVersion)
      return {false, path + ": calibration version " + std::to_string(version) + " is newer than this firmware reads (" +
                         std::to_string(kCalibrationFileVersion) + ")"};
    if (version < 1) return {false, path + ": bad calibration version " + std::to_string(version)};
    const std::string sum = field(j, "checksum", json::value_t::string).get<std::string>();
    json body = j;
    body.erase("checksum");
    if (fnv1a64_checksum(body.dump()) != sum) return {false, path + ": checksum mismatch: the file is corrupt"};
    PanoCalibration c;
    const json& im = field(j, "image", json::value_t::object);
    c.width_px = static_cast<int>(num(im, "width_px"));
    c.height_px = static_cast<int>(num(im, "height_px"));
    const json& ce = field(j, "center_px", json::value_t::object);
    c.center_col_px = num(ce, "col");
    c.center_row_px = num(ce, "row");
    const json& ri = field(j, "rims_px", json::value_t::object);
    c.rim_a_px = num(ri, "a");
    c.rim_b_px = num(ri, "b");
    const json& mo = field(j, "mount", json::value_t::object);
    c.mount.height_m = num(mo, "height_m");
    c.mount.forward_m = num(mo, "forward_m");
    c.mount.slant_rad = num(mo, "slant_rad");
    c.mount.baseline_m = num(mo, "baseline_m");
    read_model(field(j, "mirror_a", json::value_t::object), c.model_a, c.rms_a_px, c.outliers_a);
    read_model(field(j, "mirror_b", json::value_t::object), c.model_b, c.rms_b_px, c.outliers_b);
    if (c.width_px <= 0 || c.height_px <= 0 || !(c.rim_b_px > 0 && c.rim_a_px > c.rim_b_px))
      return {false, path + ": image size or mirror rims are not plausible"};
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
