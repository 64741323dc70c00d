#pragma once
// A memo of static-clearance queries made again and again near the same points (the safety
// layer asks for every drone in every dc_step, docs/safety.md). The scene is static between
// scene changes, so the answer near a point is decided by the few triangles that can be
// nearest there: for |p - c| <= R, the nearest triangle of p lies within d(c) + 2R of c
// (d is 1-Lipschitz: d(p) <= d(c) + R, and that triangle is at most R further from c).
// Those triangles are gathered once per centre c and the query runs FCL's own
// sphere-triangle routine on them: the same distance and nearest point as
// Scene::static_clearance, exactly, at a fraction of a BVH query's cost. Not thread-safe:
// one per drone, used on the engine thread.
#include <cstdint>
#include <memory>
#include <vector>

#include "geometry/types.hpp"

namespace dronecine::scene {

class Scene;
class CollisionScene;

struct ClearanceCacheStats {
  uint64_t queries = 0;
  uint64_t refreshes = 0;  // a centre (re)gathered: one FCL sphere query
  uint64_t fallbacks = 0;  // answered by the full FCL query (too many triangles nearby)
};

class StaticClearanceCache {
 public:
  // Metres a query may lie from a centre and still use its triangles. The safety layer's
  // points move 2-5 cm a frame, so a centre serves 6-15 frames; a larger radius gathers
  // more triangles per centre.
  static constexpr double kRadius = 0.3;
  // More triangles than this near a centre: the full FCL query is as cheap.
  static constexpr size_t kMaxTriangles = 48;

  // centres: how many points far apart are asked in turn and each keep their triangles (the
  // safety layer's two; a trace along a segment a few times kRadius long needs more).
  StaticClearanceCache() : StaticClearanceCache(2) {}
  explicit StaticClearanceCache(size_t centres) : centres_(centres < 1 ? 1 : centres) {}

  // The same as scene.static_clearance(p, closest).
  double static_clearance(const Scene& scene, const geometry::Vec3& p, geometry::Vec3* closest = nullptr);
  const ClearanceCacheStats& stats() const { return stats_; }

 private:
  struct Centre {
    geometry::Vec3 at = geometry::Vec3::Zero();
    // The scene's FCL model the triangles index: weak, so a scene replaced by another (even at
    // the same address) is told apart and not kept alive.
    std::weak_ptr<const CollisionScene> collision;
    bool full = false;                // too many triangles: use the full query near here
    std::vector<int32_t> triangles;
    uint64_t used = 0;
  };
  Centre& centre_for(const Scene& scene, const geometry::Vec3& p);

  std::vector<Centre> centres_;
  uint64_t clock_ = 0;
  ClearanceCacheStats stats_;
};

}  // namespace dronecine::scene
