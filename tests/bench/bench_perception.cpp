// Perception kernels against OpenCV 4.6 doing the same work on the same window, single-threaded, side by
// side in one process; and the whole perception cycle of one 1600x1200 frame against the memory
// bandwidth floor of the bytes it touches. Prints the ratios at the end.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "omni_optics.hpp"
#include "ratio_reporter.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "sim_dog.hpp"
#include "vision/binary_ops.hpp"
#include "vision/color_kernels.hpp"
#include "vision/curb_detector.hpp"
#include "vision/edges.hpp"
#include "vision/env_window.hpp"
#include "vision/landmarks.hpp"
#include "vision/line_hough.hpp"
#include "vision/obstacle_detector.hpp"
#include "vision/pano_tables.hpp"
#include "vision/ray_table.hpp"
#include "world.hpp"

namespace {
using namespace gd;

// One calibrated dog and one rendered street frame, made once.
struct Rig {
  std::vector<std::uint8_t> rgb = std::vector<std::uint8_t>(1600u * 1200u * 3u, 0);
  vision::PanoCalibration cal;
  std::unique_ptr<vision::InversePanoTable> inv = std::make_unique<vision::InversePanoTable>();
  std::unique_ptr<vision::VehicleRayTable> rays = std::make_unique<vision::VehicleRayTable>();
  std::unique_ptr<vision::PerceptionBuffers> buf = std::make_unique<vision::PerceptionBuffers>();
  std::unique_ptr<vision::GroundMatchTable> gm = std::make_unique<vision::GroundMatchTable>();
  std::unique_ptr<vision::GroundMatchLut> lut = std::make_unique<vision::GroundMatchLut>();
  std::unique_ptr<vision::CurbGrid> grid = std::make_unique<vision::CurbGrid>();
  std::unique_ptr<vision::CurbScratch> scratch = std::make_unique<vision::CurbScratch>();
  vision::EnvWindow pole_win;
  vision::PixelWindow curb_win;
  Rig() {
    sim::OmniOptics optics{sim::camera_spec_for_width(1600)};
    sim::Renderer renderer{optics, 11};
    const sim::Scene site = sim::load_scene(sim::resolve_scene_path("calibration"));
    {
      sim::World world(site);
      renderer.render(world, site.start_pose, 8.0f, 0, rgb);
    }
    std::vector<vision::KnownPoint> survey;
    for (std::size_t i = 0; i < site.markers.size(); ++i)
      survey.push_back({static_cast<int>(i), -1, -1, site.markers[i].x_m, site.markers[i].y_m, site.markers[i].z_m});
    const vision::CalibrationResult r = vision::calibrate_from_leds({rgb.data(), 1600, 1200, 4800}, survey, {});
    if (!r.ok) throw std::runtime_error(r.reason);
    cal = r.cal;
    inv->build(cal);
    rays->build(*inv, cal);
    const vision::GroundRect rect;
    gm->reset(vision::obstacle_window(cal, rect.near_m, rect.far_ext_m, rect.half_width_m * rect.far_ext_m / rect.far_m));
    vision::build_geometric(cal, *gm);
    lut->build(*gm, *rays, rect);
    grid->build(cal, vision::CurbWindowSpec{});
    sim::Scene s;
    s.sidewalk.centerline_gcs = {{-20, 0}, {20, 0}};
    s.light.sun_elevation_deg = 50;
    s.poles.push_back({});
    s.poles.back().pos_gcs = {1.8, -1.2};
    s.boxes.push_back({});
    s.boxes.back().pos_gcs = {2.0, -0.1};
    sim::World world(s);
    renderer.render(world, {0, 0, 0}, 10.0f, 1, rgb);
    pole_win = vision::cylinder_window(cal, {1.85, -1.15}, 0.45, 0.15, 1.6);
    const vision::CurbWindowSpec cs;
    curb_win = vision::ground_window(cal, cs.x0_m, cs.x1_m, cs.lat0_m, cs.lat1_m);
  }
  vision::RgbView view() const { return {rgb.data(), 1600, 1200, 4800}; }
};
Rig& rig() {
  static Rig r;
  return r;
}
const vision::HueSatRange kYellow{35, 70, 0.5f, 1.0f, false};  // one inRange for OpenCV (no wrap at 0)

void BM_ColourThreshold_Fused(benchmark::State& st) {
  Rig& g = rig();
  const vision::HueSatTest t(kYellow);
  for (auto _ : st) {
    vision::hue_sat_threshold(g.view(), g.curb_win, t, g.buf->mask, vision::PerceptionBuffers::kStride);
    benchmark::DoNotOptimize(g.buf->mask.data());
  }
  st.SetItemsProcessed(st.iterations() * g.curb_win.width() * g.curb_win.height());
}
void BM_ColourThreshold_OpenCV(benchmark::State& st) {
  Rig& g = rig();
  cv::Mat img(1200, 1600, CV_8UC3, g.rgb.data());
  const cv::Rect roi(g.curb_win.col0, g.curb_win.row0, g.curb_win.width(), g.curb_win.height());
  cv::Mat hsv, mask;
  // OpenCV's HSV: H in 0..255 for _FULL, S = (max - min) / max; the same window and a like range.
  for (auto _ : st) {
    cv::cvtColor(img(roi), hsv, cv::COLOR_RGB2HSV_FULL);
    cv::inRange(hsv, cv::Scalar(35 * 255 / 360, 128, 0), cv::Scalar(70 * 255 / 360, 255, 255), mask);
    benchmark::DoNotOptimize(mask.data);
  }
  st.SetItemsProcessed(st.iterations() * roi.area());
}

// Masks with the structure of real ones: the fused threshold of a wide colour range on the frame's curb
// window, raw (thousands of specks: the labeller's worst case, its cost grows with runs and OpenCV's
// with pixels) and opened 3x3 as the hydrant detector and the obstacle's standing-outline cue open their
// colour masks before labelling (what they label; the obstacle's sparse stereo difference is labelled
// unopened since session 16).
std::vector<std::uint8_t>& label_input(bool opened, int& w, int& h) {
  static std::vector<std::uint8_t> raw, open;
  Rig& g = rig();
  w = g.curb_win.width();
  h = g.curb_win.height();
  if (raw.empty()) {
    raw.assign(static_cast<std::size_t>(w) * h, 0);
    const vision::HueSatTest t(vision::HueSatRange{0, 360, 0.08f, 1.0f, true});
    vision::hue_sat_threshold(g.view(), g.curb_win, t, raw, w);
    open = raw;
    std::vector<std::uint8_t> t1(open.size()), t2(open.size());
    vision::open3x3(open, t1, t2, w, h, w);
  }
  return opened ? open : raw;
}
void label_ours(benchmark::State& st, bool opened) {
  int w = 0, h = 0;
  std::vector<std::uint8_t>& m = label_input(opened, w, h);
  Rig& g = rig();
  for (auto _ : st) {
    g.buf->labeler.label(m, w, h, w, g.buf->labels);
    benchmark::DoNotOptimize(g.buf->labeler.count());
  }
  long runs = 0, set = 0;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const bool on = m[static_cast<std::size_t>(r) * w + c] != 0;
      set += on;
      runs += on && (c == 0 || !m[static_cast<std::size_t>(r) * w + c - 1]);
    }
  st.counters["pixels"] = static_cast<double>(w) * h;
  st.counters["set"] = static_cast<double>(set);
  st.counters["runs"] = static_cast<double>(runs);
  st.counters["components"] = g.buf->labeler.count();
}
void label_opencv(benchmark::State& st, bool opened) {
  int w = 0, h = 0;
  std::vector<std::uint8_t>& m = label_input(opened, w, h);
  cv::Mat in(h, w, CV_8U, m.data()), lab, stats, cent;
  for (auto _ : st) benchmark::DoNotOptimize(cv::connectedComponentsWithStats(in, lab, stats, cent, 8, CV_32S));
}
void BM_Label_Ours(benchmark::State& st) { label_ours(st, true); }
void BM_Label_OpenCV(benchmark::State& st) { label_opencv(st, true); }
void BM_LabelSpeckled_Ours(benchmark::State& st) { label_ours(st, false); }
void BM_LabelSpeckled_OpenCV(benchmark::State& st) { label_opencv(st, false); }

