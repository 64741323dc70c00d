// Roadmap build/load, statistics, dynamic regions, framing and sketch plans, path checks.
#include <chrono>

#include "api/firewall.hpp"
#include "roadmap/roadmap_cache.hpp"

using namespace dronecine;
using namespace dronecine::api;

static_assert(static_cast<int>(plan::PlanStatus::Timeout) == DC_PLAN_TIMEOUT, "dc_plan_status mirrors PlanStatus");
static_assert(static_cast<int>(roadmap::CacheOutcome::RejectedAndRebuilt) == DC_CACHE_REBUILT, "dc_cache_outcome");

namespace {

roadmap::BuildParams convert(const dc_roadmap_settings& s) {
  roadmap::BuildParams p;
  p.seed = s.seed;
  p.drone_radius = s.drone_radius;
  p.min_sphere_radius = s.min_sphere_radius;
  p.max_sphere_radius = s.max_sphere_radius;
  p.coverage_samples = s.coverage_samples;
  p.max_spheres = s.max_spheres;
  p.frontier_samples = s.frontier_samples;
  p.min_portal_radius = s.min_portal_radius;
  p.visibility_rays = s.visibility_rays;
  p.visibility_range = s.visibility_range;
  p.threads = s.threads;
  roadmap::check_params(p);
  return p;
}

// The roadmap must exist and belong to the scene loaded now.
plan::PlanInputs require_roadmap(dc_context* ctx) {
  auto& sc = require_scene(ctx);
  auto& rs = ctx->roadmap;
  if (!rs.map) fail(Status::NotReady, "no roadmap is built (call dc_roadmap_build first)");
  if (rs.map->scene_hash() != sc.content_hash())
    fail(Status::NotReady, "the roadmap was built for another scene (hash ", std::hex, rs.map->scene_hash(),
         ", loaded scene ", sc.content_hash(), "): call dc_roadmap_build again");
  return {*rs.map, rs.tags, sc};
}

template <typename T, typename F>
void copy_out(T* out, int32_t capacity, int32_t* count, int64_t available, const char* what, F&& item) {
  require(count, "count");
  if (capacity < 0) fail(Status::InvalidArgument, "capacity must be >= 0, got ", capacity);
  if (available > INT32_MAX) fail(Status::Capacity, what, " count ", available, " does not fit an int32");
  *count = static_cast<int32_t>(available);
  if (available == 0) return;
  if (capacity < available) fail(Status::Capacity, "capacity ", capacity, " is below the ", available, " ", what, " available");
  require(out, "out");
  for (int64_t i = 0; i < available; ++i) out[i] = item(i);
}

std::optional<roadmap::MotionState> motion_of(const dc_drone_motion& m, const geometry::Vec3& position) {
  if (!m.enabled) return std::nullopt;
  roadmap::MotionState s;
  s.position = position;
  s.velocity = to_vec(m.velocity, "motion.velocity");
  s.max_speed = m.max_speed;
  s.max_acceleration = m.max_acceleration;
  roadmap::check_motion(s);
  return s;
}

dc_portal portal_of(const roadmap::Roadmap& map, int32_t node, const geometry::Vec3& p) {
  if (node < 0) return dc_portal{from_vec(p), {0, 0, 0}, 0.0, -1, -1};
  const auto& q = map.portals()[node];
  return dc_portal{from_vec(q.centre), from_vec(q.normal), q.radius, q.sphere_a, q.sphere_b};
}

void publish(dc_context* ctx, plan::PathKind kind, plan::Path path, dc_plan_result* out) {
  auto& buf = ctx->roadmap_out.plans[static_cast<int>(kind)];
  const auto& map = *ctx->roadmap.map;
  buf.points.clear();
  buf.portals.clear();
  buf.nodes = path.nodes;
  buf.sketch_index = path.sketch_index;
  for (size_t i = 0; i < path.points.size(); ++i) {
    buf.points.push_back(from_vec(path.points[i]));
    buf.portals.push_back(portal_of(map, path.nodes[i], path.points[i]));
  }
  out->status = static_cast<int32_t>(path.status);
  out->point_count = static_cast<int32_t>(buf.points.size());
  out->cost = path.cost;
  out->length = path.length;
  out->expansions = static_cast<int32_t>(std::min<int64_t>(path.expansions, INT32_MAX));
  out->points = buf.points.empty() ? nullptr : buf.points.data();
  out->portals = buf.portals.empty() ? nullptr : buf.portals.data();
  out->nodes = buf.nodes.empty() ? nullptr : buf.nodes.data();
  out->sketch_index = kind == plan::PathKind::Sketch && !buf.sketch_index.empty() ? buf.sketch_index.data() : nullptr;
  ctx->roadmap.last[static_cast<int>(kind)] = std::move(path);
}

void clear_result(dc_plan_result* out) {
  const int32_t size = out->size;
  *out = dc_plan_result{};
  out->size = size;
  out->status = DC_PLAN_NO_PATH;
}

// Rows are traced on demand, so the mean over every pair (O(n^2) rays) is estimated from up
// to kMeanRows evenly spaced rows (all rows, so exact, on roadmaps that small). The rows are
// kept: later plans around those spheres find them ready.
constexpr size_t kMeanRows = 64;
double mean_visibility(const roadmap::Roadmap& map) {
  const size_t n = map.spheres().size();
  if (n == 0) return 0;
  const size_t rows = std::min(n, kMeanRows);
  double v = 0;
  for (size_t k = 0; k < rows; ++k) {
    const uint8_t* row = map.visibility_row(static_cast<int32_t>(k * n / rows));
    for (size_t j = 0; j < n; ++j) v += row[j] / 255.0;
  }
  return v / static_cast<double>(rows * n);
}

}  // namespace

