// The perception kernels against OpenCV 4.6 and the thesis's formulas: HSI (eq 5.22), the fused H/S
// threshold, 3x3 morphology, labelling with statistics, Canny, and colour learning.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "vision/binary_ops.hpp"
#include "vision/color_kernels.hpp"
#include "vision/color_threshold_simd.hpp"
#include "vision/edges.hpp"

namespace gd {
namespace {

// Eq 5.22 exactly as printed (arccos form), for the comparison.
double thesis_hue_deg(int r, int g, int b) {
  const double num = 0.5 * ((r - g) + (r - b)), den = std::sqrt(double(r - g) * (r - g) + double(r - b) * (g - b));
  if (den == 0) return 0;
  const double th = std::acos(std::clamp(num / den, -1.0, 1.0)) * 180 / M_PI;
  return b <= g ? th : 360 - th;
}

TEST(PerceptionKernels, HsiMatchesEquation522) {
  std::mt19937 rng(5);
  for (int k = 0; k < 20000; ++k) {
    const int r = rng() % 256, g = rng() % 256, b = rng() % 256;
    double h = 0, s = 0, i = 0;
    vision::rgb_to_hsi(r, g, b, h, s, i);
    if (!(r == g && g == b)) {
      EXPECT_NEAR(std::remainder(h - thesis_hue_deg(r, g, b), 360.0), 0.0, 1e-6) << r << " " << g << " " << b;
    }
    EXPECT_NEAR(s, r + g + b ? 1.0 - 3.0 * std::min({r, g, b}) / (r + g + b) : 0.0, 1e-12);
    EXPECT_NEAR(i, (r + g + b) / 765.0, 1e-12);
  }
}

// The integer wedge and saturation tests agree with thresholds on eq 5.22's floating-point H and S, except
// within a hair of a boundary: 0.3 deg of hue (the wedge edges' integer weights move them by at most
// 0.26 deg) and, in S, 2e-3 or the floor's 3 / (128 (R + G + B)) on dark pixels.
TEST(PerceptionKernels, FusedThresholdEqualsFloatingPointThresholds) {
  std::mt19937 rng(7);
  const int w = 320, h = 200;
  std::vector<std::uint8_t> rgb(w * h * 3);
  for (auto& v : rgb) v = static_cast<std::uint8_t>(rng() % 256);
  for (const vision::HueSatRange& rg : {vision::HueSatRange{340, 25, 0.4f, 0.95f, false}, vision::HueSatRange{30, 70, 0.5f, 1.0f, false},
                                        vision::HueSatRange{100, 330, 0.1f, 0.6f, false}, vision::HueSatRange{0, 360, 0.0f, 0.05f, true}}) {
    const vision::HueSatTest t(rg);
    std::vector<std::uint8_t> mask(w * h, 9);
    vision::hue_sat_threshold({rgb.data(), w, h, w * 3}, {0, 0, w, h}, t, mask, w);
    int disagree = 0, near_edge = 0;
    for (int i = 0; i < w * h; ++i) {
      double hh = 0, s = 0, in = 0;
      vision::rgb_to_hsi(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2], hh, s, in);
      const double span = std::fmod(rg.h_max_deg - rg.h_min_deg + 720.0, 360.0), off = std::fmod(hh - rg.h_min_deg + 720.0, 360.0);
      const bool hue = rg.any_hue || off <= span;
      const bool want = hue && s >= rg.s_min && s <= rg.s_max && in > 0;
      const double ds = std::max(2e-3, 3.0 / (128.0 * std::max(1.0, 765.0 * in)));
      const bool edge = std::abs(s - rg.s_min) < ds || std::abs(s - rg.s_max) < ds || (!rg.any_hue && (off < 0.3 || std::abs(off - span) < 0.3 || off > 359.7));
      ASSERT_LE(mask[i], 1);
      if ((mask[i] != 0) != want) {
        ++disagree;
        near_edge += edge;
      }
    }
    EXPECT_EQ(disagree, near_edge) << "disagreements away from a threshold";
    EXPECT_LT(disagree, w * h / 500);
  }
}

// The wedge edges' integer weights (HueSatTest::q.r0, q.g0: the form w_r (R - B) + w_g (G - B)) put each
// edge within 0.26 deg of the learned hue, at every hue in 0.01 deg steps, and keep every pixel's form in
// int16 (255 x the positive weights' sum <= 32767). The figure docs/perception.md gives is this test's.
TEST(PerceptionKernels, WedgeEdgeWeightsMoveAnEdgeUnder026DegAndFitInt16) {
  double worst_deg = 0;
  for (int k = 0; k < 36000; ++k) {
    const float h = static_cast<float>(k) / 100.0f;
    const vision::HueSatTest t(vision::HueSatRange{h, std::fmod(h + 40.0f, 360.0f), 0.2f, 1.0f, false});
    // Zero of the form in the opponent plane (a, sqrt(3) bb) = (2 drb - dgb, sqrt(3) dgb): the edge is at
    // the angle of the direction where w_r drb + w_g dgb = 0 and the form grows counter-clockwise.
    const double wr = t.q.r0, wg = t.q.g0;
    const double pos = (std::abs(wr) + std::abs(wg) + std::abs(wr + wg)) / 2;
    ASSERT_LE(255.0 * pos, 32767.0) << h;
    const double edge = std::atan2(-wr / 2, (wg + wr / 2) / std::sqrt(3.0)) * 180.0 / 3.14159265358979323846;
    worst_deg = std::max(worst_deg, std::abs(std::remainder(edge - h, 360.0)));
  }
  EXPECT_LT(worst_deg, 0.26) << "worst edge shift " << worst_deg << " deg";
  std::printf("worst wedge edge shift %.3f deg\n", worst_deg);
}

// The hand-written AVX2 rows (32 pixels a step, where the CPU has AVX2) decide every pixel as the portable
// row does: one window whole (SIMD for the first multiple of 32 of each row) against 1-pixel windows
// (portable only). Black, white, grays and the saturated primaries are in the image beside random pixels.
TEST(PerceptionKernels, SimdRowsEqualThePortableRowBitForBit) {
  if (!vision::detail::threshold_simd_available()) GTEST_SKIP() << "no hand-written rows for this CPU: only the portable row runs here";
  std::mt19937 rng(11);
  const int w = 96 + 7, h = 64;
  std::vector<std::uint8_t> rgb(w * h * 3);
  for (auto& v : rgb) v = static_cast<std::uint8_t>(rng() % 256);
  const std::uint8_t special[][3] = {{0, 0, 0}, {255, 255, 255}, {128, 128, 128}, {1, 1, 1}, {255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 0}, {0, 1, 0}};
  for (std::size_t k = 0; k < std::size(special); ++k)
    for (int ch = 0; ch < 3; ++ch) rgb[3 * (5 * k) + ch] = special[k][ch];
  for (const vision::HueSatRange& rg : {vision::HueSatRange{340, 25, 0.4f, 0.95f, false}, vision::HueSatRange{30, 70, 0.5f, 1.0f, false},
                                        vision::HueSatRange{100, 330, 0.1f, 0.6f, false}, vision::HueSatRange{0, 360, 0.0f, 0.05f, true},
                                        vision::HueSatRange{0, 360, 0.0f, 1.0f, true}, vision::HueSatRange{200, 210, 0.0f, 1.0f, false}}) {
    const vision::HueSatTest t(rg);
    std::vector<std::uint8_t> whole(w * h, 9), single(1, 9);
    vision::hue_sat_threshold({rgb.data(), w, h, w * 3}, {0, 0, w, h}, t, whole, w);
    int differ = 0;
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) {
        vision::hue_sat_threshold({rgb.data(), w, h, w * 3}, {c, r, c + 1, r + 1}, t, single, 1);
        differ += single[0] != whole[r * w + c];
      }
    EXPECT_EQ(differ, 0) << rg.h_min_deg << ".." << rg.h_max_deg << " S " << rg.s_min << ".." << rg.s_max;
  }
}

