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
// Time constant of the viewpoint velocity the arrival time is estimated with (seconds): a
// prediction seconds ahead needs the sustained motion, not a gait's swing or a loop's turn
// (looped_bvh's viewpoint passes 2 m/s within a stride; with the instant velocity, and the
// meeting at the cruise only, the drone gave up anticipating there: 84% -> 54% of held ticks
// within 0.1; with both as below 74%).
constexpr double kSustainedTimeConstant = 1.0;

// The first time t >= 0 at which a point leaving the origin at speed s meets one starting at
// r and moving at velocity u, |r + u t| = s t: the smallest non-negative root of
// (u.u - s^2) t^2 + 2 r.u t + r.r = 0; negative when there is none.
double meeting_time(const Vec3& r, const Vec3& u, double s) {
  const double a = u.squaredNorm() - s * s, b = 2 * r.dot(u), c = r.squaredNorm();
  if (std::abs(a) < 1e-12) return b < 0 ? c / -b : -1;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return -1;
  const double q = std::sqrt(disc);
  double best = -1;
  for (const double t : {(-b - q) / (2 * a), (-b + q) / (2 * a)})
    if (t >= 0 && (best < 0 || t < best)) best = t;
  return best;
}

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
  // When a drone flying straight at the framing cruise meets the viewpoint moving on at its
  // sustained velocity; if only at its top speed, then (the safety filter and the controller
  // let a lagging drone speed up). The roadmap path is longer, but the drone also accelerates
  // less than the cruise suggests in short hops, and the cap keeps any underestimate
  // harmless. Never, as for runners faster than the drone (run_stop_turn): a goal predicted
  // ahead of them is never reached either. The distance over the cruise, capped, was used
  // before and kept that goal 2 s ahead of runners the drone did not catch (opt-in master 5%
  // of held ticks within 0.1); the horizon is then 0 and the drone heads for where they are.
  const Vec3 r = viewpoint(d, 0) - d.state.position;
  const Vec3 u = d.sustained_viewpoint_velocity;
  double t = meeting_time(r, u, settings_.framing_speed_fraction * d.spec.limits.max_speed);
  if (t < 0) t = meeting_time(r, u, d.spec.limits.max_speed);
  return t < 0 ? 0.0 : std::min(settings_.anticipation_horizon, t);
}

void Director::keep_goal_in_free_space(const World& w, Drone& d) const {
  // The targets predicted seconds ahead can put their viewpoint in a wall or outside the
  // flight volume, where no plan can end (Fly.TwoDroneScenario... planned to an "invalid goal"
  // at 7.06 s): the horizon is shortened to the longest of a few steps whose viewpoint a drone
  // fits at. At horizon 0 it is the request's own viewpoint, as without anticipation.
  constexpr int kSteps = 8;
  if (d.horizon <= 0 || !w.scene) return;
  const double h = d.horizon;
  for (int k = kSteps; k > 0; --k) {
    d.horizon = h * k / kSteps;
    if (!w.scene->sphere_collides(viewpoint(d, d.horizon), d.spec.radius)) return;
  }
  d.horizon = 0;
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
  d.sustained_viewpoint_velocity += (1.0 - std::exp(-dt / kSustainedTimeConstant)) *
                                    (viewpoint_velocity(d) - d.sustained_viewpoint_velocity);
  const double want = arrival_time(d);
  d.horizon = std::clamp(std::clamp(want, d.horizon - kHorizonFall * dt, d.horizon + kHorizonRise * dt), 0.0,
                         settings_.anticipation_horizon);
}

Vec3 Director::viewpoint_velocity(const Drone& d) const {
  if (d.assigned_viewpoint) return Vec3::Zero();
  return (viewpoint(d, kFeedForwardStep) - viewpoint(d, 0)) / kFeedForwardStep;
}

}  // namespace dronecine::director
