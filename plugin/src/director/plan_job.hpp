#pragma once
// One plan of the director, cut from the drone it is for: a PlanJob copies everything the
// planner and the smoother read from the director's state when the plan is asked for, and
// run_plan turns it into a smoothed curve. Nothing here touches a Drone, so the same code runs
// inside dc_step (synchronous) and on a worker thread with a snapshot of the world.
#include <memory>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "director/drone.hpp"
#include "plan/planner.hpp"
#include "roadmap/dynamic_tags.hpp"
#include "roadmap/roadmap.hpp"
#include "scene/scene.hpp"

namespace dronecine::director {

// What a step reads besides the drones: the static scene with its obstacles, and the
// roadmap with the caller's tags (nullptr: no roadmap, requests then fly straight lines if
// free). The caller's tags are only read: the director plans on its own overlay of them.
struct World {
  const scene::Scene* scene = nullptr;
  const roadmap::Roadmap* map = nullptr;
  const roadmap::Tags* tags = nullptr;
  // Owner of *map: asynchronous plans hold it so a roadmap replaced meanwhile stays alive.
  // Null: the caller keeps *map alive as long as the director.
  std::shared_ptr<const roadmap::Roadmap> map_owner;
};

// What one plan reads: the scene, the roadmap and the overlay tagged for the drone it is
// for, whose first caller_regions regions are the caller's. Inside dc_step (synchronous) the
// overlay is the director's own; on a worker it is the worker's, tagged from the snapshot
// taken when the plan was asked for. map and overlay are null together: no roadmap.
struct PlanWorld {
  const scene::Scene* scene = nullptr;
  const roadmap::Roadmap* map = nullptr;
  roadmap::Tags* overlay = nullptr;  // the planners add reachability tags to it
  size_t caller_regions = 0;
};

struct PlanJob {
  Id drone;
  uint64_t ticket = 0;  // the drone's request this plan answers; a newer one supersedes it
  Mode mode = Mode::Framing;  // Framing or Sketch
  Vec3 start = Vec3::Zero();
  // The drone's motion when the plan was asked for, the curve's start derivatives: a replan
  // in flight continues the flight (|v| <= limits.max_speed, |a| <= limits.max_acceleration).
  Vec3 start_velocity = Vec3::Zero();
  Vec3 start_acceleration = Vec3::Zero();
  roadmap::MotionState motion;
  double radius = 0.35;
  trajectory::DynamicLimits limits;
  // Framing: the viewpoint and the targets as they were when the plan was asked for.
  Vec3 goal = Vec3::Zero();
  int target_count = 1;
  Vec3 target_a = Vec3::Zero(), target_b = Vec3::Zero();
  double target_yaw = 0;
  double safety_distance = 1.0;
  double occlusion_weight = 0.5;
  // Sketch: the user's points.
  std::vector<Vec3> sketch;
  // A coordinated slave's framing (-1: none): excluded for a while if it cannot be reached.
  int framing = -1;
  double fallback_region_margin = 0.5;  // DirectorSettings
  double lead_in_min_distance = 0.05;   // DirectorSettings
};

struct PlanOutcome {
  Id drone;
  uint64_t ticket = 0;
  Vec3 start = Vec3::Zero();
  int framing = -1;
  plan::Path path;        // deduplicated key points
  bool fallback = false;  // planned without the regions around its start or goal
  std::shared_ptr<const trajectory::PiecewiseQuintic> curve;  // null: no curve (failed or < 2 points)
  trajectory::SmoothStatus smooth_status = trajectory::SmoothStatus::NotOptimised;
  bool from_motion = false;  // the curve starts with the job's velocity and acceleration
  double planning_ms = 0, smoothing_ms = 0;
  // A worker's plan that threw: its status and sentence, reported by the step that receives it.
  Status error = Status::Ok;
  std::string error_message;
};

// Plans and smooths a job on w. Writes nothing but the planner's workspaces and the overlay's
// reachability tags; a fallback plan drops regions on a copy of the overlay.
PlanOutcome run_plan(const PlanJob& job, const PlanWorld& w, plan::Planner& planner);

}  // namespace dronecine::director
