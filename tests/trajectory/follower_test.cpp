// Arc-length reparametrisation and the time-free following of section 6.4.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "common/error.hpp"
#include "sample_paths.hpp"
#include "trajectory/follower.hpp"

using namespace dronecine::trajectory;
using dronecine::trajectory::paths::random_path;

namespace {

std::shared_ptr<const PiecewiseQuintic> curve_for(int n, unsigned seed) {
  const auto p = random_path(n, seed);
  return std::make_shared<const PiecewiseQuintic>(smooth(p.keys, p.portals, SmoothSettings{}).curve);
}

class ArcSweep : public ::testing::TestWithParam<std::tuple<int, unsigned>> {};

TEST_P(ArcSweep, LengthIsMonotoneAndInvertsAndMatchesAPolyline) {
  const auto [n, seed] = GetParam();
  const auto c = curve_for(n, seed);
  const ArcLength arc(*c);
  double polyline = 0, prev = 0;
  const int m = 4000;
  for (int k = 1; k <= m; ++k) polyline += (c->evaluate(c->duration() * k / m) - c->evaluate(c->duration() * (k - 1) / m)).norm();
  EXPECT_NEAR(arc.length(), polyline, 1e-4 * polyline);
  for (int k = 0; k <= 100; ++k) {
    const double u = arc.length() * k / 100;
    const double t = arc.time_at(u);
    EXPECT_GE(t, prev - 1e-12);
    prev = t;
    EXPECT_NEAR(arc.length_at(t), u, 1e-7 * (1 + arc.length()));
    EXPECT_NEAR(arc.tangent(u).norm(), 1.0, 1e-9);
  }
}

TEST_P(ArcSweep, FollowerOnTheCurveAdvancesMonotonicallyWithinClampsAndFinishes) {
  const auto [n, seed] = GetParam();
  const auto c = curve_for(n, seed);
  FollowSettings s;
  TimeFreeFollower f(c, s);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> stick(-5, 5);
  const double dt = 1.0 / 30;
  Vec3 drone = c->evaluate(0);
  double prev_u = 0, prev_closest = 0, prev_speed = 0;
  FollowGoal g;
  for (int step = 0; step < 20000 && !g.finished; ++step) {
    // Wild stick input for a while, then full speed ahead so the run ends.
    const double input = step < 300 ? stick(rng) : 5.0;
    g = f.step(dt, drone, input, FollowInput::Acceleration);
    EXPECT_GE(g.goal_u, prev_u);
    EXPECT_GE(g.closest_u, prev_closest);
    EXPECT_LE(g.speed, s.max_speed + 1e-12);
    EXPECT_LE(std::abs(g.speed - prev_speed), s.max_acceleration * dt + 1e-12);
    EXPECT_LE(g.goal_u - g.closest_u, s.max_lead + 1e-9);
    EXPECT_TRUE(g.position.allFinite() && g.velocity.allFinite() && g.acceleration.allFinite());
    prev_u = g.goal_u, prev_closest = g.closest_u, prev_speed = g.speed;
    drone = g.position;  // a perfect drone
  }
  EXPECT_TRUE(g.finished);
  EXPECT_LT((g.position - c->evaluate(c->duration())).norm(), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Curves, ArcSweep, ::testing::Combine(::testing::Values(1, 4, 15), ::testing::Values(2u, 9u)));

TEST(Follower, ClosestPointTracksAnOffsetDroneWithoutGoingBack) {
  const auto c = curve_for(8, 5);
  TimeFreeFollower f(c, FollowSettings{});
  const ArcLength& arc = f.arc();
  const double dt = 0.05;
  double prev = 0;
  for (double u = 0; u < arc.length(); u += 0.02) {
    // The drone 5 cm off the curve, normal to it.
    Vec3 off = arc.tangent(u).cross(Vec3::UnitZ());
    if (off.norm() < 1e-6) off = Vec3::UnitX();
    const auto g = f.step(dt, arc.point(u) + 0.05 * off.normalized(), 1.0, FollowInput::Speed);
    EXPECT_NEAR(g.closest_u, u, 0.06);
    EXPECT_GE(g.closest_u, prev);
    prev = g.closest_u;
  }
  // Flying back towards the start does not move the closest point backwards.
  const auto g = f.step(dt, arc.point(0), 1.0, FollowInput::Speed);
  EXPECT_GE(g.closest_u, prev);
}

// The closest-point search as it was before it moved to curve time: 33 samples in arc length,
// golden section in arc length, every evaluation an exact ArcLength::point.
double closest_in_arc_length(const ArcLength& arc, double lo, double window, const Vec3& drone) {
  const double hi = std::min(arc.length(), lo + window);
  const auto dist2 = [&](double u) { return (arc.point(u) - drone).squaredNorm(); };
  const int n = 32;
  const double h = (hi - lo) / n;
  if (!(h > 0)) return lo;
  int best = 0;
  double best_d = dist2(lo);
  for (int k = 1; k <= n; ++k)
    if (const double d = dist2(lo + k * h); d < best_d) best_d = d, best = k;
  double a = lo + std::max(0, best - 1) * h, b = lo + std::min(n, best + 1) * h;
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double c = b - g * (b - a), d = a + g * (b - a), fc = dist2(c), fd = dist2(d);
  for (int it = 0; it < 40; ++it) {
    if (fc < fd) b = d, d = c, fd = fc, c = b - g * (b - a), fc = dist2(c);
    else a = c, c = d, fc = fd, d = a + g * (b - a), fd = dist2(d);
  }
  return std::max(lo, 0.5 * (a + b));
}

// The search runs in curve time (cheaper evaluations): it must find the point the arc-length
// search found, for drones on, near and far off random curves (seeds not used elsewhere).
TEST(Follower, ClosestPointInCurveTimeMatchesTheSearchInArcLength) {
  int compared = 0;
  double worst = 0;
  for (unsigned seed : {31u, 47u, 58u}) {
    const auto c = curve_for(12, seed);
    FollowSettings s;
    TimeFreeFollower f(c, s);
    const ArcLength& arc = f.arc();
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> off(-0.4, 0.4);
    const double dt = 1.0 / 30;
    for (int step = 0; step < 3000 && !f.last().finished; ++step) {
      const double prev = f.last().closest_u;
      const double u = std::min(arc.length(), prev + 0.03);
      const Vec3 drone = arc.point(u) + Vec3(off(rng), off(rng), off(rng));
      const double want = closest_in_arc_length(arc, prev, s.search_window, drone);
      const auto g = f.step(dt, drone, 1.0, FollowInput::Speed);
      // Same point, or (where the distance is flat) one as near to the drone.
      const double du = std::abs(g.closest_u - want);
      const double dd = (arc.point(g.closest_u) - drone).norm() - (arc.point(want) - drone).norm();
      EXPECT_TRUE(du < 1e-6 || dd < 1e-9) << "seed " << seed << " step " << step << ": " << g.closest_u << " vs " << want;
      worst = std::max(worst, du);
      ++compared;
    }
  }
  EXPECT_GT(compared, 500);
  RecordProperty("worst_du", std::to_string(worst));
}

TEST(Follower, SpeedModeReachesTheClampedSpeedAndBrakesForTheEnd) {
  const auto c = curve_for(10, 3);
  FollowSettings s;
  s.max_speed = 1.0;
  TimeFreeFollower f(c, s);
  const double dt = 0.02;
  Vec3 drone = c->evaluate(0);
  double top = 0;
  FollowGoal g;
  for (int i = 0; i < 100000 && !g.finished; ++i) {
    g = f.step(dt, drone, 10.0, FollowInput::Speed);
    top = std::max(top, g.speed);
    drone = g.position;
  }
  EXPECT_NEAR(top, 1.0, 1e-12);
  EXPECT_TRUE(g.finished);
}

// A drone taking up a new curve in flight: the goal runs from the start at the given speed
// (clamped to max_speed), not from rest.
TEST(Follower, InitialSpeedIsTakenUpAndClamped) {
  const auto c = curve_for(6, 5);
  const double dt = 0.02;
  for (const double v0 : {0.0, 0.8, 5.0}) {
    FollowSettings s;
    s.max_speed = 1.2;
    s.max_acceleration = 1.0;
    s.initial_speed = v0;
    TimeFreeFollower f(c, s);
    const FollowGoal g = f.step(dt, c->evaluate(0), 1.2, FollowInput::Speed);
    const double start = std::min(v0, s.max_speed);
    // One step changes the speed by at most max_acceleration * dt, from the initial speed.
    EXPECT_NEAR(g.speed, std::min(start + s.max_acceleration * dt, s.max_speed), 1e-12) << "v0 " << v0;
    EXPECT_NEAR(g.goal_u, g.speed * dt, 1e-9) << "v0 " << v0;
  }
}

// A path that turns back on itself (the drone's first plan in the default scenario does) is
// a tight bend when followed at cruise speed: the reference's centripetal acceleration
// kappa v^2 would be many times what the drone has. The follower slows for it in time, so the
// reference stays within max_acceleration, and speeds up again after it.
TEST(Follower, BendsAreTakenAtTheSpeedMaxAccelerationAllows) {
  const std::vector<Vec3> keys = {{0, 0, 1}, {0, 2, 1}, {0.3, 2.2, 1}, {0.6, 0.5, 1}, {2, 0, 1}};
  const auto c = std::make_shared<const PiecewiseQuintic>(smooth(keys, {}, SmoothSettings{}).curve);
  FollowSettings s;
  s.max_speed = 1.5;
  s.max_acceleration = 1.0;
  TimeFreeFollower f(c, s);
  const ArcLength& arc = f.arc();
  double kappa_max = 0;
  for (double u = 0.05; u < arc.length() - 0.05; u += 0.01) kappa_max = std::max(kappa_max, arc.curvature(u).norm());
  ASSERT_GT(kappa_max * 0.9 * 0.9, 4 * s.max_acceleration) << "the premise: at 0.9 m/s the bend asks > 4 m/s^2";
  const double dt = 0.02;
  double worst_centripetal = 0, slowest_in_bend = INFINITY, top_after = 0;
  FollowGoal g;
  for (int i = 0; i < 100000 && !g.finished; ++i) {
    g = f.step(dt, g.position.isZero() ? c->evaluate(0) : g.position, 0.9, FollowInput::Speed);
    const double kappa = arc.curvature(g.goal_u).norm();
    worst_centripetal = std::max(worst_centripetal, kappa * g.speed * g.speed);
    if (kappa > 2) slowest_in_bend = std::min(slowest_in_bend, g.speed);
    if (g.goal_u > 0.75 * arc.length()) top_after = std::max(top_after, g.speed);
  }
  EXPECT_TRUE(g.finished);
  // 2 cm profile samples average the bend's peak curvature a little: 10% margin.
  EXPECT_LT(worst_centripetal, 1.1 * s.max_acceleration);
  EXPECT_LT(slowest_in_bend, 0.6);
  EXPECT_GT(top_after, 0.85) << "back at the asked 0.9 m/s after the bend";
}

// The profile as it was first built: a sample every 2 cm of arc length, each found by
// inverting s(t). The follower now samples in curve time inside the arc-length table's
// intervals (no inversion, 0.1-1 ms less per replan inside dc_step); the caps must not move.
std::vector<double> reference_profile(const ArcLength& arc, const FollowSettings& s, double& step) {
  const double L = arc.length();
  const int n = std::max(2, static_cast<int>(std::ceil(L / 0.02)));
  step = L / n;
  std::vector<Vec3> pts(static_cast<size_t>(n + 1));
  for (int k = 0; k <= n; ++k) pts[static_cast<size_t>(k)] = arc.point(k * step);
  std::vector<double> v(static_cast<size_t>(n + 1), s.max_speed);
  for (int k = 1; k < n; ++k) {
    const Vec3 &a = pts[static_cast<size_t>(k - 1)], &b = pts[static_cast<size_t>(k)], &c = pts[static_cast<size_t>(k + 1)];
    const double den = (b - a).norm() * (c - b).norm() * (a - c).norm();
    const double kappa = den > 0 ? 2 * (b - a).cross(c - a).norm() / den : 0.0;
    if (kappa > 0) v[static_cast<size_t>(k)] = std::min(s.max_speed, std::sqrt(s.max_acceleration / kappa));
  }
  v[0] = v[1];
  v[static_cast<size_t>(n)] = v[static_cast<size_t>(n - 1)];
  for (int k = n - 1; k >= 0; --k)
    v[static_cast<size_t>(k)] = std::min(v[static_cast<size_t>(k)], std::sqrt(v[static_cast<size_t>(k + 1)] * v[static_cast<size_t>(k + 1)] + 2 * s.max_acceleration * step));
  return v;
}

// Against the 2 cm arc-length profile, on the bend test's path, random paths (3-40 segments),
// one starting with a velocity away from its path, and a tight zigzag: the same grid, and
// every cap within 1 per mille where the curve does not nearly reverse (the samples sit where
// the inverted s(t) puts them, within the Hermite's error of the exact arc length).
TEST(Follower, TheBendProfileMatchesTheArcLengthSampledOne) {
  std::vector<std::shared_ptr<const PiecewiseQuintic>> curves;
  const std::vector<Vec3> bend = {{0, 0, 1}, {0, 2, 1}, {0.3, 2.2, 1}, {0.6, 0.5, 1}, {2, 0, 1}};
  curves.push_back(std::make_shared<const PiecewiseQuintic>(smooth(bend, {}, SmoothSettings{}).curve));
  const std::vector<Vec3> zigzag = {{0, 0, 1}, {0.4, 0.1, 1}, {0, 0.2, 1}, {0.4, 0.3, 1}, {0, 0.4, 1}, {0.4, 0.5, 1.2}};
  curves.push_back(std::make_shared<const PiecewiseQuintic>(smooth(zigzag, {}, SmoothSettings{}).curve));
  for (const int n : {3, 10, 40})
    for (const unsigned seed : {1u, 2u, 7u}) curves.push_back(curve_for(n, seed));
  {
    const auto p = random_path(8, 5);
    SmoothSettings ss;
    ss.start_velocity = (p.keys[0] - p.keys[1]).normalized() * 1.0;  // leaving away from the path
    curves.push_back(std::make_shared<const PiecewiseQuintic>(smooth(p.keys, p.portals, ss).curve));
  }
  for (size_t i = 0; i < curves.size(); ++i) {
    SCOPED_TRACE("curve " + std::to_string(i));
    FollowSettings s;
    s.max_speed = 1.5;
    s.max_acceleration = 1.0;
    const TimeFreeFollower f(curves[i], s);
    const auto& v = f.profile_speeds();
    double step = 0;
    const auto ref = reference_profile(f.arc(), s, step);
    ASSERT_EQ(v.size(), ref.size()) << "the same 2 cm grid";
    EXPECT_NEAR(f.profile_step(), step, 1e-12);
    double worst = 0, worst_abs = 0, at = 0, ref_at = 0;
    int capped = 0;
    for (size_t k = 0; k < ref.size(); ++k) {
      if (std::abs(v[k] - ref[k]) / ref[k] > worst) worst = std::abs(v[k] - ref[k]) / ref[k], at = k * step, ref_at = ref[k];
      worst_abs = std::max(worst_abs, std::abs(v[k] - ref[k]));
      capped += ref[k] < s.max_speed - 1e-9;
    }
    // Where the curve nearly reverses (the zigzag, and the curve leaving backwards), the speed
    // dips inside a table interval and the Hermite's s(t) is off by up to a few millimetres
    // (measured: 0.6% and 5.6%, at most 0.013 m/s, on caps of 0.19 and 0.23 m/s).
    const bool reverses = i == 1 || i + 1 == curves.size();
    EXPECT_LT(worst, reverses ? 0.06 : 1e-3) << "at u = " << at << " m, reference cap " << ref_at;
    EXPECT_LT(worst_abs, 0.015);
    if (i < 2) EXPECT_GT(capped, 10) << "the premise: the bends cap the speed";
  }
}

TEST(Follower, BadInputsAreRefused) {
  const auto c = curve_for(3, 1);
  FollowSettings s;
  s.max_speed = 0;
  EXPECT_THROW(TimeFreeFollower(c, s), dronecine::Error);
  for (const double bad : {-0.1, static_cast<double>(NAN), static_cast<double>(INFINITY)}) {
    FollowSettings t;
    t.initial_speed = bad;
    EXPECT_THROW(TimeFreeFollower(c, t), dronecine::Error) << bad;
  }
  TimeFreeFollower f(c, FollowSettings{});
  EXPECT_THROW(f.step(0, Vec3::Zero(), 1, FollowInput::Speed), dronecine::Error);
  EXPECT_THROW(f.step(0.1, Vec3(NAN, 0, 0), 1, FollowInput::Speed), dronecine::Error);
  EXPECT_THROW(f.step(0.1, Vec3::Zero(), INFINITY, FollowInput::Speed), dronecine::Error);
  EXPECT_THROW(f.step(0.1, Vec3::Zero(), 1, static_cast<FollowInput>(7)), dronecine::Error);
}

}  // namespace
