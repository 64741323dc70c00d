#include "safety/prediction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scene/clearance_cache.hpp"
#include "scene/scene.hpp"

namespace dronecine::safety {

namespace {

// Prediction samples: 0.05 s is 5 cm at 1 m/s, finer than the margin it protects.
constexpr double kPredictionStep = 0.05;
// Hazards slower than this (m/s) are still: their sweep is their shape.
constexpr double kStill = 0.05;
// Sideways search: steps (m) and reach (m) of the escape search.
constexpr double kEscapeStep = 0.1;
constexpr double kEscapeReach = 6.0;
constexpr double kVerticalCost = 2.0;
// Headings of the held escapes (held_escape): 22.5 degrees apart, the stress check's 32
// directions halved (a heading between two is within 11 degrees of one).
constexpr int kHeldHeadings = 16;
// A held escape is flown while it keeps kHeldGain more margin (m) than the filter's command,
// and the previous step's is kept while within kHeldStick of the best (so two headings of equal
// promise do not alternate); static geometry counts over its first kHeldStaticTime s (beyond it
// the filter brakes as usual).
constexpr double kHeldGain = 0.02;
constexpr double kHeldStick = 0.05;
constexpr double kHeldStaticTime = 1.0;
// m: how much nearer static geometry than where it starts an escape's straight way may pass
// (the samples along it are 0.1 m apart; a way along a wall keeps about its distance).
constexpr double kWayTolerance = 0.01;

// Step of the central differences that give a predicted gap's outward direction (the actor
// capsule and boxes have no nearest point at hand once moved on).
constexpr double kGradientStep = 1e-4;  // m: well below any shape's size, well above rounding

template <typename F>
void for_each_moving(const Surroundings& s, F&& f) {
  if (s.scene)
    s.scene->obstacles().for_each([&](int32_t index, const scene::Shape& shape) {
      f(HazardKind::Obstacle, index, shape.centre, shape.velocity,
        [&shape](const Vec3& p, double t) { return shape.predicted(t).signed_distance(p); });
    });
  for (const Mover& m : s.drones)
    f(HazardKind::Drone, m.index, m.position, m.velocity,
      [&m](const Vec3& p, double t) { return (p - (m.position + m.velocity * t)).norm() - m.radius; });
  // Actors walk and run into still drones as surely as obstacles do: predicted the same way.
  if (s.predict_targets)
    for (const Mover& m : s.targets)
      f(HazardKind::Target, m.index, m.position, m.velocity, [&m, &s](const Vec3& p, double t) {
        return actor_gap(m.position + m.velocity * t, s.floor_z, s.target_radius, p);
      });
}

// The cheap part of being statically free: inside the bounds and out of every region.
bool bounds_and_regions_free(const Surroundings& s, const Vec3& p, double static_need) {
  if (!s.scene) return true;
  if (!s.scene->bounds().contains(p, static_need)) return false;
  for (const auto& r : s.regions) {
    double best = -std::numeric_limits<double>::infinity();
    for (const auto& pl : r.planes) best = std::max(best, pl.normal.dot(p) - pl.offset);
    if (best < static_need) return false;
  }
  return true;
}

// Inside the bounds, out of every region and at least static_need from static geometry.
bool statically_free(const Surroundings& s, const Vec3& p, double static_need) {
  return bounds_and_regions_free(s, p, static_need) && (!s.scene || !(s.scene->static_clearance(p) < static_need));
}

// predicted_gap(s, p, horizon) >= need, stopping at the first predicted gap below need
// (the minimum is >= need exactly when every sample is; a NaN sample counts in neither).
bool predicted_clear(const Surroundings& s, const Vec3& p, double horizon, double need) {
  bool clear = true;
  for_each_moving(s, [&](HazardKind, int32_t, const Vec3&, const Vec3&, const auto& gap_at) {
    for (double t = 0; clear && t <= horizon + 1e-9; t += kPredictionStep)
      if (gap_at(p, t) < need) clear = false;
  });
  return clear;
}

}  // namespace

std::optional<Threat> predict_threat(const Surroundings& s, const Vec3& p, double horizon, double need) {
  std::optional<Threat> first;
  for_each_moving(s, [&](HazardKind kind, int32_t index, const Vec3&, const Vec3&, const auto& gap_at) {
    double smallest = std::numeric_limits<double>::infinity();
    double when = -1;
    for (double t = 0; t <= horizon + 1e-9; t += kPredictionStep) {
      const double g = gap_at(p, t);
      smallest = std::min(smallest, g);
      if (g < need && when < 0) when = t;
    }
    if (when >= 0 && (!first || when < first->time)) first = Threat{kind, index, when, smallest};
  });
  return first;
}

double predicted_gap(const Surroundings& s, const Vec3& p, double horizon) {
  double smallest = std::numeric_limits<double>::infinity();
  for_each_moving(s, [&](HazardKind, int32_t, const Vec3&, const Vec3&, const auto& gap_at) {
    for (double t = 0; t <= horizon + 1e-9; t += kPredictionStep) smallest = std::min(smallest, gap_at(p, t));
  });
  return smallest;
}

std::optional<Vec3> escape_point(const Surroundings& s, const Vec3& p, const Threat& threat, double horizon, double need,
                                 double static_need) {
  // The threat's centre and velocity.
  Vec3 centre = p, velocity = Vec3::Zero();
  for_each_moving(s, [&](HazardKind kind, int32_t index, const Vec3& c, const Vec3& v, const auto&) {
    if (kind == threat.kind && index == threat.index) centre = c, velocity = v;
  });
  std::vector<Vec3> directions;
  const Vec3 away = p - centre;
  if (velocity.norm() > kStill) {
    // Off its line of motion: perpendicular to the velocity, on the side p already is; on the
    // line itself both horizontal sides are tried.
    const Vec3 w = velocity.normalized();
    Vec3 lateral = away - away.dot(w) * w;
    Vec3 side = w.cross(Vec3::UnitZ());
    if (side.norm() < 1e-6) side = Vec3::UnitX();  // vertical motion: any horizontal side
    side.normalize();
    if (lateral.norm() > 0.02) {
      directions.push_back(lateral.normalized());
    } else {
      directions.push_back(side);
      directions.push_back(-side);
    }
    directions.push_back(Vec3::UnitZ());
  } else {
    if (away.norm() > 1e-6) directions.push_back(away.normalized());
    Vec3 flat(away.x(), away.y(), 0);
    if (flat.norm() > 1e-6) directions.push_back(flat.normalized());
    directions.push_back(Vec3::UnitZ());
  }
  // Nearest first, where a metre up counts kVerticalCost metres sideways: the AR.Drone climbs
  // at 1 m/s but accelerates sideways at 2 m/s^2, and a hazard arriving fast is left sideways.
  struct Candidate {
    double cost;
    size_t dir;
    int steps;  // distance in kEscapeStep
  };
  std::vector<Candidate> candidates;
  const int max_steps = static_cast<int>(std::round(kEscapeReach / kEscapeStep));
  for (int k = 1; k <= max_steps; ++k)
    for (size_t i = 0; i < directions.size(); ++i)
      candidates.push_back({k * kEscapeStep * (std::abs(directions[i].z()) > 0.5 ? kVerticalCost : 1.0), i, k});
  std::stable_sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) { return a.cost < b.cost; });
  // The way there must be clear too, not only the end: the drone flies straight at its escape
  // point, and one beyond a wall or a set piece led it into that (stress seed 4 episode 162:
  // 0.064 m inside static geometry, escaping from an actor). Along the way the drone may not
  // come nearer static geometry than static_need, or than it is now where it starts nearer.
  // Every candidate of a direction lies on one ray from p, so each ray is walked once, lazily
  // (at most kEscapeReach / kEscapeStep static queries a direction: dc_step stays bounded).
  const double start_gap = s.scene ? s.scene->static_clearance(p) : std::numeric_limits<double>::infinity();
  const double way_need = std::min(static_need, start_gap - kWayTolerance);
  std::vector<int> walked(directions.size(), 0);               // samples 1..walked checked clear
  std::vector<bool> blocked(directions.size(), false);         // a sample at walked + 1 is not
  const auto way_free = [&](size_t dir, int steps) {
    if (!s.scene) return true;
    while (!blocked[dir] && walked[dir] < steps - 1) {
      if (s.scene->static_clearance(p + directions[dir] * ((walked[dir] + 1) * kEscapeStep)) < way_need) blocked[dir] = true;
      else ++walked[dir];
    }
    return walked[dir] >= steps - 1;
  };
  for (const Candidate& c : candidates) {
    const Vec3 q = p + directions[c.dir] * (c.steps * kEscapeStep);
    // FCL's distance query (most of the cost) after the predictions: candidates near a moving
    // hazard fail on its prediction (the search asked FCL up to 0.5 ms a step before).
    if (bounds_and_regions_free(s, q, static_need) && predicted_clear(s, q, horizon, need) &&
        (!s.scene || !(s.scene->static_clearance(q) < static_need)) && way_free(c.dir, c.steps))
      return q;
  }
  return std::nullopt;
}

