// The director's safety layer (docs/safety.md): what each drone must keep clear of, the
// predictions that move its goal out of a moving hazard's way before clearance drops, escape
// from inside radius + margin, and the last-line filter on every command that leaves dc_step.
#include <cmath>
#include <limits>

#include "director/director.hpp"
#include "safety/prediction.hpp"
#include "safety/safety_filter.hpp"

namespace dronecine::director {

namespace {

// The prediction acts at radius + margin + this (m): the dodge starts while there is still
// room to brake, not when the margin is already being eaten.
constexpr double kDodgeBuffer = 0.25;
// A dodge ends when its goal is predicted clear by this much more (m), so a hazard hovering at
// the threshold does not toggle it every frame.
constexpr double kDodgeHysteresis = 0.1;
// The filter's second static nearest point is taken this far ahead along the velocity (s).
constexpr double kLookahead = 0.5;
// An obstacle whose velocity changed by more than this (m/s) since the plan moved its sweep
// by more than the margin over the horizon (0.1 m/s x 2.5 s = 0.25 m): plan again.
constexpr double kPredictionChange = 0.1;
// The filter's conditions count as met (held_escape) below this excess (m/s or m, their units).
constexpr double kEscapeExcess = 1e-3;

std::vector<Vec3> obstacle_velocities(const safety::Surroundings& env) {
  std::vector<Vec3> v;
  if (env.scene) env.scene->obstacles().for_each([&](int32_t, const scene::Shape& s) { v.push_back(s.velocity); });
  return v;
}

bool predictions_changed(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  if (a.size() != b.size()) return true;
  for (size_t i = 0; i < a.size(); ++i)
    if ((a[i] - b[i]).norm() > kPredictionChange) return true;
  return false;
}

// m: two framed heads closer than this are one point for the Drone Toric Space (it needs two
// distinct targets); a centimetre is far below any separation a framing can show.
constexpr double kCoincidentTargets = 0.01;

}  // namespace

bool Director::framed_targets_coincide(const Drone& d) const {
  if (d.view.target_count != 2) return false;
  const Vec3 a = targets_.get(d.view.targets[0]).position, b = targets_.get(d.view.targets[1]).position;
  const double horizon = d.horizon;
  const Vec3 a_then = a + horizon * target_velocity(d.view.targets[0]), b_then = b + horizon * target_velocity(d.view.targets[1]);
  return (a - b).norm() < kCoincidentTargets || (a_then - b_then).norm() < kCoincidentTargets;
}

void Director::set_safety_settings(const safety::SafetySettings& s) {
  safety::validate(s);
  safety_ = s;
}

safety::Surroundings Director::surroundings_of(const World& w, const Drone& self) const {
  safety::Surroundings env;
  env.scene = w.scene;
  if (w.scene) env.floor_z = w.scene->floor_z();
  env.target_radius = safety_.target_radius;
  if (w.tags) env.regions = w.tags->regions();
  drones_.for_each([&](Id id, const Drone& o) {
    if (&o == &self) return;
    env.drones.push_back({o.state.position, o.state.velocity, o.spec.radius, id.index});
  });
  targets_.for_each([&](Id id, const Target& t) { env.targets.push_back({t.position, t.velocity, 0, id.index}); });
  return env;
}

void Director::guard(const safety::Surroundings& env, Drone& d) {
  const Vec3 p = d.state.position;
  const double r = d.spec.radius, need_now = r + safety_.margin, need_soon = need_now + kDodgeBuffer;
  d.out.escaping = d.out.dodging = false;
  d.out.threat_kind = -1;
  d.out.threat_time = 0;
  auto velocities = obstacle_velocities(env);
  if (predictions_changed(velocities, d.predicted_with)) {
    if ((d.mode == Mode::Framing || d.mode == Mode::Sketch) && !d.path.points.empty()) d.needs_plan = true;
    d.predicted_with = std::move(velocities);
  }
  // Inside radius + margin of anything: leave along rising clearance, sideways off a moving
  // hazard's line (never towards it), before anything else.
  const auto close = safety::hazards_at(env, p, p, need_now, safety_);
  if (!close.empty()) {
    const auto nearest = *std::min_element(close.begin(), close.end(), [](const auto& a, const auto& b) { return a.gap < b.gap; });
    std::optional<Vec3> out;
    if (nearest.kind == safety::HazardKind::Obstacle || nearest.kind == safety::HazardKind::Drone ||
        nearest.kind == safety::HazardKind::Target)
      out = safety::escape_point(env, p, {nearest.kind, nearest.index, 0, nearest.gap}, safety_.horizon, need_soon, need_now);
    if (!out) out = p + nearest.normal * (need_soon - nearest.gap);
    d.dodge = out;
    if (d.mode == Mode::Idle) d.hold = *out;  // holding: stay where it escaped to
    d.out.escaping = true;
    d.out.threat_kind = static_cast<int>(nearest.kind);
    return;
  }
  // A moving hazard predicted at the goal within the horizon: dodge before it arrives.
  const bool has_goal = d.mode == Mode::Idle || d.mode == Mode::Framing;
  const Vec3 goal = d.mode == Mode::Framing ? d.out.viewpoint : d.hold;
  // A framing goal is placed by the actors and moves with them: predicting them at it would
  // dodge every time they walk towards the camera. Escape (above) and the filter keep them.
  safety::Surroundings at_goal = env;
  at_goal.predict_targets = d.mode != Mode::Framing;
  const auto threat = has_goal ? safety::predict_threat(at_goal, goal, safety_.horizon, need_soon) : std::nullopt;
  if (threat) {
    d.out.threat_kind = static_cast<int>(threat->kind);
    d.out.threat_time = threat->time;
    // The dodge point is a fixed point, not placed by the actors: it is kept clear of their
    // predictions too (stress seed 4 episode 343: a framing drone dodging a prop flew to a point
    // an actor was running at and met it, 0.043 m inside).
    const bool keep = d.dodge && safety::predicted_gap(env, *d.dodge, safety_.horizon) >= need_soon;
    if (!keep) {
      auto q = safety::escape_point(env, goal, *threat, safety_.horizon, need_soon + kDodgeHysteresis, need_now);
      // No dodge point near the goal: stay clear from where the drone is.
      if (!q) q = safety::escape_point(env, p, *threat, safety_.horizon, need_soon + kDodgeHysteresis, need_now);
      if (q) d.dodge = q;
    }
    d.out.dodging = d.dodge.has_value();
    return;
  }
  if (d.dodge && safety::predicted_gap(at_goal, goal, safety_.horizon) >= need_soon + kDodgeHysteresis) {
    // The way is clear again: back to the shot, on a fresh plan from where the drone is.
    d.dodge.reset();
    if (d.mode == Mode::Framing || d.mode == Mode::Sketch) d.needs_plan = true;
  }
  d.out.dodging = d.dodge.has_value();
}

void Director::filter_command(const safety::Surroundings& env, Drone& d, double dt) {
  const Vec3 p = d.state.position, v = d.state.velocity;
  auto hazards = safety::hazards_at(env, p, p + v * kLookahead, std::numeric_limits<double>::infinity(), safety_);
  d.out.gaps = safety::min_gaps(hazards);
  // Where moving hazards will come nearest, so the filter starts a sideways escape while one
  // still exists instead of fleeing straight ahead of a faster hazard once it is close.
  // Along the path the airframe takes as it leans now: a drone already tilting out of a line
  // sees the side it is going to, and keeps going to it.
  const safety::FilterState x{p, v, d.state.yaw, safety::world_tilt(d.state.roll, d.state.pitch, d.state.yaw)};
  const auto& model = d.controller->settings().model;
  const auto drone_at = [&x, &model](double t) { return safety::coasting(x, model, t); };
  for (auto& h : safety::closest_approaches(env, drone_at, v, safety_.horizon, std::numeric_limits<double>::infinity(),
                                               d.spec.radius + safety_.margin))
    hazards.push_back(h);
  d.out.filtered = false;
  if (!safety_.filter) return;
  control::Command wanted;
  wanted.roll = d.out.command.roll;
  wanted.pitch = d.out.command.pitch;
  wanted.vertical_speed = d.out.command.vertical_speed;
  wanted.yaw_rate = d.out.command.yaw_rate;
  wanted.gimbal_tilt = d.out.command.tilt;
  auto res = safety::filter_command(x, wanted, model, dt, d.spec.radius, hazards, safety_);
  held_escape(env, d, x, res);
  d.out.filtered = res.changed;
  d.out.command.roll = res.command.roll;
  d.out.command.pitch = res.command.pitch;
  d.out.command.vertical_speed = res.command.vertical_speed;
  d.out.command.yaw_rate = res.command.yaw_rate;
}

void Director::held_escape(const safety::Surroundings& env, Drone& d, const safety::FilterState& x, safety::FilterResult& res) {
  // Only while the filter binds (or an escape is under way): a command it left alone met every
  // condition with room. Taken only where the conditions cannot be met, it left 4 avoidable
  // contacts in stress seed 6's 500 episodes; also where the filtered command held is predicted
  // inside radius + margin (here), 2 (docs/safety.md).
  if (!res.changed && !d.held_escape) return;
  const auto& model = d.controller->settings().model;
  d.held_escape = safety::held_escape(env, x, model, safety::command_vector(res.command, x.yaw), res.worst_excess <= kEscapeExcess,
                                      d.held_escape, d.spec.radius + safety_.margin, safety_.horizon);
  if (!d.held_escape) return;
  res.command = safety::with_vector(res.command, *d.held_escape, x.yaw);
  res.command.yaw_rate = 0;  // the heading was chosen in the body's present tilt box
  res.changed = true;
}

}  // namespace dronecine::director
