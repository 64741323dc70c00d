#pragma once
// The director's view of one drone: what it is (spec), where the tracker says it is (state),
// what the user asked of it (request) and what it is doing about it (plan, curve, follower).
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "common/slot_map.hpp"
#include "control/tracking_controller.hpp"
#include "director/framing_goal.hpp"
#include "geometry/camera.hpp"
#include "orientation/feasible_orientation.hpp"
#include "plan/path.hpp"
#include "safety/hazards.hpp"
#include "scene/clearance_cache.hpp"
#include "trajectory/follower.hpp"
#include "trajectory/smoother.hpp"

namespace dronecine::director {

using geometry::Vec2;
using geometry::Vec3;
using Id = common::SlotId;

enum class Role : int { Master = 0, Slave = 1 };
enum class Mode : int { Idle = 0, Framing = 1, Sketch = 2 };

// The one source of a drone's defaults (dc_default_drone_settings copies them): an AR.Drone 2.0
// with its fixed 78 deg, 16:9 front camera.
struct DroneSpec {
  // camera, gimbal tilt interval ([0, 0]: fixed camera), safety distance to targets (m)
  geometry::DroneModel model{{78.0 * geometry::kPi / 180, 16.0 / 9.0}, {0.0, 0.0}, 1.0};
  double radius = 0.35;                // metres: hull plus tracking error (paper: < 0.4 m)
  // Speed / acceleration the planner's curves respect. 2 m/s, not DynamicLimits' 3 m/s (the
  // toolkit smoother's default for curves of no particular drone): a drone flying among
  // actors indoors.
  trajectory::DynamicLimits limits{2.0, 1.5};
  // Autopilot response and command scaling (max tilt, vertical speed, yaw rate) and LQR
  // weights; its gimbal interval is taken from model.tilt.
  control::ControllerSettings control;
  Role role = Role::Master;
};
// The largest drone radius validate() accepts: the hull of a large camera drone plus tracking
// error is a few metres; anything beyond is a unit mistake.
constexpr double kMaxDroneRadius = 10.0;
void validate(const DroneSpec& s);

struct DroneState {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double roll = 0, pitch = 0, yaw = 0, tilt = 0;
};

// What a framing request asks: targets, their screen positions, the view angle (phi, theta
// of the DTS) and for one target the distance (the DTS sphere radius).
struct ViewRequest {
  int target_count = 2;
  Id targets[2];
  Vec2 screen[2] = {Vec2(-1.0 / 3, 0), Vec2(1.0 / 3, 0)};
  double distance = 3.0;
  double phi = 0.1, theta = 0.5;
  double occlusion_weight = 0.5;  // w_o of the tau-space metric
  // How far (DTS units) the viewpoint may move from (phi, theta) for the zero-roll camera to
  // place both targets exactly (framing_goal.hpp). 0.3 is a 15% step of theta's range: an
  // apex view stays an apex view, an external one external. Opt-in (0: the paper's
  // viewpoint): with 0.3 and anticipation 2 s the default master holds its shot within 0.1 on
  // 93% of held ticks instead of 33%, but not every shot is held better (run_stop_turn's
  // master 62% against 77%) and anticipation makes the emulated flight's pitch saturate
  // twice as often: docs/benchmarks.md, "Held framing".
  double view_tolerance = 0.0;
};

// AR.Drone 2.0-shaped command: fractions in [-1, 1], plus the gimbal tilt (radians).
struct Command {
  double roll = 0, pitch = 0, vertical_speed = 0, yaw_rate = 0;
  double tilt = 0;
};

struct DroneOutput {
  Command command;
  Mode mode = Mode::Idle;
  plan::PlanStatus plan_status = plan::PlanStatus::NoPath;
  trajectory::SmoothStatus smooth_status = trajectory::SmoothStatus::NotOptimised;
  bool replanned = false;     // a new path was planned this step
  int replans = 0;            // since the request
  Vec3 goal = Vec3::Zero();   // the reference point the controller tracks, world frame
  Vec3 goal_velocity = Vec3::Zero();
  double goal_yaw = 0, goal_tilt = 0;
  Vec3 viewpoint = Vec3::Zero();  // where the request wants the drone (end of the path)
  double progress = 0;            // fraction of the path's arc length done
  double orientation_residual = 0;  // mean screen error of the framed targets, normalised units
  // Planning and smoothing time of the plan taken up this step (synchronous: spent in this
  // step; asynchronous: spent on a worker, reported when the drone takes the plan up).
  double planning_ms = 0, smoothing_ms = 0;
  bool plan_pending = false;  // a plan runs on a worker; the drone flies its current curve or holds
  int framing = -1;                    // slaves: library framing assigned by the coordinator
  int hard_conflicts = 0, soft_conflicts = 0;  // of the assignment, involving this drone
  // Safety (docs/safety.md): per hazard kind the gap (m, centre to surface) at the tracked
  // position, what the last-line filter and the predictions did this step.
  safety::KindGaps gaps{};
  bool filtered = false;      // the filter changed the controller's command
  bool dodging = false;       // flying to a dodge point: a moving hazard is predicted at its goal
  bool escaping = false;      // inside radius + margin of something: leaving along rising clearance
  bool framing_held = false;  // the two framed targets coincide: the last viewpoint is kept (no DTS)
  int threat_kind = -1;       // safety::HazardKind of the predicted threat, -1 none
  double threat_time = 0;     // s to its predicted arrival within radius + margin + buffer
  bool framing_feasible = true;       // the request is realisable within kFeasibleResidual
  double framing_best_residual = 0;   // best mean screen error found for it, normalised units
  Vec3 asked_viewpoint = Vec3::Zero(); // the DTS point of the asked (phi, theta), same horizon
  double viewpoint_speed = 0;  // m/s: the viewpoint's velocity from the targets' motion, framing mode
};

// An orientation solved every frame for one request (director_motion.cpp, solve_per_frame):
// the last answer is the next frame's warm start while the request (targets and screen
// positions) stays the same; the full search runs when it changes and every few frames.
struct OrientationMemo {
  std::optional<orientation::WarmStart> warm;
  Id targets[2];
  Vec2 screen[2] = {Vec2::Zero(), Vec2::Zero()};
  int target_count = 0;
  int since_full = 0;  // frames since the last full search
  // How the solves went (diagnostics and bench_coordination's counters): closed form exact,
  // warm search taken, and full searches for a new request, on schedule, or after a warm
  // search was refused.
  struct Counts {
    uint64_t solves = 0, exact = 0, warm = 0, full_new = 0, full_scheduled = 0, full_refused = 0;
  } counts;
};

struct Drone {
  DroneSpec spec;
  DroneState state;
  Mode mode = Mode::Idle;
  ViewRequest view;
  bool frames_targets = false;  // sketch mode: keep the view request's targets framed
  std::vector<Vec3> sketch;
  double speed_input = 1.0;     // m/s along sketch paths
  // What is being flown.
  plan::Path path;
  std::shared_ptr<const trajectory::PiecewiseQuintic> curve;
  std::unique_ptr<trajectory::TimeFreeFollower> follower;
  Vec3 planned_viewpoint = Vec3::Zero();
  double since_plan = 1e9;  // seconds since the last plan
  double since_check = 1e9;  // seconds since its path was last checked (asynchronous mode)
  double skip_check_until = 0;  // seconds after a plan during which its validity is not re-checked
  bool needs_plan = false;
  uint64_t pending_ticket = 0;  // the asynchronous plan this drone waits for (0: none)
  uint64_t superseded_through = 0;  // its plans with tickets up to this were overtaken by a newer request
  DroneOutput out;
  std::shared_ptr<const control::TrackingController> controller;
  Vec3 hold = Vec3::Zero();  // idle: where it hovers
  // Slaves: the coordinator's destination for the assigned framing (replaces the DTS
  // viewpoint of the view request).
  std::optional<Vec3> assigned_viewpoint;
  // Slaves: framings whose plan failed, with the seconds before they may be tried again.
  std::map<int, double> excluded_framings;
  bool standing_by = false;  // slaves: the coordinator told it to wait out of everyone's way
  // Safety: while set, the drone flies here instead of its goal (a predicted hazard there, or
  // it is escaping from inside radius + margin).
  std::optional<Vec3> dodge;
  // The filter's held escape (a constant command at the limits) while it keeps more clearance
  // than any command meeting the filter's conditions can (director_safety.cpp).
  std::optional<Vec3> held_escape;
  // Obstacle velocities the current plan's sweeps were made from: when they change, so does
  // where the planner must keep out of, and the drone plans again.
  std::vector<Vec3> predicted_with;
  // Two-target framing: the roll-aware (phi, theta) chosen for the request (framing_goal.hpp),
  // kept as the warm start while the targets move.
  std::optional<ZeroRollView> view_goal;
  // ... and whether the goal is there: only when it leaves less screen error than the asked
  // view (framing_goal.cpp).
  bool roll_aware_taken = false;
  int residual_search_frames = 0;  // frames since the last least-residual search
  // Seconds ahead the goal's targets are predicted (anticipation.cpp): the drone's time to
  // arrive, changed at a bounded rate so the goal never jumps between frames or at a replan.
  double horizon = 0;
  // Following the live viewpoint past the end of the current curve (director_motion.cpp).
  bool chasing = false;
  // The viewpoint's velocity low-passed over about a second: what arrival_time predicts with.
  Vec3 sustained_viewpoint_velocity = Vec3::Zero();
  // The per-frame orientation solves: the camera's at the drone (orient), and the
  // feasibility ones at the roll-aware and at the asked viewpoint (update_framing_goal).
  OrientationMemo camera_memo, goal_memo, asked_memo;
  // The safety layer's static-clearance queries around this drone (exact, see the class).
  // Twelve centres: besides the drone and its lookahead point, the held-escape check samples
  // several candidate flights a second long, which two centres re-gathered every frame
  // (bench_coordination DirectorStep/1/1/0: refreshes 10.5% of queries with 2, 5.2% with 6,
  // 3.5% with 12; docs/benchmarks.md).
  scene::StaticClearanceCache clearance_cache{12};
  // The chase's segment traces (follow), its own memo so they do not evict the safety
  // layer's centres: up to about a metre long (replan_distance past the path's end, plus
  // end_capture), so four centres of StaticClearanceCache::kRadius hold the whole trace.
  scene::StaticClearanceCache trace_cache{4};
};

}  // namespace dronecine::director
