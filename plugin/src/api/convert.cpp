#include "api/convert.hpp"

#include "common/error.hpp"

namespace dronecine::api {

control::ControllerSettings to_controller_settings(const dc_controller_settings& s) {
  control::ControllerSettings c;
  c.period = s.period;
  auto& m = c.model;
  m.max_tilt = s.max_tilt;
  m.max_vertical_speed = s.max_vertical_speed;
  m.max_yaw_rate = s.max_yaw_rate;
  m.attitude_time_constant = s.attitude_time_constant;
  m.vertical_time_constant = s.vertical_time_constant;
  m.yaw_time_constant = s.yaw_time_constant;
  m.drag = s.drag;
  if (s.has_gimbal != 0 && s.has_gimbal != 1)
    fail(Status::InvalidArgument, "settings->has_gimbal must be 0 or 1, got ", s.has_gimbal);
  m.has_gimbal = s.has_gimbal == 1;
  m.gimbal_min = s.gimbal_min;
  m.gimbal_max = s.gimbal_max;
  auto& w = c.weights;
  w.position = s.weight_position;
  w.velocity = s.weight_velocity;
  w.tilt = s.weight_tilt;
  w.tilt_command = s.weight_tilt_command;
  w.altitude = s.weight_altitude;
  w.vertical_velocity = s.weight_vertical_velocity;
  w.vertical_command = s.weight_vertical_command;
  w.yaw = s.weight_yaw;
  w.yaw_rate = s.weight_yaw_rate;
  w.yaw_command = s.weight_yaw_command;
  return c;
}

}  // namespace dronecine::api