std::vector<Hazard> closest_approaches(const Surroundings& s, const Vec3& p, const Vec3& v, double horizon, double reach) {
  return closest_approaches(s, [&p, &v](double t) -> Vec3 { return p + v * t; }, v, horizon, reach);
}

std::vector<Hazard> closest_approaches(const Surroundings& s, const std::function<Vec3(double)>& drone_at, const Vec3& v,
                                       double horizon, double reach, double need) {
  std::vector<Hazard> out;
  // The drone's path once for every hazard (it costs a few exponentials a sample).
  std::vector<std::pair<double, Vec3>> path;
  for (double t = kPredictionStep; t <= horizon + 1e-9; t += kPredictionStep) path.push_back({t, drone_at(t)});
  for_each_moving(s, [&](HazardKind kind, int32_t index, const Vec3& centre, const Vec3& w, const auto& gap_at) {
    const auto centre_at = [&centre, &w](double t) -> Vec3 { return centre + w * t; };
    if ((v - w).norm() < kStill) return;  // no relative motion: the nearest point now is the closest
    double best = std::numeric_limits<double>::infinity(), when = 0;
    for (const auto& [t, at] : path) {
      const double g = gap_at(at, t);
      if (g < best) best = g, when = t;
    }
    if (!(best < reach)) return;
    const Vec3 q = drone_at(when);
    Vec3 n;
    for (int a = 0; a < 3; ++a) {
      Vec3 e = Vec3::Zero();
      e[a] = kGradientStep;
      n[a] = gap_at(q + e, when) - gap_at(q - e, when);
    }
    // At the true closest approach the gap stops shrinking: its gradient is square to the
    // relative velocity. The 0.05 s sampling misses that moment by up to half a step, which
    // for a hazard passing through the drone's path (its axis within centimetres of it) leaves
    // a normal along the hazard's track whose sign flips from step to step: the filter then
    // chattered between fleeing ahead and back (stress seed 1 episode 405). Projected square to
    // the relative motion, the normal points out of the line, on the side the drone's path is.
    constexpr double kDiff = 1e-3;  // s
    const Vec3 rel = (drone_at(when + kDiff) - drone_at(std::max(0.0, when - kDiff))) / (when + kDiff - std::max(0.0, when - kDiff)) - w;
    if (rel.norm() > kStill) {
      const Vec3 r = rel.normalized();
      const double along = n.dot(r);
      Vec3 across = n - along * r;
      if (across.norm() < 0.1 * n.norm()) {
        // Dead on the line: step to its left (seen along the relative motion), a fixed choice
        // so successive steps agree; the drone's own lean then keeps it on that side.
        across = Vec3::UnitZ().cross(r);
        if (across.norm() < 1e-6) across = Vec3::UnitX();
        const double lateral = (q - centre_at(when)).dot(across);
        if (lateral < 0) across = -across;
      }
      n = across;
    }
    if (n.norm() < 1e-12) return;
    Hazard h;
    h.kind = kind;
    h.normal = n.normalized();
    h.gap = best;
    h.velocity = w;
    h.index = index;
    h.time = when;
    if (kind == HazardKind::Obstacle && need > 0 && best < need) {
      // The way out sideways ends where the drone is need clear of the prop; against a wall it
      // ends in the wall (stress seed 1 episode 351: a box crossing at a drone 0.8 m from a
      // wall, the way out square to its motion pointing into it).
      h.side_blocked = !statically_free(s, q + h.normal * (need - best), need);
      // The way over the top: the drone need above the prop's top by the time its footprint,
      // grown by need, reaches the drone's path (not only at the closest approach, when the
      // prop is already under it). The top is read from the shape's own distance along the
      // vertical through its centre, so any shape gives it. Not for actors (no flying over a
      // person's head) nor drones (the other drone's filter moves too); only where the
      // ceiling and the scene leave room above.
      constexpr double kAbove = 10.0;  // m, far above any shape's top
      const Vec3 c = centre_at(when);
      const double top = c.z() + kAbove - gap_at(c + Vec3(0, 0, kAbove), when);
      double arrive = when;
      for (const auto& [t, at] : path) {
        if (t > when) break;
        if (gap_at(Vec3(at.x(), at.y(), centre_at(t).z()), t) < need) {
          arrive = t;
          break;
        }
      }
      const Vec3 qa = drone_at(arrive);
      if (statically_free(s, Vec3(qa.x(), qa.y(), top + need), need)) {
        Hazard o = h;
        o.normal = Vec3::UnitZ();
        o.gap = qa.z() - top;
        o.time = arrive;
        o.over = true;
        o.side_blocked = false;
        out.push_back(h);
        out.push_back(o);
        return;
      }
    }
    out.push_back(h);
  });
  return out;
}

