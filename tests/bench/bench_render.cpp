// Render speed of the simulated omni-camera, side by side with the naive tracer (no cone culling) in the
// same process, and against the 150 ms budget for a 1600x1200 frame on one core.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "omni_optics.hpp"
#include "ratio_reporter.hpp"
#include "renderer.hpp"
#include "world.hpp"

namespace {
using namespace gd::sim;

struct Fixture {
  Scene scene = load_scene(resolve_scene_path("default"));
  World world{scene};
  OmniOptics optics{OmniCameraSpec{}};
  Renderer renderer{optics, 1};
  std::vector<std::uint8_t> rgb = std::vector<std::uint8_t>(1600 * 1200 * 3);
};
Fixture& fx() {
  static Fixture f;
  return f;
}

void render(benchmark::State& st, bool culling) {
  Fixture& f = fx();
  f.renderer.set_culling(culling);
  std::uint32_t frame = 0;
  double x = 0;
  for (auto _ : st) {
    f.renderer.render(f.world, Pose2{x, 0, 0}, 8.0f, frame++, f.rgb);
    x = x < 38 ? x + 2 : 0;  // walk the first segment: different views each frame
    benchmark::DoNotOptimize(f.rgb.data());
  }
  st.counters["px/s"] = benchmark::Counter(static_cast<double>(st.iterations()) * 1600 * 1200, benchmark::Counter::kIsRate);
}
void BM_Render1600_Culled(benchmark::State& st) { render(st, true); }
void BM_Render1600_Naive(benchmark::State& st) { render(st, false); }
BENCHMARK(BM_Render1600_Culled)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_Render1600_Naive)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  gd::bench::RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  const double culled = rep.time("BM_Render1600_Culled/min_time:2.000"), naive = rep.time("BM_Render1600_Naive/min_time:2.000");
  if (culled > 0) {
    std::printf("\nrender 1600x1200 default scene, one core: %.1f ms per frame = %.2f x the 150 ms budget\n", culled, culled / 150.0);
    if (naive > 0) std::printf("naive tracer (every primitive per ray): %.1f ms; cone culling is %.2f x faster\n", naive, naive / culled);
  }
  return 0;
}