TEST(PerceptionKernels, HueGatedSaturationThresholdsLikeTheFusedKernel) {
  std::mt19937 rng(9);
  const int w = 200, h = 100;
  std::vector<std::uint8_t> rgb(w * h * 3);
  for (auto& v : rgb) v = static_cast<std::uint8_t>(rng() % 256);
  const vision::HueSatRange rg{340, 25, 0.5f, 1.0f, false};
  std::vector<std::uint8_t> sat(w * h), m1(w * h), m2(w * h);
  vision::hue_gated_saturation({rgb.data(), w, h, w * 3}, {0, 0, w, h}, vision::HueSatTest(rg), sat, w);
  vision::threshold_bytes(sat, w, h, w, static_cast<std::uint8_t>(std::lround(0.5 * 255)), 255, m1);
  vision::hue_sat_threshold({rgb.data(), w, h, w * 3}, {0, 0, w, h}, vision::HueSatTest(rg), m2, w);
  int diff = 0;
  for (int i = 0; i < w * h; ++i) diff += m1[i] != m2[i];
  EXPECT_LT(diff, w * h / 200);  // one S step (1/255) of rounding at the boundary
}

cv::Mat random_blobs(int w, int h, unsigned seed, double fill) {
  std::mt19937 rng(seed);
  cv::Mat m(h, w, CV_8U, cv::Scalar(0));
  for (int k = 0; k < 60; ++k)
    cv::circle(m, {static_cast<int>(rng() % w), static_cast<int>(rng() % h)}, 2 + static_cast<int>(rng() % 20), cv::Scalar(1), -1);
  for (int i = 0; i < w * h * fill; ++i) m.data[rng() % (w * h)] ^= 1;  // specks and holes
  return m;
}

