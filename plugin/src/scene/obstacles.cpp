#include "scene/obstacles.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace dronecine::scene {

namespace {

// World point into the box's local frame (box yawed about Z).
Vec3 to_box_local(const Shape& s, const Vec3& p) {
  const double c = std::cos(s.yaw), sn = std::sin(s.yaw);
  const Vec3 d = p - s.centre;
  return {c * d.x() + sn * d.y(), -sn * d.x() + c * d.y(), d.z()};
}
Vec3 from_box_local(const Shape& s, const Vec3& q) {
  const double c = std::cos(s.yaw), sn = std::sin(s.yaw);
  return s.centre + Vec3(c * q.x() - sn * q.y(), sn * q.x() + c * q.y(), q.z());
}

Vec3 capsule_axis_point(const Shape& s, const Vec3& p) {
  const double z = std::clamp(p.z() - s.centre.z(), -s.half_height, s.half_height);
  return s.centre + Vec3(0, 0, z);
}

std::optional<double> ray_sphere(const Vec3& c, double r, const Vec3& o, const Vec3& d) {
  const Vec3 oc = o - c;
  const double b = oc.dot(d), cc = oc.squaredNorm() - r * r;
  if (cc <= 0) return 0.0;  // starts inside
  const double disc = b * b - cc;
  if (disc < 0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (t < 0) return std::nullopt;
  return t;
}

}  // namespace

double Shape::signed_distance(const Vec3& p) const {
  switch (kind) {
    case ShapeKind::Sphere: return (p - centre).norm() - radius;
    case ShapeKind::Capsule: return (p - capsule_axis_point(*this, p)).norm() - radius;
    case ShapeKind::Box: {
      const Vec3 q = to_box_local(*this, p).cwiseAbs() - half_extents;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
  }
  return INFINITY;
}

Vec3 Shape::closest_point(const Vec3& p) const {
  switch (kind) {
    case ShapeKind::Sphere: {
      Vec3 d = p - centre;
      const double n = d.norm();
      return centre + (n > 0 ? Vec3(d / n) : Vec3(Vec3::UnitZ())) * radius;
    }
    case ShapeKind::Capsule: {
      const Vec3 a = capsule_axis_point(*this, p);
      Vec3 d = p - a;
      const double n = d.norm();
      return a + (n > 0 ? Vec3(d / n) : Vec3(Vec3::UnitX())) * radius;
    }
    case ShapeKind::Box: {
      Vec3 q = to_box_local(*this, p);
      const Vec3 clamped = q.cwiseMax(-half_extents).cwiseMin(half_extents);
      if (clamped != q) return from_box_local(*this, clamped);
      // Inside: push to the nearest face.
      int axis = 0;
      double best = INFINITY;
      for (int i = 0; i < 3; ++i) {
        const double gap = half_extents[i] - std::abs(q[i]);
        if (gap < best) { best = gap; axis = i; }
      }
      q[axis] = q[axis] >= 0 ? half_extents[axis] : -half_extents[axis];
      return from_box_local(*this, q);
    }
  }
  return p;
}

std::optional<double> Shape::ray_entry(const Vec3& o, const Vec3& d) const {
  switch (kind) {
    case ShapeKind::Sphere: return ray_sphere(centre, radius, o, d);
    case ShapeKind::Box: {
      geometry::Aabb local{-half_extents, half_extents};
      const Vec3 lo = to_box_local(*this, o);
      const Vec3 ld = to_box_local(*this, o + d) - lo;
      const auto iv = geometry::ray_box_interval(local, lo, ld);
      if (iv[0] > iv[1] || iv[1] < 0) return std::nullopt;
      return std::max(iv[0], 0.0);
    }
    case ShapeKind::Capsule: {
      if (signed_distance(o) <= 0) return 0.0;
      std::optional<double> best;
      auto keep = [&](std::optional<double> t) { if (t && (!best || *t < *best)) best = t; };
      keep(ray_sphere(centre + Vec3(0, 0, half_height), radius, o, d));
      keep(ray_sphere(centre - Vec3(0, 0, half_height), radius, o, d));
      // Infinite vertical cylinder, kept where the hit lies between the caps.
      const double a = d.x() * d.x() + d.y() * d.y();
      if (a > 1e-300) {
        const double ox = o.x() - centre.x(), oy = o.y() - centre.y();
        const double b = ox * d.x() + oy * d.y(), c = ox * ox + oy * oy - radius * radius;
        const double disc = b * b - a * c;
        if (disc >= 0) {
          const double t = (-b - std::sqrt(disc)) / a;
          const double z = o.z() + t * d.z() - centre.z();
          if (t >= 0 && std::abs(z) <= half_height) keep(t);
        }
      }
      return best;
    }
  }
  return std::nullopt;
}

Shape Shape::predicted(double t) const {
  Shape s = *this;
  s.centre += velocity * t;
  return s;
}

geometry::Aabb Shape::bounds() const {
  geometry::Aabb b;
  switch (kind) {
    case ShapeKind::Sphere: b.add(centre - Vec3::Constant(radius)); b.add(centre + Vec3::Constant(radius)); break;
    case ShapeKind::Capsule: {
      const Vec3 e(radius, radius, radius + half_height);
      b.add(centre - e); b.add(centre + e);
      break;
    }
    case ShapeKind::Box:
      for (int i = 0; i < 8; ++i)
        b.add(from_box_local(*this, Vec3(i & 1 ? half_extents.x() : -half_extents.x(),
                                         i & 2 ? half_extents.y() : -half_extents.y(),
                                         i & 4 ? half_extents.z() : -half_extents.z())));
      break;
  }
  return b;
}

void check_shape(const Shape& s) {
  if (!geometry::finite(s.centre))
    fail(Status::InvalidArgument, "obstacle centre is not finite (", s.centre.x(), ", ", s.centre.y(), ", ", s.centre.z(), ")");
  if (!std::isfinite(s.yaw)) fail(Status::InvalidArgument, "obstacle yaw is not finite: ", s.yaw);
  if (!geometry::finite(s.velocity))
    fail(Status::InvalidArgument, "obstacle velocity is not finite (", s.velocity.x(), ", ", s.velocity.y(), ", ", s.velocity.z(), ")");
  switch (s.kind) {
    case ShapeKind::Sphere:
      if (!(s.radius > 0 && std::isfinite(s.radius))) fail(Status::InvalidArgument, "sphere radius must be > 0, got ", s.radius);
      break;
    case ShapeKind::Capsule:
      if (!(s.radius > 0 && std::isfinite(s.radius))) fail(Status::InvalidArgument, "capsule radius must be > 0, got ", s.radius);
      if (!(s.half_height >= 0 && std::isfinite(s.half_height)))
        fail(Status::InvalidArgument, "capsule half_height must be >= 0, got ", s.half_height);
      break;
    case ShapeKind::Box:
      for (int i = 0; i < 3; ++i)
        if (!(s.half_extents[i] > 0 && std::isfinite(s.half_extents[i])))
          fail(Status::InvalidArgument, "box half_extents.", "xyz"[i], " must be > 0, got ", s.half_extents[i]);
      break;
    default: fail(Status::InvalidArgument, "obstacle kind must be 0 (sphere), 1 (box) or 2 (capsule), got ", static_cast<int>(s.kind));
  }
}

ObstacleId ObstacleSet::add(const Shape& shape) {
  check_shape(shape);
  ++version_;
  return slots_.add(shape);
}

void ObstacleSet::set_pose(ObstacleId id, const Vec3& centre, double yaw, const Vec3& velocity) {
  Shape moved = slots_.get(id);
  moved.centre = centre;
  moved.yaw = yaw;
  moved.velocity = velocity;
  check_shape(moved);
  slots_.get(id) = moved;
  ++version_;
}

void ObstacleSet::remove(ObstacleId id) {
  slots_.remove(id);
  ++version_;
}

double ObstacleSet::signed_distance(const Vec3& p, int32_t* nearest_index, Vec3* closest) const {
  double best = INFINITY;
  for_each([&](int32_t i, const Shape& s) {
    const double d = s.signed_distance(p);
    if (d < best) {
      best = d;
      if (nearest_index) *nearest_index = i;
      if (closest) *closest = s.closest_point(p);
    }
  });
  return best;
}

std::optional<std::pair<double, int32_t>> ObstacleSet::ray_entry(const Vec3& o, const Vec3& d, double max_t) const {
  std::optional<std::pair<double, int32_t>> best;
  for_each([&](int32_t i, const Shape& s) {
    auto t = s.ray_entry(o, d);
    if (t && *t <= max_t && (!best || *t < best->first)) best = std::make_pair(*t, i);
  });
  return best;
}

}  // namespace dronecine::scene
