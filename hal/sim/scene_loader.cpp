// Scene file loader (YAML, versioned): every error names the file, the line and the reason.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <string_view>

#include "scene.hpp"

namespace gd::sim {
namespace {

class Ctx {
 public:
  explicit Ctx(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& why) const {
    const int line = n.IsDefined() ? n.Mark().line + 1 : 0;
    throw SceneError(path_ + ":" + std::to_string(line) + ": " + why);
  }

  // Rejects keys that the schema does not know (a typo must not silently become a default).
  void only(const YAML::Node& map, std::initializer_list<std::string_view> keys, const std::string& where) const {
    if (!map.IsMap()) fail(map, where + " must be a mapping");
    for (const auto& kv : map) {
      const auto k = kv.first.as<std::string>();
      bool known = false;
      for (auto allowed : keys) known = known || (k == allowed);
      if (!known) fail(kv.first, "unknown field '" + k + "' in " + where);
    }
  }

  double num(const YAML::Node& map, const char* key, double lo, double hi, const std::string& where,
             const double* def = nullptr) const {
    const YAML::Node n = map[key];
    if (!n) {
      if (def) return *def;
      fail(map, "missing field '" + std::string(key) + "' in " + where);
    }
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, "field '" + std::string(key) + "' in " + where + " must be a number");
    }
    if (!std::isfinite(v) || v < lo || v > hi) {
      fail(n, "field '" + std::string(key) + "' in " + where + " = " + std::to_string(v) + " is outside [" +
                  std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return v;
  }
  double opt(const YAML::Node& map, const char* key, double def, double lo, double hi, const std::string& where) const {
    return num(map, key, lo, hi, where, &def);
  }

  Vec2 vec2(const YAML::Node& n, const std::string& where) const {
    if (!n) fail(n, "missing point in " + where);
    if (!n.IsSequence() || n.size() != 2) fail(n, where + " must be a point [x, y] in metres");
    Vec2 p;
    try {
      p = {n[0].as<double>(), n[1].as<double>()};
    } catch (const YAML::Exception&) {
      fail(n, where + " must hold two numbers");
    }
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || std::abs(p.x) > 1e4 || std::abs(p.y) > 1e4) {
      fail(n, where + " is not a finite point within 10 km");
    }
    return p;
  }
  Vec2 point(const YAML::Node& map, const char* key, const std::string& where) const {
    if (!map[key]) fail(map, "missing field '" + std::string(key) + "' in " + where);
    return vec2(map[key], where + "." + key);
  }

  Rgb color(const YAML::Node& map, const char* key, Rgb def, const std::string& where) const {
    const YAML::Node n = map[key];
    if (!n) return def;
    if (n.IsScalar()) {
      const auto s = n.as<std::string>();
      if (s == "red") return {0.60f, 0.08f, 0.07f};
      if (s == "gray" || s == "grey") return {0.48f, 0.48f, 0.47f};
      if (s == "yellow") return {0.75f, 0.62f, 0.08f};
      if (s == "white") return {0.85f, 0.85f, 0.82f};
      if (s == "blue") return {0.08f, 0.20f, 0.65f};
      if (s == "green") return {0.10f, 0.55f, 0.15f};
      if (s == "orange") return {0.85f, 0.35f, 0.05f};
      if (s == "black") return {0.05f, 0.05f, 0.05f};
      fail(n, "unknown colour '" + s + "' in " + where + " (red, gray, yellow, white, blue, green, orange, black or [r,g,b])");
    }
    if (!n.IsSequence() || n.size() != 3) fail(n, "colour in " + where + " must be a name or [r, g, b] in 0..1");
    Rgb c{};
    float* ch[3] = {&c.r, &c.g, &c.b};
    for (std::size_t i = 0; i < 3; ++i) {
      double v = -1;
      try { v = n[i].as<double>(); } catch (const YAML::Exception&) { fail(n, "colour channel must be a number"); }
      if (!(v >= 0.0 && v <= 1.0)) fail(n, "colour channel " + std::to_string(v) + " in " + where + " is outside [0, 1]");
      *ch[i] = static_cast<float>(v);
    }
    return c;
  }

