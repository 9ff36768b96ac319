// (elevation, azimuth) for every pixel of a 400x300 window: the inverse table against evaluating the
// calibrated polynomial (Newton inversion + atan2) per pixel, side by side in one process.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "vision/pano_tables.hpp"

namespace {
using namespace gd::vision;

PanoCalibration& cal() {
  static PanoCalibration c = [] {
    PanoCalibration k;
    k.width_px = 1600;
    k.height_px = 1200;
    k.center_col_px = 799.5;
    k.center_row_px = 599.5;
    k.rim_a_px = 590.8;
    k.rim_b_px = 267.2;
    std::vector<RadialPoint> pa, pb;
    for (int i = 0; i <= 20; ++i) {
      const double a = (5 + 1.9 * i) * M_PI / 180;
      pa.push_back({590 - 320 * (a - 0.087) / 0.66 + 6 * std::sin(3 * a), a, i});
      const double b = (-18 + 4.5 * i) * M_PI / 180;
      pb.push_back({266 - 250 * (b + 0.314) / 1.57 + 4 * std::cos(2 * b), b, i});
    }
    k.model_a = fit_radial(pa).model;
    k.model_b = fit_radial(pb).model;
    return k;
  }();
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

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) us_[r.benchmark_name()] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> us_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  const double t = rep.us_["BM_Window_Table"], p = rep.us_["BM_Window_Polynomial"];
  if (t > 0 && p > 0)
    std::printf("\n400x300 window: inverse table %.0f us, polynomial per pixel %.0f us: the table is %.1f x faster\n", t, p, p / t);
  return 0;
}
