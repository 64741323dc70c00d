#pragma once
// The host's simulated quadrotor behind the AR.Drone emulator (hw::Airframe), so a loopback
// flight (`fly --emulate`, tests/host/fly_test) flies the same physics as `run`: attitude,
// vertical and yaw lags, drag and gusts of sim::Quadrotor. What the quadrotor does not model
// is added here: resting on the ground, the firmware's hover (brake to a stop, hold altitude
// and heading) and falling with the motors cut.
#include "dronecine_hw/airframe.hpp"
#include "quadrotor.hpp"

namespace dronecine::sim {

class SimAirframe final : public hw::Airframe {
 public:
  // params.floor_z is the ground.
  explicit SimAirframe(QuadrotorParams params);
  void reset(const Eigen::Vector3d& position, double yaw) override;
  void step(double dt, const hw::AirframeCommand& cmd) override;
  hw::AirframeState state() const override;
  void set_limits(const hw::AirframeLimits& limits) override;
  hw::AirframeLimits limits() const override { return {p_.max_tilt, p_.max_vertical_speed, p_.max_yaw_rate}; }

 private:
  void substep(double dt, const hw::AirframeCommand& cmd);
  bool on_ground() const;
  QuadrotorParams p_;
  Quadrotor quad_;
  double pending_ = 0;  // s not yet integrated (less than one quadrotor step)
};

}  // namespace dronecine::sim
