#pragma once
// The paper's qualitative evaluation (section 8): a drone frames two actors from a start
// viewpoint and must reach a goal viewpoint. The path is planned twice on the same roadmap,
// with the tau-space metric (paper 6.1) and with the Euclidean metric (Oskam et al. 2009),
// each smoothed into a C4 trajectory and sampled uniformly along its arc length. At every
// sample the camera is oriented by Algorithm 1 for the goal's screen positions and the three
// framing distances (screen position, size, view angle) are measured against the goal framing
// and against a linear interpolation between the start and goal framings, with the actors'
// visibility. Only the public C header is used. `dronecine-host evaluate` drives this and
// writes the files; tests/host/evaluate_test.cpp checks the result.
#include <string>
#include <vector>

#include "command.hpp"
#include "roadmap_host.hpp"

namespace host {

struct EvaluateOptions {
  RoadmapOptions roadmap;                  // scene, cache, floor, roadmap seed and drone radius
  dc_vec3 actors[2] = {{6.0, 6.0, 1.7}, {8.0, 6.0, 1.7}};  // heads of A and B (metres)
  // DTS viewpoints: alpha in DEGREES (0: the angle between the view rays of `screen`), phi, theta.
  dc_dts_coord start_dts{40.0, 0.1, 0.08};  // external view of B (|theta| < 0.125)
  dc_dts_coord goal_dts{0.0, 0.2, 0.75};    // external-apex view of A (|theta| in (0.625, 0.875])
  dc_vec2 screen[2] = {{-0.33, 0.1}, {0.33, 0.1}};  // the goal's screen positions of A and B
  double safety_distance = 1.0;   // d_S of the Drone Toric Space (metres)
  double occlusion_weight = 0.5;  // w_o of both planners
  double fov_deg = 78.0;          // horizontal FOV (the drone default)
  double aspect = 16.0 / 9.0;
  double tilt_min_deg = -90.0, tilt_max_deg = 90.0;  // gimbal interval of Algorithm 1
  double target_radius = 0.3;     // the sphere whose image is an actor's size (metres)
  int samples = 200;              // samples per path, uniform in arc length (>= 2)
  bool actor_obstacles = true;    // actors are dynamic obstacles: planners fly around them
};

// A framing as measured from a pose: per actor screen position, size and view angle.
struct MeasuredFraming {
  dc_vec3 position{0, 0, 0};
  double yaw = 0, tilt = 0;
  double orientation_error = 0;  // Algorithm 1's mean screen error (normalised units)
  dc_dts_coord dts{0, 0, 0};     // alpha in radians
  dc_framing_spec spec[2]{};     // the framing as a request (screen, size, view angles)
};

struct EvalSample {
  double s = 0;        // fraction of the arc length, [0, 1]
  double arc = 0;      // metres along the curve
  double t = 0;        // seconds on the trajectory
  dc_vec3 position{0, 0, 0};
  double yaw = 0, tilt = 0, orientation_error = 0;
  dc_dts_coord dts{0, 0, 0};            // alpha in radians
  dc_framing_metrics to_goal{};         // distances to the goal framing
  dc_framing_metrics to_linear{};       // distances to the start-goal interpolation at s
  dc_framing_target_metrics actor[2]{}; // per actor, against the goal
  int visible[2] = {0, 0};              // on screen and unoccluded
  int both_visible = 0;
  double clearance = 0;                 // dc_scene_clearance (static mesh and actor obstacles)
  double actor_distance = 0;            // to the nearer actor's head
};

struct EvalSummary {
  // [0] screen position, [1] size, [2] view angle.
  double mean_goal[3] = {0, 0, 0}, max_goal[3] = {0, 0, 0};
  double mean_linear[3] = {0, 0, 0}, max_linear[3] = {0, 0, 0};
  double both_visible = 0;    // fraction of samples
  double min_clearance = 0;   // metres
  double min_actor_distance = 0;
};

struct EvalPath {
  int32_t metric = DC_METRIC_TAU;
  std::string name;                 // "tau-space" or "Euclidean"
  int32_t plan_status = DC_PLAN_NO_PATH;
  double plan_length = 0, plan_cost = 0;
  int32_t plan_expansions = 0;
  std::vector<dc_vec3> plan_points;
  std::vector<dc_portal> plan_portals;
  int32_t smooth_status = -1;
  double length = 0, duration = 0;  // smoothed curve (metres, seconds)
  std::vector<EvalSample> samples;  // empty when no path was found
  EvalSummary summary;
  bool found() const { return !samples.empty(); }
};

struct EvalResult {
  dc_vec3 actors[2]{};
  double actor_yaw[2] = {0, 0};     // A faces B and B faces A
  double goal_alpha = 0, start_alpha = 0;  // radians, as used
  MeasuredFraming start, goal;
  EvalPath paths[2];                // [0] tau-space, [1] Euclidean
  double roadmap_ms = 0;
};

// Loads the scene, builds (or loads) the roadmap, adds the actors and runs the experiment.
// Throws HostError for bad options (e.g. a viewpoint inside geometry is reported by the
// plan status instead). ctx keeps the scene, roadmap and actor obstacles afterwards.
EvalResult run_evaluation(const Context& ctx, const EvaluateOptions& o);

// Writes evaluate.csv, summary.csv, the plots, the top view and the shots into dir; returns
// the files written. ctx must be the one run_evaluation used.
std::vector<std::string> write_evaluation(const Context& ctx, const EvaluateOptions& o, const EvalResult& r,
                                          const std::string& dir);

// The summary table on stdout.
void print_evaluation(const EvaluateOptions& o, const EvalResult& r);

}  // namespace host
