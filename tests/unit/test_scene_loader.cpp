// Scene loader: shipped scenes hold what the issue asks for; a bad file is refused with its line and reason.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "scene.hpp"
#include "world.hpp"

namespace gd::sim {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("gd_scene_" + name + ".yaml");
  std::ofstream(p) << text;
  return p.string();
}

const char* kGood = R"(guidedog_scene: 1
name: t
sidewalk:
  centerline: [[0, 0], [10, 0], [20, 5]]
  width_m: 2.0
curb:
  height_m: 0.14
hydrants:
  - {pos: [3, 0.7]}
)";

// Returns the error message of loading `text`, or "" if it loaded.
std::string load_error(const std::string& name, const std::string& text) {
  try {
    load_scene(write_temp(name, text));
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneLoader, GoodSceneLoads) {
  EXPECT_EQ(load_error("good", kGood), "");
}

TEST(SceneLoader, UnknownFieldIsRefusedWithItsLine) {
  std::string t = kGood;
  t += "  - {pos: [5, 0.7], hieght_m: 0.7}\n";  // line 10, a typo
  const std::string e = load_error("typo", t);
  EXPECT_NE(e.find("gd_scene_typo.yaml:10:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown field 'hieght_m'"), std::string::npos) << e;
}

TEST(SceneLoader, BadValueIsRefusedWithItsLineAndRange) {
  std::string t = kGood;
  t.replace(t.find("height_m: 0.14"), 14, "height_m: 2.5");  // line 7
  const std::string e = load_error("range", t);
  EXPECT_NE(e.find(":7:"), std::string::npos) << e;
  EXPECT_NE(e.find("outside"), std::string::npos) << e;
}

TEST(SceneLoader, MissingFieldIsNamed) {
  std::string t = kGood;
  t.replace(t.find("  width_m: 2.0\n"), 15, "");
  const std::string e = load_error("missing", t);
  EXPECT_NE(e.find("missing field 'width_m'"), std::string::npos) << e;
}

TEST(SceneLoader, WrongTypeVersionAndSyntaxAreRefused) {
  std::string t = kGood;
  t.replace(t.find("width_m: 2.0"), 12, "width_m: wide");
  EXPECT_NE(load_error("type", t).find("must be a number"), std::string::npos);
  std::string v = kGood;
  v.replace(0, 16, "guidedog_scene: 2");
  const std::string ev = load_error("version", v);
  EXPECT_NE(ev.find(":1: unsupported scene version 2"), std::string::npos) << ev;
  const std::string es = load_error("syntax", "guidedog_scene: 1\nsidewalk: [1, 2\n");
  EXPECT_NE(es.find("YAML syntax error"), std::string::npos) << es;
  EXPECT_NE(load_error("colour", std::string(kGood) + "  - {pos: [5, 0.7], color: purple}\n").find("unknown colour 'purple'"), std::string::npos);
}

TEST(SceneLoader, CloudsDimmingMoreThanTwiceAreRefused) {
  std::string t = kGood;
  t += "light: {sun_azimuth_deg: 0, sun_elevation_deg: 60, sky_irradiance: 0.1, clouds: [{start_s: 1, sun_factor: 0.1}]}\n";
  EXPECT_NE(load_error("cloud", t).find("at most 2x"), std::string::npos);
}

TEST(SceneLoader, ShippedScenesHoldWhatTheRouteNeeds) {
  const Scene d = load_scene(resolve_scene_path("default"));
  const World wd(d);
  EXPECT_GE(wd.route_length_m(), 60.0);
  EXPECT_GE(d.sidewalk.centerline_gcs.size(), 3u);  // at least one bend
  EXPECT_GE(d.hydrants.size(), 2u);
  EXPECT_GE(d.poles.size(), 3u);
  EXPECT_GE(d.sewers.size(), 1u);
  for (const auto& p : d.poles) EXPECT_GE(p.height_m, 4.0);

  const Scene s = load_scene(resolve_scene_path("stress"));
  EXPECT_LT(s.light.sun_elevation_deg, 20.0);
  EXPECT_GE(s.light.clouds.size(), 1u);
  EXPECT_GE(s.pedestrians.size(), 1u);
  EXPECT_GE(s.curb.gaps_s_m.size(), 1u);
  EXPECT_GE(s.boxes.size(), 1u);
  EXPECT_NEAR(s.curb.color.r, s.curb.color.g, 0.02);  // gray
  // The box stands on the walking path.
  const World ws(s);
  double sm = 0, lat = 0;
  ws.route_coords(s.boxes[0].pos_gcs.x, s.boxes[0].pos_gcs.y, sm, lat);
  EXPECT_LT(std::abs(lat), 0.5);

  const Scene c = load_scene(resolve_scene_path("calibration"));
  EXPECT_GE(c.markers.size(), 12u);
  EXPECT_GE(c.markings.size(), 1u);
}

}  // namespace
}  // namespace gd::sim