// The pole window's Canny edges, once; then the vote against cv::HoughLines on the same edge image.
void pole_edges(int& n) {
  Rig& g = rig();
  const vision::PixelWindow& w = g.pole_win.a;
  vision::intensity(g.view(), w, g.buf->gray, vision::PerceptionBuffers::kStride);
  n = vision::canny(g.buf->gray, w.width(), w.height(), vision::PerceptionBuffers::kStride, 40, 100, g.buf->edge_buffers());
}
void BM_VerticalVote_Ours(benchmark::State& st) {
  Rig& g = rig();
  int n = 0;
  pole_edges(n);
  for (auto _ : st)
    benchmark::DoNotOptimize(vision::vote_vertical_lines(*g.rays, vision::Mirror::a, g.pole_win.a, g.buf->mask, g.buf->gx, g.buf->gy,
                                                         vision::PerceptionBuffers::kStride, -1.2, 0.2, 0.05 * M_PI / 180, g.buf->hist));
  st.counters["edges"] = n;
}
void BM_VerticalVote_HoughLines(benchmark::State& st) {
  Rig& g = rig();
  int n = 0;
  pole_edges(n);
  const vision::PixelWindow& w = g.pole_win.a;
  cv::Mat e(w.height(), w.width(), CV_8U);
  for (int r = 0; r < w.height(); ++r)
    for (int c = 0; c < w.width(); ++c) e.at<std::uint8_t>(r, c) = g.buf->mask[static_cast<std::size_t>(r) * vision::PerceptionBuffers::kStride + c] ? 255 : 0;
  std::vector<cv::Vec2f> lines;
  for (auto _ : st) {
    cv::HoughLines(e, lines, 1, 0.5 * CV_PI / 180, 30);
    benchmark::DoNotOptimize(lines.data());
  }
  st.counters["edges"] = n;
}

