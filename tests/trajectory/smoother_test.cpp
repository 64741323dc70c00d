// The portal-constrained jerk minimisation (section 6.3) and the feasibility re-timing.
#include <gtest/gtest.h>

#include <random>

#include "common/error.hpp"
#include "sample_paths.hpp"
#include "trajectory/c4_system.hpp"

using namespace dronecine::trajectory;
using dronecine::trajectory::paths::random_path;

namespace {

void expect_in_portals(const SmoothResult& r, const paths::SamplePath& p) {
  const int n = static_cast<int>(p.keys.size()) - 1;
  EXPECT_LT((r.curve.joint(0) - p.keys.front()).norm(), 1e-9) << "first point moved";
  EXPECT_LT((r.curve.joint(n) - p.keys.back()).norm(), 1e-7) << "last point moved";
  for (int i = 1; i < n; ++i) {
    const Portal& portal = p.portals[static_cast<size_t>(i)];
    const Vec3 k = r.curve.joint(i), nrm = portal.normal.normalized();
    const Vec3 d = k - portal.centre;
    EXPECT_LE(std::abs(d.dot(nrm)), portal_tolerance(portal)) << "key point " << i << " off its plane";
    EXPECT_LE((d - d.dot(nrm) * nrm).norm(), portal.radius + portal_tolerance(portal)) << "key point " << i << " outside";
  }
}

// Denser than the re-timing's own sampling (301 per segment), so peaks between its samples
// are caught.
void expect_within_limits(const PiecewiseQuintic& c, const DynamicLimits& limits) {
  for (int i = 0; i < c.segment_count(); ++i) {
    const double T = c.segment_durations()[static_cast<size_t>(i)];
    for (int k = 0; k <= 300; ++k) {
      EXPECT_LE(c.segment_evaluate(i, T * k / 300, 1).norm(), limits.max_speed * 1.001) << "segment " << i;
      EXPECT_LE(c.segment_evaluate(i, T * k / 300, 2).norm(), limits.max_acceleration * 1.001) << "segment " << i;
    }
  }
}

class SmoothSweep : public ::testing::TestWithParam<std::tuple<int, unsigned>> {};

TEST_P(SmoothSweep, KeyPointsStayInsideTheirPortals) {
  const auto [n, seed] = GetParam();
  const auto p = random_path(n, seed);
  const auto r = smooth(p.keys, p.portals, SmoothSettings{});
  EXPECT_NE(r.status, SmoothStatus::SolverFailed) << r.solver_message;
  expect_in_portals(r, p);
}

TEST_P(SmoothSweep, OptimisedJerkIsNoMoreThanInterpolatingAndLessOnWidePortals) {
  const auto [n, seed] = GetParam();
  const auto p = random_path(n, seed);
  const auto r = smooth(p.keys, p.portals, SmoothSettings{});
  EXPECT_LE(r.jerk_optimised, r.jerk_interpolating);
  // The planner's turns are sharp and every portal is at least 5 cm wide: moving the points
  // must buy something.
  if (n >= 2) {
    EXPECT_LT(r.jerk_optimised, 0.99 * r.jerk_interpolating);
  }
}

TEST_P(SmoothSweep, ResultIsALocalMinimumInsideTheDisks) {
  const auto [n, seed] = GetParam();
  if (n < 2) GTEST_SKIP() << "no free key point";
  const auto p = random_path(n, seed);
  const auto r = smooth(p.keys, p.portals, SmoothSettings{});
  ASSERT_EQ(r.status, SmoothStatus::Optimal) << r.solver_message;
  const C4System sys(r.allocated_times);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    KeyMatrix k = r.keys;
    for (int i = 1; i < n; ++i) {
      const Portal& portal = p.portals[static_cast<size_t>(i)];
      const Vec3 nrm = portal.normal.normalized();
      Vec3 d = k.row(i).transpose() - portal.centre + 0.01 * portal.radius * Vec3(g(rng), g(rng), g(rng));
      d -= d.dot(nrm) * nrm;
      if (d.norm() > portal.radius) d *= portal.radius / d.norm();
      k.row(i) = (portal.centre + d).transpose();
    }
    EXPECT_GE(sys.jerk_integral(k), r.jerk_optimised * (1 - 1e-6)) << "trial " << trial;
  }
}

