#pragma once
// What "safe" means for every drone of a session: the margin kept beyond each drone's radius,
// how far ahead the director predicts obstacles, targets and drones, and how hard the last-line
// filter may brake. docs/safety.md derives the filter from these.
namespace dronecine::safety {

struct SafetySettings {
  // Metres of air kept beyond the drone's radius to everything it knows about. 0.2 m is about
  // the tracking error of the simulated AR.Drone in a 1.5 m/s^2 turn (docs/trajectory.md), so a
  // drone at radius + margin is still outside its radius while the controller settles.
  double margin = 0.2;
  // Seconds over which obstacles, targets and other drones are predicted at constant velocity.
  // 2.5 s covers braking from 2 m/s at 1.5 m/s^2 (1.3 s) plus a replan and the climb-out.
  double horizon = 2.5;
  // Fraction of the tilt-limited acceleration g tan(max_tilt) the filter counts on for braking:
  // the rest absorbs drag-model error and gusts.
  double brake_fraction = 0.7;
  // A target (actor) is kept clear of as a vertical capsule of this radius from its framed
  // point (head) down to the floor (metres).
  double target_radius = 0.3;
  // 0 turns the last-line filter off (diagnostics only: the report then shows raw violations).
  bool filter = true;
};

void validate(const SafetySettings& s);

}  // namespace dronecine::safety
