#pragma once
// Embree 3 BVH over the static triangles: first hits and occlusion tests.
#include <embree3/rtcore.h>

#include <optional>

#include "scene/triangle_mesh.hpp"

namespace dronecine::scene {

struct StaticHit {
  double t;
  Vec3 normal;  // unit geometric normal (not yet oriented)
  int32_t triangle;
};

class RayScene {
 public:
  explicit RayScene(const TriangleMesh& mesh);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // First hit of o + t d, t in [t_near, t_far]; d need not be unit (t is in units of |d|).
  std::optional<StaticHit> intersect(const Vec3& o, const Vec3& d, double t_near, double t_far) const;
  // True if anything lies on the segment a-b (ends excluded by a tiny epsilon).
  bool occluded(const Vec3& a, const Vec3& b) const;
  // occluded(a[i], b[i]) for i < n, written to hit[i] (1 = occluded), with the same answers:
  // segments are handed to Embree 16 at a time (one packet traversal instead of 16), and a
  // segment reaching out of the mesh box takes the single-ray path.
  void occluded_many(const Vec3* a, const Vec3* b, size_t n, uint8_t* hit) const;
  // Number of surface crossings of the ray o + t d, t > 0 (for inside/outside parity).
  int crossings(const Vec3& o, const Vec3& d) const;

 private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

}  // namespace dronecine::scene
