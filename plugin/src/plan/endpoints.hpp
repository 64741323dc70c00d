#pragma once
// Inserting a start or goal configuration into the roadmap: links to the portals of the
// spheres containing it, or, outside every sphere, to portals of nearby spheres whose
// segment is checked by sphere tracing on the scene's clearance.
#include <vector>

#include "roadmap/dynamic_tags.hpp"
#include "roadmap/roadmap.hpp"

namespace dronecine::scene {
class Scene;
class StaticClearanceCache;
}

namespace dronecine::plan {

using geometry::Vec3;

// Everything a plan reads. Tags are mutable: reachability tags are set per plan.
struct PlanInputs {
  const roadmap::Roadmap& map;
  roadmap::Tags& tags;
  const scene::Scene& scene;
};

struct Link {
  int32_t node;    // portal index
  int32_t sphere;  // sphere holding the segment, or -1 for a traced segment
  double length;
};

struct Endpoint {
  Vec3 p = Vec3::Zero();
  std::vector<Link> links;        // sorted by node
  std::vector<int32_t> spheres;   // spheres containing p
  int32_t occlusion_sphere = -1;  // sphere whose visibility stands for p's
};

enum class EndpointState { Ok, Collides, Unconnected };

EndpointState connect_endpoint(const PlanInputs& in, const Vec3& p, Endpoint& out);
// True if the two endpoints share a containing sphere and their segment is traversable.
bool direct_link(const PlanInputs& in, const Endpoint& a, const Endpoint& b);
// Sphere tracing on Scene::clearance (static and dynamic): true if a drone of radius r can fly a-b.
bool segment_free(const scene::Scene& scene, const Vec3& a, const Vec3& b, double r);
// The same trace and answer, the static clearance asked of a memo (exact, StaticClearanceCache):
// for a segment traced again every frame a few centimetres from the last.
bool segment_free(const scene::Scene& scene, const Vec3& a, const Vec3& b, double r, scene::StaticClearanceCache& cache);

}  // namespace dronecine::plan
