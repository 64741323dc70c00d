#pragma once
// The per-session state machine dc_step drives (paper section 3): for each drone its mode,
// its path and trajectory, replanning when the remaining path would collide with a moving
// obstacle or when the targets moved enough to change the framing goal, and the command
// that steers it along its trajectory.
#include <memory>
#include <optional>
#include <vector>

#include "director/coordination_job.hpp"
#include "director/drone.hpp"
#include "director/plan_job.hpp"
#include "director/plan_workers.hpp"
#include "coordinate/coordinator.hpp"
#include "framing/framing_library.hpp"
#include "plan/planner.hpp"
#include "roadmap/dynamic_tags.hpp"
#include "roadmap/roadmap.hpp"
#include "safety/hazards.hpp"
#include "safety/safety_settings.hpp"
#include "scene/scene.hpp"

namespace dronecine::safety {
struct FilterState;
struct FilterResult;
}  // namespace dronecine::safety

namespace dronecine::director {

struct Target {
  Vec3 position = Vec3::Zero();  // the framed point (head), world frame
  double yaw = 0;                // facing, radians (0 faces +Y)
  Vec3 velocity = Vec3::Zero();  // as given; zero: estimated from the poses (anticipation.cpp)
  // Filtered finite difference of the positions seen at successive steps.
  Vec3 estimated_velocity = Vec3::Zero();
  Vec3 previous_position = Vec3::Zero();
  bool has_previous = false;
};

// A request is called realisable when the zero-roll camera can place its targets within this
// mean screen error (normalised units): 1% of the screen width, about what a viewer notices.
constexpr double kFeasibleResidual = 0.02;

struct DirectorSettings {
  // The framing goal moved this far from the planned viewpoint: plan again (metres). Below
  // it the drone tracks the moving goal directly at the end of its path.
  double replan_distance = 0.75;
  // Replans at most this often (seconds): a target walking steadily would otherwise trigger
  // a plan every frame.
  double min_replan_interval = 0.5;
  // Framing mode cruises at this fraction of the drone's speed limit along its path.
  double framing_speed_fraction = 0.6;
  // Closer than this to the end of the path the drone tracks the live viewpoint (metres).
  double end_capture = 0.3;
  // A slave framing whose plan failed is not assigned again for this long (seconds).
  double exclusion_time = 3.0;
  // Planned paths keep this much air between drones beyond their two radii (metres): the
  // downwash of a quadrotor reaches about a rotor span below and beside it.
  double drone_clearance = 0.5;
  // A path planned without the regions around its start or goal is not re-checked against
  // them for this long (seconds): long enough to fly out instead of replanning from rest.
  double fallback_grace = 2.0;
  // Coordination is redone when a target, the master (metres, radians) or the set of drones
  // changed by more than this since the last assignment; below it the assignment stands.
  // 0.1 m is a seventh of replan_distance and 0.1 rad well inside the 12-degree frustum margin,
  // so no decision the coordinator makes can change in between.
  double coordination_tolerance = 0.1;
  // Other drones' planning boxes also cover where they will be this many seconds on at their
  // current velocity: a slave does not plan through the master's next second.
  double drone_prediction = 1.0;
  // Replans start from the drone's motion: the curve begins with its measured velocity and
  // the acceleration its attitude gives, and key points behind it are skipped where a free
  // line reaches the next (plan_job.cpp). Off by default: it halves the tracking error and
  // removes the full-tilt braking after replans, but in the sample scenarios the drone then
  // reaches its moving viewpoint later and the framing error rises (docs/trajectory.md).
  bool plan_from_motion = false;
  // Anticipation (anticipation.cpp): a framing goal is planned for the targets predicted from
  // their velocities over the time the drone needs to meet its moving viewpoint (0 when it
  // cannot, and shortened where the prediction leaves free space), at most this many seconds
  // ahead; 0 (the default) plans for where they are. 2 s is the value measured (a drone
  // crosses half the studio at framing cruise in that time; walkers seldom keep a heading much
  // longer). Off by default: with it and view_tolerance 0.3 on, the emulated default flight's
  // pitch saturates on 81 of 376 ticks (40 without; Fly.*, limit 47), a replan's path leaving
  // 35 degrees off the flight turns the reference velocity 0.69 m/s in a frame, and
  // run_stop_turn's master holds its shot worse than with the defaults (62% against 77% of
  // held ticks within 0.1; docs/benchmarks.md, "Held framing", 2026-12-25 s7).
  double anticipation_horizon = 0.0;
  // A fallback plan (section 6.1's regions are blocking it) drops the director's own regions
  // that come within two drone radii plus this much air of its start or goal (metres): the
  // drone is already inside them or has to end next to them, and half a metre is the
  // clearance above. The caller's regions are never dropped.
  double fallback_region_margin = 0.5;
  // A sketch starting closer than this to the drone needs no lead-in path (metres): the
  // smoother merges key points that close anyway.
  double lead_in_min_distance = 0.05;
  // Screen layouts the coordinator gives slaves (normalised screen units, section 7.1).
  // Two-target framings keep each target within this |x|: nearer the edge the body is cut.
  double max_screen_x = 0.9;
  // One-target framings put the head this far above the centre (headroom).
  double single_target_screen_y = 0.15;
  // A slave standing by outside the shot keeps two targets at -x and +x (one: head as above).
  double standby_screen_x = 0.3;
  // The master's shot, as a region the slaves plan around, ends this far away (metres):
  // beyond the studio's size tagging would only block the roadmap.
  double frustum_far_clip = 40.0;
  // Planning off the engine thread (DESIGN.md, C ABI): false plans and smooths on worker
  // threads from a snapshot while dc_step keeps flying the current curve (the safety layer
  // on); true plans inside step, bit for bit as before, for tests and deterministic replay.
  bool synchronous = false;
  // Asynchronous mode re-checks a drone's path against its regions and the obstacles at most
  // this often (seconds; the check tests the path's segments and portals directly, no
  // re-tagging); in between, the safety layer (escape, dodge, filter) guards the drone as in
  // every step. 0.1 s is 3 frames at 30 Hz, and a replan takes longer than that to land
  // anyway. Synchronous mode checks every step on the tagged overlay, as before.
  double path_check_interval = 0.1;
  // Worker threads for asynchronous plans: one keeps planning off the frame without taking
  // a second core from the engine; more help only when several drones replan at once.
  int planner_threads = 1;
};
void validate(const DirectorSettings& s);
// More threads than this only queue for the same cores.
constexpr int kMaxPlannerThreads = 16;

struct Tracked {
  Id id;
  DroneState state;
};

class Director {
 public:
  Id add_drone(const DroneSpec& spec, const DroneState& initial);
  void remove_drone(Id id);
  Drone& drone(Id id) { return drones_.get(id); }
  const Drone& drone(Id id) const { return drones_.get(id); }
  int drone_count() const { return drones_.count(); }
  bool has_drone(Id id) const { return drones_.contains(id); }

