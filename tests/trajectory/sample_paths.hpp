#pragma once
// Random planner-like paths for the trajectory tests: a wandering polyline whose interior
// points are the centres of portal disks facing along the path.
#include <random>
#include <vector>

#include "trajectory/c4_system.hpp"
#include "trajectory/smoother.hpp"

namespace dronecine::trajectory::paths {

// Key points as the C4 system's matrix (row j = key point j).
inline KeyMatrix keys_of(const std::vector<Vec3>& v) {
  KeyMatrix K(static_cast<int>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) K.row(static_cast<int>(i)) = v[i].transpose();
  return K;
}

// Segment durations from 0.15 to 4 s.
inline std::vector<double> random_times(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> d(0.15, 4.0);
  std::vector<double> T(static_cast<size_t>(n));
  for (double& t : T) t = d(rng);
  return T;
}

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
