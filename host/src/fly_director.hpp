#pragma once
// The director of `dronecine-host fly`: the same loop as `run` (ScenarioRun over dc_step)
// with the drones external. Each tick of the Flying phase the tracked, latency-compensated
// poses and the drones' own navdata attitude go in as dc_drone_state, and the commands come
// out as hw::Motion for the FlightSequencer, whose safety supervisor has the last word.
// Shared by cmd_fly.cpp and tests/host/fly_test.cpp, so the test flies what the host flies.
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "command.hpp"
#include "dronecine_hw/ardrone_emulator.hpp"
#include "dronecine_hw/ardrone_link.hpp"
#include "dronecine_hw/flight_sequencer.hpp"
#include "dronecine_hw/safety.hpp"
#include "run_loop.hpp"

namespace host {

namespace hw = dronecine::hw;

// The drone's roll and pitch now, for the LQR's tilt state. navdata_demo comes at 15 Hz, so
// its attitude is up to 67 ms old: a delay inside the loop the LQR closes around the 0.15 s
// attitude lag (docs/hardware.md, "the pitch saturation"). Between packets the estimate
// follows the controller's first-order attitude model under the commands sent; each packet
// resets it, advanced from its arrival to now.
class AttitudeEstimator {
 public:
  // max_tilt: rad at command 1 (the configured control:euler_angle_max); tau: s, > 0.
  AttitudeEstimator(double max_tilt, double tau);
  // The roll and pitch commands (fractions, SDK signs) in force from `now` on.
  void commanded(double roll, double pitch, double now);
  // roll, pitch (rad, SDK signs) at `now`, from the link's latest navdata.
  std::pair<double, double> at(const hw::Telemetry& navdata, double now);

 private:
  void advance(double now);
  double max_tilt_, tau_;
  double roll_ = 0, pitch_ = 0, time_ = 0;
  double cmd_roll_ = 0, cmd_pitch_ = 0;
  double packet_ = -1;  // received_at of the navdata packet last used
};

// One tick of scenario time t (seconds since Flying began) lasting dt (> 0) seconds.
// drones[k].index is the ScenarioRun drone it is; a drone without a pose this tick is not
// tracked (ScenarioRun keeps its last state) and gets nullopt, which the sequencer turns into
// a hover. Returns one entry per element of `drones`, in the same order.
std::vector<std::optional<hw::Motion>> director_motions(ScenarioRun& run, double t, double dt,
                                                        const std::vector<hw::DroneView>& drones);

// The FlightSequencer's director for `run` (which must outlive it): director_motions() with
// dt the time since its previous call (the first one: since Flying began), at least 1 ms,
// and each drone's tilt from an AttitudeEstimator on its controller's model.
hw::Director make_director(ScenarioRun& run);

// director_motions() in its two halves, for a caller that must not hold its links while the
// director plans: the drones' states (reads the links' navdata), then, from the commands
// ScenarioRun::step_external() made of them, the motions.
// With `tilt` (one per drone of `run`) the states' roll and pitch are estimated now.
std::vector<std::optional<dc_drone_state>> director_states(ScenarioRun& run, const std::vector<hw::DroneView>& drones,
                                                           std::vector<AttitudeEstimator>* tilt = nullptr);
std::vector<std::optional<hw::Motion>> director_commands(const std::vector<std::optional<dc_command>>& commands,
                                                         const std::vector<hw::DroneView>& drones,
                                                         std::vector<AttitudeEstimator>* tilt = nullptr);
// One estimator per drone of `run`, on its controller's attitude model.
std::vector<AttitudeEstimator> attitude_estimators(ScenarioRun& run);

// The tracked pose and navdata attitude of one drone as the director's dc_drone_state:
// yaw from the body's forward axis (+Y of the body is the camera's view), roll and pitch
// from the drone's navdata when it is valid (the LQR's tilt state; same signs).
dc_drone_state drone_state_of(const hw::DroneView& v);

// The geofence of a flight: the loaded scene's bounds, floor to ceiling.
hw::SafetyConfig fence_from_scene(const Context& ctx);

// Where `fly --emulate` puts emulated drone i: on the floor, spread along x by 1.5 m from
// one metre inside the fence's corner.
Eigen::Vector3d emulator_start(const hw::SafetyConfig& fence, int i);

// Emulated drone i of `fly --emulate` at emulator_start(fence, i), on its own pair of loopback
// ports. It flies the simulator's quadrotor (sim::SimAirframe with the controller's design
// model, as `run` does), or with first_order the emulator's own simpler airframe.
std::unique_ptr<hw::ArDroneEmulator> make_emulator(const hw::SafetyConfig& fence, int i, bool first_order = false);
// The link to an emulator on loopback, configuring `limits` if given.
hw::LinkConfig loopback_link(const hw::ArDroneEmulator& emulator, std::optional<hw::DroneLimits> limits = std::nullopt);

// What drone i of `run` is configured to (AT*CONFIG): its controller's design limits, so the
// LQR's model is what the drone flies; the ceiling is the fence's height above the floor
// (no limit above 5 m, where the fence alone bounds it). A drone beyond the scenario's list
// takes the first drone's settings.
hw::DroneLimits drone_limits(ScenarioRun& run, int i, const hw::SafetyConfig& fence, bool outdoor);

}  // namespace host
