// Drones, targets, requests and dc_step: the director behind the four headline calls.
#include "api/convert.hpp"
#include "api/firewall.hpp"

#include <cstdio>

using namespace dronecine;
using namespace dronecine::api;

namespace {

director::Id to_id(dc_drone_id id) { return {id.index, id.generation}; }
director::Id to_id(dc_target_id id) { return {id.index, id.generation}; }

director::DroneState to_state(const dc_drone_state& s, double tilt) {
  director::DroneState d;
  d.position = to_vec(s.position, "state.position");
  d.velocity = to_vec(s.velocity, "state.velocity");
  d.roll = s.roll;
  d.pitch = s.pitch;
  d.yaw = s.yaw;
  d.tilt = tilt;
  return d;
}

director::ViewRequest to_view(const dc_view_request& v) {
  director::ViewRequest out;
  out.target_count = v.target_count;
  for (int i = 0; i < 2; ++i) {
    out.targets[i] = to_id(v.targets[i]);
    out.screen[i] = geometry::Vec2(v.screen[i].x, v.screen[i].y);
  }
  out.distance = v.distance;
  out.phi = v.phi;
  out.theta = v.theta;
  out.occlusion_weight = v.occlusion_weight;
  out.view_tolerance = v.view_tolerance;
  return out;
}

director::World world_of(dc_context* ctx) {
  director::World w;
  w.scene = ctx->scene.get();
  // A roadmap built for another scene is never used for planning.
  if (ctx->scene && ctx->roadmap.map && ctx->roadmap.map->scene_hash() == ctx->scene->content_hash()) {
    w.map = ctx->roadmap.map.get();
    w.map_owner = ctx->roadmap.map;
    w.tags = &ctx->roadmap.tags;
  }
  return w;
}

void fill_outputs(dc_context* ctx) {
  ctx->step_results.clear();
  ctx->director.for_each_drone([&](director::Id id, const director::Drone& d) {
    dc_drone_output o{};
    const auto& out = d.out;
    o.id = {id.index, id.generation};
    o.mode = static_cast<int32_t>(d.mode);
    o.role = static_cast<int32_t>(d.spec.role);
    o.plan_status = static_cast<int32_t>(out.plan_status);
    o.smooth_status = static_cast<int32_t>(out.smooth_status);
    o.replanned = out.replanned ? 1 : 0;
    o.replans = out.replans;
    o.command = {out.command.roll, out.command.pitch, out.command.vertical_speed, out.command.yaw_rate, out.command.tilt};
    o.goal = from_vec(out.goal);
    o.goal_velocity = from_vec(out.goal_velocity);
    o.goal_yaw = out.goal_yaw;
    o.goal_tilt = out.goal_tilt;
    o.viewpoint = from_vec(out.viewpoint);
    o.progress = out.progress;
    o.orientation_residual = out.orientation_residual;
    o.planning_ms = out.planning_ms;
    o.smoothing_ms = out.smoothing_ms;
    o.framing = out.framing;
    o.hard_conflicts = out.hard_conflicts;
    o.soft_conflicts = out.soft_conflicts;
    o.plan_pending = out.plan_pending ? 1 : 0;
    o.framing_feasible = d.mode == director::Mode::Framing ? (out.framing_feasible ? 1 : 0) : -1;
    o.framing_best_residual = out.framing_best_residual;
    o.asked_viewpoint = from_vec(d.mode == director::Mode::Framing ? out.asked_viewpoint : out.viewpoint);
    o.viewpoint_speed = d.mode == director::Mode::Framing ? out.viewpoint_speed : 0.0;
    if (d.frames_targets && (d.mode == director::Mode::Framing || d.mode == director::Mode::Sketch)) {
      o.framed_count = d.view.target_count;
      for (int i = 0; i < d.view.target_count; ++i) {
        o.framed[i] = {d.view.targets[i].index, d.view.targets[i].generation};
        o.framed_screen[i] = {d.view.screen[i].x(), d.view.screen[i].y()};
      }
    }
    for (int k = 0; k < DC_HAZARD_KIND_COUNT; ++k) o.clearance[k] = out.gaps[k];
    o.safety_flags = (out.filtered ? DC_SAFETY_FILTERED : 0) | (out.dodging ? DC_SAFETY_DODGING : 0) |
                     (out.escaping ? DC_SAFETY_ESCAPING : 0) | (out.framing_held ? DC_SAFETY_FRAMING_HELD : 0);
    o.threat_kind = out.threat_kind;
    o.threat_time = out.threat_time;
    ctx->step_results.push_back(o);
  });
}

}  // namespace

