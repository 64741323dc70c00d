#include "dronecine_hw/airframe.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dronecine::hw {

namespace {
// Sub-step of the explicit integration: well under the 0.15 s attitude time constant.
constexpr double kMaxSubstep = 0.005;
// A single step() longer than this is a caller bug (a stalled loop), not a flight to simulate.
constexpr double kMaxStep = 5.0;

double approach(double value, double target, double dt, double tau) {
  return target + (value - target) * std::exp(-dt / tau);
}
}  // namespace

FirstOrderQuadrotor::FirstOrderQuadrotor(FirstOrderQuadrotorParams p) : p_(p) {
  for (double v : {p.max_tilt, p.max_vertical_speed, p.max_yaw_rate, p.tilt_time_constant, p.vertical_time_constant,
                   p.hover_brake_time, p.gravity})
    if (!std::isfinite(v) || v <= 0)
      throw std::invalid_argument("FirstOrderQuadrotorParams: every parameter must be positive, got " + std::to_string(v));
  if (!std::isfinite(p.ground_z)) throw std::invalid_argument("FirstOrderQuadrotorParams.ground_z must be finite");
  if (!std::isfinite(p.drag) || p.drag < 0)
    throw std::invalid_argument("FirstOrderQuadrotorParams.drag must be >= 0, got " + std::to_string(p.drag));
}

void FirstOrderQuadrotor::set_limits(const AirframeLimits& l) {
  apply_limits(l, p_, "FirstOrderQuadrotor::set_limits");
}

void FirstOrderQuadrotor::reset(const Eigen::Vector3d& position, double yaw) {
  s_ = AirframeState{};
  s_.position = position;
  s_.yaw = yaw;
  s_.on_ground = position.z() <= p_.ground_z;
}

void FirstOrderQuadrotor::step(double dt, const AirframeCommand& cmd) {
  if (!std::isfinite(dt) || dt <= 0 || dt > kMaxStep)
    throw std::invalid_argument("FirstOrderQuadrotor::step: dt must be in (0, 5] s, got " + std::to_string(dt));
  const int n = static_cast<int>(std::ceil(dt / kMaxSubstep));
  for (int i = 0; i < n; ++i) substep(dt / n, cmd);
}

void FirstOrderQuadrotor::substep(double dt, const AirframeCommand& cmd) {
  const double g = p_.gravity;
  const Eigen::Vector3d fwd(-std::sin(s_.yaw), std::cos(s_.yaw), 0), right(std::cos(s_.yaw), std::sin(s_.yaw), 0);
  const bool powered = cmd.motors_on;
  double roll_des = 0, pitch_des = 0, vz_des = 0, yaw_rate = 0;
  if (powered && cmd.hover) {
    const Eigen::Vector3d a = -Eigen::Vector3d(s_.velocity.x(), s_.velocity.y(), 0) / p_.hover_brake_time;
    roll_des = std::atan(a.dot(right) / g);
    pitch_des = -std::atan(a.dot(fwd) / g);
  } else if (powered) {
    roll_des = std::clamp(cmd.roll, -1.0, 1.0) * p_.max_tilt;
    pitch_des = std::clamp(cmd.pitch, -1.0, 1.0) * p_.max_tilt;
    vz_des = std::clamp(cmd.gaz, -1.0, 1.0) * p_.max_vertical_speed;
    yaw_rate = -std::clamp(cmd.yaw, -1.0, 1.0) * p_.max_yaw_rate;  // SDK yaw > 0 is clockwise
  }
  roll_des = std::clamp(roll_des, -p_.max_tilt, p_.max_tilt);
  pitch_des = std::clamp(pitch_des, -p_.max_tilt, p_.max_tilt);
  s_.roll = approach(s_.roll, roll_des, dt, p_.tilt_time_constant);
  s_.pitch = approach(s_.pitch, pitch_des, dt, p_.tilt_time_constant);
  s_.yaw = std::remainder(s_.yaw + yaw_rate * dt, 2 * M_PI);

  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  if (powered && !s_.on_ground) acc = g * (std::tan(s_.roll) * right - std::tan(s_.pitch) * fwd) - p_.drag * s_.velocity;
  acc.z() = 0;
  s_.velocity.head<2>() += acc.head<2>() * dt;
  if (powered) s_.velocity.z() = approach(s_.velocity.z(), vz_des, dt, p_.vertical_time_constant);
  else if (!s_.on_ground) s_.velocity.z() -= g * dt;  // motors cut in the air: it falls
  s_.position += s_.velocity * dt;

  if (s_.position.z() <= p_.ground_z && s_.velocity.z() <= 0) {
    s_.position.z() = p_.ground_z;
    s_.velocity.setZero();
    s_.on_ground = true;
    if (!powered) s_.roll = s_.pitch = 0;
  } else if (s_.position.z() > p_.ground_z) {
    s_.on_ground = false;
  }
}

}  // namespace dronecine::hw