// One frame's perception: curb, obstacle and one landmark (the pole) window; with the firmware's
// obstacle parameters, and without the parallax cue (on by default since session 29) to show its share.
void perception_cycle(benchmark::State& st, bool parallax) {
  Rig& g = rig();
  const vision::PoleParams pp{0.2, 0.03, 1.0, 3.0};
  const vision::CurbParams cp;
  vision::ObstacleParams op;
  op.parallax_cue = parallax;
  for (auto _ : st) {
    benchmark::DoNotOptimize(vision::detect_curb(g.view(), *g.grid, cp, *g.scratch).status.found);
    benchmark::DoNotOptimize(vision::detect_obstacle(g.view(), *g.rays, *g.lut, op, *g.buf).status.found);
    benchmark::DoNotOptimize(vision::detect_pole(g.view(), *g.rays, g.pole_win, pp, *g.buf).status.found);
  }
}
void BM_PerceptionCycle(benchmark::State& st) { perception_cycle(st, vision::ObstacleParams{}.parallax_cue); }
void BM_PerceptionCycle_NoParallax(benchmark::State& st) { perception_cycle(st, false); }
// Its parts, to see where the time goes.
void BM_Cycle_Curb(benchmark::State& st) {
  Rig& g = rig();
  for (auto _ : st) benchmark::DoNotOptimize(vision::detect_curb(g.view(), *g.grid, vision::CurbParams{}, *g.scratch).status.found);
}
void BM_Cycle_Obstacle(benchmark::State& st) {
  Rig& g = rig();
  for (auto _ : st) benchmark::DoNotOptimize(vision::detect_obstacle(g.view(), *g.rays, *g.lut, vision::ObstacleParams{}, *g.buf).status.found);
}
// The obstacle detector without its parallax cue (docs/perception.md).
void BM_Cycle_ObstacleNoParallax(benchmark::State& st) {
  Rig& g = rig();
  vision::ObstacleParams p;
  p.parallax_cue = false;
  for (auto _ : st) benchmark::DoNotOptimize(vision::detect_obstacle(g.view(), *g.rays, *g.lut, p, *g.buf).status.found);
}
void BM_Cycle_Pole(benchmark::State& st) {
  Rig& g = rig();
  const vision::PoleParams pp{0.2, 0.03, 1.0, 3.0};
  for (auto _ : st) benchmark::DoNotOptimize(vision::detect_pole(g.view(), *g.rays, g.pole_win, pp, *g.buf).status.found);
}
// The bandwidth floor: streaming a buffer larger than the caches.
void BM_MemoryBandwidth(benchmark::State& st) {
  static std::vector<std::uint8_t> a(64u << 20, 1), b(64u << 20, 0);
  for (auto _ : st) {
    std::memcpy(b.data(), a.data(), a.size());
    benchmark::DoNotOptimize(b.data());
  }
  st.SetBytesProcessed(st.iterations() * static_cast<long>(2 * a.size()));
}

