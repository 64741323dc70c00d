#pragma once
// The static scene (mesh + Embree + FCL + bounds) and its dynamic obstacles. Every query
// accounts for both unless its name says "static".
#include <memory>
#include <optional>

#include "scene/collision_scene.hpp"
#include "scene/obstacles.hpp"
#include "scene/ray_scene.hpp"
#include "scene/triangle_mesh.hpp"

namespace dronecine::scene {

struct SceneSettings {
  MeshImport import;
  std::optional<double> floor_z;    // default: bottom of the mesh bounds
  std::optional<double> ceiling_z;  // default: top of the mesh bounds
  double bounds_margin = 0.0;       // metres added in x and y
};

enum class HitKind : int { Static = 0, Obstacle = 1, Bounds = 2 };

struct Hit {
  HitKind kind;
  double t;       // metres along the unit direction
  Vec3 point;
  Vec3 normal;    // unit, facing the ray origin
  int32_t primitive;
};

class Scene {
 public:
  Scene(TriangleMesh mesh, const SceneSettings& settings);
  // A copy shares the static parts (mesh, Embree and FCL BVHs: immutable after construction,
  // and both libraries allow concurrent queries) and copies the obstacles: the snapshot an
  // asynchronous plan reads while the engine thread moves the originals.
  Scene(const Scene&) = default;
  Scene& operator=(const Scene&) = delete;

  const TriangleMesh& mesh() const { return *mesh_; }
  const geometry::Aabb& bounds() const { return bounds_; }  // flight volume
  double floor_z() const { return bounds_.min.z(); }
  double ceiling_z() const { return bounds_.max.z(); }
  uint64_t content_hash() const { return hash_; }
  ObstacleSet& obstacles() { return obstacles_; }
  const ObstacleSet& obstacles() const { return obstacles_; }

  // First static or obstacle hit along o + t d (d any non-zero length), t in (0, max_t].
  std::optional<Hit> raycast(const Vec3& o, const Vec3& d, double max_t, bool with_obstacles = true) const;
  // Same, but the scene bounds also stop the ray.
  std::optional<Hit> raycast_bounded(const Vec3& o, const Vec3& d, double max_t) const;
  bool segment_visible(const Vec3& a, const Vec3& b, bool with_obstacles = true) const;
  // Inside a closed part of the static mesh (ray parity, majority of three directions).
  bool inside_static(const Vec3& p) const;
  // Distance to static geometry (0 inside it).
  double static_clearance(const Vec3& p, Vec3* closest = nullptr) const;
  // static_clearance(p) where it is below cap, else about cap (within an ulp), for callers
  // that clamp the clearance anyway: far cheaper in open space.
  double static_clearance_within(const Vec3& p, double cap) const;
  // Distance to static geometry and obstacles (0 inside either). Bounds not included.
  double clearance(const Vec3& p, Vec3* closest = nullptr) const;
  // Sphere touches geometry, an obstacle, or leaves the bounds.
  bool sphere_collides(const Vec3& c, double radius, bool with_obstacles = true) const;
  // The Embree BVH of the static mesh, shared: a roadmap keeps it to trace visibility rows
  // on demand, even after this scene is replaced. Thread-safe for concurrent queries.
  std::shared_ptr<const RayScene> static_rays() const { return rays_; }
  // The FCL side of the static mesh, shared the same way (StaticClearanceCache indexes it).
  std::shared_ptr<const CollisionScene> collision() const { return collision_; }
  // Approximate free fraction of the bounds volume (deterministic sampling).
  double free_volume_estimate(int samples = 4096) const;

 private:
  std::shared_ptr<const TriangleMesh> mesh_;
  geometry::Aabb bounds_;
  uint64_t hash_ = 0;
  std::shared_ptr<const RayScene> rays_;
  std::shared_ptr<const CollisionScene> collision_;
  ObstacleSet obstacles_;
};

}  // namespace dronecine::scene
