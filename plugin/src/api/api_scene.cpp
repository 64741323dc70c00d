// Scene loading, ray/clearance queries and dynamic obstacles.
#include "api/firewall.hpp"

using namespace dronecine;
using namespace dronecine::api;

namespace {

scene::SceneSettings convert(const dc_scene_settings& s) {
  scene::SceneSettings out;
  if (s.up_axis != DC_UP_Z && s.up_axis != DC_UP_Y && s.up_axis != DC_UP_Y_LEFT)
    fail(Status::InvalidArgument, "settings->up_axis must be DC_UP_Z (0), DC_UP_Y (1) or DC_UP_Y_LEFT (2), got ",
         s.up_axis);
  out.import.up = static_cast<scene::UpAxis>(s.up_axis);
  out.import.scale = s.scale;
  if (s.has_floor) out.floor_z = s.floor_z;
  if (s.has_ceiling) out.ceiling_z = s.ceiling_z;
  out.bounds_margin = s.bounds_margin;
  return out;
}

// Obstacles belong to the session, not the mesh: their ids survive a scene reload.
void replace_scene(dc_context* ctx, std::unique_ptr<scene::Scene> next) {
  if (ctx->scene) next->obstacles() = std::move(ctx->scene->obstacles());
  ctx->scene = std::move(next);
}

scene::ObstacleId to_id(dc_obstacle_id id) { return {id.index, id.generation}; }

scene::Shape to_shape(const dc_obstacle_desc& d) {
  scene::Shape s;
  if (d.kind < DC_SHAPE_SPHERE || d.kind > DC_SHAPE_CAPSULE)
    fail(Status::InvalidArgument, "desc->kind must be 0 (sphere), 1 (box) or 2 (capsule), got ", d.kind);
  s.kind = static_cast<scene::ShapeKind>(d.kind);
  s.centre = to_vec(d.centre, "desc->centre");
  s.radius = d.radius;
  s.half_extents = geometry::Vec3(d.half_extents.x, d.half_extents.y, d.half_extents.z);
  s.half_height = d.half_height;
  s.yaw = d.yaw;
  return s;
}

// The core reports an obstacle hit by slot index; the caller gets the id it was handed.
void fill_hit(const scene::Scene& sc, const scene::Hit& hit, dc_ray_hit& h) {
  h.hit = 1;
  h.distance = hit.t;
  h.point = from_vec(hit.point);
  h.normal = from_vec(hit.normal);
  switch (hit.kind) {
    case scene::HitKind::Static:
      h.kind = DC_HIT_MESH;
      h.triangle = hit.primitive;
      break;
    case scene::HitKind::Obstacle: {
      const auto id = sc.obstacles().id_at_index(hit.primitive);
      h.kind = DC_HIT_OBSTACLE;
      h.obstacle = {id.index, id.generation};
      break;
    }
    case scene::HitKind::Bounds:
      fail(Status::Internal, "a ray reported a scene-bounds hit, which dc_scene_raycast does not test");
  }
}

}  // namespace