TEST(PerceptionKernels, MorphologyEqualsOpenCv) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const cv::Mat in = random_blobs(257, 131, seed, 0.02);
    std::vector<std::uint8_t> a(in.data, in.data + in.total()), out(in.total()), tmp(in.total());
    cv::Mat ref;
    vision::erode3x3(a, out, tmp, in.cols, in.rows, in.cols);
    cv::erode(in, ref, cv::Mat::ones(3, 3, CV_8U));
    EXPECT_EQ(0, std::memcmp(out.data(), ref.data, in.total())) << "erode seed " << seed;
    vision::dilate3x3(a, out, tmp, in.cols, in.rows, in.cols);
    cv::dilate(in, ref, cv::Mat::ones(3, 3, CV_8U));
    EXPECT_EQ(0, std::memcmp(out.data(), ref.data, in.total())) << "dilate seed " << seed;
  }
}

// Our labelling of `in` (0/1 bytes, or any non-zero for set) against OpenCV's on the same mask: the same
// partition, the same order of labels, the same statistics. `stride` >= in.cols pads each row.
void expect_labels_like_opencv(const cv::Mat& in, int stride, const std::string& what) {
  SCOPED_TRACE(what);
  auto labeler = std::make_unique<vision::ComponentLabeler>();
  std::vector<std::uint8_t> a(static_cast<std::size_t>(in.rows) * stride, 7);  // padding must be ignored
  for (int r = 0; r < in.rows; ++r) std::memcpy(a.data() + static_cast<std::size_t>(r) * stride, in.ptr(r), in.cols);
  std::vector<std::uint16_t> labels(static_cast<std::size_t>(in.rows) * stride, 0xBEEF);
  ASSERT_EQ(labeler->label(a, in.cols, in.rows, stride, labels), vision::ComponentLabeler::Status::ok);
  cv::Mat lab, stats, cent;
  const int n = cv::connectedComponentsWithStats(in != 0, lab, stats, cent, 8, CV_32S);
  ASSERT_EQ(labeler->count(), n - 1);
  // Same partition: each of our labels maps to one OpenCV label and back (OpenCV's block-based scan may
  // number them in another order); ours come in raster order of their first pixel.
  std::vector<int> to_cv(n, -1);
  int seen = 0;
  for (int r = 0; r < in.rows; ++r)
    for (int c = 0; c < in.cols; ++c) {
      const int ours = labels[static_cast<std::size_t>(r) * stride + c], theirs = lab.at<int>(r, c);
      ASSERT_EQ(ours == 0, theirs == 0) << r << "," << c;
      if (!ours) continue;
      if (to_cv[ours] < 0) {
        ASSERT_EQ(ours, seen + 1) << "first pixel of a label out of raster order at " << r << "," << c;
        ++seen;
        to_cv[ours] = theirs;
      }
      ASSERT_EQ(to_cv[ours], theirs) << r << "," << c;
    }
  for (int ours = 1; ours < n; ++ours) {
    const vision::ComponentStats& s = labeler->stats(ours);
    const int l = to_cv[ours];
    EXPECT_EQ(s.area, stats.at<int>(l, cv::CC_STAT_AREA));
    EXPECT_EQ(s.col0, stats.at<int>(l, cv::CC_STAT_LEFT));
    EXPECT_EQ(s.row0, stats.at<int>(l, cv::CC_STAT_TOP));
    EXPECT_EQ(s.col1 - s.col0 + 1, stats.at<int>(l, cv::CC_STAT_WIDTH));
    EXPECT_EQ(s.row1 - s.row0 + 1, stats.at<int>(l, cv::CC_STAT_HEIGHT));
    EXPECT_NEAR(s.mean_col(), cent.at<double>(l, 0), 1e-9);
    EXPECT_NEAR(s.mean_row(), cent.at<double>(l, 1), 1e-9);
    // Second moments against a direct sum over the component's pixels.
    std::int64_t cc = 0, rr = 0, cr = 0;
    for (int r = 0; r < in.rows; ++r)
      for (int c = 0; c < in.cols; ++c)
        if (lab.at<int>(r, c) == l) { cc += std::int64_t{c} * c; rr += std::int64_t{r} * r; cr += std::int64_t{c} * r; }
    EXPECT_EQ(s.sum_cc, cc);
    EXPECT_EQ(s.sum_rr, rr);
    EXPECT_EQ(s.sum_cr, cr);
  }
}

