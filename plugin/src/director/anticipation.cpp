// Anticipation (issue 13): targets are predicted from their velocities (given by the caller,
// else a filtered finite difference of their poses) over the time the drone needs to reach
// its viewpoint; the plan goes to the predicted viewpoint, and at the end of the path the
// drone follows the moving viewpoint with its velocity as feed-forward.
#include <algorithm>
#include <cmath>

#include "director/director.hpp"

namespace dronecine::director {

namespace {

// Time constant of the velocity estimate (seconds): a 30 Hz tracker's jitter of a few
// millimetres becomes centimetres per second, while a walker's start or stop shows within
// half a second.
constexpr double kVelocityTimeConstant = 0.3;
// Step of the finite difference giving the viewpoint's velocity (seconds).
constexpr double kFeedForwardStep = 0.1;
// Rates (seconds of horizon per second) at which the anticipation horizon may rise and fall.
constexpr double kHorizonRise = 1.0, kHorizonFall = 2.0;

}  // namespace

void Director::estimate_target_velocities(double dt) {
  const double k = 1.0 - std::exp(-dt / kVelocityTimeConstant);
  targets_.for_each([&](Id, Target& t) {
    if (t.has_previous) t.estimated_velocity += k * ((t.position - t.previous_position) / dt - t.estimated_velocity);
    t.previous_position = t.position;
    t.has_previous = true;
  });
}

Vec3 Director::target_velocity(Id id) const {
  const Target& t = targets_.get(id);
  Vec3 v = t.velocity.squaredNorm() > 0 ? t.velocity : t.estimated_velocity;
  // Actors walk on the floor: the vertical part of a tracked head's velocity is its bob
  // (+-0.3 m/s in the sample walkers), which predicted seconds ahead would tilt the pair.
  v.z() = 0;
  return v;
}

double Director::arrival_time(const Drone& d) const {
  // Cruise speed over the straight distance, iterated once on the predicted viewpoint; the
  // roadmap path is longer, but the drone also accelerates less than the cruise suggests in
  // short hops, and the cap keeps any underestimate harmless.
  const double speed = settings_.framing_speed_fraction * d.spec.limits.max_speed;
  double t = std::min(settings_.anticipation_horizon, (viewpoint(d, 0) - d.state.position).norm() / speed);
  t = std::min(settings_.anticipation_horizon, (viewpoint(d, t) - d.state.position).norm() / speed);
  return t;
}

void Director::advance_horizon(Drone& d, double dt) const {
  // The goal is the viewpoint of the targets predicted d.horizon ahead. Recomputing the
  // horizon at each replan (the old way: arrival time at the plan, minus the time since)
  // jumped the goal by the targets' velocity times the change, up to 1.6 m for walkers:
  // the reference jumped at take-ups, replans turned and braked. Here the horizon follows
  // the arrival estimate at a bounded rate instead: falling at 1 s/s (the drone on its way)
  // the goal of steady walkers stands still; at most kHorizonRise s/s up and kHorizonFall
  // down, the goal moves at most (1 + rate) times the targets' speed.
  if (settings_.anticipation_horizon <= 0) {
    d.horizon = 0;
    return;
  }
  const double want = arrival_time(d);
  d.horizon = std::clamp(std::clamp(want, d.horizon - kHorizonFall * dt, d.horizon + kHorizonRise * dt), 0.0,
                         settings_.anticipation_horizon);
}

Vec3 Director::viewpoint_velocity(const Drone& d) const {
  if (d.assigned_viewpoint) return Vec3::Zero();
  return (viewpoint(d, kFeedForwardStep) - viewpoint(d, 0)) / kFeedForwardStep;
}

}  // namespace dronecine::director
