#pragma once
// Sphere-to-sphere visibility (Oskam et al. 2009, section 4.2), one row at a time and only
// for the spheres asked about. The framing planner reads the rows of its targets' spheres
// only, so the full n x n matrix (O(n^2) rays, 92% of a 5k-sphere build) is never traced.
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "roadmap/sphere_grid.hpp"

namespace dronecine::scene {
class RayScene;
}

namespace dronecine::roadmap {

struct BuildParams;

class VisibilityRows {
 public:
  // Traces rows on demand against rays (kept alive by this object).
  VisibilityRows(std::shared_ptr<const scene::RayScene> rays, const std::vector<Sphere>& spheres,
                 const BuildParams& params);
  // Every row given up front (n x n, symmetric); nothing is traced.
  VisibilityRows(const std::vector<Sphere>& spheres, std::vector<uint8_t> matrix);
  ~VisibilityRows();
  VisibilityRows(const VisibilityRows&) = delete;
  VisibilityRows& operator=(const VisibilityRows&) = delete;

  int32_t size() const { return n_; }
  // Row a (255 = fully visible), n bytes, valid as long as this object. Traced on first use.
  // Thread-safe: concurrent callers may trace the same row twice (identical bytes), and
  // exactly one copy is published; readers of a published row never lock.
  const uint8_t* row(int32_t a) const;
  // One entry: from a traced row when there is one, else the 8-odd rays of this pair alone.
  uint8_t pair(int32_t a, int32_t b) const;
  // Rows traced or given so far.
  int32_t rows_ready() const { return ready_.load(std::memory_order_relaxed); }

 private:
  std::vector<uint8_t> trace_row(int32_t a) const;
  uint8_t trace_pair(int32_t a, int32_t b) const;

  int32_t n_ = 0;
  int rays_per_pair_ = 0;
  double range_ = 0;
  std::shared_ptr<const scene::RayScene> rays_;
  std::vector<Sphere> spheres_;
  std::vector<Vec3> points_;  // rays_per_pair_ points in each ball, sphere-major
  std::unique_ptr<std::atomic<uint8_t*>[]> rows_;
  mutable std::atomic<int32_t> ready_{0};
};

// The whole matrix by the original method (one Embree ray at a time, every pair): the
// reference the on-demand rows are tested against, and a tool for small scenes.
std::vector<uint8_t> sphere_visibility_matrix(const scene::RayScene& rays, const std::vector<Sphere>& spheres,
                                              const BuildParams& params);

}  // namespace dronecine::roadmap
