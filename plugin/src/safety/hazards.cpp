#include "safety/hazards.hpp"

#include <cmath>
#include <limits>

#include "common/error.hpp"
#include "scene/clearance_cache.hpp"
#include "scene/scene.hpp"

namespace dronecine::safety {

namespace {

// Below this a gap has no usable direction (the drone's centre is on the surface).
constexpr double kDirectionEps = 1e-9;

Vec3 unit_or(const Vec3& v, const Vec3& fallback) {
  const double n = v.norm();
  return n > kDirectionEps ? Vec3(v / n) : fallback;
}

void add_static(const Surroundings& s, const Vec3& p, const Vec3& from, double reach, std::vector<Hazard>& out) {
  Vec3 closest;
  const double c = s.static_cache ? s.static_cache->static_clearance(*s.scene, from, &closest)
                                  : s.scene->static_clearance(from, &closest);
  const double gap = (p - closest).norm();
  if (!(gap < reach)) return;
  // Inside closed geometry the nearest surface point is still the way out.
  Hazard h;
  h.kind = HazardKind::Static;
  h.normal = unit_or(p - closest, Vec3::UnitZ());
  h.gap = (c <= 0 && from == p) ? -gap : gap;
  if (c <= 0 && from == p) h.normal = -h.normal;
  out.push_back(h);
}

void add_bounds(const geometry::Aabb& b, const Vec3& p, double reach, std::vector<Hazard>& out) {
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 n = Vec3::Zero();
    n[axis] = 1;
    const double lo = p[axis] - b.min[axis], hi = b.max[axis] - p[axis];
    if (lo < reach) out.push_back({HazardKind::Bounds, n, lo, Vec3::Zero(), 2 * axis});
    if (hi < reach) out.push_back({HazardKind::Bounds, -n, hi, Vec3::Zero(), 2 * axis + 1});
  }
}

void add_mover(HazardKind kind, const Mover& m, const Vec3& axis_point, const Vec3& p, double reach,
               std::vector<Hazard>& out) {
  const Vec3 d = p - axis_point;
  const double gap = d.norm() - m.radius;
  if (!(gap < reach)) return;
  out.push_back({kind, unit_or(d, Vec3::UnitZ()), gap, m.velocity, m.index});
}

}  // namespace

const char* hazard_kind_name(HazardKind k) {
  switch (k) {
    case HazardKind::Static: return "static";
    case HazardKind::Obstacle: return "obstacles";
    case HazardKind::Drone: return "drones";
    case HazardKind::Bounds: return "bounds";
    case HazardKind::Region: return "regions";
    case HazardKind::Target: return "targets";
  }
  return "?";
}

void validate(const SafetySettings& s) {
  if (!(s.margin >= 0 && s.margin <= 5)) fail(Status::InvalidArgument, "safety margin must be in [0, 5] m, got ", s.margin);
  if (!(s.horizon >= 0.5 && s.horizon <= 30))
    fail(Status::InvalidArgument, "safety horizon must be in [0.5, 30] s, got ", s.horizon);
  if (!(s.brake_fraction > 0 && s.brake_fraction <= 1))
    fail(Status::InvalidArgument, "brake_fraction must be in (0, 1], got ", s.brake_fraction);
  if (!(s.target_radius >= 0 && s.target_radius <= 2))
    fail(Status::InvalidArgument, "target_radius must be in [0, 2] m, got ", s.target_radius);
}

double actor_gap(const Vec3& head, double floor_z, double radius, const Vec3& p) {
  const double z = std::clamp(p.z(), std::min(floor_z, head.z()), head.z());
  return (p - Vec3(head.x(), head.y(), z)).norm() - radius;
}

std::vector<Hazard> hazards_at(const Surroundings& s, const Vec3& p, const Vec3& lookahead, double reach,
                               const SafetySettings& settings) {
  std::vector<Hazard> out;
  if (s.scene) {
    add_static(s, p, p, reach, out);
    if ((lookahead - p).norm() > 0.05) add_static(s, p, lookahead, reach, out);
    add_bounds(s.scene->bounds(), p, reach, out);
    s.scene->obstacles().for_each([&](int32_t index, const scene::Shape& shape) {
      const double sd = shape.signed_distance(p);
      if (!(sd < reach)) return;
      const Vec3 q = shape.closest_point(p);
      Vec3 n = unit_or(p - q, Vec3::UnitZ());
      if (sd < 0) n = -n;  // inside: the nearest surface point is the way out
      out.push_back({HazardKind::Obstacle, n, sd, shape.velocity, index});
    });
  }
  for (const Mover& m : s.drones) add_mover(HazardKind::Drone, m, m.position, p, reach, out);
  for (const Mover& m : s.targets) {
    // A standing person: the segment from the head down to the floor.
    Mover body = m;
    body.radius = settings.target_radius;
    const double z = std::clamp(p.z(), std::min(s.floor_z, m.position.z()), m.position.z());
    add_mover(HazardKind::Target, body, Vec3(m.position.x(), m.position.y(), z), p, reach, out);
  }
  for (size_t i = 0; i < s.regions.size(); ++i) {
    // The most separating plane: exact on faces, a lower bound near edges (conservative).
    const auto& planes = s.regions[i].planes;
    double best = -std::numeric_limits<double>::infinity();
    Vec3 n = Vec3::UnitZ();
    for (const auto& pl : planes) {
      const double dist = pl.normal.dot(p) - pl.offset;
      if (dist > best) best = dist, n = pl.normal;
    }
    if (best < reach) out.push_back({HazardKind::Region, n, best, Vec3::Zero(), static_cast<int32_t>(i)});
  }
  return out;
}

KindGaps min_gaps(const std::vector<Hazard>& hazards) {
  KindGaps g;
  g.fill(std::numeric_limits<double>::infinity());
  for (const Hazard& h : hazards) {
    double& m = g[static_cast<int>(h.kind)];
    m = std::min(m, h.gap);
  }
  return g;
}

}  // namespace dronecine::safety
