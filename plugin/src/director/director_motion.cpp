// The director's motion pipeline for one drone: ask for a plan (run_plan, inline or on a
// worker), take up its curve, follow it time-free, orient the camera with Algorithm 1, and
// the LQR command.
#include <algorithm>
#include <cmath>

#include "director/director.hpp"
#include "orientation/feasible_orientation.hpp"
#include "plan/endpoints.hpp"

namespace dronecine::director {

namespace {

Vec3 capped(const Vec3& v, double limit) { return v.norm() > limit ? Vec3(v * (limit / v.norm())) : v; }

}  // namespace

// The drone's velocity as measured, and the horizontal acceleration its measured attitude
// gives against the model's drag (the controller's own model: a curve that starts with it
// leaves the LQR no tilt error to correct at the replan). Just under the limits the smoother
// requires, so a drone at its cruise is not refused.
void Director::start_motion(const Drone& d, PlanJob& job) const {
  constexpr double kUnderLimit = 0.999;
  job.start_velocity = capped(d.state.velocity, kUnderLimit * d.spec.limits.max_speed);
  Vec3 a = Vec3::Zero();
  if (d.controller) {
    a = control::tilt_acceleration(d.state.roll, d.state.pitch, d.state.yaw) - d.controller->settings().model.drag * d.state.velocity;
    a.z() = 0;
  }
  job.start_acceleration = capped(a, kUnderLimit * d.spec.limits.max_acceleration);
}

PlanJob Director::plan_job(Id id, const Drone& d) const {
  PlanJob job;
  job.drone = id;
  job.mode = d.mode;
  job.start = d.state.position;
  if (settings_.plan_from_motion) start_motion(d, job);
  job.motion.position = d.state.position;
  job.motion.velocity = d.state.velocity;
  job.motion.max_speed = d.spec.limits.max_speed;
  job.motion.max_acceleration = d.spec.limits.max_acceleration;
  job.radius = d.spec.radius;
  job.limits = d.spec.limits;
  job.safety_distance = d.spec.model.safety_distance;
  job.fallback_region_margin = settings_.fallback_region_margin;
  job.lead_in_min_distance = settings_.lead_in_min_distance;
  job.framing = d.assigned_viewpoint ? d.out.framing : -1;
  if (d.mode == Mode::Framing) {
    job.goal = d.out.viewpoint;
    job.target_count = d.view.target_count;
    const Target& a = targets_.get(d.view.targets[0]);
    job.target_a = a.position;
    job.target_yaw = a.yaw;
    job.target_b = d.view.target_count == 2 ? targets_.get(d.view.targets[1]).position : a.position;
    job.occlusion_weight = d.view.occlusion_weight;
  } else {
    job.sketch = d.sketch;
  }
  return job;
}

void Director::request_plan(const World& w, Id id, Drone& d, bool slave) {
  if (d.mode == Mode::Framing) {
    // Plan to where the viewpoint will be when the drone gets there (anticipation.cpp).
    d.out.viewpoint = viewpoint(d, d.horizon);
  }
  PlanJob job = plan_job(id, d);
  job.ticket = ++plan_tickets_;
  d.skip_check_until = 0;
  if (d.mode == Mode::Framing) d.planned_viewpoint = job.goal;
  d.since_plan = 0;
  d.needs_plan = false;
  if (settings_.synchronous) {
    ++plan_stats_.requested;
    ++plan_stats_.adopted;
    PlanWorld pw;
    pw.scene = w.scene;
    if (w.map && w.tags && w.scene) {
      // step tagged the overlay for this drone just before (prepare_overlay).
      pw.map = w.map;
      pw.overlay = &overlay_;
      pw.caller_regions = caller_regions_;
    }
    adopt(d, run_plan(job, pw, planner_));
    return;
  }
  if (d.pending_ticket != 0) d.superseded_through = d.pending_ticket;
  d.pending_ticket = job.ticket;
  submit_plan(w, std::move(job), slave);
}

void Director::adopt(Drone& d, PlanOutcome o) {
  d.out.planning_ms += o.planning_ms;
  d.out.plan_status = o.path.status;
  if (o.fallback) d.skip_check_until = settings_.fallback_grace;  // time to fly out of the regions
  if (!o.path.found()) {
    // Keep flying the previous curve (or holding) and say so; a slave's framing that cannot
    // be reached is left out of the next assignments for a while.
    if (o.framing >= 0) d.excluded_framings[o.framing] = settings_.exclusion_time;
    return;
  }
  d.path = std::move(o.path);
  d.out.replanned = true;
  ++d.out.replans;
  if (!o.curve) {
    d.curve.reset();
    d.follower.reset();
    d.hold = d.path.points.empty() ? o.start : d.path.points.back();
    return;
  }
  d.out.smoothing_ms += o.smoothing_ms;
  d.out.smooth_status = o.smooth_status;
  d.curve = std::move(o.curve);
  start_follower(d);
}

void Director::start_follower(Drone& d) {
  trajectory::FollowSettings fs;
  fs.max_speed = d.spec.limits.max_speed;
  fs.max_acceleration = d.spec.limits.max_acceleration;
  // A drone replanning in flight takes up the new curve at its speed along the curve's start
  // (the curve starts at rest, so its direction is that of a point a little way along);
  // starting the follower at 0 braked the drone at every replan.
  const Vec3 lead = d.curve->evaluate(std::min(0.05, d.curve->duration() / 100)) - d.curve->evaluate(0);
  if (lead.norm() > 0) fs.initial_speed = std::max(0.0, d.state.velocity.dot(lead.normalized()));
  d.follower = std::make_unique<trajectory::TimeFreeFollower>(d.curve, fs);
  d.chasing = false;
}

namespace {

// Frames between full orientation searches while a warm start keeps being taken: a warm
// start cannot see another basin becoming the better one, so at 30 Hz a switch of basin is
// picked up within half a second (the gimbal and yaw take longer than that to follow).
constexpr int kFullSearchFrames = 15;

}  // namespace

orientation::OrientationResult Director::solve_per_frame(OrientationMemo& memo, const Drone& d, const Vec3& eye,
                                                         const std::vector<Vec3>& pts) const {
  const ViewRequest& v = d.view;
  bool same = memo.warm && memo.target_count == v.target_count;
  for (int i = 0; same && i < v.target_count; ++i) same = memo.targets[i] == v.targets[i] && memo.screen[i] == v.screen[i];
  const bool full = !same || memo.since_full + 1 >= kFullSearchFrames;
  const std::span<const Vec2> want(v.screen, static_cast<size_t>(v.target_count));
  auto r = orientation::solve_orientation(eye, pts, want, d.spec.model.camera, d.spec.model.tilt, {}, full ? nullptr : &*memo.warm);
  auto& n = memo.counts;
  ++n.solves;
  if (r.exact) ++n.exact;
  else if (r.warm) ++n.warm;
  else if (!same) ++n.full_new;
  else if (full) ++n.full_scheduled;
  else ++n.full_refused;
  memo.since_full = full ? 0 : memo.since_full + 1;
  memo.warm = orientation::WarmStart{r.orientation, r.mean_screen_error};
  memo.target_count = v.target_count;
  for (int i = 0; i < v.target_count; ++i) {
    memo.targets[i] = v.targets[i];
    memo.screen[i] = v.screen[i];
  }
  return r;
}

void Director::orient(Drone& d, const Vec3& eye) {
  if (d.frames_targets && d.mode != Mode::Idle) {
    std::vector<Vec3> pts;
    for (int i = 0; i < d.view.target_count; ++i) pts.push_back(targets_.get(d.view.targets[i]).position);
    // A target at the eye has no direction: keep the last orientation rather than fail a step.
    for (const auto& p : pts)
      if ((p - eye).norm() < 1e-6) return;
    const auto r = solve_per_frame(d.camera_memo, d, eye, pts);
    d.out.goal_yaw = r.orientation.yaw;
    d.out.goal_tilt = r.orientation.tilt;
    d.out.orientation_residual = r.mean_screen_error;
    return;
  }
  // Nothing to frame: look where the drone is going, camera level.
  const Vec3 v = d.out.goal_velocity;
  if (std::hypot(v.x(), v.y()) > 0.2) d.out.goal_yaw = std::atan2(-v.x(), v.y());
  d.out.goal_tilt = d.spec.model.tilt.clamp(0.0);
}

void Director::follow(const World& w, Drone& d, double dt) {
  control::Reference ref;
  if (d.follower && d.mode != Mode::Idle) {
    const double speed = d.mode == Mode::Framing ? settings_.framing_speed_fraction * d.spec.limits.max_speed : d.speed_input;
    const auto g = d.follower->step(dt, d.state.position, speed, trajectory::FollowInput::Speed);
    ref.position = g.position;
    ref.velocity = g.velocity;
    ref.acceleration = g.acceleration;
    d.out.progress = g.length > 0 ? g.goal_u / g.length : 1.0;
    const bool at_end = g.finished || g.length - g.goal_u < settings_.end_capture;
    // Past the end of its path the drone follows the moving viewpoint directly, but only
    // near the path's end and along a free segment; anything else waits for a new plan.
    const bool chase = d.mode == Mode::Framing && at_end && !d.out.framing_held &&
                       (d.out.viewpoint - d.curve->evaluate(d.curve->duration())).norm() < settings_.replan_distance &&
                       (!w.scene || plan::segment_free(*w.scene, d.out.goal, d.out.viewpoint, d.spec.radius, d.trace_cache));
    if (chase) {
      // The targets keep moving after the path ends: follow the live viewpoint, aiming at
      // where it will be next frame (its velocity as feed-forward), but never faster than the
      // framing cruise: the reference stays as continuous as the path it continues, and the
      // safety layer is not handed a faster drone than planning would give it. Measured:
      // closing at the cruise on top of the viewpoint's speed (up to max_speed) held no shot
      // better and looped_bvh's worse (81% -> 74% within 0.1; docs/benchmarks.md).
      const Vec3 ff = viewpoint_velocity(d);
      const Vec3 want = d.out.viewpoint + ff * dt - d.out.goal;
      const double step = d.spec.limits.max_speed * settings_.framing_speed_fraction * dt;
      const Vec3 move = want.norm() > step ? Vec3(want.normalized() * step) : want;
      ref.position = d.out.goal + move;
      Vec3 vel = want.norm() > step ? Vec3(move / dt) : ff;
      if (vel.norm() > step / dt) vel *= (step / dt) / vel.norm();
      ref.velocity = vel;
      ref.acceleration = Vec3::Zero();
      d.chasing = true;
    } else if (d.chasing && at_end) {
      // The chase stopped (the viewpoint left the path's end by replan_distance, or the way
      // to it is no longer free) before a new plan landed: the reference snapped back to the
      // path's end, up to 0.75 m in a frame, and the next take-up started from that jump.
      // Instead it brakes from the chase's last motion at the planning acceleration, where
      // the way is free, else stops where it is.
      const Vec3 v = d.out.goal_velocity;
      const double speed = v.norm(), slower = std::max(0.0, speed - d.spec.limits.max_acceleration * dt);
      const Vec3 vel = speed > 0 ? Vec3(v * (slower / speed)) : Vec3::Zero();
      const Vec3 next = d.out.goal + vel * dt;
      const bool free = !w.scene || plan::segment_free(*w.scene, d.out.goal, next, d.spec.radius, d.trace_cache);
      ref.position = free ? next : d.out.goal;
      ref.velocity = free ? vel : Vec3::Zero();
      ref.acceleration = Vec3::Zero();
    }
  } else {
    ref.position = d.hold;
  }
  if (d.dodge) {
    ref = control::Reference{*d.dodge};  // safety first: out of a hazard's way, then stop
    d.chasing = false;  // back on the path's end afterwards, not braking about the dodge point
  }
  d.out.goal = ref.position;
  d.out.goal_velocity = ref.velocity;
  orient(d, d.state.position);
  ref.yaw = d.out.goal_yaw;
  ref.gimbal_tilt = d.out.goal_tilt;
  control::DroneState cs;
  cs.position = d.state.position;
  cs.velocity = d.state.velocity;
  cs.roll = d.state.roll;
  cs.pitch = d.state.pitch;
  cs.yaw = d.state.yaw;
  const auto c = d.controller->command(cs, ref);
  d.out.command = {c.roll, c.pitch, c.vertical_speed, c.yaw_rate, c.gimbal_tilt};
}

}  // namespace dronecine::director
