#include "scene/ray_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.hpp"

namespace dronecine::scene {

// Embree works in float; segment ends are pulled in by this fraction so that a query point
// lying on a surface does not see itself.
constexpr float kSegmentEpsilon = 1e-4f;
// Rays are handed to Embree unchanged when they start within this of the mesh box (every
// ordinary query: bit-for-bit the old answers); from farther away they are clipped to the
// box first, so a far origin never reaches Embree's float rays. 1 km keeps float spacing at
// the clipped start below a millimetre for scenes of a few hundred metres.
constexpr double kReachMargin = 1e3;
// Direction lengths Embree's float rays can carry without overflow or underflow.
constexpr double kMinDirection = 1e-20, kMaxDirection = 1e20;

namespace {

// The mesh's box grown by kReachMargin: nothing can be hit outside it.
geometry::Aabb reach_of(RTCScene scene) {
  RTCBounds b;
  rtcGetSceneBounds(scene, &b);
  geometry::Aabb box;
  box.min = Vec3(b.lower_x, b.lower_y, b.lower_z) - Vec3::Constant(kReachMargin);
  box.max = Vec3(b.upper_x, b.upper_y, b.upper_z) + Vec3::Constant(kReachMargin);
  return box;
}

std::optional<StaticHit> embree_intersect(RTCScene scene, const Vec3& o, const Vec3& d, double t_near, double t_far);
bool embree_occluded(RTCScene scene, const Vec3& a, const Vec3& b, float t_near, float t_far);

}  // namespace

RayScene::RayScene(const TriangleMesh& mesh) {
  // One thread for the BVH build keeps builds deterministic and leaves the cores to us.
  device_ = rtcNewDevice("threads=1,verbose=0");
  if (!device_) fail(Status::Internal, "Embree device creation failed (error ", static_cast<int>(rtcGetDeviceError(nullptr)), ")");
  scene_ = rtcNewScene(device_);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.vertices.size()));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), mesh.triangles.size()));
  if (!v || !idx) fail(Status::Internal, "Embree buffer allocation failed");
  for (size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(mesh.vertices[i][k]);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) idx[3 * t + k] = static_cast<unsigned>(mesh.triangles[t][k]);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene_, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene_);
  if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) fail(Status::Internal, "Embree scene build failed");
}

RayScene::~RayScene() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

std::optional<StaticHit> RayScene::intersect(const Vec3& o, const Vec3& d, double t_near, double t_far) const {
  if (!geometry::finite(o) || !geometry::finite(d) || std::isnan(t_near) || std::isnan(t_far)) return std::nullopt;
  t_near = std::max(t_near, 0.0);
  if (!(t_near <= t_far)) return std::nullopt;
  const double len = d.norm();
  const geometry::Aabb reach = reach_of(scene_);
  if (reach.contains(o) && len > kMinDirection && len < kMaxDirection && t_near < 3e38)
    return embree_intersect(scene_, o, d, t_near, t_far);
  // Far origin or extreme direction: a unit ray from where it enters the box, in doubles.
  const double scale = d.cwiseAbs().maxCoeff();
  if (!(scale > 0)) return std::nullopt;
  const Vec3 u = (d / scale).normalized();
  const double unit = (d / scale).norm() * scale;  // |d|, without overflow in the sum of squares
  const geometry::Vec2 iv = geometry::ray_box_interval(reach, o, u);
  const double lo = std::max(iv[0], t_near * unit), hi = std::min(iv[1], t_far * unit);
  if (!(lo <= hi)) return std::nullopt;
  auto h = embree_intersect(scene_, o + lo * u, u, 0.0, hi - lo);
  if (h) h->t = (lo + h->t) / unit;
  return h;
}

namespace {

std::optional<StaticHit> embree_intersect(RTCScene scene, const Vec3& o, const Vec3& d, double t_near, double t_far) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(o.x());
  rh.ray.org_y = static_cast<float>(o.y());
  rh.ray.org_z = static_cast<float>(o.z());
  rh.ray.dir_x = static_cast<float>(d.x());
  rh.ray.dir_y = static_cast<float>(d.y());
  rh.ray.dir_z = static_cast<float>(d.z());
  rh.ray.tnear = static_cast<float>(t_near);
  rh.ray.tfar = t_far > 3e38 ? std::numeric_limits<float>::infinity() : static_cast<float>(t_far);
  rh.ray.mask = 0xffffffffu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  Vec3 n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  n.normalize();
  return StaticHit{rh.ray.tfar, n, static_cast<int32_t>(rh.hit.primID)};
}

