#include "scene/triangle_mesh.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <utility>

#include "common/error.hpp"
#include "scene/reach.hpp"
#include "common/hash.hpp"

namespace dronecine::scene {

Vec3 import_point(const Vec3& p, const MeshImport& import) {
  Vec3 q = p;
  if (import.up == UpAxis::Y) q = Vec3(p.x(), -p.z(), p.y());
  if (import.up == UpAxis::YLeft) q = Vec3(p.x(), p.z(), p.y());
  return q * import.scale;
}

namespace {

Vec3 within_reach(const Vec3& q, const char* where, size_t index) {
  if (!(q.cwiseAbs().maxCoeff() <= kMaxCoordinate))
    fail(Status::BadScene, where, " vertex ", index, " at (", q.x(), ", ", q.y(), ", ", q.z(),
         ") is farther than ", kMaxCoordinate, " m from the origin (after scale)");
  return q;
}

}  // namespace

bool import_mirrors(const MeshImport& import) { return import.up == UpAxis::YLeft; }

geometry::Aabb TriangleMesh::bounds() const {
  geometry::Aabb b;
  for (const auto& v : vertices) b.add(v);
  return b;
}

uint64_t TriangleMesh::hash() const {
  common::Fnv1a h;
  h.add_span(vertices.data(), vertices.size());
  h.add_span(triangles.data(), triangles.size());
  return h.value();
}

namespace {

void check_import(const MeshImport& import) {
  if (!(std::isfinite(import.scale) && import.scale > 0))
    fail(Status::InvalidArgument, "scene scale must be a finite number > 0, got ", import.scale);
  if (import.up != UpAxis::Z && import.up != UpAxis::Y && import.up != UpAxis::YLeft)
    fail(Status::InvalidArgument, "up_axis must be DC_UP_Z (0), DC_UP_Y (1) or DC_UP_Y_LEFT (2), got ",
         static_cast<int>(import.up));
}

// Drops zero-area triangles; rejects a mesh left with none.
void finish(TriangleMesh& mesh, const std::string& what) {
  std::vector<std::array<int32_t, 3>> kept;
  kept.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[t[0]];
    const Vec3& b = mesh.vertices[t[1]];
    const Vec3& c = mesh.vertices[t[2]];
    if (0.5 * (b - a).cross(c - a).norm() < kDegenerateArea) {
      ++mesh.dropped_degenerate;
      continue;
    }
    kept.push_back(t);
  }
  if (mesh.triangles.empty()) fail(Status::BadScene, what, " has no triangles");
  if (kept.empty())
    fail(Status::BadScene, what, " has only degenerate (zero-area) triangles: all ", mesh.triangles.size(),
         " were dropped");
  mesh.triangles = std::move(kept);
}

}  // namespace

TriangleMesh mesh_from_arrays(const double* xyz, int32_t vertex_count, const int32_t* indices,
                              int32_t triangle_count, const MeshImport& import) {
  check_import(import);
  if (vertex_count <= 0) fail(Status::BadScene, "vertex_count must be > 0, got ", vertex_count);
  if (triangle_count <= 0) fail(Status::BadScene, "triangle_count must be > 0, got ", triangle_count);
  if (!xyz) fail(Status::NullArgument, "vertices_xyz is NULL");
  if (!indices) fail(Status::NullArgument, "indices is NULL");
  TriangleMesh mesh;
  mesh.vertices.reserve(vertex_count);
  for (int32_t i = 0; i < vertex_count; ++i) {
    Vec3 p(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    if (!geometry::finite(p)) fail(Status::BadScene, "vertex ", i, " is not finite (NaN or infinity)");
    mesh.vertices.push_back(within_reach(import_point(p, import), "mesh", static_cast<size_t>(i)));
  }
  mesh.triangles.reserve(triangle_count);
  for (int32_t t = 0; t < triangle_count; ++t) {
    std::array<int32_t, 3> tri{indices[3 * t], indices[3 * t + 1], indices[3 * t + 2]};
    for (int32_t k : tri)
      if (k < 0 || k >= vertex_count)
        fail(Status::BadScene, "triangle ", t, " uses vertex index ", k, ", outside [0, ", vertex_count, ")");
    if (import_mirrors(import)) std::swap(tri[1], tri[2]);
    mesh.triangles.push_back(tri);
  }
  finish(mesh, "the mesh given as arrays");
  return mesh;
}

TriangleMesh load_mesh_file(const std::string& path, const MeshImport& import) {
  check_import(import);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail(Status::Io, "scene file '", path, "' does not exist");
  if (std::filesystem::is_directory(path, ec)) fail(Status::Io, "scene path '", path, "' is a directory");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) fail(Status::Io, "scene file '", path, "' cannot be opened for reading");
  }
  Assimp::Importer importer;
  // Keep assimp from inventing geometry: triangulate and join vertices only.
  const aiScene* sc = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                  aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (!sc) fail(Status::Io, "scene file '", path, "' could not be read: ", importer.GetErrorString());
  TriangleMesh mesh;
  for (unsigned m = 0; m < sc->mNumMeshes; ++m) {
    const aiMesh* am = sc->mMeshes[m];
    if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const int32_t base = static_cast<int32_t>(mesh.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      Vec3 p(am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z);
      if (!geometry::finite(p))
        fail(Status::BadScene, "scene file '", path, "': mesh ", m, " vertex ", v, " is not finite");
      mesh.vertices.push_back(within_reach(import_point(p, import), "scene file", v));
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      std::array<int32_t, 3> tri{base + static_cast<int32_t>(face.mIndices[0]),
                                 base + static_cast<int32_t>(face.mIndices[1]),
                                 base + static_cast<int32_t>(face.mIndices[2])};
      if (import_mirrors(import)) std::swap(tri[1], tri[2]);
      mesh.triangles.push_back(tri);
    }
  }
  finish(mesh, "scene file '" + path + "'");
  return mesh;
}

}  // namespace dronecine::scene
