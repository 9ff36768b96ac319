// The camera's per-frame conversions on the real dog, side by side on the same 1600x1200 frame: YUYV ->
// RGB24 by the scalar reference (hal/linux yuyv_to_rgb24) and by OpenCV's cvtColor (what the camera uses),
// with the memory floor of a copy; MJPEG -> RGB24 by our kept libjpeg decompressor and by cv::imdecode.
#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "hal/linux/mjpeg_decoder.hpp"
#include "hal/linux/v4l2_camera.hpp"
#include "ratio_reporter.hpp"

namespace {

constexpr int kW = 1600, kH = 1200;

const std::vector<std::uint8_t>& yuyv_frame() {
  static std::vector<std::uint8_t> f = [] {
    std::vector<std::uint8_t> v(static_cast<std::size_t>(kW * kH * 2));
    std::mt19937 rng(1);
    for (auto& b : v) b = static_cast<std::uint8_t>(16 + rng() % 220);
    return v;
  }();
  return f;
}

const std::vector<std::uint8_t>& jpeg_frame() {
  static std::vector<std::uint8_t> j = [] {
    cv::Mat bgr(kH, kW, CV_8UC3);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x)
        bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<std::uint8_t>(x / 7), static_cast<std::uint8_t>(y / 5), static_cast<std::uint8_t>((x + y) / 11));
    std::vector<std::uint8_t> out;
    cv::imencode(".jpg", bgr, out, {cv::IMWRITE_JPEG_QUALITY, 85});
    return out;
  }();
  return j;
}

void BM_Yuyv_Ours(benchmark::State& s) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(kW * kH * 3));
  for (auto _ : s) {
    gd::hal::yuyv_to_rgb24(yuyv_frame().data(), kW * 2, kW, kH, rgb.data());
    benchmark::DoNotOptimize(rgb.data());
  }
}
void BM_Yuyv_OpenCv(benchmark::State& s) {
  cv::Mat src(kH, kW, CV_8UC2, const_cast<std::uint8_t*>(yuyv_frame().data())), dst(kH, kW, CV_8UC3);
  for (auto _ : s) {
    cv::cvtColor(src, dst, cv::COLOR_YUV2RGB_YUYV);
    benchmark::DoNotOptimize(dst.data);
  }
}
void BM_Copy_Floor(benchmark::State& s) {  // reading 2 bytes and writing 3 per pixel, as memcpy would
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(kW * kH * 3));
  for (auto _ : s) {
    std::memcpy(rgb.data(), yuyv_frame().data(), yuyv_frame().size());
    std::memcpy(rgb.data() + yuyv_frame().size(), yuyv_frame().data(), rgb.size() - yuyv_frame().size());
    benchmark::DoNotOptimize(rgb.data());
  }
}
void BM_Mjpeg_Ours(benchmark::State& s) {
  gd::hal::MjpegDecoder dec;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(kW * kH * 3));
  for (auto _ : s) {
    if (!dec.decode(jpeg_frame().data(), jpeg_frame().size(), kW, kH, rgb.data())) s.SkipWithError("decode failed");
    benchmark::DoNotOptimize(rgb.data());
  }
}
void BM_Mjpeg_OpenCv(benchmark::State& s) {
  cv::Mat buf(1, static_cast<int>(jpeg_frame().size()), CV_8UC1, const_cast<std::uint8_t*>(jpeg_frame().data())), dst;
  for (auto _ : s) {
    dst = cv::imdecode(buf, cv::IMREAD_COLOR);
    benchmark::DoNotOptimize(dst.data);
  }
}
BENCHMARK(BM_Yuyv_Ours)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Yuyv_OpenCv)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Copy_Floor)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Mjpeg_Ours)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Mjpeg_OpenCv)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // one core, as the comparison is meant
  benchmark::Initialize(&argc, argv);
  gd::bench::RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  const double yo = rep.time("BM_Yuyv_Ours"), yc = rep.time("BM_Yuyv_OpenCv"), fl = rep.time("BM_Copy_Floor");
  const double mo = rep.time("BM_Mjpeg_Ours"), mc = rep.time("BM_Mjpeg_OpenCv");
  if (yo > 0 && yc > 0)
    std::printf("\n1600x1200 YUYV -> RGB24: scalar reference %.2f ms, OpenCV cvtColor (the camera's) %.2f ms = %.2f x faster; memory floor %.2f ms "
                "(OpenCV at %.1f x it)\n", yo, yc, yo / yc, fl, yc / fl);
  if (mo > 0 && mc > 0) std::printf("1600x1200 MJPEG -> RGB24: ours %.2f ms, OpenCV imdecode %.2f ms (%.2f x)\n", mo, mc, mc / mo);
  return 0;
}
