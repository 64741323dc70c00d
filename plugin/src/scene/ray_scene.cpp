#include "scene/ray_scene.hpp"

#include <limits>

#include "common/error.hpp"

namespace dronecine::scene {

// Embree works in float; segment ends are pulled in by this fraction so that a query point
// lying on a surface does not see itself.
constexpr float kSegmentEpsilon = 1e-4f;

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
  rtcIntersect1(scene_, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  Vec3 n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  n.normalize();
  return StaticHit{rh.ray.tfar, n, static_cast<int32_t>(rh.hit.primID)};
}

bool RayScene::occluded(const Vec3& a, const Vec3& b) const {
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
  r.tnear = kSegmentEpsilon;
  r.tfar = 1.0f - kSegmentEpsilon;
  r.mask = 0xffffffffu;
  rtcOccluded1(scene_, &ctx, &r);
  return r.tfar < 0;  // Embree sets tfar to -inf on occlusion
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
