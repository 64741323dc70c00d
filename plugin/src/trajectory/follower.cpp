#include "trajectory/follower.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace dronecine::trajectory {

namespace {
constexpr int kSearchSamples = 32;
constexpr int kGoldenIterations = 40;
// Spacing of the bend-speed profile: a bend much tighter than this is averaged over it, and a
// 2 cm radius already caps the speed at 0.14 m/s for 1 m/s^2.
constexpr double kProfileStep = 0.02;
constexpr int kMaxProfileSamples = 20000;
// Inverting an interval's cubic: 1e-6 of its length is far below the 2 cm spacing.
constexpr int kHermiteIterations = 30;
constexpr double kHermiteTolerance = 1e-6;

// Curvature of the circle through three points (0 when they are collinear or coincide).
double circle_curvature(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double ab = (b - a).norm(), bc = (c - b).norm(), ca = (a - c).norm();
  const double denom = ab * bc * ca;
  return denom > 0 ? 2 * (b - a).cross(c - a).norm() / denom : 0.0;
}

// tau in [0, 1] where the cubic Hermite with H(0) = 0, H'(0) = m0, H(1) = s1, H'(1) = m1
// reaches target (0 < target < s1): Newton steps kept inside a bisection bracket, so a
// Hermite that is not monotone (speeds that disagree with the length) still gives a root.
double hermite_inverse(double m0, double s1, double m1, double target) {
  const auto H = [&](double x) {
    const double x2 = x * x, x3 = x2 * x;
    return (x3 - 2 * x2 + x) * m0 + (3 * x2 - 2 * x3) * s1 + (x3 - x2) * m1;
  };
  const auto dH = [&](double x) { return (3 * x * x - 4 * x + 1) * m0 + 6 * x * (1 - x) * s1 + (3 * x * x - 2 * x) * m1; };
  double lo = 0, hi = 1, x = target / s1;
  for (int it = 0; it < kHermiteIterations; ++it) {
    const double f = H(x) - target;
    if (std::abs(f) < kHermiteTolerance * s1) break;
    (f > 0 ? hi : lo) = x;
    const double d = dH(x);
    double next = d > 0 ? x - f / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    x = next;
  }
  return x;
}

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
  table_speeds_.reserve(arc_.table_times().size());
  for (double t : arc_.table_times()) table_speeds_.push_back(curve_->evaluate(t, 1).norm());
  build_profile();
}

// The curve's timing kept its acceleration within the limits, but following it at the
// user's speed does not: at 0.9 m/s a 7 cm bend asks 12 m/s^2 of a drone that has 2 (a
// 12 degree tilt), and the controller saturates. So: the speed each bend allows, then a
// backward pass so that it is reached braking at max_acceleration.
//
// The samples are every 2 cm of arc length as before, but found without inverting s(t) per
// sample (a Newton search over Gauss-Legendre integrals, which cost 0.1-1 ms per curve
// inside dc_step). Inside each interval of the arc-length table, s(t) is taken as the cubic
// Hermite through the table's lengths and the speeds at the interval's ends, and that cubic
// is inverted instead: no curve evaluation but the sample itself. At a rest point (s ~ t^3)
// the cubic is exact to leading order, so the samples stay where they were there too.
void TimeFreeFollower::build_profile() {
  const PiecewiseQuintic& c = *curve_;
  const auto& tt = arc_.table_times();
  const auto& ss = arc_.table_lengths();
  const double L = arc_.length();
  const int n = std::max(2, std::min(kMaxProfileSamples, static_cast<int>(std::ceil(L / kProfileStep))));
  profile_step_ = L / n;
  std::vector<Vec3> pts(static_cast<size_t>(n + 1));
  size_t k = 0;  // table interval of the current sample
  int seg = 0;
  double seg_t0 = 0, m0 = 0, m1 = 0;
  const auto enter = [&](size_t interval) {
    seg = static_cast<int>(interval / ArcLength::kSubdivisions);
    seg_t0 = c.segment_start(seg);
    const double h = tt[interval + 1] - tt[interval];
    m0 = h * c.segment_evaluate(seg, tt[interval] - seg_t0, 1).norm();
    m1 = h * c.segment_evaluate(seg, tt[interval + 1] - seg_t0, 1).norm();
  };
  enter(0);
  pts[0] = c.evaluate(0);
  for (int j = 1; j <= n; ++j) {
    const double u = j == n ? L : j * profile_step_;
    const size_t before = k;
    while (k + 2 < tt.size() && ss[k + 1] < u) ++k;
    if (k != before) enter(k);
    const double ds = ss[k + 1] - ss[k];
    const double tau = ds > 0 ? hermite_inverse(m0, ds, m1, std::clamp(u - ss[k], 0.0, ds)) : 0.0;
    pts[static_cast<size_t>(j)] = c.segment_evaluate(seg, tt[k] + tau * (tt[k + 1] - tt[k]) - seg_t0, 0);
  }
  allowed_.assign(static_cast<size_t>(n + 1), s_.max_speed);
  for (int j = 1; j < n; ++j) {
    const auto i = static_cast<size_t>(j);
    const double kappa = circle_curvature(pts[i - 1], pts[i], pts[i + 1]);
    if (kappa > 0) allowed_[i] = std::min(s_.max_speed, std::sqrt(s_.max_acceleration / kappa));
  }
  // The ends: as their neighbours (the stop at the end is step()'s discrete brake, which a
  // profile ending at 0 would only approach and never reach).
  allowed_[0] = allowed_[1];
  allowed_[static_cast<size_t>(n)] = allowed_[static_cast<size_t>(n - 1)];
  for (int j = n - 1; j >= 0; --j) {
    const double next = allowed_[static_cast<size_t>(j + 1)];
    allowed_[static_cast<size_t>(j)] =
        std::min(allowed_[static_cast<size_t>(j)], std::sqrt(next * next + 2 * s_.max_acceleration * profile_step_));
  }
}

