// The renderer against the analytic projection: small markers at >= 1000 random points seen by both mirrors
// land where docs/optics.md says, within 1 px, at the full 1600x1200 resolution.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "omni_optics.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "world.hpp"

namespace gd::sim {
namespace {

Scene plaza() {
  Scene s;
  s.name = "plaza";
  s.sidewalk.centerline_gcs = {{-20, 0}, {20, 0}};
  s.sidewalk.width_m = 6;
  s.light.sun_elevation_deg = 60;
  return s;
}

struct Sample {
  Vec3 p_m;            // frame M
  double col[2], row[2];  // predicted pixel in Mirror A, Mirror B
  double radius_m;
};

TEST(RenderOptics, MarkersLandOnTheirAnalyticPixelsInBothMirrors) {
  const OmniOptics optics(OmniCameraSpec{});
  Renderer renderer(optics, 3);
  std::vector<std::uint8_t> rgb(1600 * 1200 * 3);
  GroundTruth gt;
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> alpha_deg(6, 42), azim(0, 2 * M_PI), dist(1.0, 6.0);
  int accepted = 0, batches = 0;
  double worst = 0, sum = 0;
  while (accepted < 1000 && batches < 200) {
    ++batches;
    // A batch of markers far apart in both mirrors, so that none hides another.
    std::vector<Sample> batch;
    for (int tries = 0; tries < 400 && batch.size() < 30; ++tries) {
      const double a = alpha_deg(rng) * M_PI / 180, th = azim(rng), d = dist(rng);
      Sample s;
      s.p_m = Vec3{std::cos(a) * std::cos(th), std::cos(a) * std::sin(th), std::sin(a)} * d;
      s.radius_m = 0.012 * d;
      const Vec3 v = optics.m_to_v(s.p_m);
      if (v.z < s.radius_m + 0.02) continue;  // above the ground
      if (!optics.project(MirrorId::a, s.p_m, s.col[0], s.row[0]) || !optics.project(MirrorId::b, s.p_m, s.col[1], s.row[1])) continue;
      bool far = true;
      for (const Sample& o : batch)
        for (int m = 0; m < 2; ++m) far = far && std::hypot(o.col[m] - s.col[m], o.row[m] - s.row[m]) > 40;
      if (far) batch.push_back(s);
    }
    Scene scene = plaza();
    for (const Sample& s : batch) {
      const Vec3 v = optics.m_to_v(s.p_m);  // the dog stands at the GCS origin: GCS = vehicle frame
      Marker mk;
      mk.x_m = v.x; mk.y_m = v.y; mk.z_m = v.z;
      mk.radius_m = s.radius_m;
      scene.markers.push_back(mk);
    }
    World world(scene);
    for (std::size_t i = 0; i < batch.size(); ++i) {
      int obj = -1;
      for (std::size_t k = 0; k < world.objects().size(); ++k)
        if (world.objects()[k].cls == ObjectClass::marker && world.objects()[k].index == static_cast<int>(i)) obj = static_cast<int>(k);
      bool ok = true;
      double err[2] = {0, 0};
      for (int m = 0; m < 2 && ok; ++m) {
        const int c0 = static_cast<int>(batch[i].col[m]) - 14, r0 = static_cast<int>(batch[i].row[m]) - 14;
        renderer.render(world, Pose2{}, 8.0f, 0, rgb, &gt, Roi{c0, r0, c0 + 29, r0 + 29});
        double sc = 0, sr = 0;
        int n = 0, robot = 0;
        for (int r = std::max(0, r0); r < std::min(1200, r0 + 29); ++r) {
          for (int c = std::max(0, c0); c < std::min(1600, c0 + 29); ++c) {
            const std::size_t k = static_cast<std::size_t>(r) * 1600 + c;
            if (gt.object[k] < world.objects().size() && world.objects()[gt.object[k]].cls == ObjectClass::robot) ++robot;
            if (gt.object[k] != obj || gt.mirror[k] != (m == 0 ? 1 : 2)) continue;
            sc += c; sr += r; ++n;
          }
        }
        if (robot > 0 || n < 3) { ok = false; break; }  // behind the mast, or too small to measure
        err[m] = std::hypot(sc / n - batch[i].col[m], sr / n - batch[i].row[m]);
      }
      if (!ok) continue;
      for (double e : err) {
        EXPECT_LT(e, 1.0) << "marker at M (" << batch[i].p_m.x << ", " << batch[i].p_m.y << ", " << batch[i].p_m.z << ")";
        worst = std::max(worst, e);
        sum += e;
      }
      ++accepted;
    }
  }
  EXPECT_GE(accepted, 1000);
  RecordProperty("worst_px", std::to_string(worst));
  std::printf("markers: %d, mean error %.3f px, worst %.3f px\n", accepted, sum / (2.0 * accepted), worst);
}

}  // namespace
}  // namespace gd::sim

namespace gd::sim {
namespace {

TEST(RenderOptics, CalibrationMarkersAreSeenByTheMirrorsTheSceneSays) {
  const Scene scene = load_scene(resolve_scene_path("calibration"));
  World world(scene);
  const OmniOptics optics(OmniCameraSpec{});
  Renderer renderer(optics, 1);
  std::vector<std::uint8_t> rgb(1600 * 1200 * 3);
  GroundTruth gt;
  renderer.render(world, scene.start_pose, 8.0f, 0, rgb, &gt);
  std::vector<int> seen_a(scene.markers.size()), seen_b(scene.markers.size());
  for (std::size_t k = 0; k < gt.object.size(); ++k) {
    if (gt.object[k] >= world.objects().size()) continue;
    const ObjectInfo& oi = world.objects()[gt.object[k]];
    if (oi.cls != ObjectClass::marker) continue;
    (gt.mirror[k] == 1 ? seen_a : seen_b)[oi.index]++;
  }
  // Markers 0-18 are in the stereo overlap, 19-33 cover the rest of Mirror B's wider view (see the scene file).
  ASSERT_EQ(scene.markers.size(), 34u);
  for (std::size_t i = 0; i < scene.markers.size(); ++i) {
    if (i < 19) {
      EXPECT_GE(seen_a[i], 8) << "marker " << i << " in Mirror A";
    }
    EXPECT_GE(seen_b[i], 2) << "marker " << i << " in Mirror B";
  }
}

}  // namespace
}  // namespace gd::sim
