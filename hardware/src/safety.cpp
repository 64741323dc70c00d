#include "dronecine_hw/safety.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dronecine::hw {

namespace {

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(3);
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

SafetyDecision decide(SafetyAction a, SafetyReason r, std::string msg) { return {a, r, std::move(msg)}; }

}  // namespace

const char* to_string(SafetyAction a) {
  switch (a) {
    case SafetyAction::Pass: return "pass";
    case SafetyAction::Hover: return "hover";
    case SafetyAction::Land: return "land";
  }
  return "unknown";
}

const char* to_string(SafetyReason r) {
  switch (r) {
    case SafetyReason::None: return "none";
    case SafetyReason::PredictedFenceBreach: return "predicted-fence-breach";
    case SafetyReason::FenceMargin: return "fence-margin";
    case SafetyReason::OutsideFence: return "outside-fence";
    case SafetyReason::TrackingStale: return "tracking-stale";
    case SafetyReason::TrackingLost: return "tracking-lost";
    case SafetyReason::LinkLost: return "link-lost";
    case SafetyReason::Panic: return "panic";
  }
  return "unknown";
}

SafetySupervisor::SafetySupervisor(SafetyConfig config) : config_(config) {
  const Box& f = config_.geofence;
  if (!f.min.allFinite() || !f.max.allFinite() || !((f.max - f.min).array() > 2 * config_.fence_margin).all())
    throw std::invalid_argument("SafetyConfig.geofence " + vec(f.min) + " .. " + vec(f.max) +
                                " must be finite and larger than twice the margin " + std::to_string(config_.fence_margin) +
                                " m on every axis");
  for (double v : {config_.fence_lookahead, config_.brake_deceleration, config_.floor_tolerance, config_.fence_land_after, config_.stale_hover_after, config_.lost_land_after})
    if (!std::isfinite(v) || v <= 0)
      throw std::invalid_argument("SafetyConfig: lookahead and timeouts must be positive, got " + std::to_string(v));
  if (!std::isfinite(config_.fence_margin) || config_.fence_margin < 0)
    throw std::invalid_argument("SafetyConfig.fence_margin must be >= 0, got " + std::to_string(config_.fence_margin));
  inner_.min = f.min.array() + config_.fence_margin;
  inner_.max = f.max.array() - config_.fence_margin;
  inner_.min.z() = f.min.z() - config_.floor_tolerance;
  outer_ = f;
  outer_.min.z() -= config_.floor_tolerance;
}

void SafetySupervisor::panic(const std::string& why) {
  panicked_ = true;
  panic_reason_ = why.empty() ? "operator panic" : why;
}

void SafetySupervisor::reset(int drone) { drones_.erase(drone); }

SafetyDecision SafetySupervisor::tracking(PerDrone& d, const DroneObservation& obs, double now) const {
  const double since = obs.last_pose_time ? *obs.last_pose_time : *d.first_seen;
  const double age = now - since;
  const std::string what = obs.last_pose_time ? "no tracker pose for " : "never tracked, for ";
  if (age > config_.lost_land_after)
    return decide(SafetyAction::Land, SafetyReason::TrackingLost, what + std::to_string(age) + " s: landing");
  // A drone never tracked has no known position: it gets no planner commands at all.
  if (age > config_.stale_hover_after || !obs.last_pose_time)
    return decide(SafetyAction::Hover, SafetyReason::TrackingStale, what + std::to_string(age) + " s: hovering");
  return {};
}

SafetyDecision SafetySupervisor::fence(PerDrone& d, const DroneObservation& obs, double now) const {
  if (!obs.position.allFinite() || !obs.velocity.allFinite())
    return decide(SafetyAction::Land, SafetyReason::OutsideFence, "non-finite tracked state " + vec(obs.position));
  if (!outer_.contains(obs.position))
    return decide(SafetyAction::Land, SafetyReason::OutsideFence,
                  "position " + vec(obs.position) + " is outside the geofence: landing");
  if (!inner_.contains(obs.position)) {
    if (!d.outside_since) d.outside_since = now;
    if (now - *d.outside_since > config_.fence_land_after)
      return decide(SafetyAction::Land, SafetyReason::FenceMargin,
                    "position " + vec(obs.position) + " inside the fence margin for " +
                        std::to_string(now - *d.outside_since) + " s: landing");
    return decide(SafetyAction::Hover, SafetyReason::FenceMargin,
                  "position " + vec(obs.position) + " is inside the fence margin: hovering");
  }
  d.outside_since.reset();
  const Eigen::Vector3d ahead = obs.position + obs.velocity * config_.fence_lookahead +
                                obs.velocity * obs.velocity.norm() / (2 * config_.brake_deceleration);
  if (!inner_.contains(ahead))
    return decide(SafetyAction::Hover, SafetyReason::PredictedFenceBreach,
                  "predicted stopping point " + vec(ahead) + " leaves the geofence: hovering");
  return {};
}

SafetyDecision SafetySupervisor::check(int drone, const DroneObservation& obs, double now) {
  PerDrone& d = drones_[drone];
  if (!d.first_seen) d.first_seen = now;
  if (d.landed) return *d.landed;
  SafetyDecision out;
  if (panicked_) out = decide(SafetyAction::Land, SafetyReason::Panic, panic_reason_ + ": landing all drones");
  else if (!obs.link_ok) out = decide(SafetyAction::Land, SafetyReason::LinkLost, "link lost: landing");
  else {
    const SafetyDecision t = tracking(d, obs, now);
    // A stale pose says nothing reliable about where the drone is, so the fence is only
    // judged on fresh tracking.
    out = t.action == SafetyAction::Pass ? fence(d, obs, now) : t;
  }
  if (out.action == SafetyAction::Land) d.landed = out;
  return out;
}

void SafetySupervisor::apply(const SafetyDecision& d, ArDroneLink& link, const Motion& wanted) {
  switch (d.action) {
    case SafetyAction::Pass: link.move(wanted); break;
    case SafetyAction::Hover: link.hover(); break;
    case SafetyAction::Land: link.land(); break;
  }
}

}  // namespace dronecine::hw