  template <class F>
  void each(const YAML::Node& root, const char* key, const std::string& where, F&& f) const {
    const YAML::Node list = root[key];
    if (!list) return;
    if (!list.IsSequence()) fail(list, std::string(key) + " must be a list");
    for (std::size_t i = 0; i < list.size(); ++i) f(list[i], where + "[" + std::to_string(i) + "]");
  }

 private:
  std::string path_;
};

constexpr double kPi = 3.14159265358979323846;

}  // namespace

std::string resolve_scene_path(const std::string& name_or_path) {
  namespace fs = std::filesystem;
  if (fs::exists(name_or_path)) return name_or_path;
  for (const char* dir : {GUIDEDOG_SCENE_DIR, "hal/sim/scenes", "/usr/share/guidedog/scenes"}) {
    const fs::path p = fs::path(dir) / (name_or_path + ".yaml");
    if (fs::exists(p)) return p.string();
  }
  throw SceneError(name_or_path + ": no such scene file or shipped scene (default, calibration, stress, short)");
}

Scene load_scene(const std::string& path) {
  Ctx c(path);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw SceneError(path + ":0: cannot open file");
  } catch (const YAML::ParserException& e) {
    throw SceneError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (!root || !root.IsMap()) throw SceneError(path + ":1: a scene file must be a mapping");
  c.only(root, {"guidedog_scene", "name", "seed", "sidewalk", "curb", "road_color", "verge_color", "hydrants",
                "light_poles", "sewer_covers", "boxes", "bins", "pedestrians", "trees", "walls", "markings",
                "markers", "light", "odometry", "start_pose"},
         "scene");
  if (!root["guidedog_scene"]) c.fail(root, "missing field 'guidedog_scene' (the scene format version)");
  {
    int v = -1;
    try { v = root["guidedog_scene"].as<int>(); } catch (const YAML::Exception&) { c.fail(root["guidedog_scene"], "version must be an integer"); }
    if (v != kSceneVersion) c.fail(root["guidedog_scene"], "unsupported scene version " + std::to_string(v) +
                                                               " (this firmware reads version " + std::to_string(kSceneVersion) + ")");
  }
  Scene s;
  s.source_path = path;
  s.name = root["name"] ? root["name"].as<std::string>() : std::filesystem::path(path).stem().string();
  s.seed = static_cast<std::uint64_t>(c.opt(root, "seed", 1, 0, 4e9, "scene"));

  // Sidewalk.
  const YAML::Node sw = root["sidewalk"];
  if (!sw) c.fail(root, "missing field 'sidewalk'");
  c.only(sw, {"centerline", "width_m", "curb_side", "slab_m", "color"}, "sidewalk");
  if (!sw["centerline"] || !sw["centerline"].IsSequence() || sw["centerline"].size() < 2) {
    c.fail(sw["centerline"] ? sw["centerline"] : sw, "sidewalk.centerline must be a list of at least 2 points");
  }
  for (std::size_t i = 0; i < sw["centerline"].size(); ++i) {
    s.sidewalk.centerline_gcs.push_back(c.vec2(sw["centerline"][i], "sidewalk.centerline[" + std::to_string(i) + "]"));
    if (i > 0) {
      const Vec2 a = s.sidewalk.centerline_gcs[i - 1], b = s.sidewalk.centerline_gcs[i];
      if (std::hypot(b.x - a.x, b.y - a.y) < 1.0) c.fail(sw["centerline"][i], "sidewalk segments must be at least 1 m long");
    }
  }
  s.sidewalk.width_m = c.num(sw, "width_m", 1.0, 6.0, "sidewalk");
  s.sidewalk.slab_m = c.opt(sw, "slab_m", 0.5, 0.2, 3.0, "sidewalk");
  s.sidewalk.color = c.color(sw, "color", s.sidewalk.color, "sidewalk");
  if (sw["curb_side"]) {
    const auto side = sw["curb_side"].as<std::string>();
    if (side == "left") s.sidewalk.curb_side = +1;
    else if (side == "right") s.sidewalk.curb_side = -1;
    else c.fail(sw["curb_side"], "sidewalk.curb_side must be 'left' or 'right'");
  }

  if (const YAML::Node cb = root["curb"]) {
    c.only(cb, {"height_m", "width_m", "color", "gaps"}, "curb");
    s.curb.height_m = c.num(cb, "height_m", 0.05, 0.30, "curb");
    s.curb.width_m = c.opt(cb, "width_m", 0.15, 0.05, 0.5, "curb");
    s.curb.color = c.color(cb, "color", s.curb.color, "curb");
    c.each(cb, "gaps", "curb.gaps", [&](const YAML::Node& g, const std::string& w) {
      const Vec2 iv = c.vec2(g, w);
      if (!(iv.y > iv.x && iv.x >= 0)) c.fail(g, w + " must be [start_m, end_m] with 0 <= start < end");
      s.curb.gaps_s_m.emplace_back(iv.x, iv.y);
    });
  }
  s.road_color = c.color(root, "road_color", s.road_color, "scene");
  s.verge_color = c.color(root, "verge_color", s.verge_color, "scene");

  c.each(root, "hydrants", "hydrants", [&](const YAML::Node& n, const std::string& w) {
    c.only(n, {"pos", "height_m", "body_diameter_m", "color"}, w);
    Hydrant h;
    h.pos_gcs = c.point(n, "pos", w);
    h.height_m = c.opt(n, "height_m", h.height_m, 0.4, 1.2, w);
    h.body_diameter_m = c.opt(n, "body_diameter_m", h.body_diameter_m, 0.1, 0.5, w);
    h.color = c.color(n, "color", h.color, w);
    s.hydrants.push_back(h);
  });
  c.each(root, "light_poles", "light_poles", [&](const YAML::Node& n, const std::string& w) {
    c.only(n, {"pos", "diameter_m", "height_m", "color"}, w);
    LightPole p;
    p.pos_gcs = c.point(n, "pos", w);
    p.diameter_m = c.opt(n, "diameter_m", p.diameter_m, 0.05, 0.6, w);
    p.height_m = c.opt(n, "height_m", p.height_m, 4.0, 15.0, w);
    p.color = c.color(n, "color", p.color, w);
    s.poles.push_back(p);
  });
  c.each(root, "sewer_covers", "sewer_covers", [&](const YAML::Node& n, const std::string& w) {
    c.only(n, {"pos", "diameter_m", "handle_height_m", "yaw_deg", "color"}, w);
    SewerCover sc;
    sc.pos_gcs = c.point(n, "pos", w);
    sc.diameter_m = c.opt(n, "diameter_m", sc.diameter_m, 0.3, 1.2, w);
    sc.handle_height_m = c.opt(n, "handle_height_m", sc.handle_height_m, 0.01, 0.15, w);
    sc.yaw_rad = c.opt(n, "yaw_deg", 0, -360, 360, w) * kPi / 180;
    sc.color = c.color(n, "color", sc.color, w);
    s.sewers.push_back(sc);
  });
  c.each(root, "boxes", "boxes", [&](const YAML::Node& n, const std::string& w) {
    c.only(n, {"pos", "length_m", "width_m", "height_m", "yaw_deg", "color"}, w);
    Box b;
    b.pos_gcs = c.point(n, "pos", w);
    b.length_m = c.num(n, "length_m", 0.05, 10, w);
    b.width_m = c.num(n, "width_m", 0.05, 10, w);
    b.height_m = c.num(n, "height_m", 0.05, 5, w);
    b.yaw_rad = c.opt(n, "yaw_deg", 0, -360, 360, w) * kPi / 180;
    b.color = c.color(n, "color", b.color, w);
    s.boxes.push_back(b);
  });
  c.each(root, "bins", "bins", [&](const YAML::Node& n, const std::string& w) {
    c.only(n, {"pos", "diameter_m", "height_m", "color"}, w);
    Bin b;
    b.pos_gcs = c.point(n, "pos", w);
    b.diameter_m = c.opt(n, "diameter_m", b.diameter_m, 0.1, 2, w);
    b.height_m = c.opt(n, "height_m", b.height_m, 0.1, 3, w);
    b.color = c.color(n, "color", b.color, w);
    s.bins.push_back(b);
  });
  c.each(root, "pedestrians", "pedestrians", [&](const YAML::Node& n, const std::string& w) {
    c.only(n, {"path", "speed_m_s", "start_delay_s", "diameter_m", "height_m", "color"}, w);
    Pedestrian p;
    if (!n["path"] || !n["path"].IsSequence() || n["path"].size() < 2) c.fail(n, w + ".path must hold at least 2 points");
    for (std::size_t i = 0; i < n["path"].size(); ++i) p.path_gcs.push_back(c.vec2(n["path"][i], w + ".path"));
    p.speed_m_s = c.num(n, "speed_m_s", 0.0, 3.0, w);
    p.start_delay_s = c.opt(n, "start_delay_s", 0, 0, 3600, w);
    p.diameter_m = c.opt(n, "diameter_m", p.diameter_m, 0.2, 1.0, w);
    p.height_m = c.opt(n, "height_m", p.height_m, 0.8, 2.2, w);
    p.color = c.color(n, "color", p.color, w);
    s.pedestrians.push_back(p);
  });
  c.each(root, "trees", "trees", [&](const YAML::Node& n, const std::string& w) {
    c.only(n, {"pos", "trunk_diameter_m", "trunk_height_m", "crown_radius_m"}, w);
    Tree t;
    t.pos_gcs = c.point(n, "pos", w);
    t.trunk_diameter_m = c.opt(n, "trunk_diameter_m", t.trunk_diameter_m, 0.05, 1.5, w);
    t.trunk_height_m = c.opt(n, "trunk_height_m", t.trunk_height_m, 0.5, 10, w);
    t.crown_radius_m = c.opt(n, "crown_radius_m", t.crown_radius_m, 0.2, 6, w);
    s.trees.push_back(t);
  });
  c.each(root, "walls", "walls", [&](const YAML::Node& n, const std::string& w) {
    c.only(n, {"from", "to", "height_m", "thickness_m", "color"}, w);
    Wall wl;
    wl.a_gcs = c.point(n, "from", w);
    wl.b_gcs = c.point(n, "to", w);
    wl.height_m = c.opt(n, "height_m", wl.height_m, 0.5, 50, w);
    wl.thickness_m = c.opt(n, "thickness_m", wl.thickness_m, 0.05, 2, w);
    wl.color = c.color(n, "color", wl.color, w);
    s.walls.push_back(wl);
  });
  c.each(root, "markings", "markings", [&](const YAML::Node& n, const std::string& w) {
    c.only(n, {"from", "to", "width_m", "color"}, w);
    Marking m;
    m.a_gcs = c.point(n, "from", w);
    m.b_gcs = c.point(n, "to", w);
    m.width_m = c.opt(n, "width_m", m.width_m, 0.01, 5, w);
    m.color = c.color(n, "color", m.color, w);
    s.markings.push_back(m);
  });
  c.each(root, "markers", "markers", [&](const YAML::Node& n, const std::string& w) {
    c.only(n, {"pos", "radius_m", "color", "emission"}, w);
    const YAML::Node p = n["pos"];
    if (!p || !p.IsSequence() || p.size() != 3) c.fail(p ? p : n, w + ".pos must be [x, y, z] in metres");
    Marker m;
    m.x_m = p[0].as<double>();
    m.y_m = p[1].as<double>();
    m.z_m = p[2].as<double>();
    if (m.z_m < 0 || m.z_m > 20) c.fail(p, w + ".pos z must be in [0, 20] m");
    m.radius_m = c.opt(n, "radius_m", m.radius_m, 0.005, 0.5, w);
    m.color = c.color(n, "color", m.color, w);
    m.emission = c.opt(n, "emission", 0.0, 0.0, 100.0, w);
    s.markers.push_back(m);
  });

  if (const YAML::Node l = root["light"]) {
    c.only(l, {"sun_azimuth_deg", "sun_elevation_deg", "sun_irradiance", "sky_irradiance", "clouds"}, "light");
    s.light.sun_azimuth_deg = c.num(l, "sun_azimuth_deg", -360, 360, "light");
    s.light.sun_elevation_deg = c.num(l, "sun_elevation_deg", 5, 89, "light");
    s.light.sun_irradiance = c.opt(l, "sun_irradiance", 1.0, 0.0, 10.0, "light");
    s.light.sky_irradiance = c.opt(l, "sky_irradiance", 0.35, 0.01, 10.0, "light");
    c.each(l, "clouds", "light.clouds", [&](const YAML::Node& n, const std::string& w) {
      c.only(n, {"start_s", "ramp_s", "hold_s", "sun_factor"}, w);
      Cloud cl;
      cl.start_s = c.num(n, "start_s", 0, 1e5, w);
      cl.ramp_s = c.opt(n, "ramp_s", 2, 0.1, 60, w);
      cl.hold_s = c.opt(n, "hold_s", 3, 0, 600, w);
      cl.sun_factor = c.num(n, "sun_factor", 0, 1, w);
      // Thesis 3.6.1: clouds change the illumination by up to a factor of 2. Check it on a sunlit flat surface.
      const double sun_flat = s.light.sun_irradiance * std::sin(s.light.sun_elevation_deg * kPi / 180);
      const double ratio = (sun_flat + s.light.sky_irradiance) / (cl.sun_factor * sun_flat + s.light.sky_irradiance);
      if (ratio > 2.0 + 1e-9) {
        c.fail(n["sun_factor"], w + ".sun_factor " + std::to_string(cl.sun_factor) + " dims sunlit ground by " +
                                    std::to_string(ratio) + "x; at most 2x is allowed");
      }
      s.light.clouds.push_back(cl);
    });
  }
  if (const YAML::Node o = root["odometry"]) {
    c.only(o, {"wheel_diameter_ratio", "wheelbase_ratio", "slip_sigma_per_sqrt_m"}, "odometry");
    s.odometry.wheel_diameter_ratio = c.opt(o, "wheel_diameter_ratio", 1.0, 0.9, 1.1, "odometry");
    s.odometry.wheelbase_ratio = c.opt(o, "wheelbase_ratio", 1.0, 0.8, 1.2, "odometry");
    s.odometry.slip_sigma_per_sqrt_m = c.opt(o, "slip_sigma_per_sqrt_m", 0.0, 0.0, 0.1, "odometry");
  }
  if (const YAML::Node sp = root["start_pose"]) {
    c.only(sp, {"pos", "heading_deg"}, "start_pose");
    const Vec2 p = c.point(sp, "pos", "start_pose");
    s.start_pose = {p.x, p.y, c.num(sp, "heading_deg", -360, 360, "start_pose") * kPi / 180};
  } else {
    const auto& cl = s.sidewalk.centerline_gcs;
    s.start_pose = {cl[0].x, cl[0].y, std::atan2(cl[1].y - cl[0].y, cl[1].x - cl[0].x)};
  }
  return s;
}

}  // namespace gd::sim
