#include "roadmap/sphere_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dronecine::roadmap {

SphereGrid::SphereGrid(const geometry::Aabb& bounds, double cell) : origin_(bounds.min), cell_(cell) {
  const Vec3 size = bounds.size();
  for (int i = 0; i < 3; ++i) dims_[i] = std::max(1, static_cast<int>(std::ceil(size[i] / cell_)));
  cells_.resize(static_cast<size_t>(dims_[0]) * dims_[1] * dims_[2]);
}

void SphereGrid::cell_range(const Vec3& lo, const Vec3& hi, int* a, int* b) const {
  // Clamping keeps points outside the bounds mapped to border cells instead of failing.
  // The clamp happens in double: a huge or NaN coordinate must not reach the int conversion.
  const auto cell_of = [&](double v, int i) {
    const double c = std::floor((v - origin_[i]) / cell_);
    return c >= 0 ? (c < dims_[i] - 1 ? static_cast<int>(c) : dims_[i] - 1) : 0;
  };
  for (int i = 0; i < 3; ++i) {
    a[i] = cell_of(lo[i], i);
    b[i] = cell_of(hi[i], i);
  }
}

void SphereGrid::block_box(const int* a, const int* b, Vec3& lo, Vec3& hi) const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    lo[i] = a[i] == 0 ? -inf : origin_[i] + a[i] * cell_;
    hi[i] = b[i] == dims_[i] - 1 ? inf : origin_[i] + (b[i] + 1) * cell_;
  }
}

void SphereGrid::insert(int32_t id, const Sphere& s) {
  int a[3], b[3];
  const Vec3 r = Vec3::Constant(s.radius);
  cell_range(s.centre - r, s.centre + r, a, b);
  for (int z = a[2]; z <= b[2]; ++z)
    for (int y = a[1]; y <= b[1]; ++y)
      for (int x = a[0]; x <= b[0]; ++x) cells_[index(x, y, z)].push_back(id);
}

}  // namespace dronecine::roadmap
