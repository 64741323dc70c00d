#pragma once
// Flight dynamics behind the emulator. The built-in FirstOrderQuadrotor is enough for the
// protocol to be exercised standalone; the host's simulator quadrotor can implement Airframe
// to replace it.
#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dronecine::hw {

// What the drone's firmware asks of its motors, as fractions of its configured maxima with
// the AR.Drone SDK's signs: roll > 0 banks right, pitch > 0 noses up (backwards),
// gaz > 0 climbs, yaw > 0 turns clockwise seen from above.
struct AirframeCommand {
  bool motors_on = false;
  bool hover = true;  // the firmware's own hover: brake horizontal motion, hold altitude and heading
  double roll = 0, pitch = 0, gaz = 0, yaw = 0;
};

// World frame (Z up, metres); yaw is the conventions.md yaw (0 looks along +Y, CCW positive).
struct AirframeState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double roll = 0, pitch = 0, yaw = 0;  // radians; roll/pitch with the SDK signs above
  bool on_ground = true;
};

// What a PCMD of 1 means: the drone's configured control:euler_angle_max, control_vz_max and
// control_yaw, in SI units.
struct AirframeLimits {
  double max_tilt = 0.21;           // rad
  double max_vertical_speed = 0.7;  // m/s
  double max_yaw_rate = 1.75;       // rad/s
};

// Copies `l` into any airframe's parameters with max_tilt, max_vertical_speed and
// max_yaw_rate fields; throws std::invalid_argument naming `who` unless each is positive.
template <class Params>
void apply_limits(const AirframeLimits& l, Params& p, const char* who) {
  for (double v : {l.max_tilt, l.max_vertical_speed, l.max_yaw_rate})
    if (!std::isfinite(v) || v <= 0)
      throw std::invalid_argument(std::string(who) + ": every limit must be positive, got " + std::to_string(v));
  p.max_tilt = l.max_tilt;
  p.max_vertical_speed = l.max_vertical_speed;
  p.max_yaw_rate = l.max_yaw_rate;
}

class Airframe {
 public:
  virtual ~Airframe() = default;
  virtual void reset(const Eigen::Vector3d& position, double yaw) = 0;
  // The emulator calls this when AT*CONFIG changes a limit; the flight state carries on.
  virtual void set_limits(const AirframeLimits& limits) = 0;
  virtual AirframeLimits limits() const = 0;
  // dt in seconds, > 0; implementations sub-step as they need.
  virtual void step(double dt, const AirframeCommand& cmd) = 0;
  virtual AirframeState state() const = 0;
};

// Parameters default to an AR.Drone 2.0 with its factory configuration.
struct FirstOrderQuadrotorParams {
  double max_tilt = 0.21;          // rad; control:euler_angle_max default (12 degrees)
  double max_vertical_speed = 0.7; // m/s; control:control_vz_max default 700 mm/s
  double max_yaw_rate = 1.75;      // rad/s; control:control_yaw default 100 deg/s
  double tilt_time_constant = 0.15;     // s; attitude loop response
  double vertical_time_constant = 0.3;  // s
  double drag = 0.5;                    // 1/s; linear drag on horizontal velocity
  double hover_brake_time = 0.6;        // s; how fast the firmware's hover cancels drift
  double gravity = 9.81;
  double ground_z = 0.0;  // m; the floor it takes off from and lands on
};

class FirstOrderQuadrotor final : public Airframe {
 public:
  explicit FirstOrderQuadrotor(FirstOrderQuadrotorParams p = {});
  void reset(const Eigen::Vector3d& position, double yaw) override;
  void step(double dt, const AirframeCommand& cmd) override;
  AirframeState state() const override { return s_; }
  void set_limits(const AirframeLimits& limits) override;
  AirframeLimits limits() const override { return {p_.max_tilt, p_.max_vertical_speed, p_.max_yaw_rate}; }

 private:
  void substep(double dt, const AirframeCommand& cmd);
  FirstOrderQuadrotorParams p_;
  AirframeState s_;
};

}  // namespace dronecine::hw
