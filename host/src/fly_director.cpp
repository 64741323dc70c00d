#include "fly_director.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "sim/sim_airframe.hpp"

namespace host {

dc_drone_state drone_state_of(const hw::DroneView& v) {
  dc_drone_state st{};
  if (!v.pose) return st;
  st.position = {v.pose->position.x(), v.pose->position.y(), v.pose->position.z()};
  st.velocity = {v.pose->velocity.x(), v.pose->velocity.y(), v.pose->velocity.z()};
  const Eigen::Vector3d fwd = v.pose->orientation * Eigen::Vector3d::UnitY();
  st.yaw = std::atan2(-fwd.x(), fwd.y());
  if (v.link && v.link->telemetry().valid) {
    st.roll = v.link->telemetry().roll;
    st.pitch = v.link->telemetry().pitch;
  }
  return st;
}

// dc_command already carries AT*PCMD's signs, so it is forwarded as is.
std::vector<std::optional<hw::Motion>> director_motions(ScenarioRun& run, double t, double dt,
                                                        const std::vector<hw::DroneView>& drones) {
  std::vector<std::optional<dc_drone_state>> states(run.drones().size());
  for (const auto& v : drones) {
    if (v.index < 0 || v.index >= static_cast<int>(states.size()) || !v.pose) continue;
    states[v.index] = drone_state_of(v);
  }
  const auto commands = run.step_external(t, dt, states);
  std::vector<std::optional<hw::Motion>> out(drones.size());
  for (size_t k = 0; k < drones.size(); ++k) {
    const int i = drones[k].index;
    if (i < 0 || i >= static_cast<int>(commands.size()) || !commands[i]) continue;
    const dc_command& c = *commands[i];
    out[k] = hw::Motion{c.roll, c.pitch, c.vertical_speed, c.yaw_rate};
  }
  return out;
}

hw::Director make_director(ScenarioRun& run) {
  return [&run, last_t = 0.0](double t, const std::vector<hw::DroneView>& d) mutable {
    const double dt = std::max(1e-3, t - last_t);
    last_t = t;
    return director_motions(run, t, dt, d);
  };
}

hw::SafetyConfig fence_from_scene(const Context& ctx) {
  dc_scene_info info{};
  info.size = sizeof info;
  ctx.check(dc_scene_get_info(ctx.get(), &info), "dc_scene_get_info");
  hw::SafetyConfig c;
  c.geofence.min = {info.bounds_min.x, info.bounds_min.y, info.floor_z};
  c.geofence.max = {info.bounds_max.x, info.bounds_max.y, info.ceiling_z};
  return c;
}

Eigen::Vector3d emulator_start(const hw::SafetyConfig& fence, int i) {
  return fence.geofence.min + Eigen::Vector3d(1.0 + 1.5 * i, 1.0, 0);
}

std::unique_ptr<hw::ArDroneEmulator> make_emulator(const hw::SafetyConfig& fence, int i, bool first_order) {
  hw::EmulatorConfig ec;
  ec.start_position = emulator_start(fence, i);
  if (first_order) return std::make_unique<hw::ArDroneEmulator>(ec);
  // The quadrotor's lags and drag are the controller's design model, as in `run`; its limits
  // are those of the emulated AR.Drone's factory configuration (12 deg, 0.7 m/s, 100 deg/s),
  // which the controller does not know exactly, as with a real drone.
  const hw::FirstOrderQuadrotorParams factory;
  auto params = dronecine::sim::params_from(dc_default_controller_settings());
  params.max_tilt = factory.max_tilt;
  params.max_vertical_speed = factory.max_vertical_speed;
  params.max_yaw_rate = factory.max_yaw_rate;
  params.floor_z = ec.start_position.z();
  return std::make_unique<hw::ArDroneEmulator>(ec, std::make_unique<dronecine::sim::SimAirframe>(params));
}

hw::LinkConfig loopback_link(const hw::ArDroneEmulator& emulator) {
  hw::LinkConfig lc;
  lc.drone_ip = lc.local_ip = "127.0.0.1";
  lc.at_port = emulator.at_port();
  lc.navdata_port = emulator.navdata_port();
  return lc;
}

}  // namespace host
