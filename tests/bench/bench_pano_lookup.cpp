// (elevation, azimuth) for every pixel of a 400x300 window: the inverse table against evaluating the
// calibrated polynomial (Newton inversion + atan2) per pixel, side by side in one process.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "../synthetic_calibration.hpp"
#include "ratio_reporter.hpp"
#include "vision/pano_tables.hpp"

namespace {
using namespace gd::vision;

PanoCalibration& cal() {
  static PanoCalibration c = gd::test::synthetic_calibration(4.0);  // 1600x1200
  return c;
}
InversePanoTable& table() {
  static std::unique_ptr<InversePanoTable> t = [] {
    auto p = std::make_unique<InversePanoTable>();
    p->build(cal());
    return p;
  }();
  return *t;
}
constexpr int kC0 = 900, kR0 = 100, kW = 400, kH = 300;  // a window over Mirror A, the ground ahead side

void BM_Window_Table(benchmark::State& st) {
  const InversePanoTable& t = table();
  for (auto _ : st) {
    double sum = 0;
    for (int r = kR0; r < kR0 + kH; ++r)
      for (int c = kC0; c < kC0 + kW; ++c) {
        double a = 0, th = 0;
        t.lookup(c, r, a, th);
        sum += a + th;
      }
    benchmark::DoNotOptimize(sum);
  }
}
void BM_Window_Polynomial(benchmark::State& st) {
  const PanoCalibration& k = cal();
  for (auto _ : st) {
    double sum = 0;
    for (int r = kR0; r < kR0 + kH; ++r)
      for (int c = kC0; c < kC0 + kW; ++c) {
        double a = 0, th = 0;
        k.pixel_to_ray(c, r, a, th);
        sum += a + th;
      }
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_Window_Table)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Window_Polynomial)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  gd::bench::RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  const double t = rep.time("BM_Window_Table"), p = rep.time("BM_Window_Polynomial");
  if (t > 0 && p > 0)
    std::printf("\n400x300 window: inverse table %.0f us, polynomial per pixel %.0f us: the table is %.1f x faster\n", t, p, p / t);
  return 0;
}