TEST(PerceptionKernels, LabellingEqualsConnectedComponentsWithStats) {
  for (unsigned seed : {4u, 5u, 6u}) expect_labels_like_opencv(random_blobs(300, 200, seed, 0.03), 300, "blobs seed " + std::to_string(seed));
  // Dense speckle (half the pixels): many short runs, many merges.
  expect_labels_like_opencv(random_blobs(211, 97, 7, 0.5), 224, "dense speckle");
}

// The run finder works 64 columns at a time: runs that start, end or cross there, rows of odd widths,
// full and empty masks, a one-column window and non-binary set values.
TEST(PerceptionKernels, LabellingAtWordBoundariesAndEdges) {
  for (int w : {1, 2, 7, 8, 15, 16, 17, 63, 64, 65, 127, 128, 129, 640}) {
    cv::Mat full(5, w, CV_8U, cv::Scalar(1)), empty(5, w, CV_8U, cv::Scalar(0));
    expect_labels_like_opencv(full, w, "full w=" + std::to_string(w));
    expect_labels_like_opencv(empty, w + 3, "empty w=" + std::to_string(w));
  }
  cv::Mat m(6, 200, CV_8U, cv::Scalar(0));
  m(cv::Rect(60, 0, 8, 1)) = 1;     // crosses column 64
  m(cv::Rect(64, 1, 64, 1)) = 1;    // exactly one word
  m(cv::Rect(127, 2, 2, 1)) = 255;  // crosses 128, set as 255
  m(cv::Rect(0, 3, 200, 1)) = 1;    // the whole row
  m.at<std::uint8_t>(5, 63) = 1;    // diagonal neighbours across a word boundary
  m.at<std::uint8_t>(4, 199) = 0;
  m.at<std::uint8_t>(5, 199) = 3;
  for (int c = 130; c < 200; c += 2) m.at<std::uint8_t>(0, c) = 1;
  expect_labels_like_opencv(m, 208, "boundaries");
  cv::Mat diag(64, 200, CV_8U, cv::Scalar(0));  // only 8-connected: a staircase across the words
  for (int r = 0; r < 64; ++r) diag.at<std::uint8_t>(r, 2 * r) = 1, diag.at<std::uint8_t>(r, 2 * r + 1) = 1;
  expect_labels_like_opencv(diag, 200, "staircase");
}

