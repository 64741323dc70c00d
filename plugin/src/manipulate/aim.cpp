#include "manipulate/aim.hpp"

#include <algorithm>
#include <cmath>

namespace dronecine::manipulate {

namespace {

// Vectors shorter than this (metres, or unit-vector differences) have no direction.
constexpr double kTiny = 1e-12;

// Orthonormal frame whose first axis is p and whose first two span (p, q).
std::optional<Mat3> triad(const Vec3& p, const Vec3& q) {
  const Vec3 e1 = p.normalized();
  const Vec3 n = e1.cross(q);
  if (n.norm() < kTiny) return std::nullopt;
  const Vec3 e3 = n.normalized();
  Mat3 m;
  m.col(0) = e1;
  m.col(1) = e3.cross(e1);
  m.col(2) = e3;
  return m;
}

}  // namespace

double wrap_angle(double a) {
  a = std::remainder(a, 2 * geometry::kPi);
  return a <= -geometry::kPi ? a + 2 * geometry::kPi : a;
}

std::optional<Mat3> roll_free_rotation(const CameraModel& cam, const Vec3& eye, const Vec3& a, const Vec3& b,
                                       const Vec2& sa, const Vec2& sb) {
  const Vec3 va = a - eye, vb = b - eye;
  if (va.norm() < kTiny || vb.norm() < kTiny) return std::nullopt;
  const auto world = triad(va, vb);
  const auto camf = triad(geometry::view_ray_camera_frame(cam, sa), geometry::view_ray_camera_frame(cam, sb));
  if (!world || !camf) return std::nullopt;
  // R maps camera-frame rays to world rays: R * camf = world.
  return Mat3(*world * camf->transpose());
}

double roll_of(const Mat3& r) {
  // With R = Rz Rx(p) Ry(roll): x_c.z = -cos p sin roll and z_c.z = cos p cos roll.
  return std::atan2(-r(2, 0), r(2, 2));
}

Vec2 yaw_pitch_of(const Mat3& r) {
  const Vec3 y = r.col(1);
  return {std::atan2(-y.x(), y.y()), std::asin(std::clamp(y.z(), -1.0, 1.0))};
}

std::optional<YawTilt> aim_one(const CameraModel& cam, const geometry::TiltInterval& tilt, const Vec3& eye,
                               const Vec3& p, const Vec2& s) {
  const Vec3 v = p - eye;
  if (v.norm() < kTiny) return std::nullopt;
  const Vec3 d = geometry::view_ray_camera_frame(cam, s).normalized();
  const Vec3 w = v.normalized();
  // Tilt: after Rx(tilt) the ray's height is dy sin t + dz cos t = rho sin(t + phase); it must
  // equal the target's elevation sine w.z.
  const double rho = std::hypot(d.y(), d.z());
  const double phase = std::atan2(d.z(), d.y());
  const double ratio = w.z() / rho;
  YawTilt out;
  double t = std::asin(std::clamp(ratio, -1.0, 1.0)) - phase;
  if (std::abs(ratio) > 1) out.exact = false;
  const double tc = tilt.clamp(t);
  if (std::abs(tc - t) > 1e-12) out.exact = false;
  out.tilt = tc;
  // Yaw: turn the tilted ray's horizontal projection onto the target's.
  const Vec3 dt = Eigen::AngleAxisd(tc, Vec3::UnitX()) * d;
  const double ray_az = std::atan2(dt.y(), dt.x()), target_az = std::atan2(w.y(), w.x());
  if (std::hypot(w.x(), w.y()) < kTiny || std::hypot(dt.x(), dt.y()) < kTiny) {
    out.exact = false;
    out.yaw = 0;
    return out;
  }
  out.yaw = wrap_angle(target_az - ray_az);
  return out;
}

}  // namespace dronecine::manipulate
