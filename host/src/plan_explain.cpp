#include "plan_explain.hpp"

#include <cstdio>

namespace host {

namespace {

std::string at(const dc_vec3& p) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.3g, %.3g, %.3g)", p.x, p.y, p.z);
  return b;
}

// The obstacle whose surface lies within `radius` of p (short rays along the six axes; from
// inside an obstacle every ray meets it at once), or the null id.
dc_obstacle_id nearby_obstacle(const Context& ctx, const dc_vec3& p, double radius) {
  const dc_vec3 dirs[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& d : dirs) {
    dc_ray_hit h{};
    if (dc_scene_raycast(ctx.get(), &p, &d, 1, radius, &h) != DC_OK) {
      dc_last_error(ctx.get());
      return DC_NULL_OBSTACLE_ID;
    }
    if (h.hit && h.kind == DC_HIT_OBSTACLE) return h.obstacle;
  }
  return DC_NULL_OBSTACLE_ID;
}

// "obstacle 2" by its place in the caller's list (the scenario's order), else by its id.
std::string obstacle_name(dc_obstacle_id id, const std::vector<dc_obstacle_id>& order) {
  for (size_t k = 0; k < order.size(); ++k)
    if (order[k].index == id.index && order[k].generation == id.generation) return "obstacle " + std::to_string(k);
  return "obstacle (id " + std::to_string(id.index) + ")";
}

}  // namespace

std::string explain_plan_status(const Context& ctx, int32_t status, const dc_vec3& p, double radius,
                                const std::vector<dc_obstacle_id>& obstacles) {
  std::string what = dc_plan_status_name(status);
  if (status != DC_PLAN_INVALID_START && status != DC_PLAN_INVALID_GOAL) return what;
  dc_scene_info info{};
  info.size = sizeof info;
  if (dc_scene_get_info(ctx.get(), &info) != DC_OK) return what + ": " + dc_last_error(ctx.get());
  const bool inside = p.x >= info.bounds_min.x + radius && p.x <= info.bounds_max.x - radius &&
                      p.y >= info.bounds_min.y + radius && p.y <= info.bounds_max.y - radius &&
                      p.z >= info.bounds_min.z + radius && p.z <= info.bounds_max.z - radius;
  if (!inside) return what + ": " + at(p) + " is outside the scene bounds (less than the drone radius inside them)";
  double clear = 0;
  if (dc_scene_clearance(ctx.get(), p, &clear, nullptr) != DC_OK) return what + ": " + dc_last_error(ctx.get());
  char c[96];
  std::snprintf(c, sizeof c, " (clearance %.2f m, drone radius %.2f m)", clear, radius);
  const dc_obstacle_id k = nearby_obstacle(ctx, p, radius);
  if (dc_obstacle_is_valid(ctx.get(), k)) return what + ": " + at(p) + " is inside or too close to " + obstacle_name(k, obstacles) + c;
  if (clear < radius) return what + ": " + at(p) + " is inside or too close to static geometry" + c;
  return what + ": " + at(p) + " is free but no roadmap portal is reachable from it" + c;
}

}  // namespace host