TEST_P(SmoothSweep, SpeedAndAccelerationLimitsHoldAfterRetiming) {
  const auto [n, seed] = GetParam();
  const auto p = random_path(n, seed);
  SmoothSettings s;
  s.limits.max_speed = 0.8;
  s.limits.max_acceleration = 0.5;
  s.times.nominal_speed = 2.0;  // deliberately too fast: re-timing must catch it
  const auto r = smooth(p.keys, p.portals, s);
  EXPECT_TRUE(r.retimed);
  EXPECT_GT(r.slowdown, 1.0);
  expect_within_limits(r.curve, s.limits);
  expect_in_portals(r, p);
}

TEST_P(SmoothSweep, SameInputGivesBitIdenticalCurve) {
  const auto [n, seed] = GetParam();
  const auto p = random_path(n, seed);
  const auto a = smooth(p.keys, p.portals, SmoothSettings{});
  const auto b = smooth(p.keys, p.portals, SmoothSettings{});
  ASSERT_EQ(a.curve.segment_count(), b.curve.segment_count());
  for (int i = 0; i < a.curve.segment_count(); ++i) EXPECT_EQ(a.curve.coefficients(i), b.curve.coefficients(i));
}

// A replanned curve for a drone already flying: it leaves with the drone's velocity and
// acceleration, its key points stay in their portals, the optimisation still only improves
// on the interpolating curve, and re-timing still brings it within the limits.
TEST_P(SmoothSweep, GivenStartStateIsKeptThroughOptimisationAndRetiming) {
  const auto [n, seed] = GetParam();
  const auto p = random_path(n, seed);
  SmoothSettings s;
  s.limits.max_speed = 1.2;
  s.limits.max_acceleration = 1.0;
  // 0.9 of the speed limit, pointing away from the first key point half the time.
  const Vec3 out = (p.keys[1] - p.keys[0]).normalized();
  const Vec3 side = out.cross(Vec3::UnitZ()).norm() > 1e-6 ? Vec3(out.cross(Vec3::UnitZ()).normalized()) : Vec3::UnitX();
  s.start_velocity = 1.08 * (seed % 2 ? side : Vec3(-out));
  s.start_acceleration = 0.3 * out;
  const auto r = smooth(p.keys, p.portals, s);
  EXPECT_NE(r.status, SmoothStatus::SolverFailed) << r.solver_message;
  EXPECT_LT((r.curve.evaluate(0, 1) - s.start_velocity).norm(), 1e-9);
  EXPECT_LT((r.curve.evaluate(0, 2) - s.start_acceleration).norm(), 1e-9);
  EXPECT_LT(r.curve.evaluate(r.curve.duration(), 1).norm(), 1e-7) << "still ends at rest";
  EXPECT_LE(r.jerk_optimised, r.jerk_interpolating);
  EXPECT_EQ(r.keys.rows(), n + 1) << "key points only";
  expect_in_portals(r, p);
  expect_within_limits(r.curve, s.limits);
}

