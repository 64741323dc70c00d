#pragma once
// Oskam-style visibility-aware sphere roadmap (Oskam et al. 2009; paper section 6.1).
// The static free space is covered by overlapping spheres whose radius is the clearance
// minus the drone radius, so every point inside a sphere is a safe drone centre. A node is
// a portal, the disk where two spheres intersect; edges join portals that share a sphere,
// and the straight segment of an edge lies inside that (convex) sphere.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "geometry/types.hpp"
#include "roadmap/sphere_grid.hpp"
#include "roadmap/visibility.hpp"

namespace dronecine::scene {
class Scene;
}

namespace dronecine::roadmap {

using geometry::Vec3;

struct Portal {
  Vec3 centre;
  Vec3 normal;  // unit, from sphere_a towards sphere_b
  double radius;
  int32_t sphere_a, sphere_b;  // sphere_a < sphere_b
};

struct Edge {
  int32_t to;      // portal index
  int32_t sphere;  // the sphere both portals lie on; the segment lies inside it
  double length;   // metres between portal centres
};

struct BuildParams {
  uint64_t seed = 1;
  // AR.Drone 2.0 with hull is 0.52 m across; 0.35 m adds tracking error (paper: < 0.4 m).
  double drone_radius = 0.35;
  // Spheres smaller than this add nodes without adding useful free volume.
  double min_sphere_radius = 0.25;
  // Caps big halls so they are split into several spheres: more portals, better paths.
  double max_sphere_radius = 2.0;
  // Oskam's coverage criterion: stop after this many consecutive random samples fell inside
  // existing spheres (estimated uncovered fraction ~ 1 / coverage_samples).
  int32_t coverage_samples = 300;
  int32_t max_spheres = 8000;
  // Points sampled just outside each new sphere to grow the cover along its boundary.
  int32_t frontier_samples = 20;
  // Portals thinner than this are useless for a drone of the given radius to aim through.
  double min_portal_radius = 0.1;
  // Rays per sphere pair; the stored visibility fraction has visibility_rays + 1 levels.
  int32_t visibility_rays = 8;
  // Sphere pairs whose surfaces are farther apart are stored as occluded; 0 = all pairs.
  double visibility_range = 0.0;
  int32_t threads = 2;
};

// Checks every field; throws Error(InvalidArgument) naming the bad one.
void check_params(const BuildParams& p);
uint64_t params_hash(const BuildParams& p);

// Progress during a build: fraction in [0,1] and a phase name. Return true to cancel. Always
// called on the thread that called build_roadmap.
using ProgressFn = std::function<bool(double fraction, const char* phase)>;

class Roadmap {
 public:
  Roadmap() = default;
  // Takes sampled spheres and derives portals, edges and the grid; visibility rows are traced
  // against rays when first asked for.
  Roadmap(const BuildParams& params, uint64_t scene_hash, const geometry::Aabb& bounds, std::vector<Sphere> spheres,
          std::shared_ptr<const scene::RayScene> rays);
  // Same, with every visibility row given (n x n, symmetric): the full-matrix reference.
  Roadmap(const BuildParams& params, uint64_t scene_hash, const geometry::Aabb& bounds, std::vector<Sphere> spheres,
          std::vector<uint8_t> visibility);

  const BuildParams& params() const { return params_; }
  // Distinct for every constructed roadmap (copies share it: same content), so a planner can
  // tell when its per-node caches belong to another graph. 0 for an empty roadmap.
  uint64_t instance() const { return instance_; }
  uint64_t scene_hash() const { return scene_hash_; }
  const geometry::Aabb& bounds() const { return bounds_; }
  const std::vector<Sphere>& spheres() const { return spheres_; }
  const std::vector<Portal>& portals() const { return portals_; }
  int32_t node_count() const { return static_cast<int32_t>(portals_.size()); }
  int64_t edge_count() const { return static_cast<int64_t>(edges_.size()) / 2; }
  // Every row, traced now where missing: O(n^2) rays, for tests and tools, never planning.
  std::vector<uint8_t> visibility_matrix() const;
  // Rows traced (or given) so far; shared by every copy of this roadmap.
  int32_t visibility_rows_ready() const { return visibility_ ? visibility_->rows_ready() : 0; }
  const SphereGrid& grid() const { return grid_; }

  // Edges out of a portal.
  const Edge* edges_begin(int32_t node) const { return edges_.data() + edge_offset_[node]; }
  const Edge* edges_end(int32_t node) const { return edges_.data() + edge_offset_[node + 1]; }
  // The two spheres of a portal (sphere_a, sphere_b), 8 bytes a node: a search reads them per
  // expansion, and the 64-byte Portal records would cost a cache miss each.
  const std::array<int32_t, 2>& node_spheres(int32_t node) const { return node_spheres_[node]; }
  // A portal's centre, 24 bytes a node (the same value as portals()[node].centre): searches
  // read it for every node they first see, and the 64-byte records are a cache miss each.
  const Vec3& node_centre(int32_t node) const { return node_centres_[node]; }
  // Portals lying on a sphere. A portal's edges are the other portals of its sphere_a, then of
  // its sphere_b, in these lists' order.
  const int32_t* portals_begin(int32_t sphere) const { return sphere_portals_.data() + sphere_offset_[sphere]; }
  const int32_t* portals_end(int32_t sphere) const { return sphere_portals_.data() + sphere_offset_[sphere + 1]; }

  // Fraction in [0,1] of rays between the two spheres that were unobstructed.
  double visibility(int32_t a, int32_t b) const { return visibility_->pair(a, b) / 255.0; }
  // Row a (255 = fully visible): one sphere against all, contiguous, valid while any copy of
  // this roadmap lives. Visibility is symmetric, so a planner looking up "sphere s sees target
  // sphere t" reads row t. Traced on first use (~n * visibility_rays rays, a few ms for 5k
  // spheres), then cached for every plan and drone; safe to call from several threads.
  const uint8_t* visibility_row(int32_t a) const { return visibility_->row(a); }
  // Spheres whose interior contains p.
  std::vector<int32_t> spheres_containing(const Vec3& p) const;
  // The sphere whose surface is nearest p (inside counts as negative distance); -1 if none.
  int32_t nearest_sphere(const Vec3& p) const;

 private:
  void derive_graph();
  void derive_portals();
  void derive_edges();

  BuildParams params_;
  uint64_t instance_ = 0;
  uint64_t scene_hash_ = 0;
  geometry::Aabb bounds_;
  std::vector<Sphere> spheres_;
  std::shared_ptr<const VisibilityRows> visibility_;
  std::vector<Portal> portals_;
  std::vector<std::array<int32_t, 2>> node_spheres_;
  std::vector<Vec3> node_centres_;
  std::vector<int32_t> edge_offset_;
  std::vector<Edge> edges_;
  std::vector<int32_t> sphere_offset_;
  std::vector<int32_t> sphere_portals_;
  SphereGrid grid_;
};

// Samples the static free space and derives the graph; visibility is traced later, by row, as
// plans ask for it. Deterministic for a given seed whatever params.threads is. Throws
// Error(Cancelled) when progress asks to stop.
Roadmap build_roadmap(const scene::Scene& scene, const BuildParams& params, const ProgressFn& progress = {});

// The sampling stage on its own.
std::vector<Sphere> sample_spheres(const scene::Scene& scene, const BuildParams& params, const ProgressFn& progress);

}  // namespace dronecine::roadmap
