// Push/pull collision avoidance: free segments along the half-line, the near-segment rule,
// and the blocked case.
#include <gtest/gtest.h>

#include "fixture.hpp"

using namespace mtest;
using namespace dronecine::manipulate;

namespace {

// Box obstacle 1 m thick across the line y = 10, x in [14, 15], between B and the desired point.
dctest::Soup wall() {
  dctest::Soup s;
  s.box(14, 8, 0, 15, 12, 4);
  return s;
}

// Segment ends are found by stepping, so they are exact to one min_step.
bool on_segment(const std::vector<Vec2>& segs, double t, double tol, int& index) {
  for (size_t i = 0; i < segs.size(); ++i)
    if (t >= segs[i].x() - tol && t <= segs[i].y() + tol) return index = static_cast<int>(i), true;
  return false;
}

}  // namespace

TEST(PushPull, FreeDesiredPointIsKept) {
  const auto sc = room();
  const Vec3 targets[] = {kA, kB};
  const auto r = push_pull(sc, targets, Clearances{}, kB, Vec3(16, 10, 1.7), Vec3(15, 10, 1.7));
  EXPECT_EQ(r.outcome, PushPull::Unchanged);
  EXPECT_NEAR((r.position - Vec3(16, 10, 1.7)).norm(), 0, 1e-12);
}

TEST(PushPull, SegmentsExcludeWallTargetsAndBounds) {
  const auto sc = room(wall());
  const Vec3 targets[] = {kA, kB};
  Clearances c;
  const auto segs = free_segments(sc, targets, c, kB, Vec3(1, 0, 0));
  ASSERT_EQ(segs.size(), 2u);
  // Near segment: from B's safety sphere to the wall minus the drone radius.
  EXPECT_NEAR(segs[0].x(), c.d_s + c.margin, 1e-2);
  EXPECT_NEAR(segs[0].y(), 2.0 - c.drone_radius - c.margin, 1e-2);
  // Far segment: behind the wall to the bounds.
  EXPECT_NEAR(segs[1].x(), 3.0 + c.drone_radius + c.margin, 1e-2);
  EXPECT_NEAR(segs[1].y(), 8.0 - c.drone_radius - c.margin, 1e-2);
  for (const auto& s : segs)
    for (int i = 0; i <= 20; ++i) EXPECT_GE(free_margin(sc, targets, c, kB + (s.x() + (s.y() - s.x()) * i / 20) * Vec3(1, 0, 0)), 0);
}

class PushPullSweep : public ::testing::TestWithParam<int> {};

// Desired points inside the wall, previous positions on the near side: the result lies on the
// near free segment, is free, and is the closest free point of the half-line to previous.
TEST_P(PushPullSweep, ResultIsOnTheNearFreeSegment) {
  const auto sc = room(wall());
  const Vec3 targets[] = {kA, kB};
  std::mt19937 rng(GetParam());
  std::uniform_real_distribution<double> u(-1, 1);
  Clearances c;
  for (int i = 0; i < 20; ++i) {
    const Vec3 desired(14.5, 10 + 1.5 * u(rng), 1.7 + 1.0 * u(rng));
    const Vec3 previous(13.2 + 0.3 * u(rng), 10 + 0.5 * u(rng), 1.7 + 0.5 * u(rng));
    const auto r = push_pull(sc, targets, c, kB, desired, previous);
    ASSERT_EQ(r.outcome, PushPull::Pushed);
    const Vec3 dir = (desired - kB).normalized();
    const auto segs = free_segments(sc, targets, c, kB, dir);
    const double t = (r.position - kB).dot(dir);
    EXPECT_NEAR((kB + t * dir - r.position).norm(), 0, 1e-9) << "stays on the half-line";
    int seg = -1;
    ASSERT_TRUE(on_segment(segs, t, c.min_step, seg)) << "t = " << t << " first segment " << segs[0].transpose();
    const double desired_t = (desired - kB).norm();
    EXPECT_LT(segs[seg].y(), desired_t) << "the near side of the wall";
    EXPECT_GE(free_margin(sc, targets, c, r.position), 0);
    EXPECT_FALSE(sc.sphere_collides(r.position, c.drone_radius));
    // No free point of any segment is closer to previous (sampled).
    const double best = (r.position - previous).norm();
    for (const auto& s : segs)
      for (int k = 0; k <= 200; ++k) {
        const double tt = s.x() + (s.y() - s.x()) * k / 200;
        EXPECT_GE((kB + tt * dir - previous).norm(), best - c.min_step);
      }
  }
}
INSTANTIATE_TEST_SUITE_P(Seeds, PushPullSweep, ::testing::Values(1, 2, 3));

TEST(PushPull, NoFreeSegmentLeavesDroneWhereItWas) {
  // A block filling the room from 0.9 m beyond B: along +x the half-line from B is within d_S
  // of B until it reaches the block (minus the drone radius), and the block reaches the bounds.
  dctest::Soup s;
  s.box(12.9, 0, 0, 20, 20, 5);
  const auto sc = room(s);
  const Vec3 targets[] = {kA, kB};
  const Vec3 previous(10, 12, 1.7);
  const auto r = push_pull(sc, targets, Clearances{}, kB, Vec3(14, 10, 1.7), previous);
  EXPECT_EQ(r.outcome, PushPull::Blocked);
  EXPECT_EQ(r.position, previous);
}

TEST(PushPull, OutsideBoundsIsPulledBackIn) {
  const auto sc = room();
  const Vec3 targets[] = {kA, kB};
  Clearances c;
  const auto r = push_pull(sc, targets, c, kB, Vec3(12, 10, 7), Vec3(12, 10, 4));
  ASSERT_EQ(r.outcome, PushPull::Pushed);
  EXPECT_LE(r.position.z(), 5.0 - c.drone_radius);
  EXPECT_GE(free_margin(sc, targets, c, r.position), 0);
}

TEST(PushPull, BadClearancesAreRefused) {
  Clearances c;
  c.d_s = -1;
  EXPECT_THROW(validate(c), dronecine::Error);
  c = {};
  c.drone_radius = NAN;
  EXPECT_THROW(validate(c), dronecine::Error);
}
