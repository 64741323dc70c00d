// Drone Toric Space: property sweeps over seeded random targets, safety distances and
// coordinates (surface safety, C1 junctions, round trips, the toric angle, regions, bad input).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "common/error.hpp"
#include "toric/drone_toric_space.hpp"
#include "toric/toric_surface.hpp"

using namespace dronecine;
using namespace dronecine::toric;
using geometry::kPi;

namespace {

struct Rng {
  std::mt19937_64 g;
  explicit Rng(uint64_t seed) : g(seed) {}
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
  Vec3 vec(double s) { return {uni(-s, s), uni(-s, s), uni(-s, s)}; }
};

// Random targets: separations from 5 cm to 30 m, heights different, d_s from 0.1 to 3 m
// (so d_s > separation happens often).
TwoTargets random_targets(Rng& rng) {
  TwoTargets t;
  t.a = rng.vec(20);
  Vec3 dir = rng.vec(1);
  if (rng.uni(0, 1) < 0.1) dir = Vec3(rng.uni(-1e-10, 1e-10), 0, 1);  // near-vertical AB
  t.b = t.a + dir.normalized() * std::exp(rng.uni(std::log(0.05), std::log(30.0)));
  t.d_s = std::exp(rng.uni(std::log(0.1), std::log(3.0)));
  return t;
}

double random_alpha(Rng& rng, const TwoTargets& t) {
  const double hi = max_alpha(t);
  // Log-uniform on [hi / 1000, hi] plus the ends themselves.
  const double u = rng.uni(0, 1);
  if (u < 0.02) return hi;
  return hi * std::exp(rng.uni(std::log(1e-3), 0.0));
}

Status status_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_GT(std::string(e.what()).size(), 10u);
    return e.status();
  }
  return Status::Ok;
}

class ToricSweep : public ::testing::TestWithParam<uint64_t> {};

}  // namespace

TEST_P(ToricSweep, EveryPointIsSafeAndFinite) {
  Rng rng(GetParam());
  for (int i = 0; i < 2000; ++i) {
    const TwoTargets t = random_targets(rng);
    const double alpha = random_alpha(rng, t);
    const TwoTargetSurface s(t, alpha);
    const double phi = rng.uni(-1, 1), theta = rng.uni(-1, 1);
    const Vec3 p = s.point(phi, theta);
    ASSERT_TRUE(geometry::finite(p));
    const double scale = 1e-12 * std::max(1.0, (p - t.a).norm());
    EXPECT_GE((p - t.a).norm(), t.d_s - scale) << "alpha " << alpha << " theta " << theta;
    EXPECT_GE((p - t.b).norm(), t.d_s - scale) << "alpha " << alpha << " theta " << theta;
  }
}

TEST_P(ToricSweep, PureToricPartSeesTargetsUnderAlpha) {
  Rng rng(GetParam() + 100);
  int tested = 0;
  for (int i = 0; i < 3000; ++i) {
    const TwoTargets t = random_targets(rng);
    const TwoTargetSurface s(t, random_alpha(rng, t));
    const double theta = rng.uni(-1, 1), phi = rng.uni(-1, 1);
    if (!s.on_toric_part(theta)) continue;
    ++tested;
    const Vec3 p = s.point(phi, theta);
    const Vec3 pa = t.a - p, pb = t.b - p;
    EXPECT_NEAR(std::atan2(pa.cross(pb).norm(), pa.dot(pb)), s.alpha(), 1e-9);
  }
  EXPECT_GT(tested, 500);
}