double flight_margin(const Surroundings& s, const std::function<Vec3(double)>& drone_at, double horizon, double need,
                     double static_until, bool with_static) {
  double worst = std::numeric_limits<double>::infinity();
  const auto take = [&worst](double g) { worst = std::isnan(g) ? -std::numeric_limits<double>::infinity() : std::min(worst, g); };
  std::vector<std::pair<double, Vec3>> path;
  for (double t = kPredictionStep; t <= horizon + 1e-9; t += kPredictionStep) path.push_back({t, drone_at(t)});
  for_each_moving(s, [&](HazardKind, int32_t, const Vec3&, const Vec3&, const auto& gap_at) {
    for (const auto& [t, q] : path) take(gap_at(q, t));
  });
  // What stands still (bounds, regions, static geometry) only over static_until: a flight held
  // at the limits for the whole horizon runs into a wall the drone would brake before.
  for (const auto& [t, q] : path) {
    if (t > static_until + 1e-9) break;
    if (s.scene) {
      const auto& b = s.scene->bounds();
      for (int a = 0; a < 3; ++a) take(std::min(q[a] - b.min[a], b.max[a] - q[a]));
    }
    for (const auto& r : s.regions) {
      double out = -std::numeric_limits<double>::infinity();
      for (const auto& pl : r.planes) out = std::max(out, pl.normal.dot(q) - pl.offset);
      take(out);
    }
  }
  if (s.scene && with_static && worst > -std::numeric_limits<double>::infinity()) {
    // Every kStaticEvery-th sample: 0.25 s is 25 cm at 1 m/s, the clearance changes by no more.
    constexpr size_t kStaticEvery = 5;
    for (size_t i = kStaticEvery - 1; i < path.size() && path[i].first <= static_until + 1e-9; i += kStaticEvery)
      take(s.static_cache ? s.static_cache->static_clearance(*s.scene, path[i].second) : s.scene->static_clearance(path[i].second));
  }
  return worst - need;
}

