#include "scene/collision_scene.hpp"

#include <fcl/fcl.h>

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

bool CollisionScene::sphere_collides(const Vec3& c, double radius) const {
  auto probe = std::make_shared<fcl::Sphered>(std::max(radius, kProbeRadius));
  fcl::CollisionObjectd obj(probe, fcl::Transform3d(Eigen::Translation3d(c)));
  fcl::CollisionRequestd req;
  fcl::CollisionResultd res;
  fcl::collide(mesh_.get(), &obj, req, res);
  return res.isCollision();
}

}  // namespace dronecine::scene
