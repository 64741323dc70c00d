// bench_planning's random query generator, shared with PlanGolden so that seed 2024 gives the
// golden test the benchmark's query sets. W is any world with a roadmap `map` and a scene pointer `scene`.
#pragma once

#include <optional>
#include <random>
#include <vector>

#include "geometry/types.hpp"
#include "plan/planner.hpp"
#include "toric/drone_toric_space.hpp"

namespace dronecine::test {

template <class W>
bool free_in(const W& w, const geometry::Vec3& p) {
  return !w.map.spheres_containing(p).empty() && !w.scene->sphere_collides(p, w.map.params().drone_radius);
}

template <class W>
geometry::Vec3 free_point(const W& w, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const auto& b = w.scene->bounds();
  for (;;) {
    const geometry::Vec3 p = b.min + b.size().cwiseProduct(geometry::Vec3(u(rng), u(rng), u(rng)));
    if (free_in(w, p)) return p;
  }
}

// A viewpoint framing both actors, as a framing's Drone Toric Space position: alpha from a
// wide two-shot (15 deg, ~8 m away) to a close one (50 deg), any side, camera from slightly
// below the actors to ~25 deg above.
template <class W>
bool framing_viewpoint(const W& w, const toric::TwoTargets& t, std::mt19937_64& rng, geometry::Vec3& out) {
  std::uniform_real_distribution<double> u(0, 1);
  for (int tries = 0; tries < 200; ++tries) {
    toric::DtsCoord c;
    c.alpha = (15 + 35 * u(rng)) * geometry::kPi / 180;
    c.theta = -1 + 2 * u(rng);
    c.phi = -0.1 + 0.4 * u(rng);
    out = toric::dts_to_world(t, c);
    if (free_in(w, out)) return true;
  }
  return false;
}

// One random cross-scene query, drawn in this order: the actors 2 m apart at 1.6 m anywhere,
// start and goal anywhere (`framing`); the same actors' two viewpoints (`viewpoint`, when both
// were found); a sketch of four points across the scene.
struct RandomQuery {
  plan::FramingRequest framing;
  std::optional<plan::FramingRequest> viewpoint;
  std::vector<geometry::Vec3> sketch;
};

template <class W>
RandomQuery random_query(const W& w, std::mt19937_64& rng) {
  RandomQuery q;
  geometry::Vec3 a = free_point(w, rng);
  a.z() = 1.6;
  q.framing.target_a = a;
  q.framing.target_b = a + geometry::Vec3(2, 0, 0);
  q.framing.start = free_point(w, rng);
  q.framing.goal = free_point(w, rng);
  plan::FramingRequest v = q.framing;
  const toric::TwoTargets t{v.target_a, v.target_b, v.safety_distance};
  if (framing_viewpoint(w, t, rng, v.start) && framing_viewpoint(w, t, rng, v.goal)) q.viewpoint = v;
  for (int k = 0; k < 4; ++k) q.sketch.push_back(free_point(w, rng));
  return q;
}

}  // namespace dronecine::test