  Id add_target(const Target& t);
  void remove_target(Id id);
  void set_target(Id id, const Target& t);
  const Target& target(Id id) const { return targets_.get(id); }
  bool has_target(Id id) const { return targets_.contains(id); }

  void request_framing(Id drone, const ViewRequest& view);
  void request_sketch(Id drone, std::vector<Vec3> points, const ViewRequest* framed);
  void request_hold(Id drone);
  void set_speed_input(Id drone, double speed);
  // Master/slave switch (section 7): the master becomes a slave and `drone` the master.
  void make_master(Id drone);
  Id master() const;

  // Advances every drone by dt with the tracker's states (drones not listed keep their
  // last state). Outputs are in drone index order, as for_each visits them.
  void step(const World& world, double dt, const std::vector<Tracked>& tracked);
  template <typename F>
  void for_each_drone(F&& f) const { drones_.for_each(f); }
  template <typename F>
  void for_each_drone(F&& f) { drones_.for_each(f); }

  const DirectorSettings& settings() const { return settings_; }
  // Validates and applies; a new planner_threads restarts the workers (plans already
  // running finish first, queued ones are asked again by their drones).
  void set_settings(const DirectorSettings& s);
  ~Director();
  const safety::SafetySettings& safety_settings() const { return safety_; }
  void set_safety_settings(const safety::SafetySettings& s);