// C1 at the junctions: the one-sided finite-difference tangents of the section curve agree
// with each other and with the analytic tangent, on either side of T_A and T_B.
TEST_P(ToricSweep, SurfaceIsC1AtJunctions) {
  Rng rng(GetParam() + 200);
  for (int i = 0; i < 2000; ++i) {
    const TwoTargets t = random_targets(rng);
    const TwoTargetSurface s(t, random_alpha(rng, t) * 0.999);
    for (double wj : {s.junction_omega(), kPi - s.junction_omega()}) {
      const double h = 1e-6 * std::min({wj, kPi - wj, 1.0});
      if (h <= 1e-12) continue;
      const Vec2 x0 = s.section_point(wj);
      const Vec2 left = (x0 - s.section_point(wj - h)).normalized();
      const Vec2 right = (s.section_point(wj + h) - x0).normalized();
      EXPECT_NEAR(left.dot(right), 1.0, 1e-5) << "alpha " << s.alpha() << " d " << s.separation() << " ds " << t.d_s;
      const Vec2 an_l = s.section_tangent(wj - h).normalized(), an_r = s.section_tangent(wj + h).normalized();
      EXPECT_NEAR(an_l.dot(an_r), 1.0, 1e-5);
      EXPECT_NEAR(an_l.dot(left), 1.0, 1e-5);
      // Position continuity: J(e) = |X(w+e) - X(w-e)| ~ gap + 2 e |X'|, so 2 J(e) - J(2e) ~ gap.
      // At tiny alpha the toric circle (radius r) meets the rays from M at a grazing angle ~alpha,
      // which amplifies its rounding (~r * 1e-16) by 1/alpha: hence the r / alpha term.
      const auto jump = [&](double e) { return (s.section_point(wj + e) - s.section_point(wj - e)).norm(); };
      const double tol = 1e-9 * std::max(1.0, x0.norm()) + 1e-13 * s.toric_radius() / s.alpha();
      EXPECT_LT(std::abs(2 * jump(1e-10) - jump(2e-10)), tol)
          << "alpha " << s.alpha() << " max " << max_alpha(t) << " d " << s.separation() << " ds " << t.d_s << " wj " << wj
          << " speed " << s.section_tangent(wj).norm() << " J " << jump(1e-10) << " " << jump(2e-10);
    }
  }
}

TEST_P(ToricSweep, WorldDtsWorldRoundTrip) {
  Rng rng(GetParam() + 300);
  for (int i = 0; i < 3000; ++i) {
    TwoTargets t = random_targets(rng);
    const double alpha = std::max(random_alpha(rng, t), 0.02 * max_alpha(t));
    const DtsCoord c{alpha, rng.uni(-1, 1), rng.uni(-1, 1)};
    const Vec3 p = dts_to_world(t, c);
    if ((p - t.a).norm() > 200) continue;  // 1e-9 m is below double precision far away
    const DtsCoord back = world_to_dts(t, p);
    const Vec3 q = dts_to_world(t, back);
    EXPECT_LT((q - p).norm(), 1e-9) << "alpha " << alpha << " phi " << c.phi << " theta " << c.theta;
    EXPECT_NEAR(back.alpha, alpha, 1e-7 * alpha);
  }
}

// A world point anywhere outside the excluded zones lands on exactly one surface.
TEST_P(ToricSweep, RandomWorldPointsInvert) {
  Rng rng(GetParam() + 400);
  int inside = 0;
  for (int i = 0; i < 3000; ++i) {
    const TwoTargets t = random_targets(rng);
    const Vec3 mid = 0.5 * (t.a + t.b);
    const Vec3 p = mid + rng.vec(15);
    const DtsCoord c = world_to_dts(t, p);
    ASSERT_TRUE(std::isfinite(c.alpha) && std::isfinite(c.phi) && std::isfinite(c.theta));
    EXPECT_GE(c.alpha, kMinAlpha);
    EXPECT_LE(c.alpha, max_alpha(t));
    const Vec3 q = dts_to_world(t, c);
    const double da = (p - t.a).norm(), db = (p - t.b).norm();
    const double outer = (p - mid).norm() - ((t.b - t.a).norm() / 2 + t.d_s);
    if (da > t.d_s * 1.001 && db > t.d_s * 1.001 && outer > 1e-3) {
      ++inside;
      EXPECT_LT((q - p).norm(), 1e-9) << "p " << p.transpose() << " alpha " << c.alpha;
    } else {
      // Excluded positions map to the nearest surface along the ray from M: same direction.
      EXPECT_GT((q - mid).normalized().dot((p - mid).normalized()), 1 - 1e-9);
    }
  }
  EXPECT_GT(inside, 1000);
}

