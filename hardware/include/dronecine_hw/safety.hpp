#pragma once
// The last word before a command reaches a drone, whatever the planner asked for:
//  - geofence: the scene bounds shrunk by a margin (not at the floor, where drones take off
//    and land). A predicted stopping point outside it (reaction time plus braking distance at
//    the drone's deceleration) or a breach of the margin -> hover; in the margin for
//    fence_land_after, or outside the bounds themselves -> land.
//  - tracking: no pose for stale_hover_after (100 ms) -> hover; for lost_land_after -> land.
//    A drone never tracked hovers from its first check and lands after lost_land_after.
//  - link loss -> land. Operator panic -> every drone lands.
// Land decisions latch per drone until reset(), so a drone that lost tracking does not take
// the planner's commands again because one pose came back.
#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>

#include "dronecine_hw/ardrone_link.hpp"

namespace dronecine::hw {

struct Box {
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();
  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
};

struct SafetyConfig {
  Box geofence;                    // metres, world frame; usually the scene bounds
  double fence_margin = 0.3;       // m; AR.Drone 2.0 with hull is about 0.52 m across
  double fence_lookahead = 0.3;    // s; reaction: command latency plus the attitude response
  double brake_deceleration = 2.0; // m/s^2; g * tan(12 deg), the AR.Drone's default max tilt
  double floor_tolerance = 0.1;    // m below the floor still "inside" (tracking noise on the ground)
  double fence_land_after = 1.0;   // s outside the margin before giving up and landing
  double stale_hover_after = 0.1;  // s; the 100 ms
  double lost_land_after = 1.0;    // s
};

enum class SafetyAction { Pass = 0, Hover = 1, Land = 2 };  // ordered by severity
enum class SafetyReason { None, PredictedFenceBreach, FenceMargin, OutsideFence, TrackingStale, TrackingLost, LinkLost, Panic };
const char* to_string(SafetyAction a);
const char* to_string(SafetyReason r);

struct SafetyDecision {
  SafetyAction action = SafetyAction::Pass;
  SafetyReason reason = SafetyReason::None;
  std::string message;
};

// What the supervisor knows of one drone this tick.
struct DroneObservation {
  std::optional<double> last_pose_time;  // local clock time of the newest tracker pose, if any
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  bool link_ok = true;
};

class SafetySupervisor {
 public:
  // Throws std::invalid_argument for an empty or inverted fence, or non-positive times.
  explicit SafetySupervisor(SafetyConfig config);

  SafetyDecision check(int drone, const DroneObservation& obs, double now);
  void panic(const std::string& why);
  bool panicked() const { return panicked_; }
  void reset(int drone);
  const SafetyConfig& config() const { return config_; }

  // Sends the decision to the link: Pass -> move(wanted), Hover -> hover(), Land -> land().
  static void apply(const SafetyDecision& d, ArDroneLink& link, const Motion& wanted);

 private:
  struct PerDrone {
    std::optional<double> outside_since;
    std::optional<double> first_seen;  // time we first checked it, for "never tracked"
    std::optional<SafetyDecision> landed;  // latched land decision
  };
  SafetyDecision fence(PerDrone& d, const DroneObservation& obs, double now) const;
  SafetyDecision tracking(PerDrone& d, const DroneObservation& obs, double now) const;

  SafetyConfig config_;
  Box inner_, outer_;
  bool panicked_ = false;
  std::string panic_reason_;
  std::map<int, PerDrone> drones_;
};

}  // namespace dronecine::hw
