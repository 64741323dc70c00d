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
  // Calls f(id) for the spheres of every cell whose box may_touch(lo, hi) accepts, testing
  // blocks of cells first (halving the longest side) so that a region touching a few cells
  // costs a few box tests, not one per cell. The border cells' boxes reach to infinity
  // outwards, as cell_range clamps outside points to them. f returns false to stop early.
  template <typename BoxTest, typename F>
  void for_each_in_cells_where(BoxTest&& may_touch, F&& f) const {
    if (cells_.empty()) return;
    const int a[3] = {0, 0, 0}, b[3] = {dims_[0] - 1, dims_[1] - 1, dims_[2] - 1};
    visit_block(a, b, may_touch, f);
  }
  // Calls f(id) for spheres listed in the cell holding p (a superset of those containing p).
  template <typename F>
  void for_each_at(const Vec3& p, F&& f) const {
    for_each_in_box(p, p, f);
  }

 private:
  void cell_range(const Vec3& lo, const Vec3& hi, int* a, int* b) const;
  void block_box(const int* a, const int* b, Vec3& lo, Vec3& hi) const;
  template <typename BoxTest, typename F>
  bool visit_block(const int* a, const int* b, BoxTest& may_touch, F& f) const {
    Vec3 lo, hi;
    block_box(a, b, lo, hi);
    if (!may_touch(lo, hi)) return true;
    int axis = 0;
    for (int i = 1; i < 3; ++i)
      if (b[i] - a[i] > b[axis] - a[axis]) axis = i;
    if (b[axis] == a[axis]) {  // a single cell
      for (int32_t id : cells_[index(a[0], a[1], a[2])])
        if (!f(id)) return false;
      return true;
    }
    const int mid = (a[axis] + b[axis]) / 2;
    int b1[3] = {b[0], b[1], b[2]}, a2[3] = {a[0], a[1], a[2]};
    b1[axis] = mid;
    a2[axis] = mid + 1;
    return visit_block(a, b1, may_touch, f) && visit_block(a2, b, may_touch, f);
  }
  size_t index(int x, int y, int z) const { return (static_cast<size_t>(z) * dims_[1] + y) * dims_[0] + x; }

  Vec3 origin_ = Vec3::Zero();
  double cell_ = 1.0;
  int dims_[3] = {0, 0, 0};
  std::vector<std::vector<int32_t>> cells_;
};

}  // namespace dronecine::roadmap
