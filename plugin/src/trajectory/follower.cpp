#include "trajectory/follower.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace dronecine::trajectory {

namespace {
constexpr int kSearchSamples = 32;
constexpr int kGoldenIterations = 40;

void positive(double v, const char* name) {
  if (!(v > 0 && std::isfinite(v))) fail(Status::InvalidArgument, name, " must be > 0, got ", v);
}
}  // namespace

void validate(const FollowSettings& s) {
  positive(s.max_speed, "max_speed");
  positive(s.max_acceleration, "max_acceleration");
  positive(s.search_window, "search_window");
  positive(s.max_lead, "max_lead");
  if (!(s.initial_speed >= 0 && std::isfinite(s.initial_speed)))
    fail(Status::InvalidArgument, "initial_speed must be >= 0 and finite, got ", s.initial_speed);
}

TimeFreeFollower::TimeFreeFollower(std::shared_ptr<const PiecewiseQuintic> curve, FollowSettings settings)
    : curve_(std::move(curve)), arc_(*curve_), s_(settings) {
  validate(s_);
  goal_.length = arc_.length();
  goal_.position = arc_.point(0);
  goal_.speed = std::min(s_.initial_speed, s_.max_speed);
}

// Closest point within [u_prev, u_prev + window]: coarse samples, then golden section around
// the best one. Only forward: the drone never gets a goal behind where it already was.
double TimeFreeFollower::closest(const Vec3& drone) const {
  const double lo = goal_.closest_u, hi = std::min(arc_.length(), lo + s_.search_window);
  const auto dist2 = [&](double u) { return (arc_.point(u) - drone).squaredNorm(); };
  const double h = (hi - lo) / kSearchSamples;
  if (!(h > 0)) return lo;
  int best = 0;
  double best_d = dist2(lo);
  for (int k = 1; k <= kSearchSamples; ++k)
    if (const double d = dist2(lo + k * h); d < best_d) best_d = d, best = k;
  double a = lo + std::max(0, best - 1) * h, b = lo + std::min(kSearchSamples, best + 1) * h;
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double c = b - g * (b - a), d = a + g * (b - a), fc = dist2(c), fd = dist2(d);
  for (int it = 0; it < kGoldenIterations; ++it) {
    if (fc < fd) b = d, d = c, fd = fc, c = b - g * (b - a), fc = dist2(c);
    else a = c, c = d, fc = fd, d = a + g * (b - a), fd = dist2(d);
  }
  return std::max(lo, 0.5 * (a + b));
}

FollowGoal TimeFreeFollower::step(double dt, const Vec3& drone, double input, FollowInput mode) {
  positive(dt, "dt");
  if (!geometry::finite(drone)) fail(Status::InvalidArgument, "drone position is not finite");
  if (!std::isfinite(input)) fail(Status::InvalidArgument, "input is not finite (", input, ")");
  if (mode != FollowInput::Acceleration && mode != FollowInput::Speed)
    fail(Status::InvalidArgument, "mode must be 0 (acceleration) or 1 (speed), got ", static_cast<int>(mode));

  FollowGoal g = goal_;
  g.closest_u = closest(drone);
  goal_.closest_u = g.closest_u;
  const double amax = s_.max_acceleration;
  double a = mode == FollowInput::Acceleration
                 ? std::clamp(input, -amax, amax)
                 : std::clamp((std::clamp(input, 0.0, s_.max_speed) - g.speed) / dt, -amax, amax);
  double v = g.speed + a * dt;
  // Brake in time to stop at the end: the largest v whose discrete stopping distance at
  // max_acceleration, v^2 / 2a + v dt, fits in what is left. The acceleration clamp wins
  // over the brake, so the speed never changes by more than max_acceleration * dt.
  const double start = std::max(g.goal_u, g.closest_u);
  const double left = std::max(0.0, g.length - start);
  const double v_brake = amax * (-dt + std::sqrt(dt * dt + 2 * left / amax));
  v = std::clamp(std::max(std::min(v, v_brake), g.speed - amax * dt), 0.0, s_.max_speed);
  g.goal_u = std::min({start + v * dt, g.length, g.closest_u + s_.max_lead});
  g.goal_u = std::max(g.goal_u, goal_.goal_u);
  if (g.goal_u >= g.length && v <= amax * dt) v = 0;
  a = (v - g.speed) / dt;
  g.speed = v;
  const Vec3 T = arc_.tangent(g.goal_u);
  g.position = arc_.point(g.goal_u);
  g.velocity = T * v;
  g.acceleration = T * a + arc_.curvature(g.goal_u) * v * v;
  g.finished = g.goal_u >= g.length - 1e-9 && v == 0;
  goal_ = g;
  return g;
}

}  // namespace dronecine::trajectory