double TimeFreeFollower::allowed_speed(double u) const {
  if (!(profile_step_ > 0)) return 0;
  const double x = std::clamp(u / profile_step_, 0.0, static_cast<double>(allowed_.size() - 1));
  const auto k = static_cast<size_t>(x);
  if (k + 1 >= allowed_.size()) return allowed_.back();
  const double f = x - static_cast<double>(k);
  return allowed_[k] + f * (allowed_[k + 1] - allowed_[k]);
}

// Closest point within [u_prev, u_prev + window]: coarse samples, then golden section around
// the best one. Only forward: the drone never gets a goal behind where it already was.
//
// The search is the one it always was (the same 33 arc-length samples, the same bracket, 40
// golden steps), but in curve time: the squared distance has the same minimiser in t as in
// u (s(t) is monotone), and a curve evaluation costs a twentieth of ArcLength::point (whose
// Newton inversion integrates the speed by Gauss-Legendre at every step). The coarse samples
// are placed by the arc-length table's cubic Hermite (as build_profile does, 1e-6 of an
// interval), the bracket's ends by the exact inversion, and the minimiser's arc length by one
// integral: 41 us -> a few us per drone and step in dc_step, the answer within 1e-8 m of the
// search in u (tests/trajectory/follower_test.cpp).
double TimeFreeFollower::closest(const Vec3& drone) const {
  const double lo = goal_.closest_u, hi = std::min(arc_.length(), lo + s_.search_window);
  const double h = (hi - lo) / kSearchSamples;
  if (!(h > 0)) return lo;
  const PiecewiseQuintic& c = *curve_;
  const auto& tt = arc_.table_times();
  const auto& ss = arc_.table_lengths();
  size_t k = 0;
  {
    const auto it = std::upper_bound(ss.begin(), ss.end(), lo);
    k = std::min(static_cast<size_t>(std::max<std::ptrdiff_t>(it - ss.begin() - 1, 0)), ss.size() - 2);
  }
  const auto sample = [&](double u) {  // curve time near arc length u (u ascending over the calls)
    while (k + 2 < tt.size() && ss[k + 1] < u) ++k;
    const double ds = ss[k + 1] - ss[k], dt = tt[k + 1] - tt[k];
    if (!(ds > 0)) return tt[k];
    const double tau = hermite_inverse(dt * table_speeds_[k], ds, dt * table_speeds_[k + 1], std::clamp(u - ss[k], 0.0, ds));
    return tt[k] + tau * dt;
  };
  const auto dist2_t = [&](double t) { return (c.evaluate(t) - drone).squaredNorm(); };
  int best = 0;
  double best_d = (arc_.point(lo) - drone).squaredNorm();
  for (int j = 1; j <= kSearchSamples; ++j)
    if (const double d = dist2_t(sample(lo + j * h)); d < best_d) best_d = d, best = j;
  double a = arc_.time_at(lo + std::max(0, best - 1) * h), b = arc_.time_at(lo + std::min(kSearchSamples, best + 1) * h);
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double x = b - g * (b - a), y = a + g * (b - a), fx = dist2_t(x), fy = dist2_t(y);
  for (int it = 0; it < kGoldenIterations; ++it) {
    if (fx < fy) b = y, y = x, fy = fx, x = b - g * (b - a), fx = dist2_t(x);
    else a = x, x = y, fx = fy, y = a + g * (b - a), fy = dist2_t(y);
  }
  return std::clamp(arc_.length_at(0.5 * (a + b)), lo, hi);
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
  v = std::clamp(std::max(std::min({v, v_brake, allowed_speed(start)}), g.speed - amax * dt), 0.0, s_.max_speed);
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