TEST_P(ToricSweep, SurfacesAreNestedInAlpha) {
  Rng rng(GetParam() + 500);
  for (int i = 0; i < 1000; ++i) {
    const TwoTargets t = random_targets(rng);
    const double a1 = random_alpha(rng, t), a2 = random_alpha(rng, t);
    if (std::abs(a1 - a2) < 1e-6 * a1) continue;
    const double omega = rng.uni(0.01, kPi - 0.01);
    const double r1 = TwoTargetSurface(t, std::min(a1, a2)).radius_at(omega);
    const double r2 = TwoTargetSurface(t, std::max(a1, a2)).radius_at(omega);
    EXPECT_GT(r1, r2) << "omega " << omega;
  }
}

TEST_P(ToricSweep, OneTargetRoundTripAndSafety) {
  Rng rng(GetParam() + 600);
  for (int i = 0; i < 3000; ++i) {
    OneTarget t{rng.vec(10), rng.uni(-10, 10), rng.uni(0.1, 3)};
    const DtsCoord c{t.d_s + rng.uni(0, 20), rng.uni(-0.999, 0.999), rng.uni(-0.999, 0.999)};
    const Vec3 p = dts_to_world(t, c);
    EXPECT_NEAR((p - t.position).norm(), c.alpha, 1e-9);
    const DtsCoord b = world_to_dts(t, p);
    EXPECT_NEAR(b.alpha, c.alpha, 1e-9);
    EXPECT_NEAR(b.phi, c.phi, 1e-9);
    EXPECT_NEAR(b.theta, c.theta, 1e-9);
    EXPECT_LT((dts_to_world(t, b) - p).norm(), 1e-9);
  }
}

// The prepared frame (closed-form alpha, what world_to_dts now runs) against the original
// per-call solve, on random points near and far, points on surfaces close to the junctions
// (where both closed forms nearly apply), near the axis and inside the excluded zones.
TEST_P(ToricSweep, PreparedFrameMatchesTheReferenceSolve) {
  Rng rng(GetParam() + 700);
  int compared = 0;
  double worst = 0;
  for (int i = 0; i < 400; ++i) {
    const TwoTargets t = random_targets(rng);
    const DtsFrame frame(t);
    EXPECT_EQ(frame.max_alpha(), max_alpha(t));
    const Vec3 mid = 0.5 * (t.a + t.b);
    const double d = (t.b - t.a).norm();
    std::vector<Vec3> points;
    for (double scale : {0.5 * d + t.d_s, 3 * (d + t.d_s), 30.0, 200.0})
      for (int k = 0; k < 10; ++k) points.push_back(mid + rng.vec(scale));
    for (int k = 0; k < 10; ++k) {
      const TwoTargetSurface s(t, random_alpha(rng, t));
      const double j = s.junction_theta();
      const double sign = rng.uni(0, 1) < 0.5 ? -1 : 1;
      for (double e : {0.0, 1e-14, -1e-14, 1e-9, -1e-9, 1e-5, -1e-5}) {
        const double th = std::clamp(j + e, 0.0, 1.0);
        points.push_back(s.point(rng.uni(-1, 1), sign * th));
        points.push_back(s.point(rng.uni(-1, 1), sign * (1 - th)));
      }
    }
    const Vec3 u = (t.b - t.a) / d;
    for (double along : {-3.0, -1.0, -0.5, 0.3, 1.5, 4.0})
      points.push_back(t.a + along * d * u + rng.vec(1e-7));
    points.push_back(t.a);
    points.push_back(mid);
    for (const Vec3& p : points) {
      const DtsCoord ref = reference_world_to_dts(t, p);
      const DtsCoord fast = frame.to_dts(p);
      const DtsCoord free = world_to_dts(t, p);
      ++compared;
      worst = std::max({worst, std::abs(fast.alpha - ref.alpha), std::abs(fast.phi - ref.phi),
                        std::abs(fast.theta - ref.theta)});
      EXPECT_NEAR(fast.alpha, ref.alpha, 1e-12) << "p " << p.transpose() << " A " << t.a.transpose() << " B "
                                                << t.b.transpose() << " d_s " << t.d_s;
      EXPECT_NEAR(fast.phi, ref.phi, 1e-12) << "p " << p.transpose();
      EXPECT_NEAR(fast.theta, ref.theta, 1e-12) << "p " << p.transpose();
      EXPECT_EQ(free.alpha, fast.alpha);
      EXPECT_EQ(free.phi, fast.phi);
      EXPECT_EQ(free.theta, fast.theta);
      EXPECT_EQ(frame.to_world(fast), dts_to_world(t, fast));
    }
  }
  EXPECT_GT(compared, 30000);
  RecordProperty("worst_difference", std::to_string(worst));
}

