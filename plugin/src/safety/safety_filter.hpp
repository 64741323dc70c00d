#pragma once
// The last-line safety filter between the controller and the drone (docs/safety.md). It
// changes the controller's command as little as possible (least squares in command units) so
// that, for every hazard, the drone's closing speed after the autopilot's response time is one
// it can still brake from before its clearance reaches radius + margin: a discrete
// control-barrier-function condition on the braking distance. Where no command within the
// drone's limits meets every condition, it meets them with the least uniform relaxation and
// never makes any one condition worse than the controller's command did.
#include <vector>

#include "control/tracking_controller.hpp"
#include "safety/hazards.hpp"

namespace dronecine::safety {

struct FilterState {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double yaw = 0;  // rad, dronecine convention (0 looks along +Y)
  // The measured attitude as a world-frame tilt (rad): x, y such that the airframe accelerates
  // by about g * tilt (less drag) horizontally; z unused. The autopilot takes attitude_time_constant
  // to turn it towards a new command, so what the drone is doing now matters for the next 0.2 s.
  Vec3 tilt = Vec3::Zero();
};
// Where the airframe's design model puts the drone t seconds ahead with a zero command held:
// its velocity decaying with drag, its measured tilt relaxing to level (so it still accelerates
// as it leans now for about attitude_time_constant), its vertical speed relaxing to 0.
Vec3 coasting(const FilterState& x, const control::QuadrotorModel& m, double t);
// The same with the world-frame command u (safety::command_vector) held from now: the tilt
// relaxing from the measured one to max_tilt u, the vertical speed to max_vertical_speed u_z.
Vec3 held_flight(const FilterState& x, const control::QuadrotorModel& m, const Vec3& u, double t);
// The world-frame tilt of an attitude (roll > 0 right side down, pitch > 0 nose up) at `yaw`.
Vec3 world_tilt(double roll, double pitch, double yaw);

struct FilterResult {
  control::Command command;
  bool changed = false;       // the controller's command was modified
  double worst_excess = 0;    // m/s: largest closing speed above a condition after filtering (0: all met)
  double worst_before = 0;    // the same for the controller's command
  int conditions = 0;         // hazards that gave a condition
  // The exact solver's work (diagnostics, tests): projections asked for, of which proved
  // infeasible by a certificate and enumerated over every row set, and row-set candidates
  // looked at by the others.
  int projections = 0, certified_infeasible = 0, enumerated = 0, candidates = 0;
};

// One condition per hazard: g . u >= b (u the world-frame command: horizontal tilt fractions and
// vertical speed fraction). Exposed for tests and diagnostics.
struct Condition {
  Vec3 g;
  double b;
};
std::vector<Condition> conditions(const FilterState& x, const control::QuadrotorModel& m, double period, double radius,
                                  const std::vector<Hazard>& hazards, const SafetySettings& s);
// Command <-> world-frame command vector u.
Vec3 command_vector(const control::Command& c, double yaw);
control::Command with_vector(control::Command c, const Vec3& u, double yaw);

// While the filter binds it owns the yaw: the framing's yaw turning the body's tilt box away
// from an escape (stress seed 1 episode 405: 1 rad in 0.8 s) costs up to 1 - 1/sqrt 2 of the
// tilt along it. The yaw-rate command (AR.Drone sign) that turns the body towards the box's
// diagonal nearest condition direction g; 0 for a vertical g.
double escape_yaw_rate(const Vec3& g, double yaw, const control::QuadrotorModel& m);

FilterResult filter_command(const FilterState& x, const control::Command& wanted, const control::QuadrotorModel& m,
                            double period, double radius, const std::vector<Hazard>& hazards, const SafetySettings& s);

// The distance the filter's brake needs from closing speed c (m/s) with reaction time tau (s)
// and deceleration a (m/s^2): c tau + c^2 / (2 a). Its inverse is the closing speed allowed
// with `room` metres left.
double allowed_closing_speed(double room, double tau, double a);

}  // namespace dronecine::safety
