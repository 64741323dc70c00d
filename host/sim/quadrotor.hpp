#pragma once
// Simulated AR.Drone 2.0-like quadrotor: the drone's own autopilot as the host sees it. It
// takes the AR.Drone inputs (dc_command, AT*PCMD signs, each in [-1, 1]) and integrates, at a
// fixed step, a first-order attitude response, thrust that holds altitude (so the tilt gives
// g tan(tilt) of horizontal acceleration), linear drag, a first-order vertical speed and yaw
// rate response, a rate-limited gimbal and optional seeded wind gusts. Deterministic: the
// same inputs and seed give bit-identical states.
#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "dronecine/dronecine.h"

namespace dronecine::sim {

using Vec3 = Eigen::Vector3d;

struct QuadrotorParams {
  double max_tilt = 12.0 * 3.14159265358979323846 / 180;      // rad at command 1
  double max_vertical_speed = 1.0;                            // m/s
  double max_yaw_rate = 100.0 * 3.14159265358979323846 / 180;  // rad/s
  double attitude_time_constant = 0.15;                       // s
  double vertical_time_constant = 0.3;                        // s
  double yaw_time_constant = 0.2;                             // s
  double drag = 0.5;                                          // 1/s
  double gimbal_rate = 1.5;                                   // rad/s, gimbal slew limit
  double gimbal_min = -80.0 * 3.14159265358979323846 / 180;
  double gimbal_max = 20.0 * 3.14159265358979323846 / 180;
  double floor_z = 0;          // m; the drone rests on the floor, never below
  double gust_stddev = 0;      // m/s^2, stationary standard deviation of the wind acceleration
  double gust_time = 1.0;      // s, correlation time of the gusts
  double step = 1.0 / 400;     // s, fixed integration step
  uint64_t seed = 1;
};
// The model the controller is designed on, taken from its settings (the "perfect model" case).
QuadrotorParams params_from(const dc_controller_settings& s);

struct QuadrotorState {
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero();
  double roll = 0, pitch = 0, yaw = 0, yaw_rate = 0;  // rad; roll > 0 right down, pitch > 0 nose up
  double gimbal_tilt = 0;                             // rad
  double time = 0;                                    // s
};

class Quadrotor {
 public:
  explicit Quadrotor(QuadrotorParams p, QuadrotorState initial = {});
  // Holds `command` for `duration` seconds (rounded to whole steps, at least one). Throws
  // std::invalid_argument on a non-finite command; commands beyond [-1, 1] are clamped.
  void advance(const dc_command& command, double duration);
  const QuadrotorState& state() const { return s_; }
  dc_drone_state measured() const;  // what a tracker would report
  const QuadrotorParams& params() const { return p_; }

 private:
  void integrate(const dc_command& c);
  QuadrotorParams p_;
  QuadrotorState s_;
  Vec3 gust_ = Vec3::Zero();
  std::mt19937_64 rng_;
};

}  // namespace dronecine::sim
