#include "quadrotor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dronecine::sim {

namespace {
constexpr double kGravity = 9.80665;

// Standard normal from raw mt19937_64 output: std::normal_distribution differs between
// standard libraries, which would break cross-platform determinism.
double gaussian(std::mt19937_64& rng) {
  const double u1 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * 3.14159265358979323846 * u2);
}

double checked(double v, const char* name) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string("command.") + name + " is not finite");
  return std::clamp(v, -1.0, 1.0);
}

// Exact first-order response over one step towards a held target.
double lag(double x, double target, double h, double tau) { return target + (x - target) * std::exp(-h / tau); }
}  // namespace

QuadrotorParams params_from(const dc_controller_settings& s) {
  QuadrotorParams p;
  p.max_tilt = s.max_tilt;
  p.max_vertical_speed = s.max_vertical_speed;
  p.max_yaw_rate = s.max_yaw_rate;
  p.attitude_time_constant = s.attitude_time_constant;
  p.vertical_time_constant = s.vertical_time_constant;
  p.yaw_time_constant = s.yaw_time_constant;
  p.drag = s.drag;
  p.gimbal_min = s.gimbal_min;
  p.gimbal_max = s.gimbal_max;
  return p;
}

Quadrotor::Quadrotor(QuadrotorParams p, QuadrotorState initial) : p_(p), s_(initial), rng_(p.seed) {
  if (!(p_.step > 0 && p_.step <= 0.05)) throw std::invalid_argument("QuadrotorParams.step must be in (0, 0.05] s");
  for (double v : {p_.max_tilt, p_.max_vertical_speed, p_.max_yaw_rate, p_.attitude_time_constant,
                   p_.vertical_time_constant, p_.yaw_time_constant, p_.gust_time})
    if (!(v > 0 && std::isfinite(v))) throw std::invalid_argument("QuadrotorParams: rates, limits and time constants must be > 0");
  if (!(p_.drag >= 0) || !(p_.gust_stddev >= 0)) throw std::invalid_argument("QuadrotorParams: drag and gust_stddev must be >= 0");
}

void Quadrotor::advance(const dc_command& command, double duration) {
  if (!(duration >= 0 && std::isfinite(duration))) throw std::invalid_argument("advance: duration must be >= 0");
  dc_command c = command;
  c.roll = checked(c.roll, "roll");
  c.pitch = checked(c.pitch, "pitch");
  c.vertical_speed = checked(c.vertical_speed, "vertical_speed");
  c.yaw_rate = checked(c.yaw_rate, "yaw_rate");
  if (!std::isfinite(c.gimbal_tilt)) throw std::invalid_argument("command.gimbal_tilt is not finite");
  const long steps = std::max(1L, std::lround(duration / p_.step));
  for (long i = 0; i < steps; ++i) integrate(c);
}

void Quadrotor::integrate(const dc_command& c) {
  const double h = p_.step;
  s_.roll = lag(s_.roll, c.roll * p_.max_tilt, h, p_.attitude_time_constant);
  s_.pitch = lag(s_.pitch, c.pitch * p_.max_tilt, h, p_.attitude_time_constant);
  // AT*PCMD yaw > 0 is clockwise, dronecine's yaw counter-clockwise.
  s_.yaw_rate = lag(s_.yaw_rate, -c.yaw_rate * p_.max_yaw_rate, h, p_.yaw_time_constant);
  s_.yaw = std::remainder(s_.yaw + s_.yaw_rate * h, 2 * 3.14159265358979323846);
  const double vz = lag(s_.velocity.z(), c.vertical_speed * p_.max_vertical_speed, h, p_.vertical_time_constant);

  const double ux = std::sin(s_.roll) * std::cos(s_.pitch), uy = -std::sin(s_.pitch);
  const double uz = std::cos(s_.roll) * std::cos(s_.pitch);
  const Vec3 right(std::cos(s_.yaw), std::sin(s_.yaw), 0), forward(-std::sin(s_.yaw), std::cos(s_.yaw), 0);
  Vec3 a = kGravity * (ux / uz * right + uy / uz * forward);
  a.head<2>() -= p_.drag * s_.velocity.head<2>();
  if (p_.gust_stddev > 0) {
    // Ornstein-Uhlenbeck gusts, horizontal only (the autopilot holds vertical speed).
    const double decay = std::exp(-h / p_.gust_time), kick = p_.gust_stddev * std::sqrt(1 - decay * decay);
    gust_.x() = decay * gust_.x() + kick * gaussian(rng_);
    gust_.y() = decay * gust_.y() + kick * gaussian(rng_);
    a += gust_;
  }
  s_.velocity.head<2>() += a.head<2>() * h;
  s_.velocity.z() = vz;
  s_.position += s_.velocity * h;
  if (s_.position.z() < p_.floor_z) {
    s_.position.z() = p_.floor_z;
    s_.velocity.z() = std::max(0.0, s_.velocity.z());
  }
  const double target = std::clamp(c.gimbal_tilt, p_.gimbal_min, p_.gimbal_max);
  s_.gimbal_tilt += std::clamp(target - s_.gimbal_tilt, -p_.gimbal_rate * h, p_.gimbal_rate * h);
  s_.time += h;
}

dc_drone_state Quadrotor::measured() const {
  dc_drone_state m{};
  m.position = {s_.position.x(), s_.position.y(), s_.position.z()};
  m.velocity = {s_.velocity.x(), s_.velocity.y(), s_.velocity.z()};
  m.roll = s_.roll;
  m.pitch = s_.pitch;
  m.yaw = s_.yaw;
  m.yaw_rate = s_.yaw_rate;
  return m;
}

}  // namespace dronecine::sim
