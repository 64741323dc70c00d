#pragma once
// One triangle soup in the plugin's frame (metres, Z up), validated on construction.
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/types.hpp"

namespace dronecine::scene {

using geometry::Vec3;

// Y: right-handed Y up (glTF, Godot); YLeft: left-handed Y up (Unity), a mirror.
enum class UpAxis : int { Z = 0, Y = 1, YLeft = 2 };

struct MeshImport {
  UpAxis up = UpAxis::Z;
  double scale = 1.0;  // asset units to metres
};

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int32_t, 3>> triangles;
  int32_t dropped_degenerate = 0;

  geometry::Aabb bounds() const;
  uint64_t hash() const;
};

// Triangles with an area below this are dropped: they have no normal and Embree/FCL
// treat them inconsistently. 1e-12 m^2 is a 1 micrometre sliver.
constexpr double kDegenerateArea = 1e-12;

// Throws dronecine::Error naming the problem (missing file, unreadable, empty, NaN ...).
TriangleMesh load_mesh_file(const std::string& path, const MeshImport& import);
TriangleMesh mesh_from_arrays(const double* xyz, int32_t vertex_count, const int32_t* indices,
                              int32_t triangle_count, const MeshImport& import);

// Applies the up-axis and scale conversion to one asset-space point.
// True if the conversion mirrors (det -1): triangles must then be wound the other way.
bool import_mirrors(const MeshImport& import);
Vec3 import_point(const Vec3& p, const MeshImport& import);

}  // namespace dronecine::scene