std::optional<Vec3> held_escape(const Surroundings& s, const FilterState& x, const control::QuadrotorModel& m,
                                const Vec3& filtered, bool filter_met, const std::optional<Vec3>& previous, double need,
                                double horizon) {
  const auto margin = [&](const Vec3& u, bool with_static, double static_until = kHeldStaticTime) {
    return flight_margin(s, [&](double t) { return held_flight(x, m, u, t); }, horizon, need, static_until, with_static);
  };
  // What stands still is the filter's alone while it meets its conditions: their braking
  // distance is exact for it, and a command held for a second towards a wall the filter will
  // brake before is no reason to leave the shot (the default scenario's master near a wall).
  if (filter_met && margin(filtered, false, 0) >= 0) return std::nullopt;
  const double kept = margin(filtered, true);
  // The candidates at the limits of the body's tilt box (at its present yaw: the escape holds it).
  const Vec3 r(std::cos(x.yaw), std::sin(x.yaw), 0), f(-std::sin(x.yaw), std::cos(x.yaw), 0);
  std::vector<Vec3> candidates;
  for (int k = 0; k <= kHeldHeadings; ++k) {
    Vec3 h = Vec3::Zero();
    if (k < kHeldHeadings) {
      const double a = 2 * geometry::kPi * k / kHeldHeadings;
      const Vec3 dir(std::cos(a), std::sin(a), 0);
      h = dir / std::max(std::abs(dir.dot(r)), std::abs(dir.dot(f)));
    }
    for (double z : {1.0, 0.0, -1.0}) candidates.push_back(Vec3(h.x(), h.y(), z));
  }
  // The moving hazards, bounds and regions first (cheap), then static geometry in the order of
  // that margin, stopping once no candidate left can beat the best (static only lowers it).
  std::vector<std::pair<double, size_t>> order;
  for (size_t i = 0; i < candidates.size(); ++i) order.push_back({margin(candidates[i], false), i});
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  double best = -std::numeric_limits<double>::infinity();
  Vec3 u = Vec3::Zero();
  for (const auto& [upper, i] : order) {
    if (!(upper > best)) break;
    const double got = margin(candidates[i], true);
    if (got > best) best = got, u = candidates[i];
  }
  if (previous) {
    const double before = margin(*previous, true);
    if (before >= best - kHeldStick) best = before, u = *previous;
  }
  if (!(best > kept + kHeldGain)) return std::nullopt;
  return u;
}

