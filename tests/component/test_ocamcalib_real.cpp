// The OCamCalib model and calibration against real catadioptric and fisheye images with published results.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "../ocam_reference.hpp"

namespace gd {
namespace {

using test::CsvRow;

class OcamReal : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::have_ocam_data()) GTEST_SKIP() << "no ../shared/data/ocamcalib beside the source tree";
  }
};

// Reprojection RMS of a published model with its published extrinsics.
double published_rms(const std::string& set, int test_case, bool subpixel) {
  const vision::OcamModel m = test::published_model(set, test_case);
  const auto ext = test::read_csv(test::ocam_data_dir() + "/reference/extrinsics_RRfin.csv");
  double ss = 0;
  int n = 0;
  for (const vision::BoardView& v : test::reference_views(set, subpixel)) {
    const CsvRow* e = nullptr;
    for (const CsvRow& r : ext)
      if (r.at("dataset") == set && std::stoi(r.at("test_case")) == test_case && r.at("image_file") == v.name) e = &r;
    if (!e) continue;  // an image the published calibration did not use
    auto g = [&](const char* k) { return std::stod(e->at(k)); };
    Eigen::Matrix3d RR;  // [r1 r2 t]
    RR << g("r1_x"), g("r2_x"), g("t_x_mm"), g("r1_y"), g("r2_y"), g("t_y_mm"), g("r1_z"), g("r2_z"), g("t_z_mm");
    for (std::size_t j = 0; j < v.pixel.size(); ++j) {
      const Eigen::Vector3d M = RR * Eigen::Vector3d(v.board_mm[j].x(), v.board_mm[j].y(), 1.0);
      double row = 0, col = 0;
      EXPECT_TRUE(m.world_to_cam(M, row, col));
      ss += std::pow(row - v.pixel[j].x(), 2) + std::pow(col - v.pixel[j].y(), 2);
      ++n;
    }
  }
  return std::sqrt(ss / n);
}

TEST_F(OcamReal, PublishedModelsAndExtrinsicsReproduceThePublishedRms) {
  for (const char* set : {"VMRImage", "Ladybug"}) {
    for (int tc : {1, 2}) {
      const double want = std::stod(test::result_row(set, tc).at("rms_recomputed_euclidean"));
      EXPECT_NEAR(published_rms(set, tc, tc == 2), want, 1e-3) << set << " case " << tc;
    }
  }
}

TEST_F(OcamReal, BackProjectionInvertsProjection) {
  const vision::OcamModel m = test::published_model("VMRImage", 2);
  for (double row : {100.0, 300.0, 383.0, 600.0}) {
    for (double col : {150.0, 516.0, 900.0}) {
      const Eigen::Vector3d ray = m.cam_to_world(row, col);
      double r2 = 0, c2 = 0;
      ASSERT_TRUE(m.world_to_cam(ray * 37.0, r2, c2));
      EXPECT_NEAR(r2, row, 1e-6);
      EXPECT_NEAR(c2, col, 1e-6);
    }
  }
}

TEST_F(OcamReal, CalibrationFromThePublishedSubpixelCornersMatchesOcamcalib) {
  const auto views = test::reference_views("VMRImage", true);
  ASSERT_EQ(views.size(), 10u);
  const vision::OcamCalibration cal = vision::calibrate_ocam(views, 1024, 768, 4);
  ASSERT_TRUE(cal.ok) << cal.reason;
  const vision::OcamModel ref = test::published_model("VMRImage", 2);
  std::printf("a0 %.3f (published %.3f), centre (%.2f, %.2f) (published (%.2f, %.2f)), rms %.4f px (published 0.3827), %d iterations\n",
              cal.model.a[0], ref.a[0], cal.model.center_row_px, cal.model.center_col_px, ref.center_row_px, ref.center_col_px, cal.rms_px,
              cal.iterations);
  EXPECT_NEAR(cal.model.a[0], ref.a[0], 0.02 * std::abs(ref.a[0]));
  EXPECT_LT(std::hypot(cal.model.center_row_px - ref.center_row_px, cal.model.center_col_px - ref.center_col_px), 2.0);
  EXPECT_LE(cal.rms_px, 0.3828);
}

}  // namespace
}  // namespace gd

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/checkerboard.hpp"
#include "vision/ocam_pano.hpp"
#include "vision/pano_tables.hpp"

