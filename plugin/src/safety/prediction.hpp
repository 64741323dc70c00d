#pragma once
// Constant-velocity prediction of everything that moves (obstacles, other drones) over the
// safety horizon, and where a drone goes to get out of the way: sideways off a moving hazard's
// line, or up the clearance gradient of a still one (never towards the hazard).
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "safety/hazards.hpp"
#include "safety/safety_filter.hpp"

namespace dronecine::safety {

struct Threat {
  HazardKind kind = HazardKind::Obstacle;
  int32_t index = -1;
  double time = 0;   // s from now to the first predicted gap below the need
  double gap = 0;    // m, the smallest predicted gap over the horizon
};

// The first moving hazard (obstacle or drone) predicted within `need` metres (surface to the
// point) of a point standing at p over [0, horizon]; nullopt when none.
std::optional<Threat> predict_threat(const Surroundings& s, const Vec3& p, double horizon, double need);

// Smallest gap over [0, horizon] between p and every moving hazard, predicted.
double predicted_gap(const Surroundings& s, const Vec3& p, double horizon);

// A point near p where, over the horizon, no moving hazard comes within `need` and the static
// scene and bounds leave `static_need`: p moved sideways off the threat's line of motion (on
// the side p is on) or, for a still hazard, along the clearance gradient. nullopt: none found
// within reach.
std::optional<Vec3> escape_point(const Surroundings& s, const Vec3& p, const Threat& threat, double horizon, double need,
                                 double static_need);

// For each moving hazard (obstacle, other drone, actor): the moment over (0, horizon] when it
// comes nearest to a drone at p flying on at v, both at constant velocity, as a Hazard with
// time > 0 (its normal points from the hazard to the drone at that moment). Only approaches
// that come within `reach` (m, surface gap) are returned.
std::vector<Hazard> closest_approaches(const Surroundings& s, const Vec3& p, const Vec3& v, double horizon, double reach);
// The same along the path the drone takes without a new command (`drone_at(t)`, t >= 0;
// safety::coasting gives the airframe's, tilt lag included), v its velocity now.
// With `need` > 0 (the drone's radius + margin), an obstacle predicted within it also gets the
// way over its top where the scene leaves room for it (Hazard::over), and a sideways way out
// that ends against static geometry is marked (Hazard::side_blocked).
std::vector<Hazard> closest_approaches(const Surroundings& s, const std::function<Vec3(double)>& drone_at, const Vec3& v,
                                       double horizon, double reach, double need = 0);

// The margin a flight keeps: the smallest predicted gap, less `need`, to every moving hazard
// (constant-velocity predictions) over (0, horizon], and to the bounds, the caller's regions
// and (with_static: FCL's distance, the costly part) static geometry over (0, static_until].
// -inf when a gap is NaN.
double flight_margin(const Surroundings& s, const std::function<Vec3(double)>& drone_at, double horizon, double need,
                     double static_until, bool with_static = true);

// The fallback of the last-line filter (docs/safety.md, "Held escapes"). Its conditions are
// linear, each about one moment of one hazard; where no command meets them all, their least
// relaxation can split the difference between two ways out and take neither, and where they
// are met the filtered command held may still be predicted to come inside radius + margin of
// a moving hazard (what stands still is left to the conditions while they are met).
// In either case the held flights (safety::held_flight) of constant commands at the limits
// (full tilt towards one of 16 world headings or none, each climbing, level or descending)
// are compared by the margin they keep (flight_margin, static geometry over their first
// second), and the best is flown while it keeps more than the filter's own command would held.
//   filtered: the filter's command (world-frame u); filter_met: it meets every condition;
//   previous: the escape flown last step (kept while nearly as good, so two headings of equal
//   promise do not alternate); need: radius + margin.
// Returns the command to fly instead, or nullopt to fly the filter's.
std::optional<Vec3> held_escape(const Surroundings& s, const FilterState& x, const control::QuadrotorModel& m,
                                const Vec3& filtered, bool filter_met, const std::optional<Vec3>& previous, double need,
                                double horizon);

// Convex regions (oriented boxes) swept by each moving obstacle over the horizon, grown by
// `grow` metres: the planner keeps paths out of where obstacles will be, not only where they are.
std::vector<roadmap::ConvexRegion> swept_regions(const Surroundings& s, double horizon, double grow);

}  // namespace dronecine::safety
