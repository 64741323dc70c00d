#pragma once
// Orientation pieces the manipulators need on top of geometry/camera.hpp: the roll-free
// two-target orientation of Lino & Christie 2012 (the position manipulator's satisfaction
// function, paper section 5), the roll / yaw / tilt of a rotation, and exact re-aiming of one
// target with zero roll (section 4.1's formulas for a single target).
#include <optional>

#include "geometry/camera.hpp"

namespace dronecine::manipulate {

using geometry::CameraModel;
using geometry::Mat3;
using geometry::Vec2;
using geometry::Vec3;

// The rotation (roll left free) that shows world points a and b from eye at screen positions
// sa and sb. The two angles differ when eye is not on the toric surface of the screen angle;
// a is then matched exactly and b's ray as closely as the angle allows. Nothing when a or b
// coincides with eye or the two view directions are parallel.
std::optional<Mat3> roll_free_rotation(const CameraModel& cam, const Vec3& eye, const Vec3& a, const Vec3& b,
                                       const Vec2& sa, const Vec2& sb);

// Roll of a rotation written as Rz(yaw) Rx(pitch) Ry(roll) (docs/conventions.md), radians.
double roll_of(const Mat3& r);
// Yaw and pitch of the forward axis y_c of a rotation (roll ignored), radians.
Vec2 yaw_pitch_of(const Mat3& r);

// Yaw and tilt (zero roll) that put world point p at screen position s seen from eye, with the
// tilt clamped to tilt. Nothing when p coincides with eye.
struct YawTilt {
  double yaw = 0, tilt = 0;
  bool exact = true;  // false when the tilt clamp (or a point too close to vertical) left an error
};
std::optional<YawTilt> aim_one(const CameraModel& cam, const geometry::TiltInterval& tilt, const Vec3& eye,
                               const Vec3& p, const Vec2& s);

// Angle wrapped to (-pi, pi].
double wrap_angle(double a);

}  // namespace dronecine::manipulate