// A start state for which re-timing never brought the curve within the limits: the
// director's replan from a drone flying (0.78, -0.53, 0.09) m/s in default.json, its curve
// timed at 1.25 m/s^2 (found while measuring issue 17's turn acceleration). The stretched
// durations grew to infinity and the C4 system refused them with InvalidArgument, which
// failed dc_step instead of letting the director fall back to the curve at rest. Whatever
// the smoother answers, it is a curve within the limits or Degenerate.
TEST(Smooth, GivenStartStateThatRetimingCannotFixIsDegenerate) {
  const std::vector<Vec3> keys = {{0x1.f0fa782d816bcp+2, 0x1.af3cfba37157p+1, 0x1.12330bb86b51p+1},
                                  {0x1.e83bf1f733b77p+2, 0x1.913528a0251b7p+1, 0x1.0ca58c944ac96p+1},
                                  {0x1.50c42eeab12f5p+2, 0x1.0294b0b867f2bp+2, 0x1.d5608934a361cp+0}};
  std::vector<Portal> portals(3);
  for (size_t i = 0; i < 3; ++i) portals[i].centre = keys[i];
  portals[1].normal = Vec3(-0x1.fc1d4d2a9a0a5p-1, 0x1.55daa6c2f01c9p-4, -0x1.71e1add4dce92p-4);
  portals[1].radius = 0x1.3d5186ca24687p-2;
  SmoothSettings s;
  s.limits.max_speed = 1.5;
  s.limits.max_acceleration = 0x1.402c9bf8840e2p+0;
  s.start_velocity = Vec3(0x1.8f71056cf43b1p-1, -0x1.0fcfb08a4cd5dp-1, 0x1.5caa278f46f2ap-4);
  s.start_acceleration = Vec3(-0x1.05dba8ac30cc4p-4, -0x1.5a9d01ea05018p-4, 0);
  try {
    const auto r = smooth(keys, portals, s);
    for (double T : r.curve.segment_durations()) EXPECT_TRUE(std::isfinite(T) && T > 0) << T;
    expect_within_limits(r.curve, s.limits);
  } catch (const dronecine::Error& e) {
    EXPECT_EQ(e.status(), dronecine::Status::Degenerate) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Paths, SmoothSweep,
                         ::testing::Combine(::testing::Values(1, 2, 5, 12, 40), ::testing::Values(3u, 11u, 29u)));

TEST(Smooth, GenerousLimitsNeedNoRetiming) {
  const auto p = random_path(10, 4);
  SmoothSettings s;
  s.limits.max_speed = 50;
  s.limits.max_acceleration = 50;
  const auto r = smooth(p.keys, p.portals, s);
  EXPECT_FALSE(r.retimed);
  EXPECT_DOUBLE_EQ(r.slowdown, 1.0);
}

TEST(Smooth, IterationLimitStillReturnsAFeasibleImprovedCurve) {
  const auto p = random_path(20, 8);
  SmoothSettings s;
  s.max_iterations = 2;
  const auto r = smooth(p.keys, p.portals, s);
  EXPECT_EQ(r.status, SmoothStatus::Approximate) << r.solver_message;
  EXPECT_LE(r.jerk_optimised, r.jerk_interpolating);
  expect_in_portals(r, p);
}

TEST(Smooth, ZeroRadiusPortalsPinTheKeyPoints) {
  auto p = random_path(6, 2);
  for (auto& portal : p.portals) portal.radius = 0;
  const auto r = smooth(p.keys, p.portals, SmoothSettings{});
  EXPECT_EQ(r.status, SmoothStatus::NotOptimised);
  for (int i = 0; i <= 6; ++i) EXPECT_LT((r.curve.joint(i) - p.keys[static_cast<size_t>(i)]).norm(), 1e-9);
}

TEST(Smooth, NoPortalsInterpolatesAndCoincidentPointsAreHandled) {
  std::vector<Vec3> keys{{0, 0, 1}, {0, 0, 1}, {1, 0, 1}, {1, 0, 1}};
  const auto r = smooth(keys, {}, SmoothSettings{});
  EXPECT_EQ(r.status, SmoothStatus::NotOptimised);
  EXPECT_TRUE(r.curve.coefficients(1).allFinite());
  EXPECT_GT(r.curve.duration(), 0);
}

TEST(Smooth, BadInputIsRefusedWithTheArgumentNamed) {
  auto p = random_path(4, 1);
  const auto message = [&](std::vector<Vec3> k, std::vector<Portal> q, SmoothSettings s) {
    try {
      smooth(k, q, s);
    } catch (const dronecine::Error& e) {
      EXPECT_EQ(e.status(), dronecine::Status::InvalidArgument);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({p.keys[0]}, {}, {}).find("at least 2"), std::string::npos);
  auto nan_keys = p.keys;
  nan_keys[2].y() = NAN;
  EXPECT_NE(message(nan_keys, p.portals, {}).find("key point 2"), std::string::npos);
  auto off = p.portals;
  off[2].centre += off[2].normal.normalized() * 0.5;
  EXPECT_NE(message(p.keys, off, {}).find("plane"), std::string::npos);
  auto zero_n = p.portals;
  zero_n[1].normal = Vec3::Zero();
  EXPECT_NE(message(p.keys, zero_n, {}).find("portal 1"), std::string::npos);
  SmoothSettings s;
  s.limits.max_speed = -1;
  EXPECT_NE(message(p.keys, p.portals, s).find("max_speed"), std::string::npos);
  EXPECT_NE(message(p.keys, std::vector<Portal>(2), {}).find("one per key point"), std::string::npos);
  s = SmoothSettings{};
  s.start_velocity = Vec3(0, 2 * s.limits.max_speed, 0);
  EXPECT_NE(message(p.keys, p.portals, s).find("start_velocity"), std::string::npos);
  s = SmoothSettings{};
  s.start_acceleration = Vec3(NAN, 0, 0);
  EXPECT_NE(message(p.keys, p.portals, s).find("start_acceleration"), std::string::npos);
}

}  // namespace
