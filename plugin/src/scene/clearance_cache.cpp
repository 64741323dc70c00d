#include "scene/clearance_cache.hpp"

#include <algorithm>

#include "scene/scene.hpp"

namespace dronecine::scene {

StaticClearanceCache::Centre& StaticClearanceCache::centre_for(const Scene& scene, const Vec3& p) {
  const auto model = scene.collision();
  const auto same = [&model](const std::weak_ptr<const CollisionScene>& w) {
    return !w.owner_before(model) && !model.owner_before(w) && !w.expired();
  };
  for (Centre& c : centres_)
    if (same(c.collision) && (p - c.at).norm() <= kRadius) return c;
  // The least recently used centre moves to p (the first of equals).
  Centre& c = *std::min_element(centres_.begin(), centres_.end(), [](const Centre& a, const Centre& b) { return a.used < b.used; });
  ++stats_.refreshes;
  c.at = p;
  c.collision = model;
  const double d = model->distance(p);
  c.full = !model->triangles_within(p, d + 2 * kRadius, kMaxTriangles, c.triangles);
  return c;
}

double StaticClearanceCache::static_clearance(const Scene& scene, const Vec3& p, Vec3* closest) {
  ++stats_.queries;
  if (!p.allFinite()) return scene.static_clearance(p, closest);
  Centre& c = centre_for(scene, p);
  c.used = ++clock_;
  if (c.full) {
    ++stats_.fallbacks;
    return scene.static_clearance(p, closest);
  }
  const double d = scene.collision()->distance_among(p, c.triangles, closest);
  return scene.inside_static(p) ? 0.0 : d;
}

}  // namespace dronecine::scene
