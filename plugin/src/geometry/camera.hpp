#pragma once
// Camera model of a camera drone (docs/conventions.md): horizontal FOV, aspect ratio,
// projection to normalised screen coordinates in [-1,1]^2 (+x right, +y up), frustum.
// A drone configuration q = (x, y, z, roll, pitch, yaw, tilt); the camera sits at the drone
// position and its rotation is R = Rz(yaw) * Rx(pitch + tilt) * Ry(roll), columns (x_c, y_c, z_c).
#include <array>

#include "geometry/types.hpp"

namespace dronecine::geometry {

struct CameraModel {
  double fov_h = kPi / 2;      // horizontal field of view, radians, in (0, pi)
  double aspect = 16.0 / 9.0;  // width / height, > 0
  double near_clip = 0.05;     // metres, > 0: nearer points are outside the frustum
  double far_clip = 1000.0;    // metres, > near_clip
};

// Throws Error(InvalidArgument) naming the bad field.
void validate(const CameraModel& cam);
double tan_half_fov_h(const CameraModel& cam);
// Depth below which a point counts as "at the eye": projecting it would divide by ~0.
constexpr double kMinDepth = 1e-12;
double tan_half_fov_v(const CameraModel& cam);
double fov_v(const CameraModel& cam);  // radians

// Gimbal tilt interval: a fixed camera is [0, 0].
struct TiltInterval {
  double min = -kPi / 2;  // radians, >= -pi/2
  double max = kPi / 2;   // radians, <= pi/2, >= min
  double clamp(double t) const { return t < min ? min : (t > max ? max : t); }
};
void validate(const TiltInterval& tilt);

struct DroneModel {
  CameraModel camera;
  TiltInterval tilt;
  double safety_distance = 1.0;  // metres, > 0: the drone never comes closer to a target
};

struct DroneConfig {
  Vec3 position = Vec3::Zero();  // metres, world frame (the camera's position too)
  double roll = 0, pitch = 0, yaw = 0, tilt = 0;  // radians
};

Mat3 camera_rotation(double roll, double pitch, double yaw, double tilt);
inline Mat3 camera_rotation(const DroneConfig& q) { return camera_rotation(q.roll, q.pitch, q.yaw, q.tilt); }

struct ScreenPoint {
  Vec2 xy = Vec2::Zero();  // normalised screen coordinates (may lie outside [-1,1]^2)
  double depth = 0;        // metres along y_c (negative: behind the camera)
  bool in_front = false;   // depth > 0; xy is meaningless otherwise (finite, never NaN)
};

// Projection of a direction given in the camera frame (x_c right, y_c forward, z_c up).
ScreenPoint project_camera_frame(const CameraModel& cam, const Vec3& v_cam);
ScreenPoint project(const CameraModel& cam, const Mat3& rotation, const Vec3& eye, const Vec3& world);
ScreenPoint project(const CameraModel& cam, const DroneConfig& q, const Vec3& world);

// Direction (not unit) of the view ray through a screen point: camera frame, then world frame.
Vec3 view_ray_camera_frame(const CameraModel& cam, const Vec2& screen);
Vec3 view_ray(const CameraModel& cam, const Mat3& rotation, const Vec2& screen);

// Six inward planes n.p + d >= 0 (left, right, bottom, top, near, far), world frame.
struct Frustum {
  struct Plane {
    Vec3 n;
    double d;
  };
  std::array<Plane, 6> planes;
  std::array<Vec3, 8> corners;  // near then far, each (bl, br, tr, tl)
  bool contains(const Vec3& p, double margin = 0.0) const;
};
Frustum make_frustum(const CameraModel& cam, const DroneConfig& q);

}  // namespace dronecine::geometry