  struct PlanningStats {
    int64_t requested = 0;   // plans asked for
    int64_t adopted = 0;     // plans whose result a drone took up (found or not)
    int64_t superseded = 0;  // dropped: a newer request of the same drone came first
    int64_t discarded = 0;   // dropped: the drone was removed, held or restarted meanwhile
    int32_t pending = 0;     // drones waiting for a plan now
  };
  const PlanningStats& planning_stats() const { return plan_stats_; }
  // Blocks until the workers hold no queued or running plan or coordination (true), or
  // timeout (false); what finished is taken up by the next step. For tests and repeatable
  // runs of the asynchronous mode (dc_director_wait_for_plans); an engine never calls it.
  bool wait_for_plans(double timeout_seconds);
  // The first error an asynchronous plan threw since the last call (Status::Ok: none),
  // reported by dc_step after its outputs are written.
  std::optional<Error> take_plan_error();

  // Multi-drone coordination (section 7): with a framing library, slaves are assigned
  // framings around the master's targets by min-conflict, then kept by local repair.
  void set_framing_library(framing::FramingLibrary lib);
  const framing::FramingLibrary* framing_library() const { return library_.get(); }
  coordinate::CoordinationSettings& coordination_settings() { return coord_settings_; }
  struct CoordinationStats {
    bool active = false;
    int assignments = 0;        // full min-conflict runs
    int repairs = 0;            // local repairs that changed something
    int last_reassigned = 0;
    int moved = 0;              // problems moved along with the targets (CoordinationProblem::moved), not rebuilt
    double last_ms = 0;         // coordination time in the last step
    int hard_conflicts = 0, soft_conflicts = 0;  // in the current assignment
  };
  const CoordinationStats& coordination_stats() const { return coord_stats_; }
  // Where a view request puts the drone for the targets' current poses.
  // horizon: seconds ahead, the targets predicted from their velocities (anticipation.cpp).
  Vec3 viewpoint(const Drone& d, double horizon = 0) const;
  // The velocity the targets' motion gives the viewpoint now (m/s): the chase's feed-forward.
  Vec3 viewpoint_velocity(const Drone& d) const;
  // The targets' velocity used for prediction: given, else estimated.
  Vec3 target_velocity(Id target) const;