extern "C" {

DC_API dc_drone_settings dc_default_drone_settings(void) {
  const director::DroneSpec d;
  dc_drone_settings s{};
  s.size = sizeof(dc_drone_settings);
  s.fov_h = d.model.camera.fov_h;
  s.aspect = d.model.camera.aspect;
  s.tilt_min = d.model.tilt.min;
  s.tilt_max = d.model.tilt.max;
  s.safety_distance = d.model.safety_distance;
  s.radius = d.radius;
  s.max_speed = d.limits.max_speed;
  s.max_acceleration = d.limits.max_acceleration;
  s.role = static_cast<int32_t>(d.role);
  s.control = dc_default_controller_settings();
  return s;
}

DC_API dc_status dc_drone_add(dc_context* ctx, const dc_drone_settings* settings, const dc_drone_state* initial,
                              dc_drone_id* out_id) {
  return guarded(ctx, "dc_drone_add", [&] {
    require_settings(settings, "settings");
    require(initial, "initial");
    require(out_id, "out_id");
    *out_id = dc_drone_id{};
    director::DroneSpec spec;
    spec.model.camera.fov_h = settings->fov_h;
    spec.model.camera.aspect = settings->aspect;
    spec.model.tilt.min = settings->tilt_min;
    spec.model.tilt.max = settings->tilt_max;
    spec.model.safety_distance = settings->safety_distance;
    spec.radius = settings->radius;
    spec.limits.max_speed = settings->max_speed;
    spec.limits.max_acceleration = settings->max_acceleration;
    if (settings->role != DC_ROLE_MASTER && settings->role != DC_ROLE_SLAVE)
      fail(Status::InvalidArgument, "settings->role must be DC_ROLE_MASTER (0) or DC_ROLE_SLAVE (1), got ", settings->role);
    spec.role = static_cast<director::Role>(settings->role);
    require_settings(&settings->control, "settings->control");
    spec.control = to_controller_settings(settings->control);
    const auto id = ctx->director.add_drone(spec, to_state(*initial, settings->tilt_min > 0 || settings->tilt_max < 0
                                                                           ? settings->tilt_min : 0.0));
    *out_id = {id.index, id.generation};
  });
}

DC_API dc_status dc_drone_remove(dc_context* ctx, dc_drone_id id) {
  return guarded(ctx, "dc_drone_remove", [&] { ctx->director.remove_drone(to_id(id)); });
}

DC_API int32_t dc_drone_is_valid(const dc_context* ctx, dc_drone_id id) {
  return ctx && ctx->director.has_drone(to_id(id)) ? 1 : 0;
}

DC_API int32_t dc_target_is_valid(const dc_context* ctx, dc_target_id id) {
  return ctx && ctx->director.has_target(to_id(id)) ? 1 : 0;
}

DC_API dc_status dc_target_add(dc_context* ctx, dc_vec3 position, double yaw, dc_target_id* out_id) {
  return guarded(ctx, "dc_target_add", [&] {
    require(out_id, "out_id");
    *out_id = dc_target_id{};
    require_finite(yaw, "yaw");
    director::Target t;
    t.position = to_vec(position, "position");
    t.yaw = yaw;
    const auto id = ctx->director.add_target(t);
    *out_id = {id.index, id.generation};
  });
}

DC_API dc_status dc_target_remove(dc_context* ctx, dc_target_id id) {
  return guarded(ctx, "dc_target_remove", [&] { ctx->director.remove_target(to_id(id)); });
}

DC_API dc_status dc_target_set_pose(dc_context* ctx, dc_target_id id, dc_vec3 position, double yaw, dc_vec3 velocity) {
  return guarded(ctx, "dc_target_set_pose", [&] {
    require_finite(yaw, "yaw");
    director::Target t;
    t.position = to_vec(position, "position");
    t.yaw = yaw;
    t.velocity = to_vec(velocity, "velocity");
    ctx->director.set_target(to_id(id), t);
  });
}

DC_API dc_view_request dc_default_view_request(void) {
  dc_view_request v{};
  v.size = sizeof(dc_view_request);
  v.target_count = 2;
  v.screen[0] = {-1.0 / 3, 0};
  v.screen[1] = {1.0 / 3, 0};
  v.distance = 3.0;
  v.phi = 0.1;
  v.theta = 0.5;
  v.occlusion_weight = 0.5;
  v.view_tolerance = director::ViewRequest{}.view_tolerance;
  return v;
}

DC_API dc_status dc_drone_request_framing(dc_context* ctx, dc_drone_id drone, const dc_view_request* view) {
  return guarded(ctx, "dc_drone_request_framing", [&] {
    require_settings(view, "view");
    ctx->director.request_framing(to_id(drone), to_view(*view));
  });
}

DC_API dc_status dc_drone_request_sketch(dc_context* ctx, dc_drone_id drone, const dc_vec3* points, int32_t count,
                                         const dc_view_request* framed) {
  return guarded(ctx, "dc_drone_request_sketch", [&] {
    require(points, "points");
    if (count < 2) fail(Status::InvalidArgument, "count must be >= 2 sketch points, got ", count);
    std::vector<geometry::Vec3> pts;
    pts.reserve(count);
    for (int32_t i = 0; i < count; ++i) pts.push_back(to_vec(points[i], "points[i]"));
    director::ViewRequest view;
    if (framed) {
      require_settings(framed, "framed");
      view = to_view(*framed);
    }
    ctx->director.request_sketch(to_id(drone), std::move(pts), framed ? &view : nullptr);
  });
}

DC_API dc_status dc_drone_request_hold(dc_context* ctx, dc_drone_id drone) {
  return guarded(ctx, "dc_drone_request_hold", [&] { ctx->director.request_hold(to_id(drone)); });
}

DC_API dc_status dc_drone_set_speed_input(dc_context* ctx, dc_drone_id drone, double speed) {
  return guarded(ctx, "dc_drone_set_speed_input", [&] { ctx->director.set_speed_input(to_id(drone), speed); });
}

DC_API dc_status dc_step(dc_context* ctx, double dt, const dc_tracked_drone* tracked, int32_t count) {
  return guarded(ctx, "dc_step", [&] {
    if (count < 0) fail(Status::InvalidArgument, "count must be >= 0, got ", count);
    if (count > 0) require(tracked, "tracked");
    std::vector<director::Tracked> states;
    states.reserve(count);
    for (int32_t i = 0; i < count; ++i) {
      require_finite(tracked[i].gimbal_tilt, "tracked[i].gimbal_tilt");
      states.push_back({to_id(tracked[i].id), to_state(tracked[i].state, tracked[i].gimbal_tilt)});
    }
    ctx->director.step(world_of(ctx), dt, states);
    fill_outputs(ctx);
    if (auto e = ctx->director.take_plan_error()) throw *e;
  });
}

DC_API dc_safety_settings dc_default_safety_settings(void) {
  const safety::SafetySettings d;
  dc_safety_settings s{};
  s.size = sizeof(dc_safety_settings);
  s.margin = d.margin;
  s.horizon = d.horizon;
  s.brake_fraction = d.brake_fraction;
  s.target_radius = d.target_radius;
  s.filter = d.filter ? 1 : 0;
  return s;
}

DC_API dc_status dc_safety_set(dc_context* ctx, const dc_safety_settings* settings) {
  return guarded(ctx, "dc_safety_set", [&] {
    require_settings(settings, "settings");
    if (settings->filter != 0 && settings->filter != 1)
      fail(Status::InvalidArgument, "settings->filter must be 0 or 1, got ", settings->filter);
    safety::SafetySettings s;
    s.margin = settings->margin;
    s.horizon = settings->horizon;
    s.brake_fraction = settings->brake_fraction;
    s.target_radius = settings->target_radius;
    s.filter = settings->filter != 0;
    ctx->director.set_safety_settings(s);
  });
}

DC_API dc_status dc_safety_get(dc_context* ctx, dc_safety_settings* out) {
  return guarded(ctx, "dc_safety_get", [&] {
    require_settings(out, "out");
    const auto& s = ctx->director.safety_settings();
    out->margin = s.margin;
    out->horizon = s.horizon;
    out->brake_fraction = s.brake_fraction;
    out->target_radius = s.target_radius;
    out->filter = s.filter ? 1 : 0;
  });
}

DC_API dc_status dc_step_results(dc_context* ctx, const dc_drone_output** out, int32_t* out_count) {
  return guarded(ctx, "dc_step_results", [&] {
    require(out, "out");
    require(out_count, "out_count");
    *out = ctx->step_results.data();
    *out_count = static_cast<int32_t>(ctx->step_results.size());
  });
}

DC_API dc_status dc_drone_get_path(dc_context* ctx, dc_drone_id drone, const dc_vec3** out_points, int32_t* out_count) {
  return guarded(ctx, "dc_drone_get_path", [&] {
    require(out_points, "out_points");
    require(out_count, "out_count");
    const auto& d = ctx->director.drone(to_id(drone));
    ctx->path_buffer.clear();
    for (const auto& p : d.path.points) ctx->path_buffer.push_back(from_vec(p));
    *out_points = ctx->path_buffer.data();
    *out_count = static_cast<int32_t>(ctx->path_buffer.size());
  });
}

DC_API dc_status dc_drone_sample_trajectory(dc_context* ctx, dc_drone_id drone, int32_t count, dc_vec3* out_positions,
                                            int32_t* out_written) {
  return guarded(ctx, "dc_drone_sample_trajectory", [&] {
    require(out_written, "out_written");
    *out_written = 0;
    if (count < 2) fail(Status::InvalidArgument, "count must be >= 2, got ", count);
    require(out_positions, "out_positions");
    const auto& d = ctx->director.drone(to_id(drone));
    if (!d.curve || d.curve->empty()) return;
    for (int32_t i = 0; i < count; ++i)
      out_positions[i] = from_vec(d.curve->evaluate(d.curve->duration() * i / (count - 1)));
    *out_written = count;
  });
}

DC_API dc_status dc_drone_make_master(dc_context* ctx, dc_drone_id drone) {
  return guarded(ctx, "dc_drone_make_master", [&] { ctx->director.make_master(to_id(drone)); });
}

DC_API dc_status dc_framing_library_load(dc_context* ctx, const char* path) {
  return guarded(ctx, "dc_framing_library_load", [&] {
    require(path, "path");
    ctx->director.set_framing_library(framing::load_framing_library(path));
  });
}

DC_API dc_status dc_framing_library_count(dc_context* ctx, int32_t* out_count) {
  return guarded(ctx, "dc_framing_library_count", [&] {
    require(out_count, "out_count");
    const auto* lib = ctx->director.framing_library();
    *out_count = lib ? static_cast<int32_t>(lib->framings.size()) : 0;
  });
}

DC_API dc_status dc_framing_library_get(dc_context* ctx, int32_t index, dc_framing_info* out) {
  return guarded(ctx, "dc_framing_library_get", [&] {
    require_settings(out, "out");
    const auto* lib = ctx->director.framing_library();
    if (!lib) fail(Status::NotReady, "no framing library is loaded (dc_framing_library_load)");
    if (index < 0 || index >= static_cast<int32_t>(lib->framings.size()))
      fail(Status::InvalidArgument, "index must be in [0, ", lib->framings.size(), "), got ", index);
    const auto& f = lib->framings[index];
    std::snprintf(out->name, sizeof out->name, "%s", f.name.c_str());
    out->target_count = f.target_count;
    out->subject = f.subject;
    out->alpha_min = f.alpha.lo;
    out->alpha_max = f.alpha.hi;
    out->phi_min = f.phi.lo;
    out->phi_max = f.phi.hi;
    out->theta_min = f.theta.lo;
    out->theta_max = f.theta.hi;
  });
}

DC_API dc_status dc_coordination_get_stats(dc_context* ctx, dc_coordination_stats* out) {
  return guarded(ctx, "dc_coordination_get_stats", [&] {
    require_settings(out, "out");
    const auto& s = ctx->director.coordination_stats();
    out->active = s.active ? 1 : 0;
    out->assignments = s.assignments;
    out->repairs = s.repairs;
    out->last_reassigned = s.last_reassigned;
    out->hard_conflicts = s.hard_conflicts;
    out->soft_conflicts = s.soft_conflicts;
    out->last_ms = s.last_ms;
  });
}

}  // extern "C"
