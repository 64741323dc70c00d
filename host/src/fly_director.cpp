#include "fly_director.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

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

AttitudeEstimator::AttitudeEstimator(double max_tilt, double tau) : max_tilt_(max_tilt), tau_(tau) {
  if (!(max_tilt > 0) || !(tau > 0)) throw HostError("AttitudeEstimator: max_tilt and tau must be positive");
}

void AttitudeEstimator::advance(double now) {
  if (now <= time_) return;
  const double keep = std::exp(-(now - time_) / tau_);
  roll_ = cmd_roll_ * max_tilt_ + (roll_ - cmd_roll_ * max_tilt_) * keep;
  pitch_ = cmd_pitch_ * max_tilt_ + (pitch_ - cmd_pitch_ * max_tilt_) * keep;
  time_ = now;
}

void AttitudeEstimator::commanded(double roll, double pitch, double now) {
  advance(now);
  cmd_roll_ = std::clamp(roll, -1.0, 1.0);
  cmd_pitch_ = std::clamp(pitch, -1.0, 1.0);
}

std::pair<double, double> AttitudeEstimator::at(const hw::Telemetry& navdata, double now) {
  if (navdata.valid && navdata.received_at != packet_ && navdata.received_at <= now) {
    packet_ = navdata.received_at;
    roll_ = navdata.roll;
    pitch_ = navdata.pitch;
    time_ = navdata.received_at;
  }
  advance(now);
  return {roll_, pitch_};
}

std::vector<AttitudeEstimator> attitude_estimators(ScenarioRun& run) {
  std::vector<AttitudeEstimator> out;
  for (const auto& d : run.drones()) out.emplace_back(d.settings.control.max_tilt, d.settings.control.attitude_time_constant);
  return out;
}

std::vector<std::optional<dc_drone_state>> director_states(ScenarioRun& run, const std::vector<hw::DroneView>& drones,
                                                           std::vector<AttitudeEstimator>* tilt) {
  std::vector<std::optional<dc_drone_state>> states(run.drones().size());
  for (const auto& v : drones) {
    if (v.index < 0 || v.index >= static_cast<int>(states.size()) || !v.pose) continue;
    dc_drone_state st = drone_state_of(v);
    if (tilt && v.index < static_cast<int>(tilt->size()) && v.link && v.link->telemetry().valid)
      std::tie(st.roll, st.pitch) = (*tilt)[v.index].at(v.link->telemetry(), v.now);
    states[v.index] = st;
  }
  return states;
}

// dc_command already carries AT*PCMD's signs, so it is forwarded as is.
std::vector<std::optional<hw::Motion>> director_commands(const std::vector<std::optional<dc_command>>& commands,
                                                         const std::vector<hw::DroneView>& drones,
                                                         std::vector<AttitudeEstimator>* tilt) {
  std::vector<std::optional<hw::Motion>> out(drones.size());
  for (size_t k = 0; k < drones.size(); ++k) {
    const int i = drones[k].index;
    const bool known = i >= 0 && i < static_cast<int>(commands.size());
    // A drone left to hover levels out: that is what its estimator should expect.
    if (tilt && i >= 0 && i < static_cast<int>(tilt->size()))
      (*tilt)[i].commanded(known && commands[i] ? commands[i]->roll : 0, known && commands[i] ? commands[i]->pitch : 0,
                           drones[k].now);
    if (!known || !commands[i]) continue;
    const dc_command& c = *commands[i];
    out[k] = hw::Motion{c.roll, c.pitch, c.vertical_speed, c.yaw_rate};
  }
  return out;
}

std::vector<std::optional<hw::Motion>> director_motions(ScenarioRun& run, double t, double dt,
                                                        const std::vector<hw::DroneView>& drones) {
  return director_commands(run.step_external(t, dt, director_states(run, drones)), drones);
}

hw::Director make_director(ScenarioRun& run) {
  return [&run, last_t = 0.0, tilt = attitude_estimators(run)](double t, const std::vector<hw::DroneView>& d) mutable {
    const double dt = std::max(1e-3, t - last_t);
    last_t = t;
    return director_commands(run.step_external(t, dt, director_states(run, d, &tilt)), d, &tilt);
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
  // The quadrotor's lags and drag are the controller's design model, as in `run`. Its limits
  // start at the AR.Drone's factory configuration (the emulator sets them) until the link
  // configures them with AT*CONFIG, as on a real drone.
  auto params = dronecine::sim::params_from(dc_default_controller_settings());
  params.floor_z = ec.start_position.z();
  return std::make_unique<hw::ArDroneEmulator>(ec, std::make_unique<dronecine::sim::SimAirframe>(params));
}

hw::DroneLimits drone_limits(ScenarioRun& run, int i, const hw::SafetyConfig& fence, bool outdoor) {
  if (run.drones().empty()) throw HostError("drone_limits: the scenario has no drones");
  const auto& c = run.drones()[i >= 0 && i < static_cast<int>(run.drones().size()) ? i : 0].settings.control;
  hw::DroneLimits l;
  l.max_tilt = c.max_tilt;
  l.max_vertical_speed = c.max_vertical_speed;
  l.max_yaw_rate = c.max_yaw_rate;
  const double height = fence.geofence.max.z() - fence.geofence.min.z();
  l.altitude_max = height > hw::kAltitudeRange[1] ? hw::kAltitudeUnlimited : std::max(hw::kAltitudeRange[0], height);
  l.outdoor = outdoor;
  try {
    hw::validate(l);
  } catch (const std::invalid_argument& e) {
    throw HostError("drone " + std::to_string(i) + "'s controller limits cannot be configured on an AR.Drone: " + e.what());
  }
  return l;
}

hw::LinkConfig loopback_link(const hw::ArDroneEmulator& emulator, std::optional<hw::DroneLimits> limits) {
  hw::LinkConfig lc;
  lc.limits = limits;
  lc.drone_ip = lc.local_ip = "127.0.0.1";
  lc.at_port = emulator.at_port();
  lc.navdata_port = emulator.navdata_port();
  return lc;
}

}  // namespace host
