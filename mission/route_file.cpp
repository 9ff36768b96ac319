// Route file I/O: nlohmann JSON with sorted keys, so that the checksum is over a canonical text.
#include "route_file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "vision/atomic_file.hpp"
#include "vision/json_fields.hpp"

namespace gd::mission {
namespace {
using json = nlohmann::json;

using vision::json_fields::field;
using vision::json_fields::number;
using vision::json_fields::number_f;
using vision::json_fields::to_float;

json params_json(const TaskParams& p) {
  return {{"env_intensity", p.env_intensity}, {"thr_y", p.thr_y}, {"exposure_ms", p.exposure_ms},
          {"colour", {{"h_min_deg", p.colour.h_min_deg}, {"h_max_deg", p.colour.h_max_deg}, {"s_min", p.colour.s_min}, {"s_max", p.colour.s_max},
                      {"any_hue", p.colour.any_hue}, {"s0", p.colour.s0}, {"s1", p.colour.s1}}},
          {"omega_deg", {p.omega_min_deg, p.omega_max_deg}}, {"eta", {p.eta_min, p.eta_max}}, {"height_m", {p.height_min_m, p.height_max_m}},
          {"diameter_m", p.diameter_m}, {"curb_intensity_ratio", {p.curb_intensity_ratio_min, p.curb_intensity_ratio_max}}};
}
void pair(const json& j, const char* key, float& a, float& b) {
  const json& v = field(j, key, json::value_t::array);
  if (v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
    std::string m = "'";
    m += key;
    m += "' is not a pair of numbers";
    throw std::runtime_error(m);
  }
  a = to_float(v[0], key);
  b = to_float(v[1], key);
}
TaskParams read_params(const json& j) {
  TaskParams p;
  p.env_intensity = number_f(j, "env_intensity");
  p.thr_y = number_f(j, "thr_y");
  p.exposure_ms = number_f(j, "exposure_ms");
  const json& c = field(j, "colour", json::value_t::object);
  p.colour.h_min_deg = number_f(c, "h_min_deg");
  p.colour.h_max_deg = number_f(c, "h_max_deg");
  p.colour.s_min = number_f(c, "s_min");
  p.colour.s_max = number_f(c, "s_max");
  p.colour.any_hue = field(c, "any_hue", json::value_t::boolean).get<bool>();
  p.colour.s0 = number_f(c, "s0");
  p.colour.s1 = number_f(c, "s1");
  pair(j, "omega_deg", p.omega_min_deg, p.omega_max_deg);
  pair(j, "eta", p.eta_min, p.eta_max);
  pair(j, "height_m", p.height_min_m, p.height_max_m);
  p.diameter_m = number_f(j, "diameter_m");
  pair(j, "curb_intensity_ratio", p.curb_intensity_ratio_min, p.curb_intensity_ratio_max);
  return p;
}
}  // namespace

std::string route_path(const std::string& state_dir, const std::string& name) { return state_dir + "/routes/" + name + ".route.json"; }

RouteStatus save_route(const std::string& path, const Route& r) {
  const std::string why = validate(r);
  if (!why.empty()) return {false, path + ": not saved: " + why};
  json j;
  j["format"] = kRouteFormat;
  j["version"] = kRouteFileVersion;
  j["name"] = r.name_str();
  j["curb_side"] = r.curb_side;
  j["dist1_m"] = r.dist1_m;
  j["dist2_m"] = r.dist2_m;
  j["free_m"] = r.free_m;
  json nodes = json::array();
  for (const Node& n : r.nodes)
    nodes.push_back({{"type", to_string(n.type)}, {"x_m", n.pose.x_m}, {"y_m", n.pose.y_m}, {"heading_rad", n.pose.heading_rad},
                     {"radius_m", n.radius_m}, {"curb_heading_rad", n.curb_heading_rad}, {"curb_distance_m", n.curb_distance_m},
                     {"params", params_json(n.params)}});
  j["nodes"] = nodes;
  j["checksum"] = vision::fnv1a64_checksum(j.dump());
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  const std::string err = vision::write_file_atomically(path, j.dump(2) + "\n");
  if (!err.empty()) return {false, err};
  return {true, ""};
}

RouteStatus load_route(const std::string& path, Route& out) {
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
    if (!j.is_object() || !j.contains("format") || !j["format"].is_string() || j["format"] != kRouteFormat)
      return {false, path + ": not a guidedog route file"};
    if (const std::string why = vision::json_fields::version_problem(j, kRouteFileVersion, "route"); !why.empty()) return {false, path + ": " + why};
    const std::string sum = field(j, "checksum", json::value_t::string).get<std::string>();
    json body = j;
    body.erase("checksum");
    if (vision::fnv1a64_checksum(body.dump()) != sum) return {false, path + ": checksum mismatch: the file is corrupt"};
    auto r = std::make_unique<Route>();  // a Route is large; built aside, assigned only when complete
    if (!r->set_name(field(j, "name", json::value_t::string).get<std::string>())) return {false, path + ": bad route name"};
    r->curb_side = number(j, "curb_side") >= 0 ? +1 : -1;
    r->dist1_m = number_f(j, "dist1_m");
    r->dist2_m = number_f(j, "dist2_m");
    r->free_m = number_f(j, "free_m");
    const json& nodes = field(j, "nodes", json::value_t::array);
    if (nodes.size() > kMaxNodes) return {false, path + ": " + std::to_string(nodes.size()) + " nodes, more than the " + std::to_string(kMaxNodes) + " a route holds"};
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const json& jn = nodes[i];
      Node n;
      if (!jn.is_object() || !node_type_from_string(field(jn, "type", json::value_t::string).get<std::string>(), n.type))
        return {false, path + ": node " + std::to_string(i) + ": unknown type"};
      n.pose = {number(jn, "x_m"), number(jn, "y_m"), number(jn, "heading_rad")};
      n.radius_m = number_f(jn, "radius_m");
      n.curb_heading_rad = number_f(jn, "curb_heading_rad");
      n.curb_distance_m = number_f(jn, "curb_distance_m");
      n.params = read_params(field(jn, "params", json::value_t::object));
      if (!r->nodes.push_back(n)) return {false, path + ": too many nodes"};
    }
    const std::string why = validate(*r);
    if (!why.empty()) return {false, path + ": " + why};
    out = *r;
  } catch (const std::exception& e) {
    return {false, path + ": " + e.what()};
  }
  return {true, ""};
}

RouteStatus load_route_or_previous(const std::string& path, Route& out) {
  const RouteStatus first = load_route(path, out);
  if (first.ok) return first;
  const RouteStatus prev = load_route(path + ".prev", out);
  if (prev.ok) return {true, first.reason + "; using the previous version " + path + ".prev"};
  return {false, first.reason + "; and " + prev.reason};
}

std::vector<std::string> list_routes(const std::string& state_dir) {
  std::vector<std::string> names;
  std::error_code ec;
  const std::string suffix = ".route.json";
  for (const auto& e : std::filesystem::directory_iterator(state_dir + "/routes", ec)) {
    const std::string f = e.path().filename().string();
    if (f.size() > suffix.size() && f.compare(f.size() - suffix.size(), suffix.size(), suffix) == 0) names.push_back(f.substr(0, f.size() - suffix.size()));
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace gd::mission
