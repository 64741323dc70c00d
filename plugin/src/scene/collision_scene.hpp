#pragma once
// FCL BVH (OBBRSS) over the static triangles: distances and sphere collision tests.
#include <memory>

#include "scene/triangle_mesh.hpp"

namespace fcl {
template <typename S> class CollisionObject;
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
  // True if a sphere of the given radius at c touches a triangle.
  bool sphere_collides(const Vec3& c, double radius) const;

 private:
  std::unique_ptr<fcl::CollisionObject<double>> mesh_;
};

}  // namespace dronecine::scene