 private:
  void check_view(const ViewRequest& v) const;
  void supersede_pending(Drone& d);
  void update_drone(const World& w, Id id, Drone& d, double dt, bool slave);
  // The overlay the planners read: the caller's regions first (never dropped), then the
  // director's own (other drones, the master's shot, obstacle sweeps). overlay_regions builds
  // the list; prepare_overlay tags it on overlay_, which the director owns.
  std::vector<roadmap::ConvexRegion> overlay_regions(const World& w, Id self, bool slave) const;
  void prepare_overlay(const World& w, Id self, bool slave);
  bool path_still_valid(const World& w, Id id, const Drone& d, bool slave);
  // Planning, in the order a request goes through it (director_motion.cpp, plan_job.cpp).
  PlanJob plan_job(Id id, const Drone& d) const;
  void start_motion(const Drone& d, PlanJob& job) const;
  void request_plan(const World& w, Id id, Drone& d, bool slave);
  void submit_plan(const World& w, PlanJob job, bool slave);
  void receive_plans();
  PlanWorkers& workers();
  // Joins the workers; what they held is counted as discarded and asked for again.
  void stop_workers();
  void take_landed_plan(Id id, Drone& d);
  void adopt(Drone& d, PlanOutcome o);
  void start_follower(Drone& d);
  void follow(const World& w, Drone& d, double dt);
  void orient(Drone& d, const Vec3& eye);
  // The exact orientation for d's view request from eye with the targets at pts, warm-started
  // from memo's last answer (full search on a new request and every kFullSearchFrames).
  orientation::OrientationResult solve_per_frame(OrientationMemo& memo, const Drone& d, const Vec3& eye,
                                                 const std::vector<Vec3>& pts) const;
  // framing_goal.cpp: the roll-aware view angle of a two-target request and its feasibility;
  // cold restarts the search (a new request), else it warm-starts from the last choice.
  void update_framing_goal(Drone& d, bool cold);
  // The two framed targets (now, or where the goal expects them) are too close for the Drone
  // Toric Space to place a camera: the framing is held (director_safety.cpp).
  bool framed_targets_coincide(const Drone& d) const;
  // anticipation.cpp
  void estimate_target_velocities(double dt);
  double arrival_time(const Drone& d) const;
  void advance_horizon(Drone& d, double dt) const;
  void keep_goal_in_free_space(const World& w, Drone& d) const;
  // Coordination (director_coordination.cpp), in the order coordinate_slaves runs it.
  void coordinate_slaves(const World& w);
  std::optional<roadmap::ConvexRegion> master_frustum_region() const;
  std::vector<coordinate::CoordDrone> coordination_drones(std::vector<Id>& ids) const;
  bool coordination_unchanged(const std::vector<Id>& ids, const std::vector<coordinate::CoordDrone>& cds,
                              const Drone& master);
  void apply_coordination(const CoordOutcome& o, const Drone& master);
  // Asynchronous: applies the coordination that landed for these drones and this master
  // (true), drops an overtaken or mismatched one (a new one is then asked for).
  bool take_landed_coordination(const std::vector<Id>& ids, Id master_id, const Drone& master);
  void record_conflicts(const coordinate::CoordinationProblem& problem, const std::vector<int>& assignment,
                        const std::vector<Id>& ids);
  void apply_assignment(const coordinate::CoordinationProblem& problem, const std::vector<int>& assignment,
                        const std::vector<Id>& ids, const Drone& master);
  void take_framing(Drone& d, const coordinate::Candidate& cand, const Drone& master, bool changed);
  void stand_by_outside(Drone& d, const coordinate::Candidate& cand, const Drone& master, bool changed);
  void stand_by_here(Drone& d, bool changed);
  // Safety (director_safety.cpp): what the drone must keep clear of, the predictions that
  // move its goal out of a hazard's way, and the last-line filter on its command.
  safety::Surroundings surroundings_of(const World& w, const Drone& self) const;
  void guard(const safety::Surroundings& env, Drone& d);
  void filter_command(const safety::Surroundings& env, Drone& d, double dt);
  void held_escape(const safety::Surroundings& env, Drone& d, const safety::FilterState& x, safety::FilterResult& res);

  common::SlotMap<Drone> drones_{"drone"};
  common::SlotMap<Target> targets_{"target"};
  plan::Planner planner_;
  DirectorSettings settings_;
  std::shared_ptr<const framing::FramingLibrary> library_;  // shared with coordination jobs
  coordinate::CoordinationSettings coord_settings_;
  CoordinationStats coord_stats_;
  std::vector<double> coord_key_;  // what the last coordination was computed from
  // The last coordination problem applied and the library it indexes (CoordJob::previous).
  std::shared_ptr<const coordinate::CoordinationProblem> coord_problem_;
  std::shared_ptr<const framing::FramingLibrary> coord_problem_library_;
  safety::SafetySettings safety_;
  roadmap::Tags overlay_;                      // the director's own tags (see prepare_overlay)
  const roadmap::Roadmap* overlay_map_ = nullptr;
  size_t caller_regions_ = 0;                  // the first regions of overlay_ are the caller's
  uint64_t plan_tickets_ = 0;                  // last ticket handed to a plan request
  PlanningStats plan_stats_;
  std::vector<PlanOutcome> received_;          // asynchronous plans that landed, taken up this step
  std::vector<CoordOutcome> received_coord_;   // asynchronous coordinations that landed
  uint64_t coord_tickets_ = 0;                 // last ticket handed to a coordination
  uint64_t coord_ticket_ = 0;                  // the coordination awaited from the workers (0: none)
  Id coord_master_;                            // the master it was computed for
  std::optional<Error> plan_error_;
  // Last member, so it is destroyed first: its threads are joined before anything else goes.
  std::unique_ptr<PlanWorkers> workers_;
};

}  // namespace dronecine::director