bool embree_occluded(RTCScene scene, const Vec3& a, const Vec3& b, float t_near, float t_far) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r{};
  const Vec3 d = b - a;
  r.org_x = static_cast<float>(a.x());
  r.org_y = static_cast<float>(a.y());
  r.org_z = static_cast<float>(a.z());
  r.dir_x = static_cast<float>(d.x());
  r.dir_y = static_cast<float>(d.y());
  r.dir_z = static_cast<float>(d.z());
  r.tnear = t_near;
  r.tfar = t_far;
  r.mask = 0xffffffffu;
  rtcOccluded1(scene, &ctx, &r);
  return r.tfar < 0;  // Embree sets tfar to -inf on occlusion
}

}  // namespace

bool RayScene::occluded(const Vec3& a, const Vec3& b) const {
  if (!geometry::finite(a) || !geometry::finite(b)) return false;
  const geometry::Aabb reach = reach_of(scene_);
  if (reach.contains(a) && reach.contains(b)) return embree_occluded(scene_, a, b, kSegmentEpsilon, 1.0f - kSegmentEpsilon);
  // Clip the segment (as a parameter range, so a far end never reaches float) to the box.
  const Vec3 d = b - a;
  if (!geometry::finite(d)) {
    // Ends so far apart that b - a overflows: halve and test both halves.
    const Vec3 m = 0.5 * a + 0.5 * b;
    return occluded(a, m) || occluded(m, b);
  }
  const geometry::Vec2 iv = geometry::ray_box_interval(reach, a, d);
  const double lo = std::max(iv[0], static_cast<double>(kSegmentEpsilon));
  const double hi = std::min(iv[1], 1.0 - kSegmentEpsilon);
  if (!(lo <= hi)) return false;
  return embree_occluded(scene_, a + lo * d, a + hi * d, 0.0f, 1.0f);
}

void RayScene::occluded_many(const Vec3* a, const Vec3* b, size_t n, uint8_t* hit) const {
  constexpr int kLanes = 16;
  const geometry::Aabb reach = reach_of(scene_);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  RTCRay16 r;
  alignas(64) int valid[kLanes];  // rtcOccluded16 reads the mask as one aligned 64-byte vector
  size_t lane_of[kLanes];
  int lanes = 0;
  auto flush = [&] {
    for (int k = lanes; k < kLanes; ++k) valid[k] = 0;
    rtcOccluded16(valid, scene_, &ctx, &r);
    for (int k = 0; k < lanes; ++k) hit[lane_of[k]] = r.tfar[k] < 0 ? 1 : 0;
    lanes = 0;
  };
  for (size_t i = 0; i < n; ++i) {
    if (!(geometry::finite(a[i]) && geometry::finite(b[i]) && reach.contains(a[i]) && reach.contains(b[i]))) {
      hit[i] = occluded(a[i], b[i]) ? 1 : 0;
      continue;
    }
    // Exactly the single-ray inputs of embree_occluded, so the packet sees the same floats.
    const Vec3 d = b[i] - a[i];
    const int k = lanes;
    r.org_x[k] = static_cast<float>(a[i].x());
    r.org_y[k] = static_cast<float>(a[i].y());
    r.org_z[k] = static_cast<float>(a[i].z());
    r.dir_x[k] = static_cast<float>(d.x());
    r.dir_y[k] = static_cast<float>(d.y());
    r.dir_z[k] = static_cast<float>(d.z());
    r.tnear[k] = kSegmentEpsilon;
    r.tfar[k] = 1.0f - kSegmentEpsilon;
    r.time[k] = 0.0f;
    r.mask[k] = 0xffffffffu;
    r.id[k] = 0;
    r.flags[k] = 0;
    valid[k] = -1;
    lane_of[k] = i;
    if (++lanes == kLanes) flush();
  }
  if (lanes > 0) flush();
}

int RayScene::crossings(const Vec3& o, const Vec3& d) const {
  int n = 0;
  double t = 0;
  // Each hit restarts just past the previous one; the cap guards against pathological soups.
  for (int guard = 0; guard < 256; ++guard) {
    auto h = intersect(o, d, t + 1e-5, INFINITY);
    if (!h) break;
    ++n;
    t = h->t;
  }
  return n;
}

}  // namespace dronecine::scene