extern "C" {

DC_API dc_roadmap_settings dc_default_roadmap_settings(void) {
  const roadmap::BuildParams p;
  dc_roadmap_settings s{};
  s.size = sizeof(dc_roadmap_settings);
  s.seed = p.seed;
  s.drone_radius = p.drone_radius;
  s.min_sphere_radius = p.min_sphere_radius;
  s.max_sphere_radius = p.max_sphere_radius;
  s.coverage_samples = p.coverage_samples;
  s.max_spheres = p.max_spheres;
  s.frontier_samples = p.frontier_samples;
  s.min_portal_radius = p.min_portal_radius;
  s.visibility_rays = p.visibility_rays;
  s.visibility_range = p.visibility_range;
  s.threads = p.threads;
  return s;
}

DC_API dc_status dc_roadmap_build(dc_context* ctx, const dc_roadmap_settings* settings, const char* cache_path,
                                  dc_progress_fn progress, void* user) {
  return guarded(ctx, "dc_roadmap_build", [&] {
    require_settings(settings, "settings");
    const auto params = convert(*settings);
    const auto& sc = require_scene(ctx);
    roadmap::ProgressFn fn;
    if (progress) fn = [progress, user](double f, const char* phase) { return progress(f, phase, user) != 0; };
    const auto t0 = std::chrono::steady_clock::now();
    auto built = roadmap::load_or_build(sc, params, cache_path ? cache_path : "", fn);
    // Only a finished build replaces the session's roadmap: a cancel or error keeps the old one.
    auto& rs = ctx->roadmap;
    rs.map = std::make_unique<roadmap::Roadmap>(std::move(built.map));
    rs.tags = roadmap::Tags(*rs.map);
    rs.cache_outcome = built.outcome;
    rs.cache_message = std::move(built.message);
    rs.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rs.last[0] = rs.last[1] = plan::Path{};
    for (auto& b : ctx->roadmap_out.plans) b = PlanBuffers{};
  });
}

DC_API dc_status dc_roadmap_get_stats(dc_context* ctx, dc_roadmap_stats* out) {
  return guarded(ctx, "dc_roadmap_get_stats", [&] {
    require_settings(out, "out");
    const auto in = require_roadmap(ctx);
    const auto& map = in.map;
    const int32_t size = out->size;
    *out = dc_roadmap_stats{};
    out->size = size;
    out->sphere_count = static_cast<int32_t>(map.spheres().size());
    out->node_count = map.node_count();
    out->edge_count = static_cast<int32_t>(std::min<int64_t>(map.edge_count(), INT32_MAX));
    double r = 0;
    for (const auto& s : map.spheres()) r += s.radius;
    out->mean_sphere_radius = r / std::max<size_t>(1, map.spheres().size());
    out->mean_visibility = mean_visibility(map);
    out->build_seconds = ctx->roadmap.build_seconds;
    out->cache_outcome = static_cast<int32_t>(ctx->roadmap.cache_outcome);
    out->blocked_nodes = in.tags.blocked_nodes();
    out->blocked_spheres = in.tags.blocked_spheres();
    out->unreachable_nodes = in.tags.unreachable_nodes();
    out->scene_hash = map.scene_hash();
  });
}

DC_API dc_status dc_roadmap_cache_message(dc_context* ctx, const char** out_message) {
  return guarded(ctx, "dc_roadmap_cache_message", [&] {
    require(out_message, "out_message");
    ctx->roadmap_out.cache_message = ctx->roadmap.cache_message;
    *out_message = ctx->roadmap_out.cache_message.c_str();
  });
}

DC_API dc_status dc_roadmap_get_spheres(dc_context* ctx, dc_sphere* out, int32_t capacity, int32_t* count) {
  return guarded(ctx, "dc_roadmap_get_spheres", [&] {
    const auto& map = require_roadmap(ctx).map;
    copy_out(out, capacity, count, static_cast<int64_t>(map.spheres().size()), "spheres", [&](int64_t i) {
      return dc_sphere{from_vec(map.spheres()[i].centre), map.spheres()[i].radius};
    });
  });
}

DC_API dc_status dc_roadmap_get_nodes(dc_context* ctx, dc_portal* out, int32_t capacity, int32_t* count) {
  return guarded(ctx, "dc_roadmap_get_nodes", [&] {
    const auto& map = require_roadmap(ctx).map;
    copy_out(out, capacity, count, map.node_count(), "nodes",
             [&](int64_t i) { return portal_of(map, static_cast<int32_t>(i), {}); });
  });
}

DC_API dc_status dc_roadmap_get_edges(dc_context* ctx, dc_roadmap_edge* out, int32_t capacity, int32_t* count) {
  return guarded(ctx, "dc_roadmap_get_edges", [&] {
    const auto& map = require_roadmap(ctx).map;
    std::vector<dc_roadmap_edge> edges;
    edges.reserve(static_cast<size_t>(map.edge_count()));
    for (int32_t a = 0; a < map.node_count(); ++a)
      for (auto* e = map.edges_begin(a); e != map.edges_end(a); ++e)
        if (a < e->to) edges.push_back({a, e->to, e->sphere});
    copy_out(out, capacity, count, static_cast<int64_t>(edges.size()), "edges", [&](int64_t i) { return edges[i]; });
  });
}

DC_API dc_status dc_roadmap_get_node_flags(dc_context* ctx, int32_t* out, int32_t capacity, int32_t* count) {
  return guarded(ctx, "dc_roadmap_get_node_flags", [&] {
    const auto in = require_roadmap(ctx);
    copy_out(out, capacity, count, in.map.node_count(), "nodes",
             [&](int64_t i) { return static_cast<int32_t>(in.tags.flags(static_cast<int32_t>(i))); });
  });
}

DC_API dc_status dc_roadmap_sphere_visibility(dc_context* ctx, int32_t sphere_a, int32_t sphere_b, double* out) {
  return guarded(ctx, "dc_roadmap_sphere_visibility", [&] {
    require(out, "out");
    const auto& map = require_roadmap(ctx).map;
    const auto n = static_cast<int32_t>(map.spheres().size());
    if (sphere_a < 0 || sphere_a >= n) fail(Status::InvalidArgument, "sphere_a must be in 0..", n - 1, ", got ", sphere_a);
    if (sphere_b < 0 || sphere_b >= n) fail(Status::InvalidArgument, "sphere_b must be in 0..", n - 1, ", got ", sphere_b);
    *out = map.visibility(sphere_a, sphere_b);
  });
}

DC_API dc_status dc_roadmap_set_regions(dc_context* ctx, const dc_plane* planes, const int32_t* plane_counts,
                                        int32_t region_count) {
  return guarded(ctx, "dc_roadmap_set_regions", [&] {
    auto in = require_roadmap(ctx);
    if (region_count < 0) fail(Status::InvalidArgument, "region_count must be >= 0, got ", region_count);
    std::vector<roadmap::ConvexRegion> regions(region_count);
    if (region_count > 0) {
      require(plane_counts, "plane_counts");
      require(planes, "planes");
    }
    int64_t at = 0;
    for (int32_t r = 0; r < region_count; ++r) {
      if (plane_counts[r] < 1 || plane_counts[r] > 1024)
        fail(Status::InvalidArgument, "plane_counts[", r, "] must be in 1..1024, got ", plane_counts[r]);
      for (int32_t k = 0; k < plane_counts[r]; ++k, ++at) {
        require_finite(planes[at].offset, "planes[i].offset");
        regions[r].planes.push_back({to_vec(planes[at].normal, "planes[i].normal"), planes[at].offset});
      }
    }
    in.tags.set_regions(std::move(regions));
    in.tags.update(in.map, in.scene.obstacles());
  });
}

DC_API dc_status dc_roadmap_update(dc_context* ctx) {
  return guarded(ctx, "dc_roadmap_update", [&] {
    auto in = require_roadmap(ctx);
    in.tags.update(in.map, in.scene.obstacles());
  });
}

DC_API dc_framing_plan_request dc_default_framing_plan_request(void) {
  const plan::FramingRequest d;
  const roadmap::MotionState m;
  dc_framing_plan_request r{};
  r.size = sizeof(dc_framing_plan_request);
  r.metric = DC_METRIC_TAU;
  r.target_count = d.target_count;
  r.safety_distance = d.safety_distance;
  r.occlusion_weight = d.occlusion_weight;
  r.motion.max_speed = m.max_speed;
  r.motion.max_acceleration = m.max_acceleration;
  r.max_expansions = static_cast<int32_t>(d.max_expansions);
  return r;
}

DC_API dc_sketch_plan_request dc_default_sketch_plan_request(void) {
  const plan::SketchRequest d;
  const roadmap::MotionState m;
  dc_sketch_plan_request r{};
  r.size = sizeof(dc_sketch_plan_request);
  r.resample_step = d.resample_step;
  r.window = d.window;
  r.motion.max_speed = m.max_speed;
  r.motion.max_acceleration = m.max_acceleration;
  r.max_expansions = static_cast<int32_t>(d.max_expansions);
  return r;
}

DC_API dc_status dc_plan_framing(dc_context* ctx, const dc_framing_plan_request* request, dc_plan_result* out) {
  return guarded(ctx, "dc_plan_framing", [&] {
    require_settings(request, "request");
    require_settings(out, "out");
    clear_result(out);
    const auto in = require_roadmap(ctx);
    plan::FramingRequest r;
    if (request->metric != DC_METRIC_TAU && request->metric != DC_METRIC_EUCLIDEAN)
      fail(Status::InvalidArgument, "request->metric must be DC_METRIC_TAU (0) or DC_METRIC_EUCLIDEAN (1), got ",
           request->metric);
    r.metric = static_cast<plan::Metric>(request->metric);
    r.start = to_vec(request->start, "request->start");
    r.goal = to_vec(request->goal, "request->goal");
    r.target_count = request->target_count;
    r.target_a = to_vec(request->target_a, "request->target_a");
    r.target_b = request->target_count == 2 ? to_vec(request->target_b, "request->target_b") : r.target_a;
    r.target_yaw = request->target_yaw;
    r.safety_distance = request->safety_distance;
    r.occlusion_weight = request->occlusion_weight;
    r.motion = motion_of(request->motion, r.start);
    r.max_expansions = request->max_expansions;
    publish(ctx, plan::PathKind::Framing, ctx->roadmap.planner.plan_framing(in, r), out);
  });
}

DC_API dc_status dc_plan_sketch(dc_context* ctx, const dc_vec3* points, int32_t count,
                                const dc_sketch_plan_request* request, dc_plan_result* out) {
  return guarded(ctx, "dc_plan_sketch", [&] {
    require_settings(request, "request");
    require_settings(out, "out");
    clear_result(out);
    require(points, "points");
    if (count < 2) fail(Status::InvalidArgument, "count must be >= 2 sketch points, got ", count);
    const auto in = require_roadmap(ctx);
    std::vector<geometry::Vec3> sketch;
    sketch.reserve(count);
    for (int32_t i = 0; i < count; ++i) sketch.push_back(to_vec(points[i], "points[i]"));
    plan::SketchRequest r;
    r.resample_step = request->resample_step;
    r.window = request->window;
    r.motion = motion_of(request->motion, sketch.front());
    r.max_expansions = request->max_expansions;
    publish(ctx, plan::PathKind::Sketch, ctx->roadmap.planner.plan_sketch(in, sketch, r), out);
  });
}

DC_API dc_status dc_plan_check(dc_context* ctx, int32_t kind, int32_t* out_valid, int32_t* out_first_bad_segment) {
  return guarded(ctx, "dc_plan_check", [&] {
    require(out_valid, "out_valid");
    if (kind != DC_PATH_FRAMING && kind != DC_PATH_SKETCH)
      fail(Status::InvalidArgument, "kind must be DC_PATH_FRAMING (0) or DC_PATH_SKETCH (1), got ", kind);
    const auto in = require_roadmap(ctx);
    const auto& path = ctx->roadmap.last[kind];
    if (!path.found()) fail(Status::NotReady, "there is no successful ", kind == 0 ? "framing" : "sketch", " plan to check");
    const auto v = plan::check_path(in, path);
    *out_valid = v.valid ? 1 : 0;
    if (out_first_bad_segment) *out_first_bad_segment = v.first_bad_segment;
  });
}

DC_API const char* dc_plan_status_name(int32_t status) {
  if (status < 0 || status > DC_PLAN_TIMEOUT) return "unknown";
  return plan::status_name(static_cast<plan::PlanStatus>(status));
}

}  // extern "C"
