#pragma once
// FCL BVH (OBBRSS) over the static triangles: distances and sphere collision tests.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "scene/triangle_mesh.hpp"

namespace fcl {
template <typename S> class CollisionObject;
template <typename BV> class BVHModel;
template <typename S> class OBBRSS;
}

namespace dronecine::scene {

class CollisionScene {
 public:
  explicit CollisionScene(const TriangleMesh& mesh);
  ~CollisionScene();
  CollisionScene(const CollisionScene&) = delete;
  CollisionScene& operator=(const CollisionScene&) = delete;

  // Unsigned distance from p to the nearest triangle and that triangle's closest point.
  double distance(const Vec3& p, Vec3* closest = nullptr) const;
  // distance(p) where it is below cap, else a value within an ulp of cap: FCL's traversal,
  // seeded with the cap as its best distance so far, skips every bounding volume beyond it.
  double distance_within(const Vec3& p, double cap) const;
  // True if a sphere of the given radius at c touches a triangle.
  bool sphere_collides(const Vec3& c, double radius) const;

  // Every triangle within `radius` of c (a superset: rounding errs on the side of more), in
  // ascending index order; false when there are more than `cap` of them (out is then empty).
  bool triangles_within(const Vec3& c, double radius, size_t cap, std::vector<int32_t>& out) const;
  // distance(p, closest) over the given triangles only: the same FCL sphere-triangle routine
  // on the same vertices, so the same value wherever the nearest triangle is among them.
  double distance_among(const Vec3& p, std::span<const int32_t> triangles, Vec3* closest = nullptr) const;
  size_t triangle_count() const;

 private:
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSS<double>>> model_;
  std::unique_ptr<fcl::CollisionObject<double>> mesh_;
};

}  // namespace dronecine::scene
