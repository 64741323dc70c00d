#pragma once
// A scene from samples/scenes/ with the floor at z = 0, as the core suites load it.
#include <memory>
#include <string>

#include "scene/scene.hpp"

namespace dctest {

inline std::unique_ptr<dronecine::scene::Scene> load_sample_scene(const std::string& name) {
  dronecine::scene::SceneSettings s;
  s.floor_z = 0.0;
  auto mesh = dronecine::scene::load_mesh_file(std::string(DC_SAMPLES_DIR) + "/scenes/" + name, s.import);
  return std::make_unique<dronecine::scene::Scene>(std::move(mesh), s);
}

}  // namespace dctest
