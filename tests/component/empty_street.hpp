// The short street (curb 1 m to the left of the centre line, y = 1) with nothing on it but what a test adds.
#pragma once
#include "scene.hpp"

namespace gd {

inline sim::Scene empty_street() {
  sim::Scene s = sim::load_scene(sim::resolve_scene_path("short"));
  s.boxes.clear();
  s.bins.clear();
  s.pedestrians.clear();
  s.hydrants.clear();
  s.poles.clear();
  s.sewers.clear();
  s.trees.clear();
  s.walls.clear();
  return s;
}

}  // namespace gd
