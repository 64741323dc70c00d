// Trajectory smoothing and evaluation, time-free following and the LQR controller.
#include <algorithm>
#include <vector>

#include "api/convert.hpp"
#include "api/firewall.hpp"
#include "trajectory/arc_length.hpp"

using namespace dronecine;
using namespace dronecine::api;

static_assert(static_cast<int>(trajectory::SmoothStatus::Optimal) == DC_SMOOTH_OPTIMAL);
static_assert(static_cast<int>(trajectory::SmoothStatus::Approximate) == DC_SMOOTH_APPROXIMATE);
static_assert(static_cast<int>(trajectory::SmoothStatus::SolverFailed) == DC_SMOOTH_SOLVER_FAILED);
static_assert(static_cast<int>(trajectory::SmoothStatus::NotOptimised) == DC_SMOOTH_NOT_OPTIMISED);
static_assert(static_cast<int>(trajectory::FollowInput::Speed) == DC_FOLLOW_SPEED);
static_assert(static_cast<int>(trajectory::SmoothSolver::Ipopt) == DC_SMOOTH_SOLVER_IPOPT);
static_assert(static_cast<int>(trajectory::SmoothSolver::InteriorPoint) == DC_SMOOTH_SOLVER_INTERIOR_POINT);

namespace {

using StoredPtr = std::shared_ptr<const trajectory::StoredTrajectory>;

trajectory::SmoothSettings convert(const dc_trajectory_settings& s) {
  trajectory::SmoothSettings out;
  out.limits.max_speed = s.max_speed;
  out.limits.max_acceleration = s.max_acceleration;
  out.times.nominal_speed = s.nominal_speed;
  out.times.min_segment_time = s.min_segment_time;
  if (s.optimise != 0 && s.optimise != 1) fail(Status::InvalidArgument, "settings->optimise must be 0 or 1, got ", s.optimise);
  out.optimise = s.optimise == 1;
  out.max_iterations = s.max_iterations;
  out.tolerance = s.tolerance;
  out.start_velocity = to_vec(s.start_velocity, "settings->start_velocity");
  out.start_acceleration = to_vec(s.start_acceleration, "settings->start_acceleration");
  if (s.solver != DC_SMOOTH_SOLVER_INTERIOR_POINT && s.solver != DC_SMOOTH_SOLVER_IPOPT)
    fail(Status::InvalidArgument, "settings->solver must be DC_SMOOTH_SOLVER_INTERIOR_POINT (0) or DC_SMOOTH_SOLVER_IPOPT (1), got ",
         s.solver);
  out.solver = static_cast<trajectory::SmoothSolver>(s.solver);
  return out;
}

trajectory::FollowSettings convert(const dc_follower_settings& s) {
  return {s.max_speed, s.max_acceleration, s.search_window, s.max_lead, s.initial_speed};
}


common::SlotId to_slot(dc_trajectory_id id) { return {id.index, id.generation}; }
common::SlotId to_slot(dc_follower_id id) { return {id.index, id.generation}; }

const StoredPtr& require_trajectory(dc_context* ctx, dc_trajectory_id id) {
  return ctx->trajectory.trajectories.get(to_slot(id));
}

dc_trajectory_sample sample_at(const trajectory::PiecewiseQuintic& c, double t) {
  dc_trajectory_sample s{};
  s.t = std::clamp(t, 0.0, c.duration());
  s.position = from_vec(c.evaluate(s.t, 0));
  s.velocity = from_vec(c.evaluate(s.t, 1));
  s.acceleration = from_vec(c.evaluate(s.t, 2));
  s.jerk = from_vec(c.evaluate(s.t, 3));
  s.snap = from_vec(c.evaluate(s.t, 4));
  return s;
}

std::vector<trajectory::Portal> read_portals(const dc_portal* portals, int32_t count) {
  std::vector<trajectory::Portal> out;
  if (!portals) return out;
  out.resize(static_cast<size_t>(count));
  // The end portals are ignored, so they need not be valid.
  for (int32_t i = 1; i + 1 < count; ++i) {
    const auto& p = portals[i];
    out[static_cast<size_t>(i)] = {to_vec(p.centre, "portals[i].centre"), to_vec(p.normal, "portals[i].normal"), p.radius};
  }
  return out;
}

}  // namespace

