#include "manipulate/push_pull.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.hpp"

namespace dronecine::manipulate {

namespace {

// A half-line shorter than this has no direction to push along.
constexpr double kMinHalfLine = 1e-9;  // metres

// t += step, false when the step no longer moves t (t so large that the step is below its
// spacing): without this a walk along a far-away line never ends.
bool advance(double& t, double step) {
  const double next = t + step;
  if (next == t || !std::isfinite(next)) return false;
  t = next;
  return true;
}

// Bounds of t inside the flight volume shrunk by the drone radius; empty when t1 < t0.
Vec2 bounded_range(const scene::Scene& sc, const Clearances& c, const Vec3& o, const Vec3& u) {
  geometry::Aabb inner = sc.bounds();
  inner.min.array() += c.drone_radius + c.margin;
  inner.max.array() -= c.drone_radius + c.margin;
  if (inner.empty()) return {1, 0};
  Vec2 r = geometry::ray_box_interval(inner, o, u);
  r.x() = std::max(r.x(), 0.0);
  return r;
}

// First t from t_start moving by `sign` (+1 / -1) within [lo, hi] where the drone is free.
std::optional<double> first_free(const scene::Scene& sc, std::span<const Vec3> targets, const Clearances& c,
                                 const Vec3& o, const Vec3& u, double t_start, double sign, Vec2 range) {
  double t = t_start;
  while (t >= range.x() && t <= range.y()) {
    const double f = free_margin(sc, targets, c, o + t * u);
    if (f >= 0) return t;
    if (!advance(t, sign * std::max(-f, c.min_step))) break;
  }
  return std::nullopt;
}

}  // namespace

void validate(const Clearances& c) {
  if (!(c.drone_radius >= 0 && std::isfinite(c.drone_radius)))
    fail(Status::InvalidArgument, "drone_radius must be a finite number >= 0 metres, got ", c.drone_radius);
  if (!(c.d_s > 0 && std::isfinite(c.d_s)))
    fail(Status::InvalidArgument, "safety distance d_s must be > 0 metres, got ", c.d_s);
  if (!(c.margin >= 0 && std::isfinite(c.margin))) fail(Status::InvalidArgument, "margin must be >= 0, got ", c.margin);
  if (!(c.min_step > 0 && c.min_step <= 2 * c.margin))
    fail(Status::InvalidArgument, "min_step must be in (0, 2 * margin = ", 2 * c.margin, "], got ", c.min_step);
}

double free_margin(const scene::Scene& sc, std::span<const Vec3> targets, const Clearances& c, const Vec3& p) {
  double f = sc.bounds().inner_distance(p) - c.drone_radius - c.margin;
  for (const Vec3& t : targets) f = std::min(f, (p - t).norm() - c.d_s - c.margin);
  // The FCL query is the expensive one: only ask when the cheap constraints leave room.
  if (f > 0) f = std::min(f, sc.clearance(p) - c.drone_radius - c.margin);
  return f;
}

std::vector<Vec2> free_segments(const scene::Scene& sc, std::span<const Vec3> targets, const Clearances& c,
                                const Vec3& origin, const Vec3& dir) {
  std::vector<Vec2> out;
  const Vec2 range = bounded_range(sc, c, origin, dir);
  if (!std::isfinite(range.x()) || !std::isfinite(range.y())) return out;  // no direction: no line to walk
  double t = range.x();
  bool covered = false;  // whether [last segment end, t] is known free
  while (t <= range.y()) {
    const double f = free_margin(sc, targets, c, origin + t * dir);
    if (f < 0) {
      covered = false;
      if (!advance(t, std::max(-f, c.min_step))) break;
      continue;
    }
    // 1-Lipschitz: every point within f of a free point is free. Two free points at most
    // min_step apart are joined: min_step <= 2 margin, so the points between them still clear
    // the drone radius and d_S (only the extra margin is not certified there).
    const double reach = std::min(t + f - 1e-12, range.y());
    if (covered && !out.empty()) {
      out.back().y() = reach;
    } else {
      out.emplace_back(t, reach);
    }
    covered = true;
    if (!advance(t, std::max(f, c.min_step))) break;
  }
  return out;
}

PushPullResult push_pull(const scene::Scene& sc, std::span<const Vec3> targets, const Clearances& c,
                         const Vec3& origin, const Vec3& desired, const Vec3& previous) {
  if (free_margin(sc, targets, c, desired) >= 0) return {desired, PushPull::Unchanged};
  const Vec3 d = desired - origin;
  // stableNorm: a desired point 1e200 m away squares to infinity in norm(), u became zero and
  // the walk along it never left its unbounded range.
  const double len = d.stableNorm();
  if (!(len >= kMinHalfLine && std::isfinite(len))) return {previous, PushPull::Blocked};
  const Vec3 u = d / len;
  const Vec2 range = bounded_range(sc, c, origin, u);
  if (range.y() < range.x() || !std::isfinite(range.x()) || !std::isfinite(range.y())) return {previous, PushPull::Blocked};
  // The distance to `previous` grows monotonically away from its projection on H, so the first
  // free point found walking outward on each side is the best one on that side.
  const double t_star = std::clamp((previous - origin).dot(u), range.x(), range.y());
  const auto fwd = first_free(sc, targets, c, origin, u, t_star, +1.0, range);
  const auto back = first_free(sc, targets, c, origin, u, t_star, -1.0, range);
  std::optional<double> best;
  double best_dist = std::numeric_limits<double>::infinity();
  for (const auto& t : {fwd, back}) {
    if (!t) continue;
    const double dist = (origin + *t * u - previous).norm();
    if (dist < best_dist) best_dist = dist, best = t;
  }
  if (!best) return {previous, PushPull::Blocked};
  return {origin + *best * u, PushPull::Pushed};
}

}  // namespace dronecine::manipulate