std::vector<roadmap::ConvexRegion> swept_regions(const Surroundings& s, double horizon, double grow) {
  std::vector<roadmap::ConvexRegion> out;
  if (!s.scene) return out;
  s.scene->obstacles().for_each([&](int32_t, const scene::Shape& shape) {
    const Vec3 v = shape.velocity;
    const Vec3 vh(v.x(), v.y(), 0);
    if (v.norm() < kStill) return;
    // A box along the horizontal motion enclosing the shape's bounds at both ends.
    const Vec3 ax = vh.norm() > 1e-6 ? Vec3(vh.normalized()) : Vec3::UnitX();
    const Vec3 ay = Vec3::UnitZ().cross(ax);
    geometry::Aabb b0 = shape.bounds(), b1 = shape.predicted(horizon).bounds();
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (const auto* b : {&b0, &b1})
      for (int i = 0; i < 8; ++i) {
        const Vec3 c(i & 1 ? b->max.x() : b->min.x(), i & 2 ? b->max.y() : b->min.y(), i & 4 ? b->max.z() : b->min.z());
        const double k[3] = {c.dot(ax), c.dot(ay), c.z()};
        for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], k[a]), hi[a] = std::max(hi[a], k[a]);
      }
    roadmap::ConvexRegion r;
    const Vec3 axes[3] = {ax, ay, Vec3::UnitZ()};
    for (int a = 0; a < 3; ++a) {
      r.planes.push_back({axes[a], hi[a] + grow});
      r.planes.push_back({-axes[a], -(lo[a] - grow)});
    }
    out.push_back(std::move(r));
  });
  return out;
}

}  // namespace dronecine::safety
