#include "director/director.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/error.hpp"
#include "orientation/feasible_orientation.hpp"
#include "safety/prediction.hpp"
#include "toric/drone_toric_space.hpp"
#include "toric/toric_surface.hpp"

namespace dronecine::director {

namespace {


bool finite_state(const DroneState& s) {
  return geometry::finite(s.position) && geometry::finite(s.velocity) && std::isfinite(s.roll) &&
         std::isfinite(s.pitch) && std::isfinite(s.yaw) && std::isfinite(s.tilt);
}


// The controller's model takes its gimbal interval from the drone's camera model.
control::ControllerSettings controller_settings(const DroneSpec& s) {
  control::ControllerSettings c = s.control;
  c.model.has_gimbal = s.model.tilt.max > s.model.tilt.min;
  c.model.gimbal_min = s.model.tilt.min;
  c.model.gimbal_max = s.model.tilt.max;
  return c;
}

}  // namespace

void validate(const DroneSpec& s) {
  geometry::validate(s.model.camera);
  geometry::validate(s.model.tilt);
  if (!(s.model.safety_distance > 0 && std::isfinite(s.model.safety_distance)))
    fail(Status::InvalidArgument, "safety_distance must be > 0 metres, got ", s.model.safety_distance);
  // Bounded, not only finite: a radius of 1.8e308 squared is infinite and the controller's
  // command became NaN (fuzz finding 2026-12-18, regress/abi/drone_radius_max).
  if (!(s.radius > 0 && s.radius <= kMaxDroneRadius))
    fail(Status::InvalidArgument, "radius must be > 0 and at most ", kMaxDroneRadius, " metres, got ", s.radius);
  if (!(s.limits.max_speed > 0 && std::isfinite(s.limits.max_speed)))
    fail(Status::InvalidArgument, "max_speed must be > 0 m/s, got ", s.limits.max_speed);
  if (!(s.limits.max_acceleration > 0 && std::isfinite(s.limits.max_acceleration)))
    fail(Status::InvalidArgument, "max_acceleration must be > 0 m/s^2, got ", s.limits.max_acceleration);
  if (s.role != Role::Master && s.role != Role::Slave)
    fail(Status::InvalidArgument, "role must be 0 (master) or 1 (slave), got ", static_cast<int>(s.role));
  control::validate(controller_settings(s));
}

Id Director::add_drone(const DroneSpec& spec, const DroneState& initial) {
  validate(spec);
  if (!finite_state(initial)) fail(Status::InvalidArgument, "initial drone state is not finite");
  Drone d;
  d.spec = spec;
  d.state = initial;
  d.hold = initial.position;
  d.out.goal = initial.position;
  d.out.goal_yaw = initial.yaw;
  d.controller = std::make_shared<control::TrackingController>(controller_settings(spec));
  // One master at a time: the first drone is it unless it asks to be a slave.
  if (spec.role == Role::Master && master().index != 0) d.spec.role = Role::Slave;
  return drones_.add(std::move(d));
}

void Director::remove_drone(Id id) { drones_.remove(id); }

void validate(const DirectorSettings& s) {
  const auto positive = [](double v, const char* name, const char* unit) {
    if (!(v > 0 && std::isfinite(v))) fail(Status::InvalidArgument, name, " must be > 0 ", unit, ", got ", v);
  };
  const auto non_negative = [](double v, const char* name, const char* unit) {
    if (!(v >= 0 && std::isfinite(v))) fail(Status::InvalidArgument, name, " must be >= 0 ", unit, ", got ", v);
  };
  positive(s.replan_distance, "replan_distance", "metres");
  non_negative(s.min_replan_interval, "min_replan_interval", "seconds");
  if (!(s.framing_speed_fraction > 0 && s.framing_speed_fraction <= 1))
    fail(Status::InvalidArgument, "framing_speed_fraction must be in (0, 1], got ", s.framing_speed_fraction);
  non_negative(s.end_capture, "end_capture", "metres");
  non_negative(s.exclusion_time, "exclusion_time", "seconds");
  non_negative(s.drone_clearance, "drone_clearance", "metres");
  non_negative(s.fallback_grace, "fallback_grace", "seconds");
  non_negative(s.coordination_tolerance, "coordination_tolerance", "(metres and radians)");
  non_negative(s.drone_prediction, "drone_prediction", "seconds");
  if (!(s.anticipation_horizon >= 0 && s.anticipation_horizon <= 10))
    fail(Status::InvalidArgument, "anticipation_horizon must be in [0, 10] seconds, got ", s.anticipation_horizon);
  non_negative(s.path_check_interval, "path_check_interval", "seconds");
  non_negative(s.fallback_region_margin, "fallback_region_margin", "metres");
  non_negative(s.lead_in_min_distance, "lead_in_min_distance", "metres");
  if (!(s.max_screen_x > 0 && s.max_screen_x <= 1))
    fail(Status::InvalidArgument, "max_screen_x must be in (0, 1], got ", s.max_screen_x);
  if (!(std::abs(s.single_target_screen_y) <= 1))
    fail(Status::InvalidArgument, "single_target_screen_y must be in [-1, 1], got ", s.single_target_screen_y);
  if (!(s.standby_screen_x >= 0 && s.standby_screen_x <= 1))
    fail(Status::InvalidArgument, "standby_screen_x must be in [0, 1], got ", s.standby_screen_x);
  positive(s.frustum_far_clip, "frustum_far_clip", "metres");
  if (s.planner_threads < 1 || s.planner_threads > kMaxPlannerThreads)
    fail(Status::InvalidArgument, "planner_threads must be in [1, ", kMaxPlannerThreads, "], got ", s.planner_threads);
}

Director::~Director() = default;

void Director::set_settings(const DirectorSettings& s) {
  validate(s);
  // Plans in flight would land under other rules: ask them again under the new ones.
  if (workers_ && (s.planner_threads != workers_->threads() || s.synchronous)) stop_workers();
  settings_ = s;
}

void Director::stop_workers() {
  std::vector<PlanOutcome> late;
  // Every job the workers held ends here: dropped from the queue, or finished and not taken.
  plan_stats_.discarded += workers_->stop(late) + static_cast<int64_t>(late.size());
  workers_.reset();
  drones_.for_each([&](Id, Drone& d) {
    if (d.pending_ticket == 0) return;
    d.pending_ticket = 0;
    d.needs_plan = true;
  });
  coord_ticket_ = 0;
  coord_key_.clear();
}

PlanWorkers& Director::workers() {
  if (!workers_) workers_ = std::make_unique<PlanWorkers>(settings_.planner_threads);
  return *workers_;
}

bool Director::wait_for_plans(double timeout_seconds) {
  return !workers_ || workers_->wait_idle(std::chrono::duration<double>(timeout_seconds));
}

Id Director::add_target(const Target& t) {
  if (!geometry::finite(t.position) || !std::isfinite(t.yaw) || !geometry::finite(t.velocity))
    fail(Status::InvalidArgument, "target pose is not finite");
  return targets_.add(t);
}

void Director::remove_target(Id id) { targets_.remove(id); }

void Director::set_target(Id id, const Target& t) {
  Target& dst = targets_.get(id);
  if (!geometry::finite(t.position) || !std::isfinite(t.yaw) || !geometry::finite(t.velocity))
    fail(Status::InvalidArgument, "target {index ", id.index, "} pose is not finite");
  // The pose only: the velocity estimate (anticipation.cpp) lives on across poses.
  dst.position = t.position;
  dst.yaw = t.yaw;
  dst.velocity = t.velocity;
}

void Director::check_view(const ViewRequest& v) const {
  if (v.target_count != 1 && v.target_count != 2)
    fail(Status::InvalidArgument, "target_count must be 1 or 2, got ", v.target_count);
  for (int i = 0; i < v.target_count; ++i) {
    (void)targets_.get(v.targets[i]);  // throws UnknownId naming the target
    if (!(std::abs(v.screen[i].x()) <= 1 && std::abs(v.screen[i].y()) <= 1))
      fail(Status::InvalidArgument, "screen[", i, "] must lie in [-1,1]^2, got (", v.screen[i].x(), ", ", v.screen[i].y(), ")");
  }
  if (v.target_count == 2 && v.targets[0] == v.targets[1])
    fail(Status::InvalidArgument, "the two framed targets are the same target");
  if (!(std::abs(v.phi) <= 1)) fail(Status::InvalidArgument, "phi must be in [-1, 1], got ", v.phi);
  if (!(std::abs(v.theta) <= 1)) fail(Status::InvalidArgument, "theta must be in [-1, 1], got ", v.theta);
  if (!(v.occlusion_weight >= 0 && v.occlusion_weight <= 1))
    fail(Status::InvalidArgument, "occlusion_weight must be in [0, 1], got ", v.occlusion_weight);
  if (!(v.view_tolerance >= 0 && v.view_tolerance <= 2))
    fail(Status::InvalidArgument, "view_tolerance must be in [0, 2] DTS units, got ", v.view_tolerance);
  if (v.target_count == 1 && !(v.distance > 0 && std::isfinite(v.distance)))
    fail(Status::InvalidArgument, "distance must be > 0 metres, got ", v.distance);
}

Vec3 Director::viewpoint(const Drone& d, double horizon) const {
  if (d.assigned_viewpoint) return *d.assigned_viewpoint;
  const ViewRequest& v = d.view;
  const double d_s = d.spec.model.safety_distance;
  const auto predicted = [&](int i) { return Vec3(targets_.get(v.targets[i]).position + horizon * target_velocity(v.targets[i])); };
  if (v.target_count == 1) {
    const Target& t = targets_.get(v.targets[0]);
    // The DTS sphere never comes closer than d_S: a shorter distance is raised to it.
    return toric::dts_to_world(toric::OneTarget{predicted(0), t.yaw, d_s}, {std::max(v.distance, d_s), v.phi, v.theta});
  }
  const auto& cam = d.spec.model.camera;
  const toric::TwoTargets tt{predicted(0), predicted(1), d_s};
  // Targets walking close together make the requested angle unreachable at the safety
  // distance: the framing then widens slightly instead of the step failing.
  const double alpha = std::min(toric::alpha_from_screen(v.screen[0], v.screen[1], cam.fov_h, cam.aspect),
                                0.999 * toric::max_alpha(tt));
  // The roll-aware view angle when one was chosen (framing mode), else the asked one.
  const bool roll_aware = d.view_goal && d.roll_aware_taken && d.mode == Mode::Framing;
  return toric::dts_to_world(tt, {alpha, roll_aware ? d.view_goal->phi : v.phi, roll_aware ? d.view_goal->theta : v.theta});
}

void Director::request_framing(Id id, const ViewRequest& view) {
  Drone& d = drones_.get(id);
  check_view(view);
  d.view = view;
  d.view_goal.reset();
  d.horizon = 0;
  // Two targets at one point now (actors passing through each other) is a moment, not a bad
  // request: the request is taken and held (DC_SAFETY_FRAMING_HELD) until they part.
  const bool held = framed_targets_coincide(d);
  if (!held) (void)viewpoint(d);  // other degenerate target layouts fail here, at request time
  if (held && d.mode != Mode::Framing) d.out.viewpoint = d.state.position;
  d.mode = Mode::Framing;
  d.assigned_viewpoint.reset();
  if (!held) {
    d.sustained_viewpoint_velocity = viewpoint_velocity(d);
    d.horizon = arrival_time(d);  // a new shot: its goal may jump, later ones move smoothly
    update_framing_goal(d, true);  // feasibility is known at request time
  }
  d.frames_targets = true;
  d.needs_plan = true;
  d.out.replans = 0;
  supersede_pending(d);
}

void Director::supersede_pending(Drone& d) {
  // The plan still running for the previous request is never taken up, even if it lands
  // before the step that asks for the new one.
  if (d.pending_ticket == 0) return;
  d.superseded_through = d.pending_ticket;
  d.pending_ticket = 0;
}

void Director::request_sketch(Id id, std::vector<Vec3> points, const ViewRequest* framed) {
  Drone& d = drones_.get(id);
  if (points.size() < 2) fail(Status::InvalidArgument, "a sketch needs at least 2 points, got ", points.size());
  for (size_t i = 0; i < points.size(); ++i)
    if (!geometry::finite(points[i])) fail(Status::InvalidArgument, "sketch point ", i, " is not finite");
  if (framed) {
    check_view(*framed);
    d.view = *framed;
  }
  d.view_goal.reset();
  d.frames_targets = framed != nullptr;
  d.sketch = std::move(points);
  d.mode = Mode::Sketch;
  d.needs_plan = true;
  d.out.replans = 0;
  supersede_pending(d);
}

void Director::request_hold(Id id) {
  Drone& d = drones_.get(id);
  d.mode = Mode::Idle;
  d.hold = d.state.position;
  d.follower.reset();
  d.curve.reset();
  d.path = {};
  d.pending_ticket = 0;  // a plan still running for the last request is dropped when it lands
}

void Director::set_speed_input(Id id, double speed) {
  Drone& d = drones_.get(id);
  if (!std::isfinite(speed)) fail(Status::InvalidArgument, "speed is not finite");
  // Clamped, as the paper clamps the user's input, so the path stays feasible.
  d.speed_input = std::clamp(speed, 0.0, d.spec.limits.max_speed);
}

Id Director::master() const {
  Id m;
  drones_.for_each([&](Id id, const Drone& d) {
    if (m.index == 0 && d.spec.role == Role::Master) m = id;
  });
  return m;
}

void Director::make_master(Id id) {
  Drone& next = drones_.get(id);
  drones_.for_each([](Id, Drone& d) { d.spec.role = Role::Slave; });
  next.spec.role = Role::Master;
  next.out.framing = -1;
  if (!next.assigned_viewpoint) return;
  // A coordinated slave becomes master with the shot it was ready with: its DTS view angle
  // from where it is now, so it keeps that view as the targets move.
  next.assigned_viewpoint.reset();
  const ViewRequest& v = next.view;
  const Vec3 p = next.state.position;
  const double d_s = next.spec.model.safety_distance;
  try {
    if (v.target_count == 1) {
      const Target& t = targets_.get(v.targets[0]);
      const auto c = toric::world_to_dts(toric::OneTarget{t.position, t.yaw, d_s}, p);
      next.view.distance = c.alpha;
      next.view.phi = c.phi;
      next.view.theta = c.theta;
    } else {
      const auto c = toric::world_to_dts(
          toric::TwoTargets{targets_.get(v.targets[0]).position, targets_.get(v.targets[1]).position, d_s}, p);
      next.view.phi = c.phi;
      next.view.theta = c.theta;
    }
  } catch (const Error&) {
    // Too close to a target to express in the DTS: keep the coordinator's view angle.
  }
  next.needs_plan = true;
}

void Director::set_framing_library(framing::FramingLibrary lib) {
  library_ = std::make_shared<const framing::FramingLibrary>(std::move(lib));
  coord_stats_ = {};
  // A coordination running on a worker indexes the old library's framings: drop it.
  coord_ticket_ = 0;
  coord_key_.clear();
  coord_problem_.reset();
  coord_problem_library_.reset();
}

void Director::step(const World& world, double dt, const std::vector<Tracked>& tracked) {
  if (!(dt > 0 && dt <= 1.0)) fail(Status::InvalidArgument, "dt must be in (0, 1] seconds, got ", dt);
  for (size_t i = 0; i < tracked.size(); ++i)
    if (!finite_state(tracked[i].state)) fail(Status::InvalidArgument, "tracked state ", i, " is not finite");
  for (const auto& t : tracked) (void)drones_.get(t.id);  // all ids valid before anything changes
  for (const auto& t : tracked) {
    Drone& d = drones_.get(t.id);
    d.state = t.state;
  }
  estimate_target_velocities(dt);
  receive_plans();
  const auto update = [&](Id id, Drone& d, bool slave) {
    // Synchronous: every drone's overlay is tagged before it is looked at, as always.
    // Asynchronous: never on the engine thread (plans take the overlay's regions by value
    // and tag them on the worker; path checks test the path against the regions directly).
    if (settings_.synchronous) prepare_overlay(world, id, slave);
    update_drone(world, id, d, dt, slave);
  };
  // The master first: the slaves plan around where it films from.
  drones_.for_each([&](Id id, Drone& d) {
    if (d.spec.role == Role::Master) update(id, d, false);
  });
  coordinate_slaves(world);
  drones_.for_each([&](Id id, Drone& d) {
    if (d.spec.role != Role::Master) update(id, d, true);
  });
  // Plans that landed for drones removed, held or re-asked meanwhile.
  plan_stats_.discarded += static_cast<int64_t>(received_.size());
  received_.clear();
  // A coordination not taken up this step was overtaken, or landed while the slaves were not
  // coordinated (no master shot): if it was the awaited one, the next coordination starts afresh.
  for (const auto& o : received_coord_)
    if (o.ticket == coord_ticket_) {
      coord_ticket_ = 0;
      coord_key_.clear();
    }
  received_coord_.clear();
  plan_stats_.pending = 0;
  drones_.for_each([&](Id, const Drone& d) { plan_stats_.pending += d.pending_ticket != 0; });
}

std::vector<roadmap::ConvexRegion> Director::overlay_regions(const World& world, Id self, bool slave) const {
  // The caller's no-fly regions come first and are never dropped; then every other drone (a
  // box of both radii plus a margin about it and where it is heading), slaves also around the
  // master's shot (section 7.3, figure 10), and where moving obstacles will be.
  std::vector<roadmap::ConvexRegion> regions = world.tags->regions();
  if (slave)
    if (auto f = master_frustum_region()) regions.push_back(*f);
  const Drone& me = drones_.get(self);
  drones_.for_each([&](Id other, const Drone& o) {
    if (other == self) return;
    const double h = me.spec.radius + o.spec.radius + settings_.drone_clearance;
    const Vec3 ahead = o.state.position + o.state.velocity * settings_.drone_prediction;
    roadmap::ConvexRegion box;
    for (int axis = 0; axis < 3; ++axis) {
      Vec3 n = Vec3::Zero();
      n[axis] = 1;
      box.planes.push_back({n, std::max(o.state.position[axis], ahead[axis]) + h});
      box.planes.push_back({-n, -(std::min(o.state.position[axis], ahead[axis]) - h)});
    }
    regions.push_back(box);
  });
  safety::Surroundings env;
  env.scene = world.scene;
  for (auto& r : safety::swept_regions(env, safety_.horizon, safety_.margin)) regions.push_back(std::move(r));
  return regions;
}

void Director::prepare_overlay(const World& world, Id self, bool slave) {
  if (!(world.map && world.tags && world.scene)) return;
  if (overlay_map_ != world.map || overlay_.flags_size() != static_cast<size_t>(world.map->node_count())) {
    overlay_ = roadmap::Tags(*world.map);
    overlay_map_ = world.map;
  }
  caller_regions_ = world.tags->regions().size();
  overlay_.set_regions(overlay_regions(world, self, slave));
  overlay_.update(*world.map, world.scene->obstacles());
}

bool Director::path_still_valid(const World& w, Id id, const Drone& d, bool slave) {
  plan::PathValidity validity;
  if (settings_.synchronous) {
    // step tagged the overlay for this drone (prepare_overlay), as the plans use it.
    validity = plan::check_path(plan::PlanInputs{*w.map, overlay_, *w.scene}, d.path);
  } else {
    // Nothing plans on the engine thread: the path alone is tested against the regions, which
    // spares re-tagging the roadmap per drone and check.
    std::vector<roadmap::ConvexRegion> regions = overlay_regions(w, id, slave);
    for (size_t i = 0; i < regions.size(); ++i) regions[i] = roadmap::checked_region(std::move(regions[i]), static_cast<int>(i));
    validity = plan::check_path(*w.map, regions, *w.scene, d.path);
  }
  // Only the part still ahead matters: a moving obstacle behind the drone is no reason to replan.
  if (validity.valid) return true;
  const double done = d.follower ? d.follower->last().closest_u / std::max(1e-9, d.follower->last().length) : 0.0;
  const double bad_at = static_cast<double>(validity.first_bad_segment + 1) / std::max<size_t>(1, d.path.points.size() - 1);
  return bad_at < done;
}

void Director::update_drone(const World& w, Id id, Drone& d, double dt, bool slave) {
  d.out.replanned = false;
  d.out.planning_ms = d.out.smoothing_ms = 0;
  d.out.viewpoint_speed = 0;
  d.out.mode = d.mode;
  d.since_plan += dt;
  for (auto it = d.excluded_framings.begin(); it != d.excluded_framings.end();)
    it = (it->second -= dt) <= 0 ? d.excluded_framings.erase(it) : std::next(it);
  take_landed_plan(id, d);
  d.out.framing_held = d.mode == Mode::Framing && framed_targets_coincide(d);
  if (d.mode == Mode::Framing && !d.out.framing_held) {
    advance_horizon(d, dt);
    update_framing_goal(d, false);
    keep_goal_in_free_space(w, d);
    d.out.viewpoint = viewpoint(d, d.horizon);
    d.out.viewpoint_speed = viewpoint_velocity(d).norm();
    const bool goal_moved = (d.out.viewpoint - d.planned_viewpoint).norm() > settings_.replan_distance &&
                            d.since_plan >= settings_.min_replan_interval;
    if (goal_moved) d.needs_plan = true;
  }
  // A path about to be replaced by a pending plan is not worth re-checking.
  d.since_check += dt;
  const bool check_due = settings_.synchronous || d.since_check >= settings_.path_check_interval;
  if ((d.mode == Mode::Framing || d.mode == Mode::Sketch) && w.map && w.tags && w.scene && !d.path.points.empty() &&
      !d.needs_plan && d.pending_ticket == 0 &&
      d.since_plan >= std::max(settings_.min_replan_interval, d.skip_check_until) && check_due) {
    d.since_check = 0;
    if (!path_still_valid(w, id, d, slave)) d.needs_plan = true;
  }
  // Safety before framing, every step and whether or not a plan is pending: a predicted
  // hazard at the goal (or the drone already inside radius + margin) sends it to a dodge
  // point first; planning waits until the goal is clear again.
  auto env = surroundings_of(w, d);
  env.static_cache = &d.clearance_cache;
  guard(env, d);
  // A held framing (its targets at one point) has no viewpoint to plan to: it plans once they part.
  if (d.needs_plan && !d.dodge && d.mode != Mode::Idle && !d.out.framing_held) request_plan(w, id, d, slave);
  d.out.plan_pending = d.pending_ticket != 0;
  follow(w, d, dt);
  filter_command(env, d, dt);
}

void Director::take_landed_plan(Id id, Drone& d) {
  // An asynchronous plan for this request landed: take it up before deciding anything else.
  for (auto it = received_.begin(); it != received_.end(); ++it)
    if (it->drone == id && it->ticket == d.pending_ticket) {
      d.pending_ticket = 0;
      ++plan_stats_.adopted;
      if (it->error != Status::Ok && !plan_error_)
        plan_error_.emplace(it->error, "the plan for drone {index " + std::to_string(id.index) +
                                           "} failed on a planning worker: " + it->error_message);
      adopt(d, std::move(*it));
      received_.erase(it);
      return;
    }
}

void Director::submit_plan(const World& w, PlanJob job, bool slave) {
  ++plan_stats_.requested;
  PlanSnapshot snap;
  // The obstacles as they are now: the engine thread may move them while the worker plans.
  if (w.scene) snap.scene = std::make_shared<const scene::Scene>(*w.scene);
  if (w.map && w.tags && w.scene) {
    // Without an owner the caller keeps the roadmap alive (World::map_owner): alias, no ownership.
    snap.map = w.map_owner ? w.map_owner : std::shared_ptr<const roadmap::Roadmap>(std::shared_ptr<void>(), w.map);
    snap.caller_regions = w.tags->regions().size();
    snap.regions = overlay_regions(w, job.drone, slave);
  }
  if (workers().submit(std::move(job), std::move(snap))) ++plan_stats_.superseded;
}

void Director::receive_plans() {
  if (!workers_) return;
  workers_->take_finished(received_, received_coord_);
  // A result whose ticket is no longer what its drone waits for was overtaken by a newer
  // request; the others left unwanted at the end of the step are discarded.
  for (auto it = received_.begin(); it != received_.end();) {
    const Drone* d = drones_.contains(it->drone) ? &drones_.get(it->drone) : nullptr;
    if (d && d->pending_ticket != it->ticket && it->ticket <= d->superseded_through) {
      ++plan_stats_.superseded;
      it = received_.erase(it);
    } else {
      ++it;
    }
  }
}

std::optional<Error> Director::take_plan_error() {
  std::optional<Error> e;
  e.swap(plan_error_);
  return e;
}

}  // namespace dronecine::director