extern "C" {

DC_API dc_scene_settings dc_default_scene_settings(void) {
  dc_scene_settings s{};
  s.size = sizeof(dc_scene_settings);
  s.up_axis = DC_UP_Z;
  s.scale = 1.0;
  return s;
}

DC_API dc_status dc_scene_load_file(dc_context* ctx, const char* path, const dc_scene_settings* settings) {
  return guarded(ctx, "dc_scene_load_file", [&] {
    require(path, "path");
    require_settings(settings, "settings");
    const auto ss = convert(*settings);
    auto mesh = scene::load_mesh_file(path, ss.import);
    replace_scene(ctx, std::make_unique<scene::Scene>(std::move(mesh), ss));
  });
}

DC_API dc_status dc_scene_load_arrays(dc_context* ctx, const double* vertices_xyz, int32_t vertex_count,
                                      const int32_t* indices, int32_t triangle_count,
                                      const dc_scene_settings* settings) {
  return guarded(ctx, "dc_scene_load_arrays", [&] {
    require_settings(settings, "settings");
    const auto ss = convert(*settings);
    auto mesh = scene::mesh_from_arrays(vertices_xyz, vertex_count, indices, triangle_count, ss.import);
    replace_scene(ctx, std::make_unique<scene::Scene>(std::move(mesh), ss));
  });
}

DC_API dc_status dc_scene_get_info(dc_context* ctx, dc_scene_info* out) {
  return guarded(ctx, "dc_scene_get_info", [&] {
    require_settings(out, "out");
    const auto& sc = require_scene(ctx);
    out->triangle_count = static_cast<int32_t>(sc.mesh().triangles.size());
    out->dropped_degenerate = sc.mesh().dropped_degenerate;
    out->vertex_count = static_cast<int32_t>(sc.mesh().vertices.size());
    out->bounds_min = from_vec(sc.bounds().min);
    out->bounds_max = from_vec(sc.bounds().max);
    out->floor_z = sc.floor_z();
    out->ceiling_z = sc.ceiling_z();
    out->content_hash = sc.content_hash();
  });
}

DC_API dc_status dc_scene_raycast(dc_context* ctx, const dc_vec3* origins, const dc_vec3* directions,
                                  int32_t count, double max_distance, dc_ray_hit* out_hits) {
  return guarded(ctx, "dc_scene_raycast", [&] {
    require(origins, "origins");
    require(directions, "directions");
    require(out_hits, "out_hits");
    if (count < 0) fail(Status::InvalidArgument, "count must be >= 0, got ", count);
    if (!(max_distance > 0)) fail(Status::InvalidArgument, "max_distance must be > 0, got ", max_distance);
    const auto& sc = require_scene(ctx);
    for (int32_t i = 0; i < count; ++i) {
      const auto o = to_vec(origins[i], "origins[i]");
      const auto d = to_vec(directions[i], "directions[i]");
      if (!(d.norm() > 0)) fail(Status::InvalidArgument, "directions[", i, "] has zero length");
      dc_ray_hit& h = out_hits[i];
      h = dc_ray_hit{};
      h.triangle = -1;
      if (auto hit = sc.raycast(o, d, max_distance)) fill_hit(sc, *hit, h);
    }
  });
}

DC_API dc_status dc_scene_segment_visible(dc_context* ctx, dc_vec3 a, dc_vec3 b, int32_t* out_visible) {
  return guarded(ctx, "dc_scene_segment_visible", [&] {
    require(out_visible, "out_visible");
    *out_visible = require_scene(ctx).segment_visible(to_vec(a, "a"), to_vec(b, "b")) ? 1 : 0;
  });
}

DC_API dc_status dc_scene_clearance(dc_context* ctx, dc_vec3 p, double* out_distance, dc_vec3* out_closest) {
  return guarded(ctx, "dc_scene_clearance", [&] {
    require(out_distance, "out_distance");
    geometry::Vec3 c;
    *out_distance = require_scene(ctx).clearance(to_vec(p, "p"), out_closest ? &c : nullptr);
    if (out_closest) *out_closest = from_vec(c);
  });
}

DC_API dc_status dc_scene_sphere_collides(dc_context* ctx, dc_vec3 centre, double radius, int32_t* out_collides) {
  return guarded(ctx, "dc_scene_sphere_collides", [&] {
    require(out_collides, "out_collides");
    if (!(radius >= 0 && std::isfinite(radius))) fail(Status::InvalidArgument, "radius must be >= 0, got ", radius);
    *out_collides = require_scene(ctx).sphere_collides(to_vec(centre, "centre"), radius) ? 1 : 0;
  });
}

DC_API dc_status dc_scene_free_volume(dc_context* ctx, int32_t samples, double* out_m3) {
  return guarded(ctx, "dc_scene_free_volume", [&] {
    require(out_m3, "out_m3");
    if (samples < 1 || samples > 10000000) fail(Status::InvalidArgument, "samples must be within 1..10^7, got ", samples);
    *out_m3 = require_scene(ctx).free_volume_estimate(samples);
  });
}

DC_API dc_obstacle_desc dc_default_obstacle_desc(void) {
  dc_obstacle_desc d{};
  d.size = sizeof(dc_obstacle_desc);
  d.kind = DC_SHAPE_SPHERE;
  d.radius = 0.5;
  d.half_extents = {0.5, 0.5, 0.5};
  d.half_height = 0.5;
  return d;
}

DC_API dc_status dc_obstacle_add(dc_context* ctx, const dc_obstacle_desc* desc, dc_obstacle_id* out_id) {
  return guarded(ctx, "dc_obstacle_add", [&] {
    require_settings(desc, "desc");
    require(out_id, "out_id");
    *out_id = dc_obstacle_id{};
    auto id = require_scene(ctx).obstacles().add(to_shape(*desc));
    *out_id = {id.index, id.generation};
  });
}

DC_API dc_status dc_obstacle_set_pose(dc_context* ctx, dc_obstacle_id id, dc_vec3 centre, double yaw, dc_vec3 velocity) {
  return guarded(ctx, "dc_obstacle_set_pose", [&] {
    require_finite(yaw, "yaw");
    require_scene(ctx).obstacles().set_pose(to_id(id), to_vec(centre, "centre"), yaw, to_vec(velocity, "velocity"));
  });
}

DC_API dc_status dc_obstacle_remove(dc_context* ctx, dc_obstacle_id id) {
  return guarded(ctx, "dc_obstacle_remove", [&] { require_scene(ctx).obstacles().remove(to_id(id)); });
}

DC_API int32_t dc_obstacle_is_valid(const dc_context* ctx, dc_obstacle_id id) {
  return ctx && ctx->scene && ctx->scene->obstacles().contains(to_id(id)) ? 1 : 0;
}

DC_API dc_status dc_obstacle_count(dc_context* ctx, int32_t* out_count) {
  return guarded(ctx, "dc_obstacle_count", [&] {
    require(out_count, "out_count");
    *out_count = require_scene(ctx).obstacles().count();
  });
}

}  // extern "C"
