// run_plan: the director's planning steps for one job (paper 6.1-6.3): a framing path on the
// roadmap (with a fallback without the regions the drone starts in), or a sketch path with its
// lead-in, then duplicates dropped and the C4 smoothing.
#include "director/plan_job.hpp"

#include <algorithm>
#include <chrono>
#include <optional>

namespace dronecine::director {

namespace {

// Consecutive key points closer than this are one point: the smoother needs distinct keys,
// and 1 mm is far below the roadmap's resolution.
constexpr double kDuplicateDistance = 1e-3;
// Below this (m/s, m/s^2) a drone is at rest: its curve is the paper's rest-to-rest one.
constexpr double kAtRest = 0.25;
// The curve's first segments checked for clearance, sampled evenly: 64 samples over two
// segments are under 4 cm apart on the director's paths (segments up to about 1.2 m).
constexpr int kStartSegmentsChecked = 2;
constexpr int kStartSamples = 64;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

bool have_map(const PlanWorld& w) { return w.map && w.overlay && w.scene; }
plan::PlanInputs inputs(const PlanWorld& w) { return plan::PlanInputs{*w.map, *w.overlay, *w.scene}; }

// Portal disks of the path's interior points (endpoints are pinned: radius 0).
std::vector<trajectory::Portal> portals_of(const roadmap::Roadmap* map, const plan::Path& path) {
  std::vector<trajectory::Portal> out(path.points.size());
  for (size_t i = 0; i < path.points.size(); ++i) {
    out[i].centre = path.points[i];
    const int32_t node = path.nodes.size() == path.points.size() ? path.nodes[i] : -1;
    if (map && node >= 0 && i > 0 && i + 1 < path.points.size()) {
      const auto& p = map->portals()[node];
      out[i] = {p.centre, p.normal, p.radius};
    }
  }
  return out;
}

void dedupe(plan::Path& path) {
  plan::Path out = path;
  out.points.clear();
  out.nodes.clear();
  for (size_t i = 0; i < path.points.size(); ++i) {
    if (!out.points.empty() && (path.points[i] - out.points.back()).norm() < kDuplicateDistance) continue;
    out.points.push_back(path.points[i]);
    out.nodes.push_back(i < path.nodes.size() ? path.nodes[i] : -1);
  }
  path = std::move(out);
}

plan::Path straight_line(const scene::Scene* scene, const Vec3& a, const Vec3& b, double radius) {
  plan::Path p;
  const bool free = !scene || plan::segment_free(*scene, a, b, radius);
  p.status = free ? plan::PlanStatus::Exact : plan::PlanStatus::NoPath;
  if (free) {
    p.points = {a, b};
    p.nodes = {plan::kStartNode, plan::kGoalNode};
    p.length = (b - a).norm();
  }
  return p;
}

trajectory::SmoothSettings rest_settings(const PlanJob& job) {
  trajectory::SmoothSettings ss;
  ss.limits = job.limits;
  return ss;
}

// True if a drone of radius r flying the curve's first segments keeps clear of the scene
// (static and moving obstacles, bounds) and of the overlay's regions. A curve that starts
// with the drone's velocity swings out where its path turns back, beyond the portals' reach,
// and only those first segments differ from the curve at rest: the start state's effect
// falls off by a constant factor at every joint of a C4 spline.
bool start_is_free(const trajectory::PiecewiseQuintic& c, const PlanJob& job, const PlanWorld& w) {
  if (!w.scene) return true;
  const int segments = std::min(c.segment_count(), kStartSegmentsChecked);
  const double end = c.segment_start(segments);
  Vec3 prev = c.evaluate(0);
  for (int k = 1; k <= kStartSamples; ++k) {
    const Vec3 p = c.evaluate(end * k / kStartSamples);
    if (!plan::segment_free(*w.scene, prev, p, job.radius)) return false;
    if (w.overlay && !w.overlay->segment_clear(w.scene->obstacles(), prev, p, job.radius)) return false;
    prev = p;
  }
  return true;
}

// The curve from the drone's motion (paper 6.3's C4 system with the start velocity and
// acceleration given instead of zero). Where the path leaves behind the drone, the curve
// keeps the flight direction and turns within the limits instead of starting at rest on a
// reversal the controller would brake at full tilt. Nothing when the drone is at rest or the
// turn would leave free space: then the curve at rest.
std::optional<trajectory::SmoothResult> smooth_from_motion(const PlanJob& job, const PlanWorld& w, const plan::Path& path) {
  if (job.start_velocity.norm() < kAtRest) return std::nullopt;
  trajectory::SmoothSettings ss = rest_settings(job);
  ss.start_velocity = job.start_velocity;
  ss.start_acceleration = job.start_acceleration;
  // The start state can make the durations re-timing settles on degenerate for the C4
  // system (seen in four_drones.json); the curve at rest through the same points is the
  // answer then, as for a turn that leaves free space.
  try {
    auto r = trajectory::smooth(path.points, portals_of(w.map, path), ss);
    if (!start_is_free(r.curve, job, w)) return std::nullopt;
    return r;
  } catch (const Error& e) {
    if (e.status() != Status::Degenerate) throw;
    return std::nullopt;
  }
}

// A roadmap path starts by linking the drone to a portal of the sphere it is in, and that
// portal can lie behind a drone in flight ((1.23, 2.88) -> (0.86, 2.67) while it flies +y at
// 0.84 m/s in the default flight): a reversal the airframe cannot fly, which the controller
// brakes at full tilt. Where the drone has a free line to a later key point, the key points
// behind it are left out, so the curve (which starts with the drone's velocity) turns
// towards the rest of the path instead of looping back. The goal is never left out.
void skip_points_behind(const PlanJob& job, const PlanWorld& w, plan::Path& path) {
  const double speed = job.start_velocity.norm();
  if (speed < kAtRest || !w.scene) return;
  const Vec3 dir = job.start_velocity / speed;
  const Vec3 p0 = path.points.front();
  const auto free = [&](const Vec3& b) {
    return plan::segment_free(*w.scene, p0, b, job.radius) &&
           (!w.overlay || w.overlay->segment_clear(w.scene->obstacles(), p0, b, job.radius));
  };
  size_t drop = 0;  // key points 1 .. drop are left out
  for (size_t i = 1; i + 1 < path.points.size() && (path.points[i] - p0).dot(dir) < 0; ++i)
    if (free(path.points[i + 1])) drop = i;
  if (drop == 0) return;
  path.points.erase(path.points.begin() + 1, path.points.begin() + static_cast<std::ptrdiff_t>(drop) + 1);
  path.nodes.erase(path.nodes.begin() + 1, path.nodes.begin() + static_cast<std::ptrdiff_t>(drop) + 1);
  path.length = 0;
  for (size_t i = 1; i < path.points.size(); ++i) path.length += (path.points[i] - path.points[i - 1]).norm();
}

plan::FramingRequest framing_request(const PlanJob& job) {
  plan::FramingRequest req;
  req.start = job.start;
  req.goal = job.goal;
  req.target_count = job.target_count;
  req.target_a = job.target_a;
  req.target_yaw = job.target_yaw;
  req.target_b = job.target_count == 2 ? job.target_b : job.target_a;
  req.safety_distance = job.safety_distance;
  req.occlusion_weight = job.occlusion_weight;
  req.motion = job.motion;
  return req;
}

// A drone that starts inside one of the director's own regions (the master's frustum,
// another drone's box, an obstacle's sweep), or whose goal touches one, still has to move:
// plan again on a copy of the overlay without exactly those regions (the caller's no-fly
// regions always stay; the safety filter guards the rest).
plan::Path plan_outside_own_regions(const PlanJob& job, const PlanWorld& w, plan::Planner& planner,
                                    const plan::FramingRequest& req) {
  const auto inside = [](const roadmap::ConvexRegion& r, const Vec3& p, double margin) {
    for (const auto& pl : r.planes)
      if (pl.normal.dot(p) > pl.offset + margin) return false;
    return true;
  };
  const auto& regions = w.overlay->regions();
  std::vector<roadmap::ConvexRegion> kept(regions.begin(), regions.begin() + w.caller_regions);
  const double margin = 2 * job.radius + job.fallback_region_margin;
  for (size_t i = w.caller_regions; i < regions.size(); ++i)
    if (!inside(regions[i], job.start, margin) && !inside(regions[i], job.goal, margin)) kept.push_back(regions[i]);
  roadmap::Tags fallback = *w.overlay;
  fallback.set_regions(std::move(kept));
  fallback.update(*w.map, w.scene->obstacles());
  return planner.plan_framing(plan::PlanInputs{*w.map, fallback, *w.scene}, req);
}

plan::Path framing_path(const PlanJob& job, const PlanWorld& w, plan::Planner& planner, bool& fallback) {
  if (!have_map(w)) return straight_line(w.scene, job.start, job.goal, job.radius);
  const plan::FramingRequest req = framing_request(job);
  plan::Path path = planner.plan_framing(inputs(w), req);
  const bool failed = path.status == plan::PlanStatus::NoPath || path.status == plan::PlanStatus::InvalidStart ||
                      path.status == plan::PlanStatus::InvalidGoal;
  if (!failed || w.overlay->regions().size() <= w.caller_regions) return path;
  // Given time to leave the dropped regions before the path is checked against them again.
  fallback = true;
  return plan_outside_own_regions(job, w, planner, req);
}

// The sketch path with a lead-in from where the drone is to where it starts (paper fig. 5).
plan::Path with_lead_in(const PlanJob& job, const PlanWorld& w, plan::Planner& planner, plan::Path sk) {
  plan::FramingRequest lead;
  lead.start = job.start;
  lead.goal = sk.points.front();
  lead.metric = plan::Metric::Euclidean;
  lead.target_count = 1;
  lead.target_a = lead.target_b = sk.points.front();
  lead.occlusion_weight = 0;
  lead.motion = job.motion;
  plan::Path in_path = (job.start - sk.points.front()).norm() < job.lead_in_min_distance
                           ? plan::Path{}
                           : planner.plan_framing(inputs(w), lead);
  if (!in_path.found()) {
    // No lead-in needed or none found: fly straight to the sketch's first point.
    sk.points.insert(sk.points.begin(), job.start);
    sk.nodes.insert(sk.nodes.begin(), plan::kStartNode);
    return sk;
  }
  in_path.points.insert(in_path.points.end(), sk.points.begin() + 1, sk.points.end());
  in_path.nodes.insert(in_path.nodes.end(), sk.nodes.begin() + 1, sk.nodes.end());
  in_path.status = sk.status;
  return in_path;
}

plan::Path sketch_path(const PlanJob& job, const PlanWorld& w, plan::Planner& planner) {
  if (!have_map(w)) {
    plan::Path path;
    path.status = plan::PlanStatus::Exact;
    path.points = job.sketch;
    path.points.insert(path.points.begin(), job.start);
    path.nodes.assign(path.points.size(), -1);
    return path;
  }
  plan::SketchRequest req;
  req.motion = job.motion;
  plan::Path sk = planner.plan_sketch(inputs(w), job.sketch, req);
  if (!sk.found()) return sk;
  return with_lead_in(job, w, planner, std::move(sk));
}

}  // namespace

PlanOutcome run_plan(const PlanJob& job, const PlanWorld& w, plan::Planner& planner) {
  PlanOutcome o;
  o.drone = job.drone;
  o.ticket = job.ticket;
  o.start = job.start;
  o.framing = job.framing;
  const auto t0 = std::chrono::steady_clock::now();
  o.path = job.mode == Mode::Framing ? framing_path(job, w, planner, o.fallback) : sketch_path(job, w, planner);
  o.planning_ms = ms_since(t0);
  if (!o.path.found()) return o;
  dedupe(o.path);
  if (job.mode == Mode::Framing) skip_points_behind(job, w, o.path);
  if (o.path.points.size() < 2) return o;
  const auto t1 = std::chrono::steady_clock::now();
  auto smoothed = smooth_from_motion(job, w, o.path);
  o.from_motion = smoothed.has_value();
  if (!smoothed) smoothed = trajectory::smooth(o.path.points, portals_of(w.map, o.path), rest_settings(job));
  o.smoothing_ms = ms_since(t1);
  o.smooth_status = smoothed->status;
  o.curve = std::make_shared<const trajectory::PiecewiseQuintic>(smoothed->curve);
  return o;
}

}  // namespace dronecine::director