TEST(PerceptionKernels, LabellingReportsCapacityInsteadOfOverflowing) {
  auto labeler = std::make_unique<vision::ComponentLabeler>();
  // A checkerboard of isolated pixels (no 8-neighbours): 640x480 / 4 components > kMaxComponents.
  const int w = 640, h = 480;
  std::vector<std::uint8_t> m(w * h, 0);
  for (int r = 0; r < h; r += 2)
    for (int c = 0; c < w; c += 2) m[r * w + c] = 1;
  std::vector<std::uint16_t> labels(w * h);
  EXPECT_EQ(labeler->label(m, w, h, w, labels), vision::ComponentLabeler::Status::too_many_labels);
}

TEST(PerceptionKernels, CannyAgreesWithOpenCv) {
  cv::Mat img(240, 320, CV_8U, cv::Scalar(90));
  cv::circle(img, {160, 120}, 70, cv::Scalar(170), -1);
  cv::rectangle(img, {20, 20}, {90, 200}, cv::Scalar(40), -1);
  cv::Mat noise(img.size(), CV_8U);
  cv::randn(noise, 0, 3);
  img += noise;
  cv::Mat ref;
  cv::Canny(img, ref, 40, 100, 3, false);
  const int n = img.cols * img.rows;
  std::vector<std::int16_t> gx(n), gy(n);
  std::vector<std::uint16_t> mag(n);
  std::vector<std::uint8_t> edges(n);
  std::vector<std::uint32_t> stack(n);
  const int count = vision::canny({img.data, static_cast<std::size_t>(n)}, img.cols, img.rows, img.cols, 40, 100, {gx, gy, mag, edges, stack});
  // Edge pixels of each within one pixel of the other's.
  auto near = [&](const std::uint8_t* a, int c, int r) {
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        const int rr = r + dr, cc = c + dc;
        if (rr >= 0 && cc >= 0 && rr < img.rows && cc < img.cols && a[rr * img.cols + cc]) return true;
      }
    return false;
  };
  int ours = 0, ours_near = 0, theirs = 0, theirs_near = 0;
  for (int r = 1; r < img.rows - 1; ++r)
    for (int c = 1; c < img.cols - 1; ++c) {
      const int i = r * img.cols + c;
      if (edges[i]) { ++ours; ours_near += near(ref.data, c, r); }
      if (ref.data[i]) { ++theirs; theirs_near += near(edges.data(), c, r); }
    }
  EXPECT_EQ(count, ours);
  ASSERT_GT(theirs, 500);
  EXPECT_GT(static_cast<double>(ours_near) / ours, 0.97);
  EXPECT_GT(static_cast<double>(theirs_near) / theirs, 0.97);
}

TEST(PerceptionKernels, LearnedRangeCoversTheSampleAndExcludesOtherColours) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 3);
  auto sample = [&](double r, double g, double b, int n) {
    std::vector<std::uint8_t> v;
    for (int k = 0; k < n; ++k)
      for (double x : {r, g, b}) v.push_back(static_cast<std::uint8_t>(std::clamp(x + noise(rng), 0.0, 255.0)));
    return v;
  };
  vision::HueSatRange red;
  ASSERT_TRUE(vision::learn_hue_sat(sample(180, 25, 20, 500), red));
  EXPECT_FALSE(red.any_hue);
  const vision::HueSatTest t(red);
  int in = 0, yellow = 0, gray = 0;
  for (int k = 0; k < 200; ++k) {
    const auto a = sample(180, 25, 20, 1), y = sample(190, 160, 20, 1), g = sample(140, 135, 128, 1);
    in += t.hue_ok(a[0], a[1], a[2]) && t.sat_ok(a[0], a[1], a[2]);
    yellow += t.hue_ok(y[0], y[1], y[2]) && t.sat_ok(y[0], y[1], y[2]);
    gray += t.hue_ok(g[0], g[1], g[2]) && t.sat_ok(g[0], g[1], g[2]);
  }
  EXPECT_GE(in, 196);
  EXPECT_EQ(yellow, 0);
  EXPECT_EQ(gray, 0);
  vision::HueSatRange grayish;
  ASSERT_TRUE(vision::learn_hue_sat(sample(120, 120, 118, 500), grayish, 12.0, 0.01));
  EXPECT_TRUE(grayish.any_hue);  // no stable hue below the colourful saturation
  EXPECT_FALSE(vision::learn_hue_sat(sample(1, 2, 3, 5), grayish));
}

}  // namespace
}  // namespace gd