TEST(ToricPreparedFrame, RefusesWhatTheFreeFunctionsRefuse) {
  EXPECT_EQ(status_of([] { DtsFrame(TwoTargets{{1, 1, 1}, {1, 1, 1}, 1.0}); }), Status::Degenerate);
  EXPECT_EQ(status_of([] { DtsFrame(TwoTargets{{0, 0, 0}, {2, 0, 0}, 0.0}); }), Status::InvalidArgument);
  EXPECT_EQ(status_of([] { DtsFrame(TwoTargets{{NAN, 0, 0}, {2, 0, 0}, 1.0}); }), Status::InvalidArgument);
  const DtsFrame f(TwoTargets{{0, 0, 0}, {2, 0, 0}, 1.0});
  EXPECT_EQ(status_of([&] { f.to_dts(Vec3(NAN, 0, 0)); }), Status::InvalidArgument);
  EXPECT_EQ(status_of([&] { f.to_world({0.3, 1.5, 0.5}); }), Status::InvalidArgument);
  EXPECT_EQ(status_of([&] { f.to_world({kPi - 0.01, 0, 0.5}); }), Status::InvalidArgument);
}

INSTANTIATE_TEST_SUITE_P(Seeds, ToricSweep, ::testing::Values(1u, 2u, 3u));

TEST(ToricParametrisation, ThetaZeroBehindBAndOneBehindA) {
  const TwoTargets t{{0, 0, 1.5}, {4, 0, 1.5}, 1.0};
  for (double alpha : {0.1, 0.5, max_alpha(t)}) {
    for (double phi : {-1.0, -0.3, 0.0, 0.7, 1.0}) {
      EXPECT_LT((dts_to_world(t, {alpha, phi, 0.0}) - Vec3(5, 0, 1.5)).norm(), 1e-9) << "behind B at d_s";
      EXPECT_LT((dts_to_world(t, {alpha, phi, 1.0}) - Vec3(-1, 0, 1.5)).norm(), 1e-9) << "behind A at d_s";
      EXPECT_LT((dts_to_world(t, {alpha, phi, -1.0}) - Vec3(-1, 0, 1.5)).norm(), 1e-9);
    }
  }
}

TEST(ToricParametrisation, PhiAndThetaSignsFollowTheConventions) {
  const TwoTargets t{{0, 0, 1.5}, {4, 0, 1.5}, 1.0};
  const double alpha = 0.6;
  // theta > 0 is the (B - A) x Z = -Y side; phi = 0 at the targets' height.
  const Vec3 p = dts_to_world(t, {alpha, 0.0, 0.5});
  EXPECT_NEAR(p.z(), 1.5, 1e-12);
  EXPECT_LT(p.y(), -1);
  EXPECT_NEAR(p.x(), 2.0, 1e-12) << "theta = 0.5 is the apex, equidistant";
  EXPECT_GT(dts_to_world(t, {alpha, 0.0, -0.5}).y(), 1);
  EXPECT_GT(dts_to_world(t, {alpha, 0.5, 0.5}).z(), 2.0) << "phi > 0 above";
  EXPECT_LT(dts_to_world(t, {alpha, -0.5, 0.5}).z(), 1.0) << "phi < 0 below";
  // Both sides meet straight above and below the line of interest (the 180-degree line).
  for (double theta : {0.2, 0.5, 0.9}) {
    EXPECT_LT((dts_to_world(t, {alpha, 1.0, theta}) - dts_to_world(t, {alpha, 1.0, -theta})).norm(), 1e-9);
    EXPECT_LT((dts_to_world(t, {alpha, -1.0, theta}) - dts_to_world(t, {alpha, -1.0, -theta})).norm(), 1e-9);
  }
}

