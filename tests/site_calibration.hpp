// Test helper: the trainer's calibration session on the simulated dog, as `guidedog sim-calibrate` does
// it: renders the calibration site into `rgb` (1600x1200) and calibrates from its LED markers.
#pragma once
#include <cstdint>
#include <vector>

#include "renderer.hpp"
#include "scene.hpp"
#include "vision/pano_calibration.hpp"
#include "world.hpp"

namespace gd::test {

inline vision::CalibrationResult calibrate_at_site(sim::Renderer& renderer, std::vector<std::uint8_t>& rgb) {
  const sim::Scene site = sim::load_scene(sim::resolve_scene_path("calibration"));
  sim::World world(site);
  rgb.assign(1600u * 1200u * 3u, 0);
  renderer.render(world, site.start_pose, 8.0f, 0, rgb);
  std::vector<vision::KnownPoint> survey;
  for (std::size_t i = 0; i < site.markers.size(); ++i)
    survey.push_back({static_cast<int>(i), -1, -1, site.markers[i].x_m, site.markers[i].y_m, site.markers[i].z_m});
  return vision::calibrate_from_leds({rgb.data(), 1600, 1200, 4800}, survey, {});
}

}  // namespace gd::test
