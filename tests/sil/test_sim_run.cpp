// SIL: the guidedog binary runs the default plan on the simulated dog (stepped clock) and its outputs agree
// with the simulator's ground truth. The plan is driven on odometry alone (a commissioning drive), so the
// scene's odometry errors (the issue's, which is why the dog follows the curb) are scaled to a fiftieth here
// (0.5 % wheel mismatch turns the dog by 0.9 deg per metre: a metre off the line after 15 m).
#include <gtest/gtest.h>

#include "../test_files.hpp"
#include "scene.hpp"
#include "scene_variant.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <vector>

namespace {

std::vector<std::vector<double>> read_csv(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(f, line)) {
    std::vector<double> r;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) r.push_back(std::stod(cell));
    rows.push_back(r);
  }
  return rows;
}

TEST(SimRun, DefaultPlanFinishesWithoutCollisionAndTheFirmwareOdometryIsTheRobots) {
  namespace fs = std::filesystem;
  const fs::path out = gd::test::temp_path("gd_sil_run");
  gd::test::TempPaths::instance().add(out.string() + ".log");  // the run's output beside its folder
  fs::remove_all(out);
  const std::string cmd = std::string(GUIDEDOG_BINARY_DIR) + "/firmware/guidedog run --plan " + std::string(GUIDEDOG_SOURCE_DIR) + "/hal/sim/scenes/default.plan.yaml --no-dynamic --odometry-scale 0.02 --width 320 --out " + out.string() + " > " +
                          (out.string() + ".log") + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "see " << out << ".log";
  for (const char* f : {"map.png", "truth.csv", "track.csv", "omni_start.png", "omni_bend.png", "omni_end.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto truth = read_csv(out / "truth.csv");
  const auto track = read_csv(out / "track.csv");
  ASSERT_GT(truth.size(), 100u);
  ASSERT_GT(track.size(), 100u);
  EXPECT_EQ(truth.back()[7], 0.0) << "collisions";
  // Planned end: 40 m east, then 26.5 m along the 25.64 deg segment. Odometry-only driving drifts, but
  // stays on the sidewalk with the default scene's error parameters.
  const double ex = 40 + 26.5 * std::cos(25.64 * M_PI / 180), ey = 26.5 * std::sin(25.64 * M_PI / 180);
  EXPECT_LT(std::hypot(truth.back()[1] - ex, truth.back()[2] - ey), 1.5);
  // The firmware's odometry (decoded from SIPs over the pty) is the robot's own, up to one SIP period old.
  std::size_t j = 0;
  double worst = 0;
  for (const auto& ft : track) {
    while (j + 1 < truth.size() && truth[j + 1][0] <= ft[0]) ++j;
    worst = std::max(worst, std::hypot(ft[1] - truth[j][4], ft[2] - truth[j][5]));
  }
  EXPECT_LT(worst, 0.1);  // 0.8 m/s * one 100 ms SIP period + sampling
  // And the odometry has drifted from the truth by a measurable amount: the sim is not ideal.
  EXPECT_GT(std::hypot(truth.back()[1] - truth.back()[4], truth.back()[2] - truth.back()[5]), 0.01);
}

using gd::test::slurp;

TEST(SimRun, TheSameSeedGivesTheSameRunAndAnotherSeedDoesNot) {
  namespace fs = std::filesystem;
  const fs::path base = gd::test::temp_path("gd_sil_seed");
  fs::remove_all(base);
  auto run = [&](const std::string& name, int seed) {
    const fs::path out = base / name;
    const std::string cmd = std::string(GUIDEDOG_BINARY_DIR) + "/firmware/guidedog run --plan " + std::string(GUIDEDOG_SOURCE_DIR) + "/hal/sim/scenes/default.plan.yaml --no-dynamic --odometry-scale 0.02 --width 160 --max-time 30 --seed " +
                            std::to_string(seed) + " --out " + out.string() + " > /dev/null 2>&1";
    std::system(cmd.c_str());  // exit 3 at the time limit is expected here
    return out;
  };
  const fs::path a = run("a", 5), b = run("b", 5), c = run("c", 6);
  ASSERT_FALSE(slurp(a / "truth.csv").empty());
  ASSERT_FALSE(slurp(a / "omni_hydrant1.png").empty());
  EXPECT_EQ(slurp(a / "truth.csv"), slurp(b / "truth.csv"));
  EXPECT_EQ(slurp(a / "track.csv"), slurp(b / "track.csv"));
  EXPECT_EQ(slurp(a / "omni_hydrant1.png"), slurp(b / "omni_hydrant1.png"));
  EXPECT_NE(slurp(a / "truth.csv"), slurp(c / "truth.csv"));
}

}  // namespace

namespace {

TEST(SimRun, TheLoopReportsItsTasksAndTheStateMachineArrives) {
  namespace fs = std::filesystem;
  const fs::path out = gd::test::temp_path("gd_sil_run_loop");
  gd::test::TempPaths::instance().add(out.string() + ".log");  // the run's output beside its folder
  fs::remove_all(out);
  const std::string cmd = std::string(GUIDEDOG_BINARY_DIR) + "/firmware/guidedog run --plan " + std::string(GUIDEDOG_SOURCE_DIR) + "/hal/sim/scenes/default.plan.yaml --no-dynamic --odometry-scale 0.02 --width 160 --out " + out.string() + " > " +
                          (out.string() + ".log") + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "see " << out << ".log";
  const std::string loop = slurp((out / "loop.json").string());
  EXPECT_NE(loop.find("\"final_state\": \"arrived\""), std::string::npos) << loop;
  EXPECT_NE(loop.find("\"fault\": \"none\""), std::string::npos) << loop;
  for (const char* k : {"\"ticks\"", "\"overruns\"", "\"late_ticks\"", "\"worst_cycle_ms\"", "\"link\"", "\"handle\"", "\"control\""})
    EXPECT_NE(loop.find(k), std::string::npos) << k;
  const std::string log = slurp(out.string() + ".log");
  // The starting cue before the first move: "starting" is printed at connect, the first move 1.3 s later.
  EXPECT_NE(log.find("start pose confirmed, starting"), std::string::npos);
}

TEST(SimRun, TheStopButtonStopsTheDogAtOnceAndTheRunEndsInASafeStop) {
  namespace fs = std::filesystem;
  const fs::path out = gd::test::temp_path("gd_sil_run_stop");
  gd::test::TempPaths::instance().add(out.string() + ".log");  // the run's output beside its folder
  fs::remove_all(out);
  const std::string cmd = std::string(GUIDEDOG_BINARY_DIR) + "/firmware/guidedog run --plan " + std::string(GUIDEDOG_SOURCE_DIR) + "/hal/sim/scenes/default.plan.yaml --no-dynamic --odometry-scale 0.02 --width 160 --press stop@25 --out " + out.string() +
                          " > " + (out.string() + ".log") + " 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 4) << "a fault ends the run with exit code 4";
  EXPECT_NE(slurp((out / "loop.json").string()).find("\"fault\": \"stop button\""), std::string::npos);
  EXPECT_NE(slurp(out.string() + ".log").find("SAFE STOP: stop button"), std::string::npos);
  // Truth: the dog was moving at 0.8 m/s when the stop was pressed at 25 s, and came to rest at once: it
  // travelled no more than a stopping distance after the press, and not the whole route.
  const auto truth = read_csv(out / "truth.csv");
  ASSERT_GT(truth.size(), 50u);
  double x_at_press = 0;
  for (const auto& t : truth)
    if (t[0] <= 25.0) x_at_press = t[1];
  EXPECT_GT(x_at_press, 5.0);
  EXPECT_LT(truth.back()[1] - x_at_press, 0.6);
  EXPECT_EQ(truth.back()[7], 0.0) << "collisions";
  // At rest at the end: the last second of truth does not move.
  const auto& last = truth.back();
  const auto& before = truth[truth.size() - 10];
  EXPECT_LT(std::hypot(last[1] - before[1], last[2] - before[2]), 0.01);
}

}  // namespace

// check-scene --variant prints where the variant put the boxes, hydrants and light poles: the same
// places the simulator's own variation gives (in-process, the peer), each to the millimetre printed.
TEST(SimRun, CheckSceneListsTheVariantsBoxesAndLandmarksWhereTheSimulatorPutsThem) {
  namespace fs = std::filesystem;
  const fs::path out = gd::test::temp_path("gd_sil_check_scene.txt");
  const std::string cmd = std::string(GUIDEDOG_BINARY_DIR) + "/firmware/guidedog check-scene stress --variant 1006 > " + out.string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string text = gd::test::slurp(out.string());
  gd::sim::Scene s = gd::sim::load_scene(gd::sim::resolve_scene_path("stress"));
  gd::sim::vary_scene(s, 1006);
  const auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("\nhydrant at "), s.hydrants.size());
  EXPECT_EQ(count("light pole at "), s.poles.size());
  char line[96];
  for (const auto& h : s.hydrants) {
    std::snprintf(line, sizeof line, "hydrant at (%.3f, %.3f) m", h.pos_gcs.x, h.pos_gcs.y);
    EXPECT_NE(text.find(line), std::string::npos) << line << "\n" << text;
  }
  for (const auto& p : s.poles) {
    std::snprintf(line, sizeof line, "light pole at (%.3f, %.3f) m", p.pos_gcs.x, p.pos_gcs.y);
    EXPECT_NE(text.find(line), std::string::npos) << line << "\n" << text;
  }
  // The variant moved them: not the scene file's places.
  const gd::sim::Scene plain = gd::sim::load_scene(gd::sim::resolve_scene_path("stress"));
  std::snprintf(line, sizeof line, "light pole at (%.3f, %.3f) m", plain.poles[0].pos_gcs.x, plain.poles[0].pos_gcs.y);
  EXPECT_EQ(text.find(line), std::string::npos) << "the variant left the first pole where the scene file has it";
}
