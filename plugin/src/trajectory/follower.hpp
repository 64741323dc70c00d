#pragma once
// Time-free following (section 6.4): the user (or a scenario) drives the speed along the
// curve; each step tracks the curve point closest to the drone, monotonically from the
// previous one, and produces the goal ahead of it with its velocity and acceleration as the
// controller's feed-forward.
#include <memory>
#include <vector>

#include "trajectory/arc_length.hpp"

namespace dronecine::trajectory {

enum class FollowInput {
  Acceleration = 0,  // input is the acceleration along the path, m/s^2
  Speed = 1,         // input is the desired speed along the path, m/s, reached at max_acceleration
};

struct FollowSettings {
  double max_speed = 1.5;         // m/s; the clamp the paper puts on the user's speed
  double max_acceleration = 1.0;  // m/s^2; likewise, keeps the drone within tracking reach. It
                                  // bounds the centripetal part too: the speed is capped at
                                  // sqrt(max_acceleration / curvature) and braked for in time
                                  // (the curve's own timing, which respected it, is not used)
  double search_window = 2.0;     // m ahead of the previous closest point searched each step
  double max_lead = 1.0;          // m the goal may run ahead of the closest point (so a lagging
                                  // drone is waited for instead of left behind)
  // m/s along the path at its start, >= 0, above max_speed it is clamped: a replanned curve
  // taken up by a drone already flying continues at its speed instead of starting at rest.
  double initial_speed = 0.0;
};
void validate(const FollowSettings& s);

struct FollowGoal {
  Vec3 position = Vec3::Zero();      // world frame, on the curve
  Vec3 velocity = Vec3::Zero();      // m/s
  Vec3 acceleration = Vec3::Zero();  // m/s^2 (tangential plus centripetal)
  double closest_u = 0;              // arc length of the point closest to the drone
  double goal_u = 0;                 // arc length of the goal
  double speed = 0;                  // current speed along the path, after clamping
  double length = 0;                 // total arc length
  bool finished = false;             // goal at the end of the curve and stopped
};

class TimeFreeFollower {
 public:
  TimeFreeFollower(std::shared_ptr<const PiecewiseQuintic> curve, FollowSettings settings);

  // dt > 0 (s); drone: its current position; input per mode, clamped to the settings.
  FollowGoal step(double dt, const Vec3& drone, double input, FollowInput mode);
  const FollowGoal& last() const { return goal_; }
  const ArcLength& arc() const { return arc_; }
  // The bend-speed profile: the speed allowed (m/s) at arc lengths k * profile_step() (m).
  double profile_step() const { return profile_step_; }
  const std::vector<double>& profile_speeds() const { return allowed_; }

 private:
  double closest(const Vec3& drone) const;
  void build_profile();
  // Highest speed at arc length u from which the drone can still take every later bend at
  // max_acceleration.
  double allowed_speed(double u) const;
  std::shared_ptr<const PiecewiseQuintic> curve_;
  ArcLength arc_;
  FollowSettings s_;
  double profile_step_ = 0;     // m between samples of the speed profile
  std::vector<double> allowed_;  // allowed_speed at k * profile_step_
  std::vector<double> table_speeds_;  // |dc/dt| at the arc-length table's times (closest())
  FollowGoal goal_;
};

}  // namespace dronecine::trajectory