extern "C" {

DC_API dc_trajectory_settings dc_default_trajectory_settings(void) {
  const trajectory::SmoothSettings d;
  dc_trajectory_settings s{};
  s.size = sizeof(dc_trajectory_settings);
  s.max_speed = d.limits.max_speed;
  s.max_acceleration = d.limits.max_acceleration;
  s.nominal_speed = d.times.nominal_speed;
  s.min_segment_time = d.times.min_segment_time;
  s.optimise = d.optimise ? 1 : 0;
  s.max_iterations = d.max_iterations;
  s.tolerance = d.tolerance;
  s.start_velocity = from_vec(d.start_velocity);
  s.start_acceleration = from_vec(d.start_acceleration);
  s.solver = static_cast<int32_t>(d.solver);
  return s;
}

DC_API dc_status dc_trajectory_smooth(dc_context* ctx, const dc_vec3* key_points, const dc_portal* portals,
                                      int32_t count, const dc_trajectory_settings* settings,
                                      dc_trajectory_id* out_id) {
  return guarded(ctx, "dc_trajectory_smooth", [&] {
    require(key_points, "key_points");
    require_settings(settings, "settings");
    require(out_id, "out_id");
    *out_id = dc_trajectory_id{};
    if (count < 2) fail(Status::InvalidArgument, "count must be >= 2, got ", count);
    std::vector<geometry::Vec3> keys(static_cast<size_t>(count));
    for (int32_t i = 0; i < count; ++i) {
      const auto& k = key_points[i];
      if (!(std::isfinite(k.x) && std::isfinite(k.y) && std::isfinite(k.z)))
        fail(Status::InvalidArgument, "key_points[", i, "] is not finite");
      keys[static_cast<size_t>(i)] = {k.x, k.y, k.z};
    }
    auto stored = std::make_shared<trajectory::StoredTrajectory>();
    stored->result = trajectory::smooth(keys, read_portals(portals, count), convert(*settings));
    stored->length = trajectory::ArcLength(stored->result.curve).length();
    const auto id = ctx->trajectory.trajectories.add(std::move(stored));
    *out_id = {id.index, id.generation};
  });
}

DC_API dc_status dc_trajectory_destroy(dc_context* ctx, dc_trajectory_id id) {
  return guarded(ctx, "dc_trajectory_destroy", [&] { ctx->trajectory.trajectories.remove(to_slot(id)); });
}

DC_API int32_t dc_trajectory_is_valid(const dc_context* ctx, dc_trajectory_id id) {
  return ctx && ctx->trajectory.trajectories.contains(to_slot(id)) ? 1 : 0;
}

DC_API dc_status dc_trajectory_get_info(dc_context* ctx, dc_trajectory_id id, dc_trajectory_info* out) {
  return guarded(ctx, "dc_trajectory_get_info", [&] {
    require_settings(out, "out");
    const auto& t = *require_trajectory(ctx, id);
    const auto& r = t.result;
    out->status = static_cast<int32_t>(r.status);
    out->retimed = r.retimed ? 1 : 0;
    out->segment_count = r.curve.segment_count();
    out->iterations = r.iterations;
    out->duration = r.curve.duration();
    out->length = t.length;
    out->jerk_interpolating = r.jerk_interpolating;
    out->jerk_optimised = r.jerk_optimised;
    out->slowdown = r.slowdown;
    out->peak_speed = r.peak.speed;
    out->peak_acceleration = r.peak.acceleration;
  });
}

DC_API dc_status dc_trajectory_evaluate(dc_context* ctx, dc_trajectory_id id, double t, dc_trajectory_sample* out) {
  return guarded(ctx, "dc_trajectory_evaluate", [&] {
    require(out, "out");
    require_finite(t, "t");
    *out = sample_at(require_trajectory(ctx, id)->result.curve, t);
  });
}

DC_API dc_status dc_trajectory_sample_uniform(dc_context* ctx, dc_trajectory_id id, int32_t count,
                                              dc_trajectory_sample* out) {
  return guarded(ctx, "dc_trajectory_sample_uniform", [&] {
    require(out, "out");
    if (count < 2) fail(Status::InvalidArgument, "count must be >= 2, got ", count);
    const auto& c = require_trajectory(ctx, id)->result.curve;
    for (int32_t i = 0; i < count; ++i) out[i] = sample_at(c, c.duration() * i / (count - 1));
  });
}

DC_API dc_status dc_trajectory_get_key_points(dc_context* ctx, dc_trajectory_id id, dc_vec3* out_points,
                                              double* out_times, int32_t capacity, int32_t* out_count) {
  return guarded(ctx, "dc_trajectory_get_key_points", [&] {
    require(out_count, "out_count");
    const auto& c = require_trajectory(ctx, id)->result.curve;
    *out_count = c.segment_count() + 1;
    if (capacity < *out_count) fail(Status::Capacity, "capacity is ", capacity, " but ", *out_count, " key points are needed");
    require(out_points, "out_points");
    for (int32_t j = 0; j <= c.segment_count(); ++j) {
      out_points[j] = from_vec(c.joint(j));
      if (out_times) out_times[j] = c.segment_start(j);
    }
  });
}

DC_API dc_follower_settings dc_default_follower_settings(void) {
  const trajectory::FollowSettings d;
  dc_follower_settings s{};
  s.size = sizeof(dc_follower_settings);
  s.max_speed = d.max_speed;
  s.max_acceleration = d.max_acceleration;
  s.search_window = d.search_window;
  s.max_lead = d.max_lead;
  s.initial_speed = d.initial_speed;
  return s;
}

DC_API dc_status dc_follower_create(dc_context* ctx, dc_trajectory_id trajectory, const dc_follower_settings* settings,
                                    dc_follower_id* out_id) {
  return guarded(ctx, "dc_follower_create", [&] {
    require_settings(settings, "settings");
    require(out_id, "out_id");
    *out_id = dc_follower_id{};
    const StoredPtr& t = require_trajectory(ctx, trajectory);
    std::shared_ptr<const trajectory::PiecewiseQuintic> curve(t, &t->result.curve);
    auto f = std::make_shared<trajectory::TimeFreeFollower>(std::move(curve), convert(*settings));
    const auto id = ctx->trajectory.followers.add(std::move(f));
    *out_id = {id.index, id.generation};
  });
}

DC_API dc_status dc_follower_step(dc_context* ctx, dc_follower_id id, double dt, dc_vec3 drone_position,
                                  double input, int32_t mode, dc_follow_goal* out_goal) {
  return guarded(ctx, "dc_follower_step", [&] {
    require(out_goal, "out_goal");
    if (mode != DC_FOLLOW_ACCELERATION && mode != DC_FOLLOW_SPEED)
      fail(Status::InvalidArgument, "mode must be DC_FOLLOW_ACCELERATION (0) or DC_FOLLOW_SPEED (1), got ", mode);
    auto& f = *ctx->trajectory.followers.get(to_slot(id));
    const auto g = f.step(dt, to_vec(drone_position, "drone_position"), input, static_cast<trajectory::FollowInput>(mode));
    *out_goal = dc_follow_goal{from_vec(g.position), from_vec(g.velocity), from_vec(g.acceleration), g.closest_u,
                               g.goal_u, g.speed, g.length, g.finished ? 1 : 0};
  });
}

DC_API dc_status dc_follower_destroy(dc_context* ctx, dc_follower_id id) {
  return guarded(ctx, "dc_follower_destroy", [&] { ctx->trajectory.followers.remove(to_slot(id)); });
}

DC_API int32_t dc_follower_is_valid(const dc_context* ctx, dc_follower_id id) {
  return ctx && ctx->trajectory.followers.contains(to_slot(id)) ? 1 : 0;
}

DC_API dc_controller_settings dc_default_controller_settings(void) {
  const control::ControllerSettings d;
  dc_controller_settings s{};
  s.size = sizeof(dc_controller_settings);
  s.period = d.period;
  s.max_tilt = d.model.max_tilt;
  s.max_vertical_speed = d.model.max_vertical_speed;
  s.max_yaw_rate = d.model.max_yaw_rate;
  s.attitude_time_constant = d.model.attitude_time_constant;
  s.vertical_time_constant = d.model.vertical_time_constant;
  s.yaw_time_constant = d.model.yaw_time_constant;
  s.drag = d.model.drag;
  s.has_gimbal = d.model.has_gimbal ? 1 : 0;
  s.gimbal_min = d.model.gimbal_min;
  s.gimbal_max = d.model.gimbal_max;
  s.weight_position = d.weights.position;
  s.weight_velocity = d.weights.velocity;
  s.weight_tilt = d.weights.tilt;
  s.weight_tilt_command = d.weights.tilt_command;
  s.weight_altitude = d.weights.altitude;
  s.weight_vertical_velocity = d.weights.vertical_velocity;
  s.weight_vertical_command = d.weights.vertical_command;
  s.weight_yaw = d.weights.yaw;
  s.weight_yaw_rate = d.weights.yaw_rate;
  s.weight_yaw_command = d.weights.yaw_command;
  return s;
}

DC_API dc_status dc_controller_step(dc_context* ctx, const dc_controller_settings* settings,
                                    const dc_drone_state* state, const dc_reference* reference, dc_command* out) {
  return guarded(ctx, "dc_controller_step", [&] {
    require_settings(settings, "settings");
    require(state, "state");
    require(reference, "reference");
    require(out, "out");
    const auto& controller = ctx->controller.get(to_controller_settings(*settings));
    control::DroneState x;
    x.position = to_vec(state->position, "state->position");
    x.velocity = to_vec(state->velocity, "state->velocity");
    x.roll = state->roll, x.pitch = state->pitch, x.yaw = state->yaw, x.yaw_rate = state->yaw_rate;
    control::Reference r;
    r.position = to_vec(reference->position, "reference->position");
    r.velocity = to_vec(reference->velocity, "reference->velocity");
    r.acceleration = to_vec(reference->acceleration, "reference->acceleration");
    r.jerk = to_vec(reference->jerk, "reference->jerk");
    r.yaw = reference->yaw, r.yaw_rate = reference->yaw_rate, r.gimbal_tilt = reference->gimbal_tilt;
    const auto c = controller.command(x, r);
    *out = dc_command{c.roll, c.pitch, c.vertical_speed, c.yaw_rate, c.gimbal_tilt};
  });
}

}  // extern "C"
