// The banded form of the portal problem (jerk_problem.hpp), the interior-point solver
// (disk_qcqp.hpp), and the interior point against Ipopt, the reference, on the same paths.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <random>

#include "sample_paths.hpp"
#include "trajectory/disk_qcqp.hpp"
#include "trajectory/jerk_problem.hpp"

using namespace dronecine::trajectory;
using dronecine::trajectory::paths::keys_of;
using dronecine::trajectory::paths::random_path;
using dronecine::trajectory::paths::random_times;

namespace {

class JerkSweep : public ::testing::TestWithParam<std::tuple<int, unsigned, StartState>> {};

// The claim the formulation rests on: with the key points fixed, the joint velocities and
// accelerations that minimise the banded quadratic are those of the C4 spline, and its
// minimum is the C4 spline's jerk integral.
TEST_P(JerkSweep, MinimumOverJointDerivativesIsTheC4Spline) {
  const auto [n, seed, start] = GetParam();
  const auto path = random_path(n, seed);
  const auto T = random_times(n, seed + 7);
  KeyMatrix in = keys_of(path.keys);
  if (start == StartState::Given) in = with_start_state(in, Vec3(0.4, -0.2, 0.1), Vec3(-0.3, 0.2, 0.05));
  const PiecewiseQuintic c4 = C4System(T, C4System::Energy::Skip, start).interpolate(in);
  const JerkProblem p = build_jerk_problem(in, T, start, {});
  ASSERT_EQ(p.size(), 6 * (n - 1));
  const double J = c4.jerk_integral();
  EXPECT_NEAR(p.objective(p.variables(c4, in)), J, 1e-8 * std::max(1.0, J));
  if (n < 2) return;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(p.A);
  ASSERT_EQ(ldlt.info(), Eigen::Success);
  const Eigen::VectorXd x = ldlt.solve(-p.b);
  const Eigen::VectorXd expected = p.variables(c4, in);
  EXPECT_LE((x - expected).lpNorm<Eigen::Infinity>(), 1e-6 * std::max(1.0, expected.lpNorm<Eigen::Infinity>()));
  EXPECT_NEAR(p.objective(x), J, 1e-8 * std::max(1.0, J));
}

// Banded: joint j's variables meet only those of joints j-1..j+1.
TEST_P(JerkSweep, HessianCouplesOnlyNeighbouringJoints) {
  const auto [n_, seed, start] = GetParam();
  const int n = n_;  // clang 14 (the fuzz build) cannot capture a structured binding in a lambda
  const auto path = random_path(n, seed);
  const auto T = random_times(n, seed + 3);
  std::vector<PortalDisk> disks;
  for (int j = 1; j < n; j += 2)
    disks.push_back({j, path.keys[static_cast<size_t>(j)], Vec3::UnitX(), Vec3::UnitY(), 0.3, -1});
  KeyMatrix in = keys_of(path.keys);
  if (start == StartState::Given) in = with_start_state(in, Vec3(0.4, -0.2, 0.1), Vec3::Zero());
  const JerkProblem p = build_jerk_problem(in, T, start, disks);
  ASSERT_EQ(p.size(), 6 * (n - 1) + 2 * static_cast<int>(disks.size()));
  const auto joint_of = [&](int var) {
    int j = 1;
    while (j + 1 < n && p.joint_var[static_cast<size_t>(j + 1)] <= var) ++j;
    return j;
  };
  for (int k = 0; k < p.A.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(p.A, k); it; ++it)
      EXPECT_LE(std::abs(joint_of(static_cast<int>(it.row())) - joint_of(static_cast<int>(it.col()))), 1);
}

INSTANTIATE_TEST_SUITE_P(Paths, JerkSweep,
                         ::testing::Combine(::testing::Values(1, 2, 7, 30), ::testing::Values(5u, 17u),
                                            ::testing::Values(StartState::AtRest, StartState::Given)));

TEST(DiskQcqp, FindsTheBoundaryOptimumFromOutsideAndTheInteriorOneFromInside) {
  // 1/2 |x - c|^2 over the unit disk: the projection of c.
  DiskQcqp q;
  q.P.resize(2, 2);
  q.P.insert(0, 0) = 1;
  q.P.insert(1, 1) = 1;
  q.var = {0};
  q.radius = {1};
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(3, 4), Eigen::Vector2d(0.2, -0.5)}) {
    q.q = -c;
    for (const Eigen::Vector2d& x0 : {Eigen::Vector2d(5, -5), Eigen::Vector2d(0, 0)}) {
      const auto r = solve_disk_qcqp(q, x0, 100, 1e-9, 1e-12);
      ASSERT_EQ(r.status, DiskQcqpResult::Status::Converged);
      const Eigen::Vector2d expected = c.norm() > 1 ? Eigen::Vector2d(c.normalized()) : c;
      EXPECT_LT((r.x - expected).norm(), 1e-6) << c.transpose() << " from " << x0.transpose();
    }
  }
}

TEST(DiskQcqp, IterationLimitIsReported) {
  DiskQcqp q;
  q.P.resize(2, 2);
  q.P.insert(0, 0) = 1;
  q.P.insert(1, 1) = 1;
  q.q = Eigen::Vector2d(-3, -4);
  q.var = {0};
  q.radius = {1};
  const auto r = solve_disk_qcqp(q, Eigen::Vector2d::Zero(), 1, 1e-12, 1e-12);
  EXPECT_EQ(r.status, DiskQcqpResult::Status::IterationLimit);
  EXPECT_EQ(r.iterations, 1);
}

// The interior point and Ipopt solve the same strictly convex problem, so they must meet.
// Ipopt at its default tolerance stops up to 1e-4 (relative) above the optimum on these
// paths, so the reference runs at 1e-10; the interior point at its default 1e-6 (Mehrotra's
// corrector converges superlinearly: it ends well inside that) must match it to 1e-8 in jerk
// and 0.5 mm in every key point: the jerk is that flat along the path over up to 0.2 mm.
class SolverAgreement : public ::testing::TestWithParam<std::tuple<int, unsigned, bool>> {};

TEST_P(SolverAgreement, InteriorPointReachesIpoptsOptimum) {
  const auto [n, seed, given] = GetParam();
  const auto p = random_path(n, seed);
  SmoothSettings s;
  if (given) s.start_velocity = 0.8 * (p.keys[1] - p.keys[0]).normalized();
  SmoothSettings reference = s;
  reference.solver = SmoothSolver::Ipopt;
  reference.tolerance = 1e-10;
  reference.max_iterations = 200;
  const SmoothResult ref = smooth(p.keys, p.portals, reference);
  const SmoothResult ip = smooth(p.keys, p.portals, s);
  ASSERT_EQ(ref.status, SmoothStatus::Optimal) << ref.solver_message;
  ASSERT_EQ(ip.status, SmoothStatus::Optimal) << ip.solver_message;
  EXPECT_NEAR(ip.jerk_optimised, ref.jerk_optimised, 1e-8 * ref.jerk_optimised);
  EXPECT_LT(ip.jerk_optimised, ref.jerk_interpolating);
  for (int j = 0; j <= n; ++j)
    EXPECT_LT((ip.keys.row(j) - ref.keys.row(j)).norm(), 5e-4) << "key point " << j;
}

INSTANTIATE_TEST_SUITE_P(Paths, SolverAgreement,
                         ::testing::Combine(::testing::Values(2, 5, 12, 40, 80), ::testing::Values(3u, 11u, 29u),
                                            ::testing::Bool()));

}  // namespace
