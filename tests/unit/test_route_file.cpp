// The path map's route files: a round trip, and every kind of bad file refused whole with the saved map
// (and its previous version) kept.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <fstream>
#include <memory>

#include "../resigned_json.hpp"
#include "../test_files.hpp"
#include "mission/route_file.hpp"

namespace gd {
namespace {
namespace fs = std::filesystem;
using mission::Node;
using mission::NodeType;

std::unique_ptr<mission::Route> sample_route(double end_x = 20.0) {
  auto r = std::make_unique<mission::Route>();
  EXPECT_TRUE(r->set_name("home_to_shop"));
  auto add = [&](NodeType t, double x, double y, double h, float radius = 0) {
    Node n;
    n.type = t;
    n.pose = {x, y, h};
    n.radius_m = radius;
    n.params.env_intensity = 101.5f;
    n.params.colour = {340, 20, 0.6f, 0.95f, false, 0.4f, 0.9f};
    EXPECT_TRUE(r->nodes.push_back(n));
  };
  add(NodeType::terminal, 0, 0, 0);
  add(NodeType::curb_following, 10, 0.1, 0.01);
  add(NodeType::localization, 11.2, 0.05, 0.0);
  add(NodeType::hydrant, 12.0, 0.72, 0, 0.125f);
  add(NodeType::fixed_obstacle, 27.0, -0.7, 0, 0.6f);
  add(NodeType::terminal, end_x, 0, 0);
  r->nodes[1].curb_distance_m = 0.5f;
  return r;
}

fs::path fresh_dir(const char* name) {
  const fs::path d = test::temp_path(name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(RouteFile, RoundTripKeepsEveryField) {
  const fs::path d = fresh_dir("gd_route_rt");
  const std::string path = mission::route_path(d.string(), "home_to_shop");
  auto r = sample_route();
  ASSERT_TRUE(mission::save_route(path, *r).ok);
  auto back = std::make_unique<mission::Route>();
  const mission::RouteStatus st = mission::load_route(path, *back);
  ASSERT_TRUE(st.ok) << st.reason;
  EXPECT_EQ(back->name_str(), "home_to_shop");
  ASSERT_EQ(back->nodes.size(), r->nodes.size());
  for (std::size_t i = 0; i < r->nodes.size(); ++i) {
    EXPECT_EQ(back->nodes[i].type, r->nodes[i].type);
    EXPECT_DOUBLE_EQ(back->nodes[i].pose.x_m, r->nodes[i].pose.x_m);
    EXPECT_DOUBLE_EQ(back->nodes[i].pose.y_m, r->nodes[i].pose.y_m);
    EXPECT_FLOAT_EQ(back->nodes[i].radius_m, r->nodes[i].radius_m);
    EXPECT_FLOAT_EQ(back->nodes[i].params.colour.s_min, 0.6f);
    EXPECT_FLOAT_EQ(back->nodes[i].params.env_intensity, 101.5f);
  }
  EXPECT_FLOAT_EQ(back->nodes[1].curb_distance_m, 0.5f);
  EXPECT_EQ(mission::list_routes(d.string()), std::vector<std::string>{"home_to_shop"});
}

// Loading `path` is refused with `reason` in its message, and nothing of the file half-loaded.
void expect_refused_whole(const std::string& path, const char* reason) {
  auto out = std::make_unique<mission::Route>();
  out->nodes.clear();
  const mission::RouteStatus st = mission::load_route(path, *out);
  EXPECT_FALSE(st.ok);
  EXPECT_NE(st.reason.find(reason), std::string::npos) << st.reason;
  EXPECT_EQ(out->nodes.size(), 0u) << "half-loaded";
}

TEST(RouteFile, BadFilesAreRefusedWholeAndThePreviousVersionStillLoads) {
  const fs::path d = fresh_dir("gd_route_bad");
  const std::string path = mission::route_path(d.string(), "r");
  auto v1 = sample_route(20.0), v2 = sample_route(30.0);
  ASSERT_TRUE(mission::save_route(path, *v1).ok);
  ASSERT_TRUE(mission::save_route(path, *v2).ok);  // v1 becomes path.prev
  const std::string good = test::slurp(path);
  struct Case { const char* what; std::string text; const char* reason; };
  std::string flipped = good;
  flipped[flipped.find("30.0")] = '4';  // one digit changed: the checksum no longer matches
  std::string newer = good;
  newer.replace(newer.find("\"version\": 1"), 12, "\"version\": 9");
  const Case cases[] = {
      {"truncated", good.substr(0, good.size() / 2), "truncated or corrupt"},
      {"corrupt", flipped, "checksum mismatch"},
      {"foreign", "{\"format\": \"something_else\", \"version\": 1}", "not a guidedog route file"},
      {"newer", newer, "newer than this firmware"},
      {"empty", "", "truncated or corrupt"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    { std::ofstream(path, std::ios::binary) << c.text; }
    expect_refused_whole(path, c.reason);
    // The previous version is still there and loads.
    auto out = std::make_unique<mission::Route>();
    const mission::RouteStatus prev = mission::load_route_or_previous(path, *out);
    ASSERT_TRUE(prev.ok) << prev.reason;
    EXPECT_NE(prev.reason.find(".prev"), std::string::npos);
    EXPECT_DOUBLE_EQ(out->nodes.back().pose.x_m, 20.0);
  }
}

// Behind a checksum made right again (a hand edit, another tool): a value out of its type's range is
// refused by name, never cast (a double outside int's or float's range cast is undefined behaviour).
TEST(RouteFile, ValuesOutOfRangeUnderAGoodChecksumAreRefusedByName) {
  const fs::path d = fresh_dir("gd_route_range");
  const std::string path = mission::route_path(d.string(), "r");
  ASSERT_TRUE(mission::save_route(path, *sample_route()).ok);
  const std::string good = test::slurp(path);
  using nlohmann::json;
  struct Case { const char* what; std::function<void(json&)> edit; const char* reason; };
  const Case cases[] = {
      {"version far too new", [](json& j) { j["version"] = 1e300; }, "newer than this firmware"},
      {"version fractional", [](json& j) { j["version"] = 0.5; }, "bad route version"},
      {"version far negative", [](json& j) { j["version"] = -1e300; }, "bad route version"},
      {"a float field", [](json& j) { j["dist1_m"] = 1e300; }, "'dist1_m' is out of range for a float"},
      {"a node's float", [](json& j) { j["nodes"][1]["radius_m"] = -3.5e38; }, "'radius_m' is out of range"},
      {"a pair", [](json& j) { j["nodes"][3]["params"]["omega_deg"] = {1e300, 0}; }, "'omega_deg' is out of range"},
      {"a number as text", [](json& j) { j["nodes"][2]["x_m"] = "12"; }, "'x_m' has the wrong type"},
      {"a node far away", [](json& j) { j["nodes"][2]["x_m"] = 1e300; }, "node 2 (localization) lies out of any route's reach"},
      {"a huge radius", [](json& j) { j["nodes"][3]["radius_m"] = 3e38; }, "node 3 (hydrant) has a radius or curb reading out of range"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    { std::ofstream(path, std::ios::binary) << test::resigned(good, c.edit); }
    expect_refused_whole(path, c.reason);
  }
}

// Every number of a saved route replaced in turn by a hostile value under a good checksum: the loader
// returns (the sanitizer build fails a cast out of range), refuses with the file named, or loads a
// route that validates and saves again.
TEST(RouteFile, AnyNumberReplacedByAHostileValueLoadsValidOrIsRefused) {
  const fs::path d = fresh_dir("gd_route_hostile");
  const std::string path = mission::route_path(d.string(), "r");
  ASSERT_TRUE(mission::save_route(path, *sample_route()).ok);
  const std::string good = test::slurp(path);
  int refused = 0, loaded = 0;
  const std::size_t numbers = test::for_each_hostile_file(good, 1500, 11, [&](const auto& at, const nlohmann::json& v, const std::string& text) {
    { std::ofstream(path, std::ios::binary) << text; }
    auto out = std::make_unique<mission::Route>();
    out->nodes.clear();
    const mission::RouteStatus st = mission::load_route(path, *out);
    if (!st.ok) {
      ++refused;
      EXPECT_EQ(st.reason.rfind(path, 0), 0u) << st.reason;
      EXPECT_EQ(out->nodes.size(), 0u) << at.to_string() << " = " << v.dump() << ": half-loaded";
      return;
    }
    ++loaded;
    EXPECT_EQ(mission::validate(*out), "") << at.to_string() << " = " << v.dump();
    EXPECT_TRUE(mission::save_route((d / "again.route.json").string(), *out).ok) << at.to_string() << " = " << v.dump();
  });
  EXPECT_GT(numbers, 100u);
  EXPECT_GT(refused, 100);
  EXPECT_GT(loaded, 10);  // values in range (0, -1, 0.5 where a number may be anything) still load
}

TEST(RouteFile, AFailedSaveLeavesTheSavedRouteAsItWas) {
  const fs::path d = fresh_dir("gd_route_fail");
  const std::string path = mission::route_path(d.string(), "r");
  auto v1 = sample_route();
  ASSERT_TRUE(mission::save_route(path, *v1).ok);
  const std::string before = test::slurp(path);
  auto bad = sample_route();
  bad->nodes[0].type = NodeType::curb_following;  // no start node: invalid
  const mission::RouteStatus st = mission::save_route(path, *bad);
  EXPECT_FALSE(st.ok);
  EXPECT_NE(st.reason.find("start"), std::string::npos) << st.reason;
  EXPECT_EQ(test::slurp(path), before);
  // An unwritable place fails with a message, nothing half-written.
  const mission::RouteStatus st2 = mission::save_route("/proc/no/such/dir/r.route.json", *v1);
  EXPECT_FALSE(st2.ok);
  EXPECT_FALSE(st2.reason.empty());
}

TEST(RouteFile, ValidationNamesTheProblem) {
  auto r = sample_route();
  EXPECT_EQ(mission::validate(*r), "");
  r->nodes[3].radius_m = 0;
  EXPECT_NE(mission::validate(*r).find("node 3 (hydrant) has no radius"), std::string::npos);
  auto r2 = sample_route();
  r2->dist2_m = r2->dist1_m;
  EXPECT_NE(mission::validate(*r2).find("Dist1"), std::string::npos);
  mission::Route r3;
  EXPECT_FALSE(r3.set_name("bad name!"));
  EXPECT_FALSE(r3.set_name(std::string(40, 'a')));
  EXPECT_TRUE(r3.set_name("ok_name-2"));
}

TEST(FixedVector, RefusesWhenFull) {
  mission::FixedVector<int, 3> v;
  EXPECT_TRUE(v.push_back(1));
  EXPECT_TRUE(v.push_back(2));
  EXPECT_TRUE(v.push_back(3));
  EXPECT_FALSE(v.push_back(4));
  EXPECT_EQ(v.size(), 3u);
  EXPECT_EQ(v.back(), 3);
}

}  // namespace
}  // namespace gd
