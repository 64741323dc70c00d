#pragma once
// Per-frame tags on the static roadmap (paper section 6.1): nodes and spheres touched by a
// moving obstacle or by a caller-given convex region (e.g. another drone's frustum) are
// non-traversable; nodes the drone cannot reach given its current motion are tagged too.
// Edges through a touched sphere stay usable when their own segment is clear: a small
// obstacle inside a large sphere should not cut every path through it.
#include <cstdint>
#include <vector>

#include "roadmap/roadmap.hpp"

namespace dronecine::scene {
class ObstacleSet;
}

namespace dronecine::roadmap {

// Half-space normal . x <= offset; the region is the intersection of its planes.
struct Plane {
  Vec3 normal;  // unit (normalised by check_region)
  double offset;
};
struct ConvexRegion {
  std::vector<Plane> planes;
};

// Normalises the normals; throws Error(InvalidArgument) for empty regions, zero or
// non-finite normals and non-finite offsets.
ConvexRegion checked_region(ConvexRegion r, int index);

// The drone's motion for reachability tagging: metres, m/s, m/s^2, world frame.
struct MotionState {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double max_speed = 3.0;
  double max_acceleration = 2.0;
};
void check_motion(const MotionState& m);

enum NodeFlag : uint8_t { kBlocked = 1, kUnreachable = 2 };

class Tags {
 public:
  Tags() = default;
  explicit Tags(const Roadmap& map);

  void set_regions(std::vector<ConvexRegion> regions);
  const std::vector<ConvexRegion>& regions() const { return regions_; }
  // Re-tags from obstacles and regions when either changed since the last call.
  void update(const Roadmap& map, const scene::ObstacleSet& obstacles);
  // Tags nodes behind the drone within its braking distance |v|^2 / (2 a_max): reaching them
  // needs a turn-around the drone cannot make before it has stopped. nullptr clears the tags.
  void tag_reachability(const Roadmap& map, const MotionState* motion);

  uint8_t flags(int32_t node) const { return flags_[node]; }
  bool node_ok(int32_t node) const { return flags_[node] == 0; }
  bool sphere_blocked(int32_t sphere) const { return sphere_blocked_[sphere] != 0; }
  // True if a drone of radius r flying a-b stays clear of every obstacle and region.
  bool segment_clear(const scene::ObstacleSet& obstacles, const Vec3& a, const Vec3& b, double r) const;
  // An edge is traversable when its sphere is untouched or its own segment is clear.
  bool edge_ok(const Roadmap& map, const scene::ObstacleSet& obstacles, int32_t from, const Edge& e) const {
    return !sphere_blocked_[e.sphere] ||
           segment_clear(obstacles, map.portals()[from].centre, map.portals()[e.to].centre, map.params().drone_radius);
  }
  size_t flags_size() const { return flags_.size(); }
  int32_t blocked_nodes() const { return count(kBlocked); }
  int32_t unreachable_nodes() const { return count(kUnreachable); }
  int32_t blocked_spheres() const;

 private:
  int32_t count(uint8_t bit) const;
  void retag(const Roadmap& map, const scene::ObstacleSet& obstacles);

  std::vector<uint8_t> flags_;
  std::vector<uint8_t> sphere_blocked_;
  std::vector<ConvexRegion> regions_;
  uint64_t obstacle_version_ = ~0ull;
  bool regions_dirty_ = true;
};

// Distance-bound tests shared with the planners' path checks.
bool sphere_touches_region(const ConvexRegion& r, const Vec3& c, double radius);
bool segment_touches_region(const ConvexRegion& r, const Vec3& a, const Vec3& b, double radius);
// False only if the box [lo, hi] (sides may be infinite) lies farther than pad outside one of
// the region's planes: then no sphere of radius <= pad centred in it touches the region.
bool box_may_touch_region(const ConvexRegion& r, const Vec3& lo, const Vec3& hi, double pad);
// Sphere tracing on the obstacles' exact signed distance: false as soon as the clearance of a
// drone of radius r would drop below kSegmentTolerance.
bool segment_clear_of_obstacles(const scene::ObstacleSet& obstacles, const Vec3& a, const Vec3& b, double r);

}  // namespace dronecine::roadmap
