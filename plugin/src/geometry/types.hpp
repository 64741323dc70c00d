#pragma once
// Eigen-based types shared by every module. World frame: metres, right-handed, Z up.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace dronecine::geometry {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr double kPi = 3.14159265358979323846;

inline bool finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

// Axis-aligned box; empty until a point is added.
struct Aabb {
  Vec3 min{Vec3::Constant(INFINITY)};
  Vec3 max{Vec3::Constant(-INFINITY)};
  bool empty() const { return !(min.x() <= max.x()); }
  void add(const Vec3& p) { min = min.cwiseMin(p); max = max.cwiseMax(p); }
  bool contains(const Vec3& p, double margin = 0.0) const {
    return (p.array() >= min.array() + margin).all() && (p.array() <= max.array() - margin).all();
  }
  // Distance from an inside point to the nearest face (negative outside).
  double inner_distance(const Vec3& p) const {
    return std::min((p - min).minCoeff(), (max - p).minCoeff());
  }
  Vec3 size() const { return max - min; }
  Vec3 centre() const { return 0.5 * (min + max); }
};

// Slab test of the ray o + t d against the box; returns the [t0, t1] interval inside (t0 > t1: miss).
inline Vec2 ray_box_interval(const Aabb& b, const Vec3& o, const Vec3& d) {
  double t0 = -INFINITY, t1 = INFINITY;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-300) {
      if (o[i] < b.min[i] || o[i] > b.max[i]) return {1.0, 0.0};
      continue;
    }
    double a = (b.min[i] - o[i]) / d[i], c = (b.max[i] - o[i]) / d[i];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
  }
  return {t0, t1};
}

}  // namespace dronecine::geometry