namespace gd {
namespace {

std::vector<vision::BoardView> detect_views(const std::string& set, int cols, int rows, int& found, int& total) {
  std::vector<vision::BoardView> views;
  found = total = 0;
  for (int i = 0; i < 10; ++i) {
    const std::string file = test::ocam_data_dir() + "/images/" + set + "/" + set + std::to_string(i) + ".jpg";
    const cv::Mat bgr = cv::imread(file, cv::IMREAD_COLOR);
    if (bgr.empty()) continue;
    ++total;
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    const vision::CornerDetection d = vision::find_checkerboard({rgb.data, rgb.cols, rgb.rows, static_cast<int>(rgb.step)}, cols, rows);
    if (!d.found) continue;
    ++found;
    vision::BoardView v;
    v.name = file;
    v.pixel = d.pixel;
    for (int k = 0; k < cols * rows; ++k) v.board_mm.emplace_back((k / cols) * 30.0, (k % cols) * 30.0);
    views.push_back(v);
  }
  return views;
}

TEST_F(OcamReal, EndToEndOnTheVmrImagesWithTheProjectsOwnCorners) {
  int found = 0, total = 0;
  const auto views = detect_views("VMRImage", 6, 7, found, total);
  ASSERT_EQ(total, 10);
  EXPECT_GE(found, 9);
  // The detected corners agree with the published sub-pixel ones (up to the grid's labelling).
  const vision::OcamCalibration cal = vision::calibrate_ocam(views, 1024, 768, 4);
  ASSERT_TRUE(cal.ok) << cal.reason;
  const vision::OcamModel ref = test::published_model("VMRImage", 2);
  std::printf("end to end: %d/%d boards, rms %.4f px, centre (%.2f, %.2f), a0 %.3f\n", found, total, cal.rms_px, cal.model.center_row_px,
              cal.model.center_col_px, cal.model.a[0]);
  EXPECT_LE(cal.rms_px, 0.5);
  EXPECT_LT(std::hypot(cal.model.center_row_px - ref.center_row_px, cal.model.center_col_px - ref.center_col_px), 3.0);
  EXPECT_NEAR(cal.model.a[0], ref.a[0], 0.02 * std::abs(ref.a[0]));
}

TEST_F(OcamReal, PanoTablesFromTheOcamModelAgreeWithItsProjection) {
  const vision::OcamModel m = test::published_model("VMRImage", 2);
  const vision::PanoCalibration pc = vision::pano_from_ocam(m, 380.0);
  ASSERT_TRUE(pc.model_a.valid());
  auto table = std::make_unique<vision::PanoMappingTable>();
  table->build(pc, vision::Mirror::a);
  double worst = 0;
  for (int j = 0; j < vision::PanoMappingTable::kElevSteps; j += 9) {
    for (int i = 0; i < vision::PanoMappingTable::kAzimSteps; i += 23) {
      const double alpha = table->alpha0_rad + table->dalpha_rad * j, theta = 2 * M_PI * i / vision::PanoMappingTable::kAzimSteps;
      double col = 0, row = 0;
      ASSERT_TRUE(table->lookup(alpha, theta, col, row));
      // The same direction through the OCam model: a ray at elevation alpha toward the centre ray's side.
      const double s = m.a[0] < 0 ? -1.0 : 1.0;
      const Eigen::Vector3d ray(std::cos(alpha) * std::sin(theta), std::cos(alpha) * std::cos(theta), s * std::sin(alpha));
      double r2 = 0, c2 = 0;
      ASSERT_TRUE(m.world_to_cam(ray, r2, c2));
      worst = std::max(worst, std::hypot(row - r2, col - c2));
    }
  }
  // Table quantization is 1/8 px; the affine terms the radial table leaves out add < 0.1 px here.
  EXPECT_LT(worst, 0.3);
}

}  // namespace
}  // namespace gd
