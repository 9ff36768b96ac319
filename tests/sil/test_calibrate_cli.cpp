// SIL: `guidedog calibrate` on real checkerboard images: the JSON it prints, and refusals that leave an
// earlier calibration file as it was.
#include <gtest/gtest.h>

#include "../test_files.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../ocam_reference.hpp"

namespace {

using gd::test::slurp;

const std::string& bin() {
  static const std::string b = std::string(GUIDEDOG_BINARY_DIR) + "/firmware/guidedog";
  return b;
}

TEST(CalibrateCli, PrintsTheModelAndWritesTheFile) {
  if (!gd::test::have_ocam_data()) GTEST_SKIP() << "no ../shared/data/ocamcalib beside the source tree";
  namespace fs = std::filesystem;
  const fs::path dir = gd::test::temp_path("gd_sil_calibrate");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string out = (dir / "stdout.json").string(), cal = (dir / "ocam.json").string();
  const std::string cmd = bin() + " calibrate --images " + gd::test::ocam_data_dir() + "/images/VMRImage --board 6x7 --square-mm 30 --out " + cal +
                          " > " + out;
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(out));
  for (const char* k : {"center_row_px", "center_col_px", "poly", "affine", "rms_px", "images_used", "images", "images_without_board"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_GE(j["images_used"].get<int>(), 9);
  EXPECT_LE(j["rms_px"].get<double>(), 0.5);
  EXPECT_EQ(j["poly"][1].get<double>(), 0.0);  // OCamCalib convention: a1 = 0
  EXPECT_EQ(j["images"][0]["corners"].get<int>(), 42);
  const nlohmann::json f = nlohmann::json::parse(slurp(cal));
  EXPECT_EQ(f["format"], "guidedog-ocam-calibration");
  EXPECT_EQ(f["version"], 1);

  // A folder without the board: no usable image, a clear message, a non-zero exit, the file untouched.
  const fs::path empty = dir / "no_board";
  fs::create_directories(empty);
  {
    std::ofstream(empty / "x.txt") << "not an image";
  }
  const std::string before = slurp(cal);
  const std::string err = (dir / "err.txt").string();
  ASSERT_EQ(std::system((bin() + " render --width 400 --out " + (empty / "street.png").string() + " > /dev/null").c_str()), 0);
  EXPECT_NE(std::system((bin() + " calibrate --images " + empty.string() + " --board 6x7 --square-mm 30 --out " + cal + " 2> " + err).c_str()), 0);
  EXPECT_NE(slurp(err).find("no usable images"), std::string::npos) << slurp(err);
  EXPECT_EQ(slurp(cal), before);
  // Bad arguments are refused with a reason.
  EXPECT_NE(std::system((bin() + " calibrate --images " + empty.string() + " --board six --square-mm 30 2> " + err).c_str()), 0);
  EXPECT_NE(slurp(err).find("COLSxROWS"), std::string::npos) << slurp(err);
  EXPECT_NE(std::system((bin() + " calibrate --images /nonexistent --board 6x7 --square-mm 30 2> " + err).c_str()), 0);
  EXPECT_NE(slurp(err).find("not a folder"), std::string::npos) << slurp(err);
}

}  // namespace
