#include "geometry/camera.hpp"

#include <algorithm>

#include "common/error.hpp"

namespace dronecine::geometry {


void validate(const CameraModel& cam) {
  if (!(cam.fov_h > 0 && cam.fov_h < kPi)) fail(Status::InvalidArgument, "camera fov_h must be in (0, pi) radians, got ", cam.fov_h);
  if (!(cam.aspect > 0 && std::isfinite(cam.aspect))) fail(Status::InvalidArgument, "camera aspect must be > 0, got ", cam.aspect);
  if (!(cam.near_clip > 0 && std::isfinite(cam.near_clip)))
    fail(Status::InvalidArgument, "camera near_clip must be > 0 metres, got ", cam.near_clip);
  if (!(cam.far_clip > cam.near_clip && std::isfinite(cam.far_clip)))
    fail(Status::InvalidArgument, "camera far_clip must be finite and > near_clip (", cam.near_clip, "), got ", cam.far_clip);
}

void validate(const TiltInterval& tilt) {
  if (!(tilt.min >= -kPi / 2 && tilt.max <= kPi / 2 && tilt.min <= tilt.max))
    fail(Status::InvalidArgument, "tilt interval must satisfy -pi/2 <= min <= max <= pi/2, got [", tilt.min, ", ", tilt.max, "]");
}

double tan_half_fov_h(const CameraModel& cam) { return std::tan(cam.fov_h / 2); }
double tan_half_fov_v(const CameraModel& cam) { return std::tan(cam.fov_h / 2) / cam.aspect; }
double fov_v(const CameraModel& cam) { return 2 * std::atan(tan_half_fov_v(cam)); }

Mat3 camera_rotation(double roll, double pitch, double yaw, double tilt) {
  using Eigen::AngleAxisd;
  return (AngleAxisd(yaw, Vec3::UnitZ()) * AngleAxisd(pitch + tilt, Vec3::UnitX()) * AngleAxisd(roll, Vec3::UnitY()))
      .toRotationMatrix();
}

ScreenPoint project_camera_frame(const CameraModel& cam, const Vec3& v) {
  ScreenPoint s;
  s.depth = v.y();
  s.in_front = v.y() > 0;
  const double depth = std::max(std::abs(v.y()), kMinDepth);
  s.xy = Vec2(v.x() / depth / tan_half_fov_h(cam), v.z() / depth / tan_half_fov_v(cam));
  return s;
}

ScreenPoint project(const CameraModel& cam, const Mat3& rotation, const Vec3& eye, const Vec3& world) {
  return project_camera_frame(cam, rotation.transpose() * (world - eye));
}

ScreenPoint project(const CameraModel& cam, const DroneConfig& q, const Vec3& world) {
  return project(cam, camera_rotation(q), q.position, world);
}

Vec3 view_ray_camera_frame(const CameraModel& cam, const Vec2& s) {
  return Vec3(s.x() * tan_half_fov_h(cam), 1.0, s.y() * tan_half_fov_v(cam));
}

Vec3 view_ray(const CameraModel& cam, const Mat3& rotation, const Vec2& s) {
  return rotation * view_ray_camera_frame(cam, s);
}

bool Frustum::contains(const Vec3& p, double margin) const {
  return std::all_of(planes.begin(), planes.end(), [&](const Plane& pl) { return pl.n.dot(p) + pl.d >= margin; });
}

Frustum make_frustum(const CameraModel& cam, const DroneConfig& q) {
  const Mat3 R = camera_rotation(q);
  const double th = tan_half_fov_h(cam), tv = tan_half_fov_v(cam);
  // Inward normals in the camera frame; every side plane passes through the eye.
  const std::array<Vec3, 6> n_cam = {Vec3(1, th, 0).normalized(), Vec3(-1, th, 0).normalized(),
                                     Vec3(0, tv, 1).normalized(), Vec3(0, tv, -1).normalized(),
                                     Vec3(0, 1, 0), Vec3(0, -1, 0)};
  Frustum f;
  for (int i = 0; i < 6; ++i) {
    const Vec3 n = R * n_cam[i];
    f.planes[i] = {n, -n.dot(q.position)};
  }
  f.planes[4].d -= cam.near_clip;
  f.planes[5].d += cam.far_clip;
  const double depth[2] = {cam.near_clip, cam.far_clip};
  const Vec2 corner[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (int k = 0; k < 2; ++k)
    for (int c = 0; c < 4; ++c) f.corners[4 * k + c] = q.position + depth[k] * view_ray(cam, R, corner[c]);
  return f;
}

}  // namespace dronecine::geometry
