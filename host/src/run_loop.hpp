#pragma once
// A scenario run: the director loop of the reference host. Each tick the actors and scripted
// obstacles move, the timeline's requests fire, the tracked drone states go into dc_step,
// and the commands come back out to the drones (the simulator here; `fly` sends them to
// real AR.Drones). Everything is recorded for the outputs.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "held_framing.hpp"
#include "render.hpp"
#include "sample_log.hpp"
#include "scenario.hpp"
#include "sim/quadrotor.hpp"
#include "sim/scripted.hpp"

namespace host {

namespace sim = dronecine::sim;

// Plans kept per drone for the top view: an hour of replanning drawn at once is unreadable
// and would grow the run's memory without bound.
constexpr size_t kDrawnPlans = 24;

struct RunDrone {
  std::string name;
  dc_drone_id id{};
  dc_drone_settings settings{};
  std::unique_ptr<sim::Quadrotor> quad;       // simulated drones only
  dc_drone_state state{};                     // the latest measured state (simulator or tracker)
  double gimbal_tilt = 0;
  bool tracked = true;                        // external drones: a pose arrived this tick
  SampleLog samples;                          // bounded: see sample_log.hpp
  HeldFramingTally held;                      // the run's settle time is set before the first tick
  std::vector<std::vector<dc_vec3>> paths;    // the latest kDrawnPlans planned polylines (all when keeping history)
  std::vector<std::vector<dc_vec3>> curves;   // the latest kDrawnPlans smoothed trajectories (sampled)
  std::vector<dc_vec3> curve;                 // the current one, for tracking error
  int32_t last_plan_status = DC_PLAN_EXACT;   // failures are explained once per change
  std::vector<int> framed_targets;            // indices into RunTarget of the current request
  std::vector<dc_vec2> framed_screen;
  std::string request;           // the current framing request, named for warnings
  bool warned_infeasible = false;
  // The targets moving the viewpoint faster than the drone can fly (dc_drone_output's
  // viewpoint_speed over max_speed): since when (-1: not now), warned for this request, and
  // the run's total seconds (report.json).
  double outpaced_since = -1;
  bool warned_outpaced = false;
  double outpaced_s = 0;
  bool framing_held = false;     // the framed targets coincide (DC_SAFETY_FRAMING_HELD): warned on each start
};
// Seconds the viewpoint must outpace the drone before the run warns: a turn of the pair
// swings the viewpoint fast for a moment without the drone losing the shot.
constexpr double kOutpacedWarnTime = 0.5;

struct RunTarget {
  std::string name;
  dc_target_id id{};
  sim::TargetTrack track;
  double yaw = 0;
  Thinned<dc_vec3> path;  // sampled head positions (thinned in long runs)
};

struct TimelineEvent {
  double t = 0;
  nlohmann::json what;
  bool done = false;
};

struct ShotRequest {
  double t = 0;
  std::string name;
};

class ScenarioRun {
 public:
  // simulate: the drones are the simulator's quadrotors; otherwise they are external (real
  // or emulated AR.Drones) and step_external() supplies their states.
  ScenarioRun(const Context& ctx, const Scenario& sc, bool quiet, bool simulate = true);
  // Advances one tick of dt seconds (simulated drones).
  void tick();
  // External drones: their tracked states (nullopt: not tracked this tick) in, commands out
  // (nullopt: hover), for a tick of dt seconds ending at scenario time t.
  std::vector<std::optional<dc_command>> step_external(double t, double dt, const std::vector<std::optional<dc_drone_state>>& states);
  bool finished() const { return t_ >= duration_ - 1e-9; }
  // Waits for the director's workers before every dc_step (--planning lockstep): each plan
  // lands in the step after the one that asked for it, so asynchronous runs repeat exactly.
  void set_lockstep(bool on) { lockstep_ = on; }
  double time() const { return t_; }
  double dt() const { return dt_; }

  std::vector<RunDrone>& drones() { return drones_; }
  std::vector<RunTarget>& targets() { return targets_; }
  const std::vector<ShotRequest>& shots() const { return shots_; }
  // Camera of drone i as flown now, and the actors and other drones as props.
  ShotCamera camera_of(int i, int width, int height) const;
  std::vector<Prop> props_for(int i) const;
  uint64_t trajectory_hash() const { return hash_; }
  double roadmap_ms() const { return roadmap_ms_; }
  std::string roadmap_summary() const { return roadmap_summary_; }
  int obstacle_count() const { return static_cast<int>(obstacles_.size()); }
  const nlohmann::json& doc() const { return sc_.doc; }
  const Scenario& scenario() const { return sc_; }
  const std::vector<RunDrone>& drones() const { return drones_; }
  const std::vector<RunTarget>& targets() const { return targets_; }
  // The scripted obstacles at time t, for renderers that keep their own scene context.
  std::vector<dc_obstacle_desc> obstacles_at(double t) const;

 private:
  void load_roadmap(bool quiet);
  void load_targets();
  void load_obstacles();
  void load_drones();
  void fire(const nlohmann::json& e);
  dc_view_request view_from(const nlohmann::json& j, RunDrone& d);
  void record(int i, const dc_drone_output& out);
  void move_world(double t);
  std::vector<dc_obstacle_id> obstacle_ids() const;  // in the scenario's order
  std::vector<dc_drone_output> director_step(double dt);

  const Context& ctx_;
  const Scenario& sc_;
  bool simulate_ = true;
  bool lockstep_ = false;
  double t_ = 0, dt_ = 1.0 / 30, duration_ = 20;
  double floor_z_ = 0;
  std::vector<RunDrone> drones_;
  std::vector<RunTarget> targets_;
  std::vector<std::pair<dc_obstacle_id, sim::ScriptedObstacle>> obstacles_;
  std::vector<TimelineEvent> timeline_;
  std::vector<ShotRequest> shots_;
  uint64_t hash_ = 1469598103934665603ull;
  double roadmap_ms_ = 0;
  std::string roadmap_summary_;
};

int find_drone(const std::vector<RunDrone>& drones, const std::string& name);
int find_target(const std::vector<RunTarget>& targets, const std::string& name);

}  // namespace host