TEST(ToricParametrisation, ParametrisationIsContinuousAcrossTheLine) {
  const TwoTargets t{{1, 2, 1}, {3, 5, 2}, 0.8};
  const double alpha = 0.4, e = 1e-7;
  for (double theta : {0.1, 0.4, 0.8}) {
    const Vec3 top = dts_to_world(t, {alpha, 1.0, theta});
    EXPECT_LT((dts_to_world(t, {alpha, 1 - e, theta}) - top).norm(), 1e-5);
    EXPECT_LT((dts_to_world(t, {alpha, 1 - e, -theta}) - top).norm(), 1e-5);
  }
}

TEST(ToricSafetyTypes, TypesChangeAtThePlaneAlpha) {
  const TwoTargets t{{0, 0, 0}, {3, 0, 0}, 1.0};
  const double a3 = plane_alpha(3, 1);
  EXPECT_EQ(safety_types(t, a3 * 0.5).first, SafetyType::Concave);
  EXPECT_EQ(safety_types(t, a3).first, SafetyType::Plane);
  EXPECT_EQ(safety_types(t, (a3 + max_alpha(t)) / 2).second, SafetyType::Convex);
  // The plane surface's A-side replacement is exactly x = -d_s.
  const TwoTargetSurface s(t, a3);
  for (double w = s.junction_omega() + 1e-3; w < kPi - 1e-3; w += 0.01) EXPECT_NEAR(s.section_point(w).x(), -1.0, 1e-9);
  // At max_alpha the surface is the sphere of radius d/2 + d_s about the midpoint.
  const TwoTargetSurface m(t, max_alpha(t));
  for (double w = 0.01; w < kPi; w += 0.05) EXPECT_NEAR(m.radius_at(w), 2.5, 1e-9);
}

TEST(ToricSafetyTypes, ClosestConvexTurnsConcaveIntoPlane) {
  const TwoTargets t{{0, 0, 0}, {3, 0, 0}, 1.0};
  const double alpha = plane_alpha(3, 1) * 0.5;
  const TwoTargets c = closest_convex(t, alpha);
  EXPECT_GT(c.d_s, t.d_s);
  EXPECT_EQ(TwoTargetSurface(c, alpha).safety_type(), SafetyType::Plane);
  const double convex = (plane_alpha(3, 1) + max_alpha(t)) / 2;
  EXPECT_EQ(closest_convex(t, convex).d_s, t.d_s);
}

TEST(ToricRegions, IntervalsTileTheThetaAxisWithWidthQuarter) {
  for (Region r : {Region::ExternalA, Region::ExternalApexA, Region::Apex, Region::ExternalApexB, Region::ExternalB}) {
    const Vec2 iv = region_interval(r);
    const bool single_sided = r == Region::ExternalA || r == Region::ExternalB;
    // Signed-theta width: the external regions span both signs around 0 or +-1.
    EXPECT_NEAR((iv.y() - iv.x()) * (single_sided ? 2 : 1), 0.25, 1e-15);
    EXPECT_EQ(region_of(0.5 * (iv.x() + iv.y())), r);
    EXPECT_EQ(region_of(-0.5 * (iv.x() + iv.y())), r);
  }
  EXPECT_EQ(region_of(0.0), Region::ExternalB);
  EXPECT_EQ(region_of(-1.0), Region::ExternalA);
  EXPECT_EQ(region_of(0.5), Region::Apex);
  EXPECT_EQ(status_of([] { region_of(1.5); }), Status::InvalidArgument);
  EXPECT_EQ(status_of([] { region_of(NAN); }), Status::InvalidArgument);
}

TEST(ToricAlphaFromScreen, MatchesTheAngleBetweenViewRays) {
  const double fov = 1.2, aspect = 1.5;
  EXPECT_NEAR(alpha_from_screen({-1, 0}, {1, 0}, fov, aspect), fov, 1e-12);
  EXPECT_NEAR(alpha_from_screen({0, 0}, {1, 0}, fov, aspect), fov / 2, 1e-12);
  EXPECT_NEAR(alpha_from_screen({0.3, 0.2}, {0.3, 0.2}, fov, aspect), 0.0, 1e-12);
  const double tv = std::tan(fov / 2) / aspect;
  EXPECT_NEAR(alpha_from_screen({0, -1}, {0, 1}, fov, aspect), 2 * std::atan(tv), 1e-12);
  EXPECT_EQ(status_of([] { alpha_from_screen({0, 0}, {1, 0}, 0.0, 1.0); }), Status::InvalidArgument);
  EXPECT_EQ(status_of([] { alpha_from_screen({NAN, 0}, {1, 0}, 1.0, 1.0); }), Status::InvalidArgument);
  EXPECT_EQ(status_of([] { alpha_from_screen({0, 0}, {1, 0}, 1.0, -1.0); }), Status::InvalidArgument);
}

