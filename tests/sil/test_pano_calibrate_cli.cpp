// SIL: a trainer's calibration session with the binary: render the site, calibrate, and a failed second
// calibration leaves the saved file as it was.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(PanoCalibrateCli, CalibratesFromTheSiteAndARefusedRunKeepsTheFile) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "gd_sil_pano";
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
}

}  // namespace
