// SIL: a trainer's calibration session with the binary: render the site, calibrate, and a failed second
// calibration leaves the saved file as it was.
#include <gtest/gtest.h>

#include "../test_files.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "omni_optics.hpp"
#include "scene.hpp"

namespace {

using gd::test::slurp;

TEST(PanoCalibrateCli, CalibratesFromTheSiteAndARefusedRunKeepsTheFile) {
  namespace fs = std::filesystem;
  const fs::path dir = gd::test::temp_path("gd_sil_pano");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string bin = std::string(GUIDEDOG_BINARY_DIR) + "/firmware/guidedog";
  const std::string scenes = std::string(GUIDEDOG_SOURCE_DIR) + "/hal/sim/scenes/";
  const std::string site = (dir / "site.png").string(), street = (dir / "street.png").string(), cal = (dir / "cal.json").string();
  ASSERT_EQ(std::system((bin + " render --scene calibration --out " + site + " > /dev/null").c_str()), 0);
  ASSERT_EQ(std::system((bin + " render --scene default --out " + street + " > /dev/null").c_str()), 0);
  const std::string out = (dir / "out.json").string();
  ASSERT_EQ(std::system((bin + " pano-calibrate --image " + site + " --survey " + scenes + "calibration.yaml --out " + cal + " > " + out).c_str()), 0);
  const std::string summary = slurp(out);
  EXPECT_NE(summary.find("\"outliers\": []"), std::string::npos) << summary;
  const std::string saved = slurp(cal);
  ASSERT_FALSE(saved.empty());
  // No markers in this image: refused with a reason and a non-zero exit; the saved calibration is intact.
  const std::string err = (dir / "err.txt").string();
  const int rc = std::system((bin + " pano-calibrate --image " + street + " --survey " + scenes + "calibration.yaml --out " + cal + " 2> " + err).c_str());
  EXPECT_NE(rc, 0);
  EXPECT_NE(slurp(err).find("refused"), std::string::npos) << slurp(err);
  EXPECT_EQ(slurp(cal), saved);

  // The firmware loads the calibration at start-up and builds its per-pixel table once.
  const std::string run_out = (dir / "run.txt").string();
  std::system((bin + " run --plan " + scenes + "default.plan.yaml --max-time 1 --calibration " + cal + " --out " + (dir / "run").string() + " > " + run_out + " 2>&1").c_str());
  EXPECT_NE(slurp(run_out).find("per-pixel table built"), std::string::npos) << slurp(run_out);
  // A camera of another size than the calibration's is refused before anything moves.
  EXPECT_NE(std::system((bin + " run --plan " + scenes + "default.plan.yaml --width 400 --max-time 1 --calibration " + cal + " --out " + (dir / "run2").string() + " > " + run_out + " 2>&1").c_str()), 0);
  EXPECT_NE(slurp(run_out).find("but the camera gives 400x300"), std::string::npos) << slurp(run_out);
  // Neither the file nor a previous version usable: no start.
  {
    std::ofstream(cal) << "garbage";
    std::ofstream(cal + ".prev") << "garbage";
  }
  EXPECT_NE(std::system((bin + " run --plan " + scenes + "default.plan.yaml --max-time 1 --calibration " + cal + " --out " + (dir / "run3").string() + " > " + run_out + " 2>&1").c_str()), 0);
  EXPECT_NE(slurp(run_out).find("no usable calibration"), std::string::npos) << slurp(run_out);
}

TEST(PanoCalibrateCli, APointsFileCalibratesAndAMalformedOneIsRefused) {
  namespace fs = std::filesystem;
  const fs::path dir = gd::test::temp_path("gd_sil_pano_points");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string bin = std::string(GUIDEDOG_BINARY_DIR) + "/firmware/guidedog";
  const std::string site = (dir / "site.png").string(), cal = (dir / "cal.json").string();
  ASSERT_EQ(std::system((bin + " render --scene calibration --out " + site + " > /dev/null").c_str()), 0);
  // A trainer's points file: where each surveyed marker appears in each mirror (as a trainer would click
  // it; here the exact projection) with its surveyed position in the vehicle frame.
  const gd::sim::Scene scene = gd::sim::load_scene(gd::sim::resolve_scene_path("calibration"));
  const gd::sim::OmniOptics optics{gd::sim::OmniCameraSpec{}};
  auto write_points = [&](const fs::path& path, bool break_one) {
    std::ofstream pts(path);
    pts << "guidedog_points: 1\n";
    for (gd::sim::MirrorId m : {gd::sim::MirrorId::a, gd::sim::MirrorId::b}) {
      pts << (m == gd::sim::MirrorId::a ? "mirror_a:\n" : "mirror_b:\n");
      for (std::size_t i = 0; i < scene.markers.size(); ++i) {
        const auto& mk = scene.markers[i];
        double col = 0, row = 0;
        if (!optics.project(m, optics.v_to_m({mk.x_m, mk.y_m, mk.z_m}), col, row)) continue;
        if (break_one && m == gd::sim::MirrorId::b && i == 3) {
          pts << "  - {id: " << i << ", image: [" << col << ", " << row << "]}\n";  // the world position forgotten
          continue;
        }
        pts << "  - {id: " << i << ", image: [" << col << ", " << row << "], world: [" << mk.x_m << ", " << mk.y_m << ", " << mk.z_m << "]}\n";
      }
    }
  };
  write_points(dir / "points.yaml", false);
  write_points(dir / "bad_points.yaml", true);
  const std::string out = (dir / "out.json").string();
  ASSERT_EQ(std::system((bin + " pano-calibrate --image " + site + " --survey " + (dir / "points.yaml").string() + " --out " + cal + " > " + out).c_str()), 0);
  EXPECT_NE(slurp(out).find("\"outliers\": []"), std::string::npos) << slurp(out);
  const std::string saved = slurp(cal);
  const std::string err = (dir / "err.txt").string();
  // Malformed: a Mirror B point without its world position is refused with its line.
  EXPECT_NE(std::system((bin + " pano-calibrate --image " + site + " --survey " + (dir / "bad_points.yaml").string() + " --out " + cal + " 2> " + err).c_str()), 0);
  EXPECT_NE(slurp(err).find("bad_points.yaml:"), std::string::npos) << slurp(err);
  EXPECT_NE(slurp(err).find("each point needs world"), std::string::npos) << slurp(err);
  EXPECT_EQ(slurp(cal), saved);
}

}  // namespace