TEST(ToricBadInput, ClearStatusesNeverNaN) {
  const TwoTargets t{{0, 0, 0}, {2, 0, 0}, 1.0};
  EXPECT_EQ(status_of([] { dts_to_world(TwoTargets{{1, 1, 1}, {1, 1, 1}, 1.0}, {0.3, 0, 0.5}); }), Status::Degenerate);
  EXPECT_EQ(status_of([] { world_to_dts(TwoTargets{{1, 1, 1}, {1, 1, 1}, 1.0}, {0, 0, 0}); }), Status::Degenerate);
  EXPECT_EQ(status_of([&] { dts_to_world(t, {0.3, 1.5, 0.5}); }), Status::InvalidArgument);
  EXPECT_EQ(status_of([&] { dts_to_world(t, {0.3, 0, -2}); }), Status::InvalidArgument);
  EXPECT_EQ(status_of([&] { dts_to_world(t, {NAN, 0, 0}); }), Status::InvalidArgument);
  EXPECT_EQ(status_of([&] { dts_to_world(t, {kPi - 0.01, 0, 0.5}); }), Status::InvalidArgument) << "alpha above max";
  EXPECT_EQ(status_of([&] { dts_to_world(t, {0.0, 0, 0.5}); }), Status::InvalidArgument);
  EXPECT_EQ(status_of([&] { world_to_dts(t, Vec3(NAN, 0, 0)); }), Status::InvalidArgument);
  EXPECT_EQ(status_of([] { world_to_dts(TwoTargets{{0, 0, 0}, {2, 0, 0}, 0.0}, {0, 5, 0}); }), Status::InvalidArgument);
  EXPECT_EQ(status_of([] { dts_to_world(OneTarget{{0, 0, 0}, 0, 1.0}, {0.5, 0, 0}); }), Status::InvalidArgument);
  // Points with no surface map somewhere finite: the midpoint, a target, the axis far behind A.
  for (const Vec3& p : {Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(-50, 0, 0), Vec3(3, 0, 0), Vec3(1, 1e-300, 0)}) {
    const DtsCoord c = world_to_dts(t, p);
    EXPECT_TRUE(std::isfinite(c.alpha) && std::isfinite(c.phi) && std::isfinite(c.theta));
    EXPECT_TRUE(geometry::finite(dts_to_world(t, c)));
  }
  const DtsCoord c1 = world_to_dts(OneTarget{{0, 0, 0}, 0, 1.0}, Vec3(0, 0, 0));
  EXPECT_EQ(c1.alpha, 1.0);
  EXPECT_FALSE(in_dts(t, Vec3(1, 0.5, 0)));
  EXPECT_TRUE(in_dts(t, dts_to_world(t, {0.3, 0.2, 0.4})));
}

TEST(ToricEdgeCases, CloseTargetsAndLargeSafety) {
  // Targets 1 cm apart with d_s = 2 m: tiny alpha range, still a smooth safe surface.
  const TwoTargets t{{0, 0, 1}, {0.01, 0, 1}, 2.0};
  const double hi = max_alpha(t);
  EXPECT_GT(hi, 0);
  EXPECT_LT(hi, 0.01);
  const TwoTargetSurface s(t, hi * 0.5);
  for (double th = -1; th <= 1; th += 0.01) {
    const Vec3 p = s.point(0.3, th);
    EXPECT_GE((p - t.a).norm(), 2.0 - 1e-12);
    const DtsCoord c = world_to_dts(t, p);
    EXPECT_LT((dts_to_world(t, c) - p).norm(), 1e-9);
  }
}
