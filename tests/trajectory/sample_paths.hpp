#pragma once
// Random planner-like paths for the trajectory tests: a wandering polyline whose interior
// points are the centres of portal disks facing along the path.
#include <random>
#include <vector>

#include "trajectory/smoother.hpp"

namespace dronecine::trajectory::paths {

struct SamplePath {
  std::vector<Vec3> keys;
  std::vector<Portal> portals;
};

inline SamplePath random_path(int segments, unsigned seed, double step = 1.5, double max_radius = 0.8) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> turn(-1.2, 1.2), climb(-0.3, 0.3), radius(0.05, max_radius);
  SamplePath p;
  Vec3 at(0, 0, 1.5);
  double heading = 0;
  p.keys.push_back(at);
  for (int i = 0; i < segments; ++i) {
    heading += turn(rng);
    at += Vec3(step * std::cos(heading), step * std::sin(heading), climb(rng));
    p.keys.push_back(at);
  }
  p.portals.resize(p.keys.size());
  for (size_t i = 1; i + 1 < p.keys.size(); ++i) {
    const Vec3 dir = (p.keys[i + 1] - p.keys[i - 1]);
    p.portals[i] = Portal{p.keys[i], dir.norm() > 0 ? Vec3(dir.normalized()) : Vec3::UnitX(), radius(rng)};
  }
  return p;
}

}  // namespace dronecine::trajectory::paths
