#include "roadmap/dynamic_tags.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "scene/obstacles.hpp"

namespace dronecine::roadmap {
namespace {

// Sphere tracing stops when the free distance left is below 1 mm: a graze counts as a hit.
constexpr double kSegmentTolerance = 1e-3;
// Beyond this many steps a segment crawling along a surface is declared blocked (no hang).
constexpr int kMaxTraceSteps = 4096;

}  // namespace

ConvexRegion checked_region(ConvexRegion r, int index) {
  if (r.planes.empty()) fail(Status::InvalidArgument, "region ", index, " has no planes");
  for (size_t k = 0; k < r.planes.size(); ++k) {
    Plane& p = r.planes[k];
    const double len = p.normal.norm();
    if (!(geometry::finite(p.normal) && std::isfinite(p.offset) && len > 1e-12))
      fail(Status::InvalidArgument, "region ", index, " plane ", k, " has a zero or non-finite normal or offset");
    p.normal /= len;
    p.offset /= len;
  }
  return r;
}

void check_motion(const MotionState& m) {
  if (!geometry::finite(m.position)) fail(Status::InvalidArgument, "motion position is not finite");
  if (!geometry::finite(m.velocity)) fail(Status::InvalidArgument, "motion velocity is not finite");
  if (!(std::isfinite(m.max_speed) && m.max_speed > 0))
    fail(Status::InvalidArgument, "motion max_speed must be > 0, got ", m.max_speed);
  if (!(std::isfinite(m.max_acceleration) && m.max_acceleration > 0))
    fail(Status::InvalidArgument, "motion max_acceleration must be > 0, got ", m.max_acceleration);
}

bool sphere_touches_region(const ConvexRegion& r, const Vec3& c, double radius) {
  // Conservative near the region's edges and corners, exact on its faces.
  for (const Plane& p : r.planes)
    if (p.normal.dot(c) - p.offset > radius) return false;
  return true;
}

bool box_may_touch_region(const ConvexRegion& r, const Vec3& lo, const Vec3& hi, double pad) {
  for (const Plane& p : r.planes) {
    double nearest = 0;  // min over the box of normal . x; infinite sides give -inf
    for (int i = 0; i < 3; ++i)
      if (p.normal[i] != 0) nearest += p.normal[i] * (p.normal[i] > 0 ? lo[i] : hi[i]);
    if (nearest - p.offset > pad) return false;
  }
  return true;
}

bool segment_touches_region(const ConvexRegion& r, const Vec3& a, const Vec3& b, double radius) {
  // Clip the segment against every plane pushed out by radius (Cyrus-Beck).
  double t0 = 0, t1 = 1;
  const Vec3 d = b - a;
  for (const Plane& p : r.planes) {
    const double num = p.offset + radius - p.normal.dot(a), den = p.normal.dot(d);
    if (std::abs(den) < 1e-15) {
      if (num < 0) return false;
      continue;
    }
    const double t = num / den;
    if (den > 0) t1 = std::min(t1, t);
    else t0 = std::max(t0, t);
    if (t0 > t1) return false;
  }
  return true;
}

bool segment_clear_of_obstacles(const scene::ObstacleSet& obstacles, const Vec3& a, const Vec3& b, double r) {
  if (obstacles.count() == 0) return true;
  const Vec3 d = b - a;
  const double len = d.norm();
  double t = 0;
  for (int step = 0; step < kMaxTraceSteps; ++step) {
    const Vec3 p = len > 0 ? Vec3(a + d * (t / len)) : a;
    const double free = obstacles.signed_distance(p) - r;
    if (free < kSegmentTolerance) return false;
    if (t >= len) return true;
    t = std::min(len, t + free);
  }
  return false;
}

Tags::Tags(const Roadmap& map) : flags_(map.node_count(), 0), sphere_blocked_(map.spheres().size(), 0) {}

void Tags::set_regions(std::vector<ConvexRegion> regions) {
  for (size_t i = 0; i < regions.size(); ++i) regions[i] = checked_region(std::move(regions[i]), static_cast<int>(i));
  regions_ = std::move(regions);
  regions_dirty_ = true;
}

void Tags::update(const Roadmap& map, const scene::ObstacleSet& obstacles) {
  if (!regions_dirty_ && obstacles.version() == obstacle_version_) return;
  retag(map, obstacles);
  obstacle_version_ = obstacles.version();
  regions_dirty_ = false;
}

void Tags::retag(const Roadmap& map, const scene::ObstacleSet& obstacles) {
  const double dr = map.params().drone_radius;
  std::fill(sphere_blocked_.begin(), sphere_blocked_.end(), 0);
  for (auto& f : flags_) f &= static_cast<uint8_t>(~kBlocked);
  const auto& spheres = map.spheres();
  obstacles.for_each([&](int32_t, const scene::Shape& shape) {
    const auto box = shape.bounds();
    const Vec3 pad = Vec3::Constant(dr);
    map.grid().for_each_in_box(box.min - pad, box.max + pad, [&](int32_t s) {
      if (!sphere_blocked_[s] && shape.signed_distance(spheres[s].centre) < spheres[s].radius + dr) sphere_blocked_[s] = 1;
      return true;
    });
  });
  if (!regions_.empty()) {
    double max_radius = 0;
    for (const Sphere& s : spheres) max_radius = std::max(max_radius, s.radius);
    // A sphere the test below accepts has its centre in a cell that box_may_touch_region
    // accepts with this pad, so culling cells loses none of them.
    const double pad = max_radius + dr;
    for (const ConvexRegion& r : regions_)
      map.grid().for_each_in_cells_where([&](const Vec3& lo, const Vec3& hi) { return box_may_touch_region(r, lo, hi, pad); },
                                         [&](int32_t s) {
                                           if (!sphere_blocked_[s] &&
                                               sphere_touches_region(r, spheres[s].centre, spheres[s].radius + dr))
                                             sphere_blocked_[s] = 1;
                                           return true;
                                         });
  }
  // A portal lies inside both its spheres, so only portals of touched spheres can be touched.
  for (size_t s = 0; s < spheres.size(); ++s) {
    if (!sphere_blocked_[s]) continue;
    for (const int32_t* q = map.portals_begin(static_cast<int32_t>(s)); q != map.portals_end(static_cast<int32_t>(s)); ++q) {
      const Portal& p = map.portals()[*q];
      bool hit = obstacles.count() > 0 && obstacles.signed_distance(p.centre) < p.radius + dr;
      for (const ConvexRegion& r : regions_) hit = hit || sphere_touches_region(r, p.centre, p.radius + dr);
      if (hit) flags_[*q] |= kBlocked;
    }
  }
}

void Tags::tag_reachability(const Roadmap& map, const MotionState* motion) {
  for (auto& f : flags_) f &= static_cast<uint8_t>(~kUnreachable);
  if (!motion) return;
  check_motion(*motion);
  const double speed = motion->velocity.norm();
  const double braking = speed * speed / (2 * motion->max_acceleration);
  if (!(braking > 0)) return;
  const Vec3 dir = motion->velocity / speed;
  for (int32_t k = 0; k < map.node_count(); ++k) {
    const Vec3 rel = map.portals()[k].centre - motion->position;
    if (rel.squaredNorm() < braking * braking && rel.dot(dir) < 0) flags_[k] |= kUnreachable;
  }
}

bool Tags::segment_clear(const scene::ObstacleSet& obstacles, const Vec3& a, const Vec3& b, double r) const {
  for (const ConvexRegion& reg : regions_)
    if (segment_touches_region(reg, a, b, r)) return false;
  return segment_clear_of_obstacles(obstacles, a, b, r);
}

int32_t Tags::count(uint8_t bit) const {
  return static_cast<int32_t>(std::count_if(flags_.begin(), flags_.end(), [bit](uint8_t f) { return (f & bit) != 0; }));
}

int32_t Tags::blocked_spheres() const {
  return static_cast<int32_t>(std::count(sphere_blocked_.begin(), sphere_blocked_.end(), 1));
}

}  // namespace dronecine::roadmap
