#pragma once
// Uniform grid over the flight volume listing the spheres overlapping each cell, for
// coverage tests during sampling and for obstacle and point queries afterwards.
#include <cstdint>
#include <vector>

#include "geometry/types.hpp"

namespace dronecine::roadmap {

using geometry::Vec3;

struct Sphere {
  Vec3 centre;
  double radius;
};

class SphereGrid {
 public:
  SphereGrid() = default;
  SphereGrid(const geometry::Aabb& bounds, double cell);

  void insert(int32_t id, const Sphere& s);
  // Calls f(id) once for each sphere whose cell range overlaps the box [lo, hi]; f returns
  // false to stop early. Ids may repeat across cells, so callers dedupe when it matters.
  template <typename F>
  void for_each_in_box(const Vec3& lo, const Vec3& hi, F&& f) const {
    if (cells_.empty()) return;
    int a[3], b[3];
    cell_range(lo, hi, a, b);
    for (int z = a[2]; z <= b[2]; ++z)
      for (int y = a[1]; y <= b[1]; ++y)
        for (int x = a[0]; x <= b[0]; ++x)
          for (int32_t id : cells_[index(x, y, z)])
            if (!f(id)) return;
  }
  // Calls f(id) for spheres listed in the cell holding p (a superset of those containing p).
  template <typename F>
  void for_each_at(const Vec3& p, F&& f) const {
    for_each_in_box(p, p, f);
  }

 private:
  void cell_range(const Vec3& lo, const Vec3& hi, int* a, int* b) const;
  size_t index(int x, int y, int z) const { return (static_cast<size_t>(z) * dims_[1] + y) * dims_[0] + x; }

  Vec3 origin_ = Vec3::Zero();
  double cell_ = 1.0;
  int dims_[3] = {0, 0, 0};
  std::vector<std::vector<int32_t>> cells_;
};

}  // namespace dronecine::roadmap
