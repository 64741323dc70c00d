#pragma once
// Axis-aligned boxes as triangle soups, for tests and benchmarks that need known geometry.
#include <array>
#include <cstdint>
#include <vector>

namespace dctest {

struct Soup {
  std::vector<double> xyz;       // vertex_count * 3
  std::vector<int32_t> indices;  // triangle_count * 3
  int32_t vertex_count() const { return static_cast<int32_t>(xyz.size() / 3); }
  int32_t triangle_count() const { return static_cast<int32_t>(indices.size() / 3); }

  // Closed box with outward-facing triangles.
  void box(double x0, double y0, double z0, double x1, double y1, double z1) {
    const int32_t base = vertex_count();
    for (int i = 0; i < 8; ++i) {
      xyz.push_back(i & 1 ? x1 : x0);
      xyz.push_back(i & 2 ? y1 : y0);
      xyz.push_back(i & 4 ? z1 : z0);
    }
    const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (auto& k : q) {
      for (int t : {k[0], k[1], k[2], k[0], k[2], k[3]}) indices.push_back(base + t);
    }
  }
};

// A 10 x 10 m floor slab (top at z = 0) and a 1 m cube centred at (5, 5, 0.5).
inline Soup floor_and_cube() {
  Soup s;
  s.box(0, 0, -0.1, 10, 10, 0);
  s.box(4.5, 4.5, 0, 5.5, 5.5, 1);
  return s;
}

}  // namespace dctest
