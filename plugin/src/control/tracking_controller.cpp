#include "control/tracking_controller.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "control/lqr.hpp"

namespace dronecine::control {

namespace {

constexpr double kGravity = 9.80665;

void positive(double v, const char* name) {
  if (!(v > 0 && std::isfinite(v))) fail(Status::InvalidArgument, name, " must be > 0, got ", v);
}
void non_negative(double v, const char* name) {
  if (!(v >= 0 && std::isfinite(v))) fail(Status::InvalidArgument, name, " must be >= 0, got ", v);
}

double wrap_angle(double a) { return std::remainder(a, 2 * geometry::kPi); }

Vec3 right_of(double yaw) { return {std::cos(yaw), std::sin(yaw), 0}; }
Vec3 forward_of(double yaw) { return {-std::sin(yaw), std::cos(yaw), 0}; }

// First-order rate loop: state (angle or height, rate), input the rate command fraction.
Eigen::RowVector2d rate_loop_gain(double max_rate, double tau, double dt, double q0, double q1, double r) {
  Eigen::Matrix2d A;
  A << 0, 1, 0, -1 / tau;
  Eigen::Vector2d B(0, max_rate / tau);
  const auto sys = discretise(A, B, dt);
  const Eigen::Matrix2d Q = Eigen::Vector2d(q0, q1).asDiagonal();
  return lqr_gain(sys, Q, Eigen::MatrixXd::Constant(1, 1, r));
}

}  // namespace

void validate(const ControllerSettings& s) {
  const auto& m = s.model;
  positive(m.max_tilt, "max_tilt");
  if (m.max_tilt >= geometry::kPi / 3) fail(Status::InvalidArgument, "max_tilt must be < 60 degrees, got ", m.max_tilt, " rad");
  positive(m.max_vertical_speed, "max_vertical_speed");
  positive(m.max_yaw_rate, "max_yaw_rate");
  positive(m.attitude_time_constant, "attitude_time_constant");
  positive(m.vertical_time_constant, "vertical_time_constant");
  positive(m.yaw_time_constant, "yaw_time_constant");
  non_negative(m.drag, "drag");
  if (!(std::isfinite(m.gimbal_min) && std::isfinite(m.gimbal_max) && m.gimbal_min <= m.gimbal_max))
    fail(Status::InvalidArgument, "gimbal_min must be <= gimbal_max, got ", m.gimbal_min, " and ", m.gimbal_max);
  const auto& w = s.weights;
  for (double v : {w.position, w.velocity, w.tilt, w.altitude, w.vertical_velocity, w.yaw, w.yaw_rate})
    non_negative(v, "every LQR state weight");
  positive(w.position, "weights.position");
  positive(w.altitude, "weights.altitude");
  positive(w.yaw, "weights.yaw");
  positive(w.tilt_command, "weights.tilt_command");
  positive(w.vertical_command, "weights.vertical_command");
  positive(w.yaw_command, "weights.yaw_command");
  positive(s.period, "period");
  if (s.period > 1.0) fail(Status::InvalidArgument, "period must be <= 1 s, got ", s.period);
}

Vec3 tilt_acceleration(double roll, double pitch, double yaw) {
  // Body up axis after pitch (nose up tilts it backwards) then roll (right side down tilts it
  // right), in (right, forward, up); thrust is scaled to hold altitude.
  const double ux = std::sin(roll) * std::cos(pitch), uy = -std::sin(pitch), uz = std::cos(roll) * std::cos(pitch);
  return kGravity * (ux / uz * right_of(yaw) + uy / uz * forward_of(yaw));
}

TrackingController::TrackingController(const ControllerSettings& s) : s_(s) {
  validate(s_);
  const auto& m = s_.model;
  const auto& w = s_.weights;
  Eigen::Matrix3d A;
  A << 0, 1, 0, 0, -m.drag, kGravity, 0, 0, -1 / m.attitude_time_constant;
  const Eigen::Vector3d B(0, 0, m.max_tilt / m.attitude_time_constant);
  const Eigen::Matrix3d Q = Eigen::Vector3d(w.position, w.velocity, w.tilt).asDiagonal();
  k_xy_ = lqr_gain(discretise(A, B, s_.period), Q, Eigen::MatrixXd::Constant(1, 1, w.tilt_command));
  k_z_ = rate_loop_gain(m.max_vertical_speed, m.vertical_time_constant, s_.period, w.altitude, w.vertical_velocity,
                        w.vertical_command);
  k_yaw_ = rate_loop_gain(m.max_yaw_rate, m.yaw_time_constant, s_.period, w.yaw, w.yaw_rate, w.yaw_command);
}

Command TrackingController::command(const DroneState& x, const Reference& r) const {
  const auto& m = s_.model;
  for (const Vec3* v : {&x.position, &x.velocity, &r.position, &r.velocity, &r.acceleration, &r.jerk})
    if (!geometry::finite(*v)) fail(Status::InvalidArgument, "state and reference vectors must be finite");
  for (double v : {x.roll, x.pitch, x.yaw, x.yaw_rate, r.yaw, r.yaw_rate, r.gimbal_tilt})
    if (!std::isfinite(v)) fail(Status::InvalidArgument, "state and reference angles must be finite");

  // Horizontal, per world axis: tilt that produces the reference acceleration against drag,
  // and its rate (from the jerk) so the attitude lag is anticipated.
  const Vec3 tilt = tilt_acceleration(x.roll, x.pitch, x.yaw) / kGravity;
  const Vec3 tilt_ref = (r.acceleration + m.drag * r.velocity) / kGravity;
  const Vec3 tilt_rate_ref = (r.jerk + m.drag * r.acceleration) / kGravity;
  Vec3 u = Vec3::Zero();
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Vector3d e(x.position[axis] - r.position[axis], x.velocity[axis] - r.velocity[axis],
                            tilt[axis] - tilt_ref[axis]);
    const double ff = (tilt_ref[axis] + m.attitude_time_constant * tilt_rate_ref[axis]) / m.max_tilt;
    u[axis] = ff - k_xy_.dot(e);
  }
  Command c;
  c.roll = std::clamp(u.dot(right_of(x.yaw)), -1.0, 1.0);
  c.pitch = std::clamp(-u.dot(forward_of(x.yaw)), -1.0, 1.0);

  const Eigen::Vector2d ez(x.position.z() - r.position.z(), x.velocity.z() - r.velocity.z());
  const double ffz = (r.velocity.z() + m.vertical_time_constant * r.acceleration.z()) / m.max_vertical_speed;
  c.vertical_speed = std::clamp(ffz - k_z_.dot(ez), -1.0, 1.0);

  const Eigen::Vector2d eyaw(wrap_angle(x.yaw - r.yaw), x.yaw_rate - r.yaw_rate);
  c.yaw_rate = std::clamp(-(r.yaw_rate / m.max_yaw_rate - k_yaw_.dot(eyaw)), -1.0, 1.0);
  c.gimbal_tilt = m.has_gimbal ? std::clamp(r.gimbal_tilt, m.gimbal_min, m.gimbal_max) : 0.0;
  return c;
}

}  // namespace dronecine::control
