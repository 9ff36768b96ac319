// SIL: the trainer calibrates, teaches the short route from its teach plan (on a clear day: no box),
// and the dog repeats it with the box on the path; the report compares the repeat with the truth.
// Also: a corrupt route file is refused and the previous version is repeated instead.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <vector>
#include <filesystem>
#include <fstream>
#include <string>

#include "../test_files.hpp"
#include "mission/route_file.hpp"

namespace gd {
namespace {
namespace fs = std::filesystem;

const std::string& bin() {
  static const std::string b = std::string(GUIDEDOG_BINARY_DIR) + "/firmware/guidedog";
  return b;
}
int sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Rows of a CSV file of numbers after its header (non-numeric cells read as 0; outputs.csv's names are
// turned into 0 buzzer / 1 vibration first).
std::vector<std::vector<double>> read_rows(const fs::path& path) {
  std::vector<std::vector<double>> rows;
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  while (std::getline(f, line)) {
    std::vector<double> r;
    std::size_t i = 0;
    while (i <= line.size()) {
      const std::size_t j = std::min(line.find(',', i), line.size());
      const std::string cell = line.substr(i, j - i);
      r.push_back(cell == "buzzer" ? 0.0 : cell == "vibration" ? 1.0 : std::atof(cell.c_str()));
      i = j + 1;
    }
    rows.push_back(r);
  }
  return rows;
}
// The true position (x, y) at time t_s (the last sample at or before it).
std::array<double, 2> true_at(const std::vector<std::vector<double>>& truth, double t_s) {
  std::array<double, 2> p{truth.front()[1], truth.front()[2]};
  for (const auto& r : truth)
    if (r[0] <= t_s) p = {r[1], r[2]};
  return p;
}

struct Taught {
  fs::path dir;
  int teach_rc = -1;
};
// One teaching for all tests of this file (it is the slow part).
const Taught& taught() {
  static Taught t = [] {
    Taught x;
    x.dir = test::temp_path("gd_teach_repeat");
    fs::remove_all(x.dir);
    fs::create_directories(x.dir);
    const std::string d = x.dir.string();
    if (sh(bin() + " sim-calibrate --state-dir " + d + "/state > /dev/null") != 0) return x;
    if (sh(bin() + " teach-plan --scene short > " + d + "/short.plan") != 0) return x;
    x.teach_rc = sh(bin() + " teach --scene short --no-dynamic --plan " + d + "/short.plan --state-dir " + d + "/state --out " + d + "/teach > " + d +
                    "/teach.log 2>&1");
    return x;
  }();
  return t;
}

TEST(TeachRepeat, TheTaughtRouteHasItsNodesAndTheRepeatArrivesAroundTheBoxWithoutCollision) {
  const Taught& t = taught();
  ASSERT_EQ(t.teach_rc, 0) << test::slurp((t.dir / "teach.log").string());
  const std::string d = t.dir.string();
  mission::Route route;
  const mission::RouteStatus st = mission::load_route(mission::route_path(d + "/state", "short"), route);
  ASSERT_TRUE(st.ok) << st.reason;
  int landmarks = 0, loc_nodes = 0;
  for (const auto& n : route.nodes) {
    landmarks += n.type == mission::NodeType::hydrant || n.type == mission::NodeType::light_pole;
    loc_nodes += n.type == mission::NodeType::localization;
  }
  EXPECT_EQ(landmarks, 2);
  EXPECT_EQ(loc_nodes, 2);
  // The hydrant as far from the pose it is looked at from as it truly is. (The route frame is the
  // teaching's odometry, which turns away from the truth by about a degree per metre in this scene, so
  // the map's coordinates are not the scene's; distances between near nodes are.)
  const nlohmann::json tm = nlohmann::json::parse(test::slurp(d + "/teach/mission.json"));
  const auto truth = read_rows(t.dir / "teach" / "truth.csv");
  ASSERT_FALSE(truth.empty());
  int checked = 0;
  for (std::size_t i = 1; i < route.nodes.size(); ++i) {
    if (route.nodes[i].type != mission::NodeType::hydrant) continue;
    const auto& loc = route.nodes[i - 1];
    ASSERT_EQ(loc.type, mission::NodeType::localization);
    double t_learned = -1;
    for (const auto& e : tm["events"])
      if (e["kind"] == "node_learned" && e["node"] == static_cast<int>(i)) t_learned = e["t_s"];
    ASSERT_GE(t_learned, 0);
    const std::array<double, 2> q = true_at(truth, t_learned);
    const double d_map = std::hypot(route.nodes[i].pose.x_m - loc.pose.x_m, route.nodes[i].pose.y_m - loc.pose.y_m);
    const double d_true = std::hypot(6.0 - q[0], 0.72 - q[1]);
    EXPECT_NEAR(d_map, d_true, 0.05);
    ++checked;
  }
  EXPECT_EQ(checked, 1);

  ASSERT_EQ(sh(bin() + " run --scene short --auto-go --state-dir " + d + "/state --out " + d + "/repeat > " + d + "/repeat.log 2>&1"), 0)
      << test::slurp(d + "/repeat.log");
  ASSERT_EQ(sh(bin() + " report --scene short --teach " + d + "/teach --repeat " + d + "/repeat --out " + d + " > /dev/null"), 0);
  const nlohmann::json s = nlohmann::json::parse(test::slurp(d + "/summary.json"));
  EXPECT_TRUE(s["arrived"].get<bool>());
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  EXPECT_LT(s["arrival_error_m"].get<double>(), 0.2) << s.dump();
  EXPECT_LT(s["lateral_rms_m"].get<double>(), 0.1) << s.dump();
  EXPECT_GE(s["obstacles_avoided"].get<int>() + s["blocked"].get<int>(), 1) << s.dump();  // the box was seen and dealt with
  EXPECT_GE(s["landmark_fixes"].get<int>(), 1) << s.dump();
  EXPECT_GT(s["min_curb_distance_m"].get<double>(), s["dist1_m"].get<double>() - 0.05) << s.dump();
  EXPECT_TRUE(fs::exists(t.dir / "map.png"));
  for (const char* k : {"lateral_max_m", "landmarks_missed", "overruns", "worst_cycle_ms"}) EXPECT_TRUE(s.contains(k)) << k;
}

TEST(TeachRepeat, ACorruptRouteFileIsRefusedAndThePreviousVersionIsRepeated) {
  const Taught& t = taught();
  ASSERT_EQ(t.teach_rc, 0);
  const fs::path state = t.dir / "state2";
  fs::remove_all(state);
  fs::create_directories(state / "routes");
  fs::copy_file(t.dir / "state" / "calibration.json", state / "calibration.json");
  const std::string file = mission::route_path(state.string(), "short");
  // An earlier good save is the previous version; the current file is cut short.
  fs::copy_file(mission::route_path((t.dir / "state").string(), "short"), file + ".prev");
  std::string text = test::slurp(mission::route_path((t.dir / "state").string(), "short"));
  { std::ofstream f(file); f << text.substr(0, text.size() / 2); }
  const std::string log = (t.dir / "repeat2.log").string();
  ASSERT_EQ(sh(bin() + " run --scene short --auto-go --max-time 5 --state-dir " + state.string() + " --out " + (t.dir / "repeat2").string() + " > " + log +
               " 2>&1"),
            3);  // time limit: it started on the previous version (5 s is not the whole route)
  const std::string out = test::slurp(log);
  EXPECT_NE(out.find("truncated or corrupt"), std::string::npos) << out;
  EXPECT_NE(out.find("start pose confirmed"), std::string::npos) << out;
  // The corrupt file is left as it was for the trainer to see; nothing was written over it.
  EXPECT_EQ(test::slurp(file), text.substr(0, text.size() / 2));
  // Without a previous version there is nothing to repeat: a clear message and exit 6, no move.
  fs::remove(file + ".prev");
  EXPECT_EQ(sh(bin() + " run --scene short --auto-go --state-dir " + state.string() + " --out " + (t.dir / "repeat3").string() + " > " + log + " 2>&1"), 6);
  EXPECT_NE(test::slurp(log).find("no usable route to repeat"), std::string::npos);
}

}  // namespace
}  // namespace gd

namespace gd {
namespace {

TEST(TeachRepeat, TheSelectButtonStepsThroughTheDogsRoutes) {
  const Taught& t = taught();
  ASSERT_EQ(t.teach_rc, 0);
  const fs::path state = t.dir / "state3";
  fs::remove_all(state);
  fs::create_directories(state / "routes");
  fs::copy_file(t.dir / "state" / "calibration.json", state / "calibration.json");
  for (const char* name : {"home", "work"}) fs::copy_file(mission::route_path((t.dir / "state").string(), "short"), mission::route_path(state.string(), name));
  const std::string log = (t.dir / "select.log").string();
  // No go press: the dog waits with route 1 selected; a select press makes it route 2; nothing moves.
  EXPECT_EQ(sh(bin() + " run --scene short --press select@2.5 --max-time 6 --state-dir " + state.string() + " --out " + (t.dir / "select").string() + " > " +
               log + " 2>&1"),
            3);
  const std::string out = test::slurp(log);
  const std::size_t r1 = out.find("route 1 selected: home"), r2 = out.find("route 2 selected: work");
  EXPECT_NE(r1, std::string::npos) << out;
  EXPECT_NE(r2, std::string::npos) << out;
  EXPECT_LT(r1, r2);
  EXPECT_EQ(out.find("SAFE STOP"), std::string::npos);
  // And it never moved: the sim's truth ends where it started.
  EXPECT_NE(out.find("travelled 0.0 m"), std::string::npos) << out;
}

}  // namespace
}  // namespace gd

namespace gd {
namespace {

// The whole firmware on the simulated dog: the camera, then the serial line, pulled in the middle of the
// route and put back 5 s later. The dog must stop and stay stopped, tell the user by the fault pattern
// until the user's go is taken, refuse a go while the device is away, and go on from where it stands
// when it is back: to the end of the route, without a collision.
TEST(TeachRepeat, APulledCameraOrSerialLineStopsTheDogAndItGoesOnWhenTheDeviceIsBack) {
  const Taught& t = taught();
  ASSERT_EQ(t.teach_rc, 0) << test::slurp((t.dir / "teach.log").string());
  struct Pull {
    const char* device;
    const char* fault;
    double max_stop_m;  // true travel from the pull to rest
  };
  // The camera: 1 s without frames, then the deceleration. The serial line: 1 s without a SIP on our side,
  // while the robot drives on until its own 2 s watchdog, then decelerates (the base's safety, not ours).
  const Pull pulls[] = {{"camera", "camera stopped delivering frames", 0.9}, {"serial", "base link lost", 1.8}};
  const double pull_s = 17.0, away_s = 5.0;
  for (const Pull& p : pulls) {
    SCOPED_TRACE(p.device);
    const fs::path out = t.dir / (std::string("pull_") + p.device);
    const std::string log = out.string() + ".log";
    // A go while it is still away (refused), then one after it is back.
    const std::string presses = "go@" + std::to_string(pull_s + 3) + ",go@" + std::to_string(pull_s + away_s + 4);
    ASSERT_EQ(sh(bin() + " run --scene short --auto-go --state-dir " + (t.dir / "state").string() + " --out " + out.string() + " --unplug " + p.device + "@" +
                 std::to_string(pull_s) + ":" + std::to_string(away_s) + " --press " + presses + " > " + log + " 2>&1"),
              0)
        << test::slurp(log);
    const std::string text = test::slurp(log);
    EXPECT_NE(text.find(std::string("SAFE STOP: ") + p.fault), std::string::npos) << text;
    EXPECT_NE(text.find("go refused"), std::string::npos) << text;
    const nlohmann::json m = nlohmann::json::parse(test::slurp((out / "mission.json").string()));
    EXPECT_EQ(m["final_state"], "arrived");
    ASSERT_EQ(m["safe_stops"].size(), 1u) << m["safe_stops"].dump();
    const nlohmann::json& ss = m["safe_stops"][0];
    EXPECT_EQ(ss["fault"], p.fault);
    const double stop_t = ss["t_s"], gone_t = ss["gone_t_s"], go_t = ss["go_t_s"];
    EXPECT_GE(stop_t, pull_s);
    EXPECT_LE(stop_t, pull_s + 1.5);                  // the parent's timeouts: camera 1 s, link 1 s
    EXPECT_GE(gone_t, pull_s + away_s);               // not cleared while the device was away
    EXPECT_LE(gone_t, pull_s + away_s + 3.0);         // the link re-handshakes after its retry pause
    EXPECT_GE(go_t, pull_s + away_s + 4.0 - 0.1);     // the refused go did not count
    // Stopped and stayed stopped until the go: the truth, not the firmware's belief.
    const auto truth = read_rows(out / "truth.csv");
    ASSERT_GT(truth.size(), 100u);
    const auto at_pull = true_at(truth, pull_s), at_rest = true_at(truth, pull_s + 4.0), before_go = true_at(truth, go_t);
    EXPECT_LT(std::hypot(at_rest[0] - at_pull[0], at_rest[1] - at_pull[1]), p.max_stop_m);
    EXPECT_LT(std::hypot(before_go[0] - at_rest[0], before_go[1] - at_rest[1]), 0.01) << "moved while stopped";
    // The fault pattern (pulses on both lines) while it stood, and not after the go was taken.
    int buzz = 0, vib = 0, late = 0;
    for (const auto& r : read_rows(out / "outputs.csv")) {
      if (r[2] != 1.0) continue;
      if (r[0] >= stop_t && r[0] < go_t) (r[1] == 0.0 ? buzz : vib) += 1;
      if (r[0] >= go_t + 1.4 && r[0] < go_t + 4.0 && r[1] == 0.0) ++late;  // after the starting cue, driving
    }
    EXPECT_GE(buzz, 10);
    EXPECT_GE(vib, 10);
    EXPECT_LT(late, 3) << "the fault pattern went on after the go";
    ASSERT_EQ(sh(bin() + " report --scene short --teach " + (t.dir / "teach").string() + " --repeat " + out.string() + " --out " + out.string() +
                 " > /dev/null"),
              0);
    const nlohmann::json s = nlohmann::json::parse(test::slurp((out / "summary.json").string()));
    EXPECT_TRUE(s["arrived"].get<bool>());
    EXPECT_EQ(s["collisions"].get<int>(), 0);
    EXPECT_LT(s["arrival_error_m"].get<double>(), 0.25) << s.dump();
  }
}

}  // namespace
}  // namespace gd
