// The closed-form C4 spline of section 6.3: continuity, interpolation, end conditions and the
// jerk quadratic form.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "common/error.hpp"

#include "sample_paths.hpp"
#include "trajectory/c4_system.hpp"

using namespace dronecine::trajectory;
using dronecine::trajectory::paths::keys_of;
using dronecine::trajectory::paths::random_path;
using dronecine::trajectory::paths::random_times;

namespace {

// 1e-6 relative, as the issue asks; the scale is the largest derivative seen at the joint.
void expect_close_relative(const Vec3& a, const Vec3& b, const char* what, int joint, int order) {
  const double scale = std::max({1.0, a.norm(), b.norm()});
  EXPECT_LE((a - b).norm(), 1e-6 * scale) << what << " at joint " << joint << ", order " << order;
}

class C4Sweep : public ::testing::TestWithParam<std::tuple<int, unsigned>> {};

TEST_P(C4Sweep, DerivativesZeroToFourMatchAtEveryJoint) {
  const auto [n, seed] = GetParam();
  const auto path = random_path(n, seed);
  const C4System sys(random_times(n, seed + 1));
  const auto curve = sys.interpolate(keys_of(path.keys));
  for (int j = 1; j < n; ++j) {
    const double Tl = curve.segment_durations()[static_cast<size_t>(j - 1)];
    for (int order = 0; order <= 4; ++order)
      expect_close_relative(curve.segment_evaluate(j - 1, Tl, order), curve.segment_evaluate(j, 0, order), "C4", j, order);
  }
}

TEST_P(C4Sweep, PassesThroughKeyPointsAndStartsAndEndsAtRest) {
  const auto [n, seed] = GetParam();
  const auto path = random_path(n, seed);
  const auto curve = C4System(random_times(n, seed + 2)).interpolate(keys_of(path.keys));
  for (int j = 0; j <= n; ++j) EXPECT_LT((curve.joint(j) - path.keys[static_cast<size_t>(j)]).norm(), 1e-9);
  for (int order = 1; order <= 2; ++order) {
    EXPECT_LT(curve.evaluate(0, order).norm(), 1e-9) << "order " << order << " at the start";
    EXPECT_LT(curve.evaluate(curve.duration(), order).norm(), 1e-7) << "order " << order << " at the end";
  }
}

TEST_P(C4Sweep, QuadraticFormEqualsQuadratureOfSquaredJerk) {
  const auto [n, seed] = GetParam();
  const auto path = random_path(n, seed);
  const C4System sys(random_times(n, seed + 3));
  const auto curve = sys.interpolate(keys_of(path.keys));
  // 3-point Gauss-Legendre is exact up to degree 5; |jerk|^2 has degree 4.
  double quad = 0;
  for (int i = 0; i < n; ++i) {
    const double T = curve.segment_durations()[static_cast<size_t>(i)];
    const int m = 8;
    for (int k = 0; k < m; ++k) {
      const double a = T * k / m, b = T * (k + 1) / m;
      const auto f = [&](double s) { return curve.segment_evaluate(i, s, 3).squaredNorm(); };
      const double h = 0.5 * (b - a), c = 0.5 * (a + b), x = std::sqrt(0.6);
      quad += h * (5.0 / 9 * f(c - h * x) + 8.0 / 9 * f(c) + 5.0 / 9 * f(c + h * x));
    }
  }
  EXPECT_NEAR(sys.jerk_integral(keys_of(path.keys)), quad, 1e-8 * std::max(1.0, quad));
  EXPECT_NEAR(curve.jerk_integral(), quad, 1e-8 * std::max(1.0, quad));
}

// A curve taken up in flight: the given start velocity and acceleration hold exactly, the
// curve is still C4 at every joint, passes the key points, ends at rest, and its energy form
// (now over the key points and the start state) still equals the quadrature.
TEST_P(C4Sweep, GivenStartStateHoldsAndTheCurveStaysC4) {
  const auto [n, seed] = GetParam();
  const auto path = random_path(n, seed);
  std::mt19937_64 rng(seed + 11);
  std::normal_distribution<double> g(0, 1);
  const Vec3 v0(g(rng), g(rng), 0.3 * g(rng)), a0(0.5 * g(rng), 0.5 * g(rng), 0.1 * g(rng));
  const C4System sys(random_times(n, seed + 4), C4System::Energy::Compute, StartState::Given);
  ASSERT_EQ(sys.input_count(), n + 3);
  const KeyMatrix in = with_start_state(keys_of(path.keys), v0, a0);
  const auto curve = sys.interpolate(in);
  EXPECT_LT((curve.evaluate(0, 1) - v0).norm(), 1e-9);
  EXPECT_LT((curve.evaluate(0, 2) - a0).norm(), 1e-9);
  for (int order = 1; order <= 2; ++order)
    EXPECT_LT(curve.evaluate(curve.duration(), order).norm(), 1e-7) << "order " << order << " at the end";
  for (int j = 0; j <= n; ++j) EXPECT_LT((curve.joint(j) - path.keys[static_cast<size_t>(j)]).norm(), 1e-9);
  for (int j = 1; j < n; ++j) {
    const double Tl = curve.segment_durations()[static_cast<size_t>(j - 1)];
    for (int order = 0; order <= 4; ++order)
      expect_close_relative(curve.segment_evaluate(j - 1, Tl, order), curve.segment_evaluate(j, 0, order), "C4", j, order);
  }
  EXPECT_NEAR(sys.jerk_integral(in), curve.jerk_integral(), 1e-8 * std::max(1.0, curve.jerk_integral()));
  // A zero start state is the rest-to-rest curve.
  const auto rest = C4System(random_times(n, seed + 4)).interpolate(keys_of(path.keys));
  const auto zero = sys.interpolate(with_start_state(keys_of(path.keys), Vec3::Zero(), Vec3::Zero()));
  for (double t = 0; t <= rest.duration(); t += rest.duration() / 37) EXPECT_LT((rest.evaluate(t) - zero.evaluate(t)).norm(), 1e-9);
  // The wrong number of inputs is refused by name.
  EXPECT_THROW(sys.interpolate(keys_of(path.keys)), dronecine::Error);
}

INSTANTIATE_TEST_SUITE_P(Segments, C4Sweep,
                         ::testing::Combine(::testing::Values(1, 2, 3, 7, 20, 60), ::testing::Values(1u, 7u, 42u)));

TEST(C4System, RejectsNonPositiveDurations) {
  EXPECT_THROW(C4System({1.0, 0.0}), dronecine::Error);
  EXPECT_THROW(C4System({1.0, -2.0}), dronecine::Error);
  EXPECT_THROW(C4System({NAN}), dronecine::Error);
  EXPECT_THROW(C4System(std::vector<double>{}), dronecine::Error);
}

TEST(C4System, EnergyIsPositiveSemiDefiniteAndZeroOnConstants) {
  const C4System sys(random_times(12, 5));
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(13);
  EXPECT_LT((sys.energy() * ones).norm(), 1e-6 * sys.energy().norm());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(sys.energy());
  EXPECT_GT(es.eigenvalues().minCoeff(), -1e-8 * es.eigenvalues().maxCoeff());
}

}  // namespace
