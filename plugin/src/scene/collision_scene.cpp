#include "scene/collision_scene.hpp"

#include <fcl/fcl.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/sphere_triangle.h>

#include <algorithm>
#include <limits>

#include "common/error.hpp"

namespace dronecine::scene {

// FCL cannot take a zero-radius sphere; distances from this probe are corrected by its radius.
constexpr double kProbeRadius = 1e-6;

CollisionScene::CollisionScene(const TriangleMesh& mesh) {
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> verts(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  if (model->beginModel() != fcl::BVH_OK || model->addSubModel(verts, tris) != fcl::BVH_OK ||
      model->endModel() != fcl::BVH_OK)
    fail(Status::Internal, "FCL BVH construction failed");
  model->computeLocalAABB();
  model_ = model;
  mesh_ = std::make_unique<fcl::CollisionObjectd>(model);
}

CollisionScene::~CollisionScene() = default;

double CollisionScene::distance(const Vec3& p, Vec3* closest) const {
  auto probe = std::make_shared<fcl::Sphered>(kProbeRadius);
  fcl::CollisionObjectd obj(probe, fcl::Transform3d(Eigen::Translation3d(p)));
  fcl::DistanceRequestd req(closest != nullptr);
  fcl::DistanceResultd res;
  fcl::distance(mesh_.get(), &obj, req, res);
  if (closest) *closest = res.nearest_points[0];
  return std::max(0.0, res.min_distance + kProbeRadius);
}

double CollisionScene::distance_within(const Vec3& p, double cap) const {
  auto probe = std::make_shared<fcl::Sphered>(kProbeRadius);
  fcl::CollisionObjectd obj(probe, fcl::Transform3d(Eigen::Translation3d(p)));
  // The traversal prunes a volume whose bound is not below the best distance so far and keeps
  // a leaf only when it is strictly closer, so the nearest triangle under the cap is still
  // reached and measured by the same routine as in distance().
  fcl::DistanceResultd res(cap - kProbeRadius);
  fcl::distance(mesh_.get(), &obj, fcl::DistanceRequestd(false), res);
  return std::max(0.0, res.min_distance + kProbeRadius);
}

bool CollisionScene::sphere_collides(const Vec3& c, double radius) const {
  auto probe = std::make_shared<fcl::Sphered>(std::max(radius, kProbeRadius));
  fcl::CollisionObjectd obj(probe, fcl::Transform3d(Eigen::Translation3d(c)));
  fcl::CollisionRequestd req;
  fcl::CollisionResultd res;
  fcl::collide(mesh_.get(), &obj, req, res);
  return res.isCollision();
}

bool CollisionScene::triangles_within(const Vec3& c, double radius, size_t cap, std::vector<int32_t>& out) const {
  out.clear();
  // FCL's sphere-triangle overlap test decides membership; the slack keeps a triangle at the
  // radius itself (up to rounding) in the set.
  auto probe = std::make_shared<fcl::Sphered>(radius * (1 + 1e-9) + 1e-9);
  fcl::CollisionObjectd obj(probe, fcl::Transform3d(Eigen::Translation3d(c)));
  fcl::CollisionRequestd req(cap + 1, true);
  fcl::CollisionResultd res;
  fcl::collide(mesh_.get(), &obj, req, res);
  if (res.numContacts() > cap) return false;
  for (size_t i = 0; i < res.numContacts(); ++i) out.push_back(res.getContact(i).b1);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return true;
}

double CollisionScene::distance_among(const Vec3& p, std::span<const int32_t> triangles, Vec3* closest) const {
  const fcl::Sphered probe(kProbeRadius);
  fcl::Transform3d at = fcl::Transform3d::Identity();
  at.translation() = p;
  // What fcl::distance keeps (DistanceResult::update): the first strictly smaller distance.
  double best = std::numeric_limits<double>::max();
  Vec3 best_point = Vec3::Zero();
  for (const int32_t i : triangles) {
    const fcl::Triangle& t = model_->tri_indices[i];
    const fcl::Vector3d &a = model_->vertices[t[0]], &b = model_->vertices[t[1]], &c = model_->vertices[t[2]];
    double d;
    fcl::Vector3d on_probe, on_mesh;
    if (!fcl::detail::sphereTriangleDistance(probe, at, a, b, c, &d, &on_probe, &on_mesh)) {
      // Within the probe's radius of the triangle (FCL leaves the distance unset there):
      // touching, so the clearance is 0 at the projection.
      const auto pr = fcl::detail::Project<double>::projectTriangle(a, b, c, p);
      d = -kProbeRadius;
      on_mesh = a * pr.parameterization[0] + b * pr.parameterization[1] + c * pr.parameterization[2];
    }
    if (best > d) {
      best = d;
      best_point = on_mesh;
    }
  }
  if (closest) *closest = best_point;
  return std::max(0.0, best + kProbeRadius);
}

size_t CollisionScene::triangle_count() const { return static_cast<size_t>(model_->num_tris); }

}  // namespace dronecine::scene
