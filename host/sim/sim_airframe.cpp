#include "sim_airframe.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dronecine::sim {

namespace {
constexpr double kGravity = 9.80665;
// The hover brake and the ground test run at this step: a velocity loop around the 0.15 s
// attitude lag needs to be sampled well inside it.
constexpr double kSubstep = 0.01;
// As hw::FirstOrderQuadrotor: a single step this long is a stalled caller, not a flight.
constexpr double kMaxStep = 5.0;
// Time constant of the firmware's hover brake (hw::FirstOrderQuadrotorParams default).
constexpr double kHoverBrakeTime = 0.6;
constexpr double kGroundTolerance = 1e-6;
}  // namespace

SimAirframe::SimAirframe(QuadrotorParams params) : p_(params), quad_(params) {}

void SimAirframe::reset(const Eigen::Vector3d& position, double yaw) {
  QuadrotorState s;
  s.position = position;
  s.yaw = yaw;
  quad_ = Quadrotor(p_, s);
  pending_ = 0;
}

void SimAirframe::set_limits(const hw::AirframeLimits& l) {
  hw::apply_limits(l, p_, "SimAirframe::set_limits");
  // The quadrotor keeps its state; only what a command of 1 means changes.
  quad_ = Quadrotor(p_, quad_.state());
}

bool SimAirframe::on_ground() const {
  const auto& s = quad_.state();
  return s.position.z() <= p_.floor_z + kGroundTolerance && s.velocity.z() <= 0;
}

void SimAirframe::step(double dt, const hw::AirframeCommand& cmd) {
  if (!std::isfinite(dt) || dt <= 0 || dt > kMaxStep)
    throw std::invalid_argument("SimAirframe::step: dt must be in (0, 5] s, got " + std::to_string(dt));
  const int n = static_cast<int>(std::ceil(dt / kSubstep));
  for (int i = 0; i < n; ++i) substep(dt / n, cmd);
}

void SimAirframe::substep(double dt, const hw::AirframeCommand& cmd) {
  QuadrotorState s = quad_.state();
  if (!cmd.motors_on) {
    if (on_ground()) return;  // at rest
    // Motors cut in the air: the quadrotor's thrust always holds altitude, so fall here.
    s.roll = s.pitch = s.yaw_rate = 0;
    s.velocity.z() -= kGravity * dt;
    s.position += s.velocity * dt;
    if (s.position.z() <= p_.floor_z) s.position.z() = p_.floor_z, s.velocity.setZero();
    s.time += dt;
    quad_ = Quadrotor(p_, s);
    return;
  }
  dc_command c{};
  if (cmd.hover) {
    // The firmware's hover: tilt against the horizontal velocity, hold altitude and heading.
    const Eigen::Vector3d right(std::cos(s.yaw), std::sin(s.yaw), 0), fwd(-std::sin(s.yaw), std::cos(s.yaw), 0);
    const Eigen::Vector3d a = -Eigen::Vector3d(s.velocity.x(), s.velocity.y(), 0) / kHoverBrakeTime;
    c.roll = std::clamp(std::atan(a.dot(right) / kGravity) / p_.max_tilt, -1.0, 1.0);
    c.pitch = std::clamp(-std::atan(a.dot(fwd) / kGravity) / p_.max_tilt, -1.0, 1.0);
  } else {
    c.roll = cmd.roll, c.pitch = cmd.pitch, c.vertical_speed = cmd.gaz, c.yaw_rate = cmd.yaw;
  }
  // On the ground only a climb lifts it; tilting there would slide it across the floor.
  if (on_ground() && !(c.vertical_speed > 0)) return;
  c.gimbal_tilt = s.gimbal_tilt;
  // Whole quadrotor steps only, the remainder carried, so the flight's clock stays exact.
  pending_ += dt;
  const double whole = std::floor(pending_ / p_.step + 1e-9);
  if (whole < 1) return;
  quad_.advance(c, whole * p_.step);
  pending_ = std::max(0.0, pending_ - whole * p_.step);
}

hw::AirframeState SimAirframe::state() const {
  const auto& s = quad_.state();
  hw::AirframeState out;
  out.position = s.position;
  out.velocity = s.velocity;
  out.roll = s.roll;
  out.pitch = s.pitch;
  out.yaw = s.yaw;
  out.on_ground = on_ground();
  return out;
}

}  // namespace dronecine::sim
