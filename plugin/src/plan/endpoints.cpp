#include "plan/endpoints.hpp"

#include <algorithm>

#include "scene/clearance_cache.hpp"
#include "scene/scene.hpp"

namespace dronecine::plan {
namespace {

// Outside every sphere, portals of this many nearest spheres are tried.
constexpr int kFallbackSpheres = 6;
constexpr double kTraceTolerance = 1e-3;  // metres of clearance below which a trace stops
constexpr int kMaxTraceSteps = 4096;

std::vector<int32_t> nearest_spheres(const roadmap::Roadmap& map, const Vec3& p, int k) {
  std::vector<std::pair<double, int32_t>> d;
  d.reserve(map.spheres().size());
  for (size_t i = 0; i < map.spheres().size(); ++i)
    d.push_back({(p - map.spheres()[i].centre).norm() - map.spheres()[i].radius, static_cast<int32_t>(i)});
  k = std::min<int>(k, static_cast<int>(d.size()));
  std::partial_sort(d.begin(), d.begin() + k, d.end());
  std::vector<int32_t> out;
  for (int i = 0; i < k; ++i) out.push_back(d[i].second);
  return out;
}

void add_sphere_links(const PlanInputs& in, const Vec3& p, int32_t s, bool traced, std::vector<Link>& links) {
  const auto& map = in.map;
  const double dr = map.params().drone_radius;
  for (const int32_t* q = map.portals_begin(s); q != map.portals_end(s); ++q) {
    if (!in.tags.node_ok(*q)) continue;
    const Vec3& c = map.portals()[*q].centre;
    const bool ok = traced ? segment_free(in.scene, p, c, dr)
                           : (!in.tags.sphere_blocked(s) || in.tags.segment_clear(in.scene.obstacles(), p, c, dr));
    if (ok) links.push_back({*q, traced ? -1 : s, (c - p).norm()});
  }
}

}  // namespace

namespace {

template <class Clearance>
bool trace_segment(const scene::Scene& scene, const Vec3& a, const Vec3& b, double r, Clearance&& clearance) {
  const Vec3 d = b - a;
  const double len = d.norm();
  double t = 0;
  for (int step = 0; step < kMaxTraceSteps; ++step) {
    const Vec3 p = len > 0 ? Vec3(a + d * (t / len)) : a;
    const double free = std::min(clearance(p), scene.bounds().inner_distance(p)) - r;
    if (free < kTraceTolerance) return false;
    if (t >= len) return true;
    t = std::min(len, t + free);
  }
  return false;
}

}  // namespace

bool segment_free(const scene::Scene& scene, const Vec3& a, const Vec3& b, double r) {
  return trace_segment(scene, a, b, r, [&scene](const Vec3& p) { return scene.clearance(p); });
}

bool segment_free(const scene::Scene& scene, const Vec3& a, const Vec3& b, double r, scene::StaticClearanceCache& cache) {
  return trace_segment(scene, a, b, r, [&](const Vec3& p) {
    // Scene::clearance's own combination, its static part from the memo.
    double c = cache.static_clearance(scene, p);
    if (scene.obstacles().count() > 0) {
      const double od = std::max(0.0, scene.obstacles().signed_distance(p, nullptr, nullptr));
      if (od < c) c = od;
    }
    return c;
  });
}

EndpointState connect_endpoint(const PlanInputs& in, const Vec3& p, Endpoint& out) {
  out = Endpoint{};
  out.p = p;
  const double dr = in.map.params().drone_radius;
  if (!geometry::finite(p) || in.scene.sphere_collides(p, dr)) return EndpointState::Collides;
  out.spheres = in.map.spheres_containing(p);
  for (int32_t s : out.spheres) add_sphere_links(in, p, s, false, out.links);
  if (out.spheres.empty())
    for (int32_t s : nearest_spheres(in.map, p, kFallbackSpheres)) add_sphere_links(in, p, s, true, out.links);
  std::sort(out.links.begin(), out.links.end(), [](const Link& a, const Link& b) { return a.node < b.node; });
  out.links.erase(std::unique(out.links.begin(), out.links.end(), [](const Link& a, const Link& b) { return a.node == b.node; }),
                  out.links.end());
  out.occlusion_sphere = out.spheres.empty() ? in.map.nearest_sphere(p) : out.spheres.front();
  return out.links.empty() ? EndpointState::Unconnected : EndpointState::Ok;
}

bool direct_link(const PlanInputs& in, const Endpoint& a, const Endpoint& b) {
  const double dr = in.map.params().drone_radius;
  for (int32_t s : a.spheres)
    if (std::binary_search(b.spheres.begin(), b.spheres.end(), s))
      return !in.tags.sphere_blocked(s) || in.tags.segment_clear(in.scene.obstacles(), a.p, b.p, dr);
  return false;
}

}  // namespace dronecine::plan
