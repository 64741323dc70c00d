#pragma once
// LQR trajectory tracking for an AR.Drone 2.0-like quadrotor (section 6.4, after Fleureau et
// al. 2016). The drone's own autopilot takes the AR.Drone inputs, each in [-1, 1]:
//   roll   > 0: tilt right (right side down), accelerating towards the camera's right;
//   pitch  > 0: nose up, accelerating backwards (the AR.Drone's AT*PCMD sign, forwarded as is);
//   vertical_speed > 0: climb; yaw_rate > 0: turn clockwise seen from above (AT*PCMD's sign,
//   i.e. the opposite of dronecine's counter-clockwise yaw).
// The design model, per horizontal world axis: p' = v, v' = g theta - drag v,
// theta' = (max_tilt u - theta) / tau (first-order attitude response); vertically and in yaw a
// first-order rate response. Gains come from the discrete Riccati equation at the command
// period; the reference's velocity, acceleration and jerk give the feed-forward.
#include <Eigen/Core>

#include "geometry/types.hpp"

namespace dronecine::control {

using geometry::Vec3;

struct QuadrotorModel {
  double max_tilt = 12.0 * geometry::kPi / 180;           // rad; AR.Drone 2.0 indoor default
  double max_vertical_speed = 1.0;                        // m/s; AR.Drone control:control_vz_max
  double max_yaw_rate = 100.0 * geometry::kPi / 180;      // rad/s; AR.Drone control:control_yaw
  double attitude_time_constant = 0.15;                   // s; tilt response of the autopilot
  double vertical_time_constant = 0.3;                    // s
  double yaw_time_constant = 0.2;                         // s
  double drag = 0.5;                                      // 1/s; top speed g tan(max_tilt)/drag ~ 4.2 m/s
  bool has_gimbal = true;
  double gimbal_min = -80.0 * geometry::kPi / 180;         // rad, camera tilt interval
  double gimbal_max = 20.0 * geometry::kPi / 180;
  bool operator==(const QuadrotorModel&) const = default;
};

struct LqrWeights {
  // State costs per unit error squared (m, m/s, rad) against command cost per unit command:
  // tuned so the simulated AR.Drone tracks 1.5 m/s^2 curves within a few centimetres without
  // saturating on small errors.
  double position = 40, velocity = 4, tilt = 0.5, tilt_command = 1;
  double altitude = 20, vertical_velocity = 1, vertical_command = 1;
  double yaw = 10, yaw_rate = 0.5, yaw_command = 1;
  bool operator==(const LqrWeights&) const = default;
};

struct ControllerSettings {
  QuadrotorModel model;
  LqrWeights weights;
  double period = 1.0 / 30;  // s between commands; the AR.Drone's navdata/command rate
  bool operator==(const ControllerSettings&) const = default;
};
void validate(const ControllerSettings& s);

struct DroneState {
  Vec3 position = Vec3::Zero();  // m, world frame
  Vec3 velocity = Vec3::Zero();  // m/s, world frame
  double roll = 0;               // rad, > 0 right side down
  double pitch = 0;              // rad, > 0 nose up
  double yaw = 0;                // rad, dronecine convention (0 looks along +Y, > 0 turns left)
  double yaw_rate = 0;           // rad/s, dronecine convention
};

struct Reference {
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero(), acceleration = Vec3::Zero(), jerk = Vec3::Zero();
  double yaw = 0, yaw_rate = 0;  // dronecine convention
  double gimbal_tilt = 0;        // rad, > 0 looks up
};

struct Command {
  double roll = 0, pitch = 0, vertical_speed = 0, yaw_rate = 0;  // AR.Drone inputs, [-1, 1]
  double gimbal_tilt = 0;  // rad, within the model's gimbal interval (0 without gimbal)
};

class TrackingController {
 public:
  explicit TrackingController(const ControllerSettings& s);
  Command command(const DroneState& state, const Reference& ref) const;

  const Eigen::RowVector3d& horizontal_gain() const { return k_xy_; }
  const Eigen::RowVector2d& vertical_gain() const { return k_z_; }
  const Eigen::RowVector2d& yaw_gain() const { return k_yaw_; }
  const ControllerSettings& settings() const { return s_; }

 private:
  ControllerSettings s_;
  Eigen::RowVector3d k_xy_;
  Eigen::RowVector2d k_z_, k_yaw_;
};

// Horizontal acceleration (world) a level-holding drone gets from roll and pitch angles.
Vec3 tilt_acceleration(double roll, double pitch, double yaw);

}  // namespace dronecine::control
