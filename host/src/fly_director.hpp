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

// One tick of scenario time t (seconds since Flying began) lasting dt (> 0) seconds.
// drones[k].index is the ScenarioRun drone it is; a drone without a pose this tick is not
// tracked (ScenarioRun keeps its last state) and gets nullopt, which the sequencer turns into
// a hover. Returns one entry per element of `drones`, in the same order.
std::vector<std::optional<hw::Motion>> director_motions(ScenarioRun& run, double t, double dt,
                                                        const std::vector<hw::DroneView>& drones);

// The FlightSequencer's director for `run` (which must outlive it): director_motions() with
// dt the time since its previous call (the first one: since Flying began), at least 1 ms.
hw::Director make_director(ScenarioRun& run);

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
// The link to an emulator on loopback.
hw::LinkConfig loopback_link(const hw::ArDroneEmulator& emulator);

}  // namespace host
