#include "scene/scene.hpp"

#include <cmath>
#include <random>

#include "common/error.hpp"
#include "common/hash.hpp"

namespace dronecine::scene {

Scene::Scene(TriangleMesh mesh, const SceneSettings& settings)
    : mesh_(std::make_shared<const TriangleMesh>(std::move(mesh))) {
  if (!(std::isfinite(settings.bounds_margin) && settings.bounds_margin >= 0))
    fail(Status::InvalidArgument, "bounds_margin must be >= 0, got ", settings.bounds_margin);
  bounds_ = mesh_->bounds();
  bounds_.min.x() -= settings.bounds_margin;
  bounds_.min.y() -= settings.bounds_margin;
  bounds_.max.x() += settings.bounds_margin;
  bounds_.max.y() += settings.bounds_margin;
  if (settings.floor_z) {
    if (!std::isfinite(*settings.floor_z)) fail(Status::InvalidArgument, "floor_z is not finite");
    bounds_.min.z() = *settings.floor_z;
  }
  if (settings.ceiling_z) {
    if (!std::isfinite(*settings.ceiling_z)) fail(Status::InvalidArgument, "ceiling_z is not finite");
    bounds_.max.z() = *settings.ceiling_z;
  }
  if (!(bounds_.max.z() > bounds_.min.z()))
    fail(Status::BadScene, "ceiling_z (", bounds_.max.z(), ") must be above floor_z (", bounds_.min.z(), ")");
  if (!(bounds_.max.x() > bounds_.min.x()) || !(bounds_.max.y() > bounds_.min.y()))
    fail(Status::BadScene, "the scene is flat in x or y (bounds ", bounds_.min.transpose(), " .. ",
         bounds_.max.transpose(), "); give bounds_margin > 0");
  common::Fnv1a h;
  h.add(mesh_->hash());
  h.add_span(bounds_.min.data(), 3);
  h.add_span(bounds_.max.data(), 3);
  hash_ = h.value();
  rays_ = std::make_shared<const RayScene>(*mesh_);
  collision_ = std::make_shared<const CollisionScene>(*mesh_);
}

std::optional<Hit> Scene::raycast(const Vec3& o, const Vec3& d_in, double max_t, bool with_obstacles) const {
  const double len = d_in.norm();
  if (!(len > 0)) return std::nullopt;
  const Vec3 d = d_in / len;
  std::optional<Hit> best;
  if (auto h = rays_->intersect(o, d, 0.0, max_t)) {
    const Vec3 n = h->normal.dot(d) > 0 ? Vec3(-h->normal) : h->normal;
    best = Hit{HitKind::Static, h->t, o + h->t * d, n, h->triangle};
  }
  if (with_obstacles) {
    if (auto e = obstacles_.ray_entry(o, d, best ? best->t : max_t)) {
      const Shape& s = obstacles_.at_index(e->second);
      const Vec3 p = o + e->first * d;
      // Normal from a finite difference of the signed distance: works for all three shapes.
      const double h = 1e-6;
      Vec3 n(s.signed_distance(p + Vec3(h, 0, 0)) - s.signed_distance(p - Vec3(h, 0, 0)),
               s.signed_distance(p + Vec3(0, h, 0)) - s.signed_distance(p - Vec3(0, h, 0)),
               s.signed_distance(p + Vec3(0, 0, h)) - s.signed_distance(p - Vec3(0, 0, h)));
      n = n.norm() > 0 ? n.normalized() : Vec3(-d);
      if (n.dot(d) > 0) n = -n;
      best = Hit{HitKind::Obstacle, e->first, p, n, e->second};
    }
  }
  return best;
}

std::optional<Hit> Scene::raycast_bounded(const Vec3& o, const Vec3& d_in, double max_t) const {
  auto hit = raycast(o, d_in, max_t);
  const double len = d_in.norm();
  if (!(len > 0)) return hit;
  const Vec3 d = d_in / len;
  const auto iv = geometry::ray_box_interval(bounds_, o, d);
  if (iv[0] <= iv[1] && iv[1] >= 0) {
    const double t_exit = iv[0] > 0 ? iv[0] : iv[1];  // outside: entry face, inside: exit face
    if (t_exit <= max_t && (!hit || t_exit < hit->t)) {
      const Vec3 p = o + t_exit * d;
      Vec3 n = Vec3::Zero();
      int axis = 0;
      double best = INFINITY;
      for (int i = 0; i < 3; ++i) {
        const double e = std::min(std::abs(p[i] - bounds_.min[i]), std::abs(p[i] - bounds_.max[i]));
        if (e < best) { best = e; axis = i; }
      }
      n[axis] = d[axis] > 0 ? -1 : 1;
      hit = Hit{HitKind::Bounds, t_exit, p, n, -1};
    }
  }
  return hit;
}

bool Scene::segment_visible(const Vec3& a, const Vec3& b, bool with_obstacles) const {
  if (rays_->occluded(a, b)) return false;
  if (!with_obstacles || obstacles_.count() == 0) return true;
  const Vec3 d = b - a;
  const double len = d.norm();
  if (!(len > 0)) return true;
  return !obstacles_.ray_entry(a, d / len, len).has_value();
}

bool Scene::inside_static(const Vec3& p) const {
  // Irrational-ish directions avoid grazing the axis-aligned edges of generated boxes.
  static const Vec3 dirs[3] = {Vec3(0.5773, 0.6172, 0.5345).normalized(), Vec3(-0.7071, 0.1234, -0.6963).normalized(),
                               Vec3(0.2673, -0.8018, 0.5345).normalized()};
  int odd = 0;
  for (const auto& d : dirs) odd += rays_->crossings(p, d) % 2;
  return odd >= 2;
}

double Scene::static_clearance(const Vec3& p, Vec3* closest) const {
  const double d = collision_->distance(p, closest);
  return inside_static(p) ? 0.0 : d;
}

double Scene::static_clearance_within(const Vec3& p, double cap) const {
  const double d = collision_->distance_within(p, cap);
  return inside_static(p) ? 0.0 : d;
}

double Scene::clearance(const Vec3& p, Vec3* closest) const {
  Vec3 cs;
  double d = static_clearance(p, closest ? &cs : nullptr);
  if (closest) *closest = cs;
  if (obstacles_.count() > 0) {
    Vec3 co;
    const double od = std::max(0.0, obstacles_.signed_distance(p, nullptr, closest ? &co : nullptr));
    if (od < d) {
      d = od;
      if (closest) *closest = co;
    }
  }
  return d;
}

bool Scene::sphere_collides(const Vec3& c, double radius, bool with_obstacles) const {
  if (!bounds_.contains(c, radius)) return true;
  if (collision_->sphere_collides(c, radius) || inside_static(c)) return true;
  return with_obstacles && obstacles_.count() > 0 && obstacles_.signed_distance(c) < radius;
}

double Scene::free_volume_estimate(int samples) const {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int free = 0;
  for (int i = 0; i < samples; ++i) {
    const Vec3 p = bounds_.min + bounds_.size().cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
    if (!inside_static(p) && !(obstacles_.count() > 0 && obstacles_.signed_distance(p) < 0)) ++free;
  }
  return bounds_.size().prod() * free / std::max(1, samples);
}

}  // namespace dronecine::scene
