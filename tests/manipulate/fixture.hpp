#pragma once
// Shared scene and request builders of the manipulate suite: a 20 x 20 m room with a 5 m
// ceiling and two actors 4 m apart at head height.
#include <cmath>
#include <random>

#include "box_mesh.hpp"
#include "manipulate/manipulate.hpp"
#include "scene/scene.hpp"

namespace mtest {

using namespace dronecine;
using geometry::Vec2;
using geometry::Vec3;

inline scene::Scene room(const dctest::Soup& extra = {}) {
  dctest::Soup s = extra;
  s.box(0, 0, -0.1, 20, 20, 0);
  scene::SceneSettings st;
  st.ceiling_z = 5.0;
  return scene::Scene(scene::mesh_from_arrays(s.xyz.data(), s.vertex_count(), s.indices.data(), s.triangle_count(), st.import), st);
}

inline const Vec3 kA{8, 10, 1.7}, kB{12, 10, 1.7};

// Zero-roll pose at p looking at the targets' midpoint.
inline geometry::DroneConfig looking_at(const Vec3& p, const Vec3& at) {
  const Vec3 d = (at - p).normalized();
  geometry::DroneConfig q;
  q.position = p;
  q.yaw = std::atan2(-d.x(), d.y());
  q.tilt = std::asin(d.z());
  return q;
}

inline manipulate::Request request(manipulate::Kind k, const geometry::DroneConfig& start, Vec2 value = Vec2::Zero()) {
  manipulate::Request r;
  r.kind = k;
  r.targets = {kA, kB};
  r.drone.camera.fov_h = 80 * geometry::kPi / 180;
  r.drone.tilt = {-geometry::kPi / 3, geometry::kPi / 6};
  r.drone.safety_distance = 1.0;
  r.drone_radius = 0.3;
  r.start = start;
  r.previous = start;
  r.value = value;
  return r;
}

inline Vec2 screen(const manipulate::Request& r, const geometry::DroneConfig& q, int target) {
  return geometry::project(r.drone.camera, q, r.targets[target]).xy;
}

}  // namespace mtest
