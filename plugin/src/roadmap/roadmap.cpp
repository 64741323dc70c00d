// Portals and edges derived from the sampled spheres, and the build pipeline.
#include "roadmap/roadmap.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "common/error.hpp"
#include "scene/scene.hpp"

namespace dronecine::roadmap {
namespace {

double grid_cell(const BuildParams& p) { return std::max(0.5, p.max_sphere_radius); }

uint64_t next_instance() {
  static std::atomic<uint64_t> counter{0};
  return ++counter;
}

}  // namespace

Roadmap::Roadmap(const BuildParams& params, uint64_t scene_hash, const geometry::Aabb& bounds,
                 std::vector<Sphere> spheres, std::shared_ptr<const scene::RayScene> rays)
    : params_(params), instance_(next_instance()), scene_hash_(scene_hash), bounds_(bounds), spheres_(std::move(spheres)),
      grid_(bounds, grid_cell(params)) {
  visibility_ = std::make_shared<const VisibilityRows>(std::move(rays), spheres_, params_);
  derive_graph();
}

Roadmap::Roadmap(const BuildParams& params, uint64_t scene_hash, const geometry::Aabb& bounds,
                 std::vector<Sphere> spheres, std::vector<uint8_t> visibility)
    : params_(params), instance_(next_instance()), scene_hash_(scene_hash), bounds_(bounds), spheres_(std::move(spheres)),
      grid_(bounds, grid_cell(params)) {
  visibility_ = std::make_shared<const VisibilityRows>(spheres_, std::move(visibility));
  derive_graph();
}

void Roadmap::derive_graph() {
  for (size_t i = 0; i < spheres_.size(); ++i) grid_.insert(static_cast<int32_t>(i), spheres_[i]);
  derive_portals();
  derive_edges();
}

std::vector<uint8_t> Roadmap::visibility_matrix() const {
  const size_t n = spheres_.size();
  std::vector<uint8_t> out(n * n);
  for (size_t a = 0; a < n; ++a) std::copy_n(visibility_row(static_cast<int32_t>(a)), n, out.data() + a * n);
  return out;
}

void Roadmap::derive_portals() {
  const auto n = static_cast<int32_t>(spheres_.size());
  std::vector<int32_t> seen(n, -1), near;
  for (int32_t i = 0; i < n; ++i) {
    const Sphere& a = spheres_[i];
    near.clear();
    const Vec3 r = Vec3::Constant(a.radius);
    grid_.for_each_in_box(a.centre - r, a.centre + r, [&](int32_t j) {
      if (j > i && seen[j] != i) {
        seen[j] = i;
        near.push_back(j);
      }
      return true;
    });
    std::sort(near.begin(), near.end());
    for (int32_t j : near) {
      const Sphere& b = spheres_[j];
      const Vec3 ab = b.centre - a.centre;
      const double d = ab.norm();
      if (!(d < a.radius + b.radius) || d <= std::abs(a.radius - b.radius)) continue;
      const double x = (d * d + a.radius * a.radius - b.radius * b.radius) / (2 * d);
      const double rad = std::sqrt(std::max(0.0, a.radius * a.radius - x * x));
      if (rad < params_.min_portal_radius) continue;
      const Vec3 nrm = ab / d;
      portals_.push_back({a.centre + x * nrm, nrm, rad, i, j});
    }
  }
}

void Roadmap::derive_edges() {
  const auto ns = static_cast<int32_t>(spheres_.size());
  sphere_offset_.assign(ns + 1, 0);
  for (const Portal& p : portals_) {
    ++sphere_offset_[p.sphere_a + 1];
    ++sphere_offset_[p.sphere_b + 1];
  }
  for (int32_t s = 0; s < ns; ++s) sphere_offset_[s + 1] += sphere_offset_[s];
  sphere_portals_.assign(sphere_offset_[ns], 0);
  std::vector<int32_t> fill(sphere_offset_.begin(), sphere_offset_.end() - 1);
  for (int32_t k = 0; k < node_count(); ++k) {
    sphere_portals_[fill[portals_[k].sphere_a]++] = k;
    sphere_portals_[fill[portals_[k].sphere_b]++] = k;
  }
  node_spheres_.resize(portals_.size());
  for (int32_t k = 0; k < node_count(); ++k) node_spheres_[k] = {portals_[k].sphere_a, portals_[k].sphere_b};
  node_centres_.resize(portals_.size());
  for (int32_t k = 0; k < node_count(); ++k) node_centres_[k] = portals_[k].centre;
  edge_offset_.assign(node_count() + 1, 0);
  for (int32_t k = 0; k < node_count(); ++k) {
    const Portal& p = portals_[k];
    edge_offset_[k + 1] = edge_offset_[k] + (sphere_offset_[p.sphere_a + 1] - sphere_offset_[p.sphere_a] - 1) +
                          (sphere_offset_[p.sphere_b + 1] - sphere_offset_[p.sphere_b] - 1);
  }
  edges_.resize(edge_offset_.back());
  for (int32_t k = 0; k < node_count(); ++k) {
    Edge* out = edges_.data() + edge_offset_[k];
    for (int32_t s : {portals_[k].sphere_a, portals_[k].sphere_b})
      for (const int32_t* q = portals_begin(s); q != portals_end(s); ++q)
        if (*q != k) *out++ = {*q, s, (portals_[*q].centre - portals_[k].centre).norm()};
  }
}

std::vector<int32_t> Roadmap::spheres_containing(const Vec3& p) const {
  std::vector<int32_t> out;
  grid_.for_each_at(p, [&](int32_t id) {
    if ((p - spheres_[id].centre).squaredNorm() < spheres_[id].radius * spheres_[id].radius) out.push_back(id);
    return true;
  });
  std::sort(out.begin(), out.end());
  return out;
}

int32_t Roadmap::nearest_sphere(const Vec3& p) const {
  int32_t best = -1;
  double best_d = INFINITY;
  for (size_t i = 0; i < spheres_.size(); ++i) {
    const double d = (p - spheres_[i].centre).norm() - spheres_[i].radius;
    if (d < best_d) {
      best_d = d;
      best = static_cast<int32_t>(i);
    }
  }
  return best;
}

Roadmap build_roadmap(const scene::Scene& scene, const BuildParams& params, const ProgressFn& progress) {
  check_params(params);
  auto spheres = sample_spheres(scene, params, progress);
  if (spheres.empty())
    fail(Status::BadScene, "roadmap: no free space for a drone of radius ", params.drone_radius,
         " m was found (every sample had clearance below drone_radius + min_sphere_radius = ",
         params.drone_radius + params.min_sphere_radius, " m)");
  Roadmap map(params, scene.content_hash(), scene.bounds(), std::move(spheres), scene.static_rays());
  if (progress && progress(1.0, "graph"))
    fail(Status::Cancelled, "roadmap build cancelled by the progress callback after deriving the graph");
  return map;
}

}  // namespace dronecine::roadmap
