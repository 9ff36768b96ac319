// Calibration file and lookup tables: round trip, every kind of bad file refused whole (the previous
// calibration and the saved file survive), and the quantized tables against the models.
#include <gtest/gtest.h>

#include "../resigned_json.hpp"
#include "../test_files.hpp"

#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <memory>
#include <sstream>

#include "../synthetic_calibration.hpp"
#include "vision/calibration_file.hpp"
#include "vision/pano_tables.hpp"

namespace gd::vision {
namespace {

namespace fs = std::filesystem;

PanoCalibration synthetic() {
  const PanoCalibration c = test::synthetic_calibration();
  EXPECT_TRUE(c.valid());
  return c;
}

std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() / (std::string("gd_cal_") + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return (dir / name).string();
}

using test::slurp;

TEST(CalibrationFile, RoundTripsExactly) {
  const PanoCalibration c = synthetic();
  const std::string p = temp_path("cal.json");
  ASSERT_TRUE(save_calibration(p, c).ok);
  PanoCalibration back;
  const FileStatus st = load_calibration(p, back);
  ASSERT_TRUE(st.ok) << st.reason;
  EXPECT_EQ(back.center_col_px, c.center_col_px);
  EXPECT_EQ(back.model_a.coef, c.model_a.coef);
  EXPECT_EQ(back.model_b.degree, c.model_b.degree);
  double a1 = 0, a2 = 0, t = 0;
  EXPECT_EQ(c.pixel_to_ray(330, 150, a1, t), back.pixel_to_ray(330, 150, a2, t));
  EXPECT_EQ(a1, a2);
}

TEST(CalibrationFile, BadFilesAreRefusedWholeAndThePreviousCalibrationStays) {
  const PanoCalibration c = synthetic();
  const std::string p = temp_path("cal.json");
  ASSERT_TRUE(save_calibration(p, c).ok);
  const std::string good = slurp(p);
  PanoCalibration in_use = c;  // what the dog runs on
  struct Case { const char* what; std::string text; const char* says; };
  std::string corrupt = good;
  corrupt[corrupt.find("\"col\": ") + 8] ^= 0x01;  // one digit of the centre changed
  std::string newer = good;
  newer.replace(newer.find("\"version\": 1"), 12, "\"version\": 2");
  std::string missing = good;
  missing.replace(missing.find("\"rms_px\""), 8, "\"rms_XX\"");
  const Case cases[] = {
      {"corrupt", corrupt, "checksum mismatch"},
      {"truncated", good.substr(0, good.size() / 2), "truncated"},
      {"empty", "", "truncated"},
      {"foreign json", "{\"hello\": 1}", "not a guidedog calibration file"},
      {"foreign text", "guidedog_scene: 1\n", "truncated"},
      {"newer", newer, "newer than this firmware"},
      {"missing field", missing, "checksum mismatch"},
  };
  for (const Case& k : cases) {
    const std::string bad = temp_path(std::string("bad_") + std::to_string(&k - cases) + ".json");
    std::ofstream(bad) << k.text;
    PanoCalibration out = in_use;
    const FileStatus st = load_calibration(bad, out);
    EXPECT_FALSE(st.ok) << k.what;
    EXPECT_NE(st.reason.find(k.says), std::string::npos) << k.what << ": " << st.reason;
    EXPECT_NE(st.reason.find(bad), std::string::npos) << "the message names the file";
    EXPECT_EQ(out.model_a.coef, in_use.model_a.coef) << k.what << ": a refused file must not change the calibration";
  }
  EXPECT_FALSE(load_calibration(temp_path("does_not_exist.json"), in_use).ok);
}

// Behind a checksum made right again (a hand edit, another tool): a value out of range is refused by
// name, never cast (a double outside int's range cast is undefined behaviour).
TEST(CalibrationFile, ValuesOutOfRangeUnderAGoodChecksumAreRefusedByName) {
  const std::string p = temp_path("cal.json");
  ASSERT_TRUE(save_calibration(p, synthetic()).ok);
  const std::string good = slurp(p);
  using nlohmann::json;
  struct Case { const char* what; std::function<void(json&)> edit; const char* says; };
  const Case cases[] = {
      {"version far too new", [](json& j) { j["version"] = 1e300; }, "newer than this firmware"},
      {"version fractional", [](json& j) { j["version"] = 0.5; }, "bad calibration version"},
      {"width beyond int", [](json& j) { j["image"]["width_px"] = 1e300; }, "'width_px' is not a whole number"},
      {"height fractional", [](json& j) { j["image"]["height_px"] = 1200.5; }, "'height_px' is not a whole number"},
      {"degree beyond int", [](json& j) { j["mirror_a"]["degree"] = -1e300; }, "'degree' is not a whole number in [1, "},
      {"an outlier beyond int", [](json& j) { j["mirror_b"]["outliers"] = {3, 1e300}; }, "'outliers' is not a whole number"},
      {"centre off the image", [](json& j) { j["center_px"]["col"] = 1e300; }, "outside the image"},
      {"mount 1 km up", [](json& j) { j["mount"]["height_m"] = 1000.0; }, "mount is not plausible"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    { std::ofstream(p, std::ios::binary) << test::resigned(good, c.edit); }
    PanoCalibration in_use = synthetic();
    const FileStatus st = load_calibration(p, in_use);
    EXPECT_FALSE(st.ok);
    EXPECT_NE(st.reason.find(c.says), std::string::npos) << st.reason;
    EXPECT_EQ(in_use.center_col_px, synthetic().center_col_px) << "changed by a refused file";
  }
}

// Every number of a saved calibration replaced in turn by a hostile value under a good checksum: the
// loader returns (the sanitizer build fails a cast out of range) and refuses with the file named, or
// loads a calibration whose models are valid and whose rays are finite.
TEST(CalibrationFile, AnyNumberReplacedByAHostileValueLoadsUsableOrIsRefused) {
  const std::string p = temp_path("cal.json");
  ASSERT_TRUE(save_calibration(p, synthetic()).ok);
  const std::string good = slurp(p);
  int refused = 0, loaded = 0;
  const std::size_t numbers = test::for_each_hostile_file(good, 1000, 5, [&](const auto& at, const nlohmann::json& v, const std::string& text) {
    { std::ofstream(p, std::ios::binary) << text; }
    PanoCalibration c;
    const FileStatus st = load_calibration(p, c);
    if (!st.ok) {
      ++refused;
      EXPECT_EQ(st.reason.rfind(p, 0), 0u) << st.reason;
      return;
    }
    ++loaded;
    ASSERT_TRUE(c.valid()) << at.to_string() << " = " << v.dump();
    // Rays through a few pixels of each ring: finite where a mirror is found (the tables cast them).
    for (const double f : {0.3, 0.6, 0.9})
      for (const double r_px : {c.rim_b_px * f, c.rim_b_px + (c.rim_a_px - c.rim_b_px) * f}) {
        double alpha = 0, theta = 0;
        if (c.pixel_to_ray(c.center_col_px + r_px, c.center_row_px, alpha, theta) != Mirror::none) {
          EXPECT_TRUE(std::isfinite(alpha) && std::isfinite(theta)) << at.to_string() << " = " << v.dump();
        }
      }
  });
  EXPECT_GT(numbers, 20u);
  EXPECT_GT(refused, 100);
  EXPECT_GT(loaded, 50);  // in-range values where a number may be anything (an outlier id, a residual)
}

TEST(CalibrationFile, SavingKeepsThePreviousFileAndAFailedSaveChangesNothing) {
  PanoCalibration c = synthetic();
  const std::string p = temp_path("cal.json");
  ASSERT_TRUE(save_calibration(p, c).ok);
  const std::string first = slurp(p);
  c.center_col_px += 1.0;
  ASSERT_TRUE(save_calibration(p, c).ok);
  EXPECT_EQ(slurp(p + ".prev"), first);
  const std::string second = slurp(p);
  // Make the temporary file impossible to create: the save must fail and leave the file as it was.
  fs::create_directories(p + ".tmp");
  c.center_col_px += 1.0;
  const FileStatus st = save_calibration(p, c);
  EXPECT_FALSE(st.ok);
  EXPECT_NE(st.reason.find(".tmp"), std::string::npos) << st.reason;
  EXPECT_EQ(slurp(p), second);
  PanoCalibration back;
  EXPECT_TRUE(load_calibration(p, back).ok);
}

TEST(CalibrationFile, AtStartUpACorruptFileFallsBackToThePreviousOne) {
  PanoCalibration c = synthetic();
  const std::string p = temp_path("cal.json");
  ASSERT_TRUE(save_calibration(p, c).ok);
  c.center_col_px += 2.0;
  ASSERT_TRUE(save_calibration(p, c).ok);  // the first one is now cal.json.prev
  std::string text = slurp(p);
  text.resize(text.size() / 3);  // power cut while copying by hand: truncated
  std::ofstream(p) << text;
  PanoCalibration out;
  const FileStatus st = load_calibration_or_previous(p, out);
  ASSERT_TRUE(st.ok) << st.reason;
  EXPECT_NE(st.reason.find("using the previous calibration"), std::string::npos) << st.reason;
  EXPECT_EQ(out.center_col_px, c.center_col_px - 2.0);
  std::ofstream(p + ".prev") << "{}";
  PanoCalibration none;
  const FileStatus both = load_calibration_or_previous(p, none);
  EXPECT_FALSE(both.ok);
  EXPECT_NE(both.reason.find(".prev"), std::string::npos) << both.reason;
}

TEST(PanoTables, InverseTableMatchesTheModelsWithinItsQuantization) {
  const PanoCalibration c = synthetic();
  auto table = std::make_unique<InversePanoTable>();
  table->build(c);
  int n = 0;
  double worst_e = 0, worst_t = 0;
  for (int r = 0; r < c.height_px; ++r) {
    for (int col = 0; col < c.width_px; ++col) {
      double a = 0, t = 0, qa = 0, qt = 0;
      const Mirror m = c.pixel_to_ray(col, r, a, t);
      const Mirror q = table->lookup(col, r, qa, qt);
      ASSERT_EQ(m, q);
      if (m == Mirror::none) continue;
      ++n;
      worst_e = std::max(worst_e, std::abs(qa - a));
      worst_t = std::max(worst_t, std::abs(std::remainder(qt - t, 2 * M_PI)));
    }
  }
  EXPECT_GT(n, 40000);
  EXPECT_LE(worst_e, 0.5 * kElevUnitRad + 1e-12);
  EXPECT_LE(worst_t, 0.5 * kAzimUnitRad + 1e-9);
}

TEST(PanoTables, PanoMappingTableNodesAreTheModelsImagePoints) {
  const PanoCalibration c = synthetic();
  auto t = std::make_unique<PanoMappingTable>();
  t->build(c, Mirror::a);
  for (int j = 0; j < PanoMappingTable::kElevSteps; j += 17) {
    for (int i = 0; i < PanoMappingTable::kAzimSteps; i += 31) {
      const double a = t->alpha0_rad + t->dalpha_rad * j, th = 2 * M_PI * i / PanoMappingTable::kAzimSteps;
      double col = 0, row = 0, ec = 0, er = 0;
      ASSERT_TRUE(t->lookup(a, th, col, row));
      ASSERT_TRUE(c.ray_to_pixel(Mirror::a, std::min(a, c.model_a.alpha_hi_rad), th, ec, er));
      EXPECT_NEAR(col, ec, 1.0 / 16 + 1e-9);
      EXPECT_NEAR(row, er, 1.0 / 16 + 1e-9);
    }
  }
  double col = 0, row = 0;
  EXPECT_FALSE(t->lookup(c.model_a.alpha_hi_rad + 0.05, 0, col, row));
}

}  // namespace
}  // namespace gd::vision
