#pragma once
// Dynamic obstacles (sphere, yawed box, vertical capsule) with generation-checked ids.
// Queries here are analytic: a handful of primitives do not need a BVH.
#include <cstdint>
#include <optional>
#include <vector>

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

struct ObstacleId {
  int32_t index = 0;  // 1-based; 0 is "none"
  uint32_t generation = 0;
};

class ObstacleSet {
 public:
  ObstacleId add(const Shape& s);
  void move(ObstacleId id, const Vec3& centre, double yaw);
  void remove(ObstacleId id);
  const Shape& get(ObstacleId id) const;
  // Live obstacle by 1-based slot index (as reported by queries); no generation check.
  const Shape& at_index(int32_t index) const { return slots_.at(index - 1).shape; }
  int32_t count() const { return live_; }
  // Version bumped on every change, so dependants (the roadmap tags) know to refresh.
  uint64_t version() const { return version_; }

  template <typename F>
  void for_each(F&& f) const {
    for (size_t i = 0; i < slots_.size(); ++i)
      if (slots_[i].alive) f(static_cast<int32_t>(i + 1), slots_[i].shape);
  }
  double signed_distance(const Vec3& p, int32_t* nearest_index = nullptr, Vec3* closest = nullptr) const;
  // Nearest ray entry among obstacles: (t, obstacle index).
  std::optional<std::pair<double, int32_t>> ray_entry(const Vec3& o, const Vec3& d, double max_t) const;

 private:
  struct Slot {
    Shape shape;
    uint32_t generation = 0;
    bool alive = false;
  };
  Slot& slot(ObstacleId id);
  std::vector<Slot> slots_;
  std::vector<int32_t> free_;
  int32_t live_ = 0;
  uint64_t version_ = 0;
};

}  // namespace dronecine::scene
