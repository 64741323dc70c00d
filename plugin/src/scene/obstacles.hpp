#pragma once
// Dynamic obstacles (sphere, yawed box, vertical capsule) with generation-checked ids.
// Queries here are analytic: a handful of primitives do not need a BVH.
#include <cstdint>
#include <optional>
#include <vector>

#include "common/slot_map.hpp"
#include "geometry/types.hpp"

namespace dronecine::scene {

using geometry::Vec3;

enum class ShapeKind : int { Sphere = 0, Box = 1, Capsule = 2 };

struct Shape {
  ShapeKind kind = ShapeKind::Sphere;
  Vec3 centre = Vec3::Zero();
  double radius = 0.5;                 // sphere, capsule
  Vec3 half_extents = Vec3::Constant(0.5);  // box
  double half_height = 0.5;            // capsule, along Z
  double yaw = 0.0;                    // box, radians about Z
  Vec3 velocity = Vec3::Zero();        // m/s, world frame: what the director predicts with

  // The same shape moved on by its velocity for t seconds (constant-velocity prediction).
  Shape predicted(double t) const;
  // Signed distance from p (negative inside).
  double signed_distance(const Vec3& p) const;
  // Closest surface point to p.
  Vec3 closest_point(const Vec3& p) const;
  // First t >= 0 where o + t d enters the shape (d unit), if any.
  std::optional<double> ray_entry(const Vec3& o, const Vec3& d) const;
  geometry::Aabb bounds() const;
};

// Validates a shape; throws dronecine::Error naming the bad field.
void check_shape(const Shape& s);

using ObstacleId = common::SlotId;

class ObstacleSet {
 public:
  ObstacleId add(const Shape& s);
  // New pose and velocity (m/s, world frame); shape and size stay.
  void set_pose(ObstacleId id, const Vec3& centre, double yaw, const Vec3& velocity);
  void remove(ObstacleId id);
  const Shape& get(ObstacleId id) const { return slots_.get(id); }
  // Live obstacle by 1-based slot index (as reported by queries); no generation check.
  const Shape& at_index(int32_t index) const { return slots_.at_index(index); }
  ObstacleId id_at_index(int32_t index) const { return slots_.id_at_index(index); }
  bool contains(ObstacleId id) const { return slots_.contains(id); }
  int32_t count() const { return slots_.count(); }
  // Version bumped on every change, so dependants (the roadmap tags) know to refresh.
  uint64_t version() const { return version_; }

  // f(slot index, shape) over live obstacles in index order.
  template <typename F>
  void for_each(F&& f) const {
    slots_.for_each([&](common::SlotId id, const Shape& s) { f(id.index, s); });
  }
  double signed_distance(const Vec3& p, int32_t* nearest_index = nullptr, Vec3* closest = nullptr) const;
  // Nearest ray entry among obstacles: (t, obstacle index).
  std::optional<std::pair<double, int32_t>> ray_entry(const Vec3& o, const Vec3& d, double max_t) const;

 private:
  common::SlotMap<Shape> slots_{"obstacle"};
  uint64_t version_ = 0;
};

}  // namespace dronecine::scene