BENCHMARK(BM_ColourThreshold_Fused)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ColourThreshold_OpenCV)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Label_Ours)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Label_OpenCV)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LabelSpeckled_Ours)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LabelSpeckled_OpenCV)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_VerticalVote_Ours)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_VerticalVote_HoughLines)->Unit(benchmark::kMicrosecond);
// The fastest repetition beside the median: on a shared machine the noise only adds time.
BENCHMARK(BM_PerceptionCycle)->Unit(benchmark::kMicrosecond)->ComputeStatistics("min", [](const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
});
BENCHMARK(BM_PerceptionCycle_NoParallax)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Cycle_Curb)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Cycle_Obstacle)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Cycle_ObstacleNoParallax)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Cycle_Pole)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MemoryBandwidth)->Unit(benchmark::kMicrosecond);

// Bytes one cycle reads at least once: the windows' pixels (3 B), their ray-table entries (5 B), the
// ground-matching entries (8 B) and Mirror B's matched pixels, the curb grid (4 B a sample, 27 B of pixels).
double cycle_bytes() {
  Rig& g = rig();
  const auto px = [](const vision::PixelWindow& w) { return static_cast<double>(w.width()) * w.height(); };
  const double obstacle = px(g.lut->window()) * (3 + 5 + 8 + 3);
  const double pole = (px(g.pole_win.a) + px(g.pole_win.b)) * (3 + 5);
  const double curb = static_cast<double>(g.grid->rows()) * g.grid->cols() * (4 + 27);
  return obstacle + pole + curb;
}
}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // OpenCV single-threaded, as the comparison is meant (pinning alone leaves its pool)
  benchmark::Initialize(&argc, argv);
  gd::bench::RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  auto ratio = [&](const char* a, const char* b) {
    const double ta = rep.time(a), tb = rep.time(b);
    return ta > 0 && tb > 0 ? tb / ta : 0.0;
  };
  std::printf("\nfused colour threshold vs cvtColor + inRange:        %.1f x faster (aim 10x)\n", ratio("BM_ColourThreshold_Fused", "BM_ColourThreshold_OpenCV"));
  std::printf("labelling with statistics vs connectedComponentsWithStats, the opened mask the detectors label: %.1f x faster (aim 5x)\n",
              ratio("BM_Label_Ours", "BM_Label_OpenCV"));
  std::printf("  the same on the raw speckled threshold (worst case, thousands of specks): %.1f x faster\n",
              ratio("BM_LabelSpeckled_Ours", "BM_LabelSpeckled_OpenCV"));
  std::printf("vertical-line vote vs cv::HoughLines on the same edges: %.1f x cheaper (aim 20x)\n", ratio("BM_VerticalVote_Ours", "BM_VerticalVote_HoughLines"));
  const double cycle_us = rep.time("BM_PerceptionCycle"), bw_us = rep.time("BM_MemoryBandwidth");
  if (cycle_us > 0 && bw_us > 0) {
    const double bytes_per_us = 2.0 * (64u << 20) / bw_us, floor_us = cycle_bytes() / bytes_per_us;
    const int reps = rep.repetitions("BM_PerceptionCycle");
    std::printf("perception cycle (curb + obstacle + pole window, 1600x1200): %.2f ms (aim 3 ms%s); touches %.1f MB, bandwidth floor %.3f ms: %.1f x the floor\n",
                cycle_us / 1000, reps > 1 ? ", the median of the repetitions" : "", cycle_bytes() / 1e6, floor_us / 1000, cycle_us / floor_us);
    if (const double min_us = rep.aggregate("BM_PerceptionCycle", "min"); min_us > 0)
      std::printf("  the fastest of its %d repetitions: %.2f ms\n", reps, min_us / 1000);
  }
  if (const double no_par_us = rep.time("BM_PerceptionCycle_NoParallax"); no_par_us > 0)
    std::printf("  without the obstacle detector's parallax cue (on by default): %.2f ms\n", no_par_us / 1000);
  return 0;
}
