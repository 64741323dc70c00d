// Min-conflict and local repair on small problems whose answers are known.
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "coordinate/min_conflict.hpp"

using namespace dronecine::coordinate;

namespace {

// A table-driven problem: pair(a, ca, b, cb), unary(a, ca), cost(a, ca).
struct TableProblem : AssignmentProblem {
  int n = 0;
  std::vector<int> candidates;
  std::vector<char> is_fixed;
  std::function<double(int, int, int, int)> pair = [](int, int, int, int) { return 0.0; };
  std::function<double(int, int)> unary = [](int, int) { return 0.0; };
  std::function<double(int, int)> move_cost = [](int, int) { return 0.0; };
  int drone_count() const override { return n; }
  int candidate_count(int d) const override { return candidates[d]; }
  bool fixed(int d) const override { return is_fixed[d]; }
  double pair_conflict(int a, int ca, int b, int cb) const override { return pair(a, ca, b, cb); }
  double unary_conflict(int a, int ca) const override { return unary(a, ca); }
  double cost(int a, int ca) const override { return move_cost(a, ca); }
};

// Ring colouring: neighbours on a cycle must take different colours.
TableProblem ring(int n, int colours) {
  TableProblem p;
  p.n = n;
  p.candidates.assign(n, colours);
  p.is_fixed.assign(n, 0);
  p.pair = [n](int a, int ca, int b, int cb) {
    const bool adjacent = (a + 1) % n == b || (b + 1) % n == a;
    return adjacent && ca == cb ? 1.0 : 0.0;
  };
  return p;
}

}  // namespace

class RingColouring : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(RingColouring, ReachesZeroConflictsFromRandomStarts) {
  const auto [n, seed] = GetParam();
  TableProblem p = ring(n, 3);
  std::mt19937 rng(seed);
  std::vector<int> start(n);
  for (auto& c : start) c = static_cast<int>(rng() % 3);
  const auto r = min_conflict(p, start);
  EXPECT_EQ(r.conflicts, 0.0) << "n=" << n << " seed=" << seed;
  EXPECT_EQ(total_conflicts(p, r.assignment), 0.0);
  // Deterministic: the same start gives the same answer.
  EXPECT_EQ(min_conflict(p, start).assignment, r.assignment);
}
INSTANTIATE_TEST_SUITE_P(Sizes, RingColouring,
                         ::testing::Combine(::testing::Values(3, 4, 6, 9), ::testing::Values(1, 2, 3, 4, 5)));

TEST(MinConflict, FixedDroneNeverMoves) {
  TableProblem p = ring(4, 2);
  p.is_fixed[0] = 1;
  const auto r = min_conflict(p, {0, 0, 0, 0});
  EXPECT_EQ(r.assignment[0], 0);
  EXPECT_EQ(r.conflicts, 0.0);
  EXPECT_EQ(r.assignment, (std::vector<int>{0, 1, 0, 1}));
}

TEST(MinConflict, UnassignedDronesStartCheapestAndPreferCheapAmongEquals) {
  TableProblem p;
  p.n = 2;
  p.candidates = {3, 3};
  p.is_fixed = {0, 0};
  p.move_cost = [](int d, int c) { return d == 0 ? (c == 2 ? 0.0 : 5.0) : (c == 1 ? 0.0 : 5.0); };
  const auto r = min_conflict(p, {-1, -1});
  EXPECT_EQ(r.assignment, (std::vector<int>{2, 1}));
  EXPECT_EQ(r.iterations, 0);
}

TEST(MinConflict, HardConflictsOutweighCost) {
  // Drone 1's cheap candidate collides with the master (hard, weight 1000).
  TableProblem p;
  p.n = 2;
  p.candidates = {1, 2};
  p.is_fixed = {1, 0};
  p.pair = [](int a, int ca, int b, int cb) {
    (void)ca;
    (void)cb;
    const int slave_c = a == 1 ? ca : cb;
    return (a + b == 1 && slave_c == 0) ? 1000.0 : 0.0;
  };
  p.move_cost = [](int d, int c) { return d == 1 && c == 1 ? 50.0 : 0.0; };
  const auto r = min_conflict(p, {0, 0});
  EXPECT_EQ(r.assignment[1], 1);
  EXPECT_EQ(r.conflicts, 0.0);
}

TEST(MinConflict, ReturnsBestSeenInALockedProblem) {
  // Three drones, two candidates, all pairs conflict on equal candidates: one conflict must remain.
  TableProblem p;
  p.n = 3;
  p.candidates = {2, 2, 2};
  p.is_fixed = {0, 0, 0};
  p.pair = [](int, int ca, int, int cb) { return ca == cb ? 1.0 : 0.0; };
  const auto r = min_conflict(p, {0, 0, 0});
  EXPECT_EQ(r.conflicts, 1.0);
}

TEST(LocalRepair, TouchesOnlyDronesInConflictWhenThatSuffices) {
  // Four slaves on distinct candidates; drones 2 and 3 collide; moving one of them suffices.
  TableProblem p;
  p.n = 5;
  p.candidates = {1, 6, 6, 6, 6};
  p.is_fixed = {1, 0, 0, 0, 0};
  p.pair = [](int a, int ca, int b, int cb) { return a != 0 && b != 0 && ca == cb ? 1.0 : 0.0; };
  const std::vector<int> before{0, 1, 2, 4, 4};
  const auto r = local_repair(p, before);
  EXPECT_EQ(r.result.conflicts, 0.0);
  EXPECT_EQ(r.repaired, (std::vector<int>{3, 4}));
  EXPECT_EQ(r.result.reassigned, 1);
  EXPECT_EQ(r.result.assignment[1], 1);
  EXPECT_EQ(r.result.assignment[2], 2);
}

TEST(LocalRepair, GrowsTheListWithTheDronesBlockingAFix) {
  // Drone 1 conflicts (hard) with the master on candidate 0; its other candidate collides
  // with drone 2, which is conflict-free at first and must move too.
  TableProblem p;
  p.n = 3;
  p.candidates = {1, 2, 2};
  p.is_fixed = {1, 0, 0};
  p.pair = [](int a, int ca, int b, int cb) {
    if (a > b) std::swap(a, b), std::swap(ca, cb);
    if (a == 0 && b == 1) return ca == 0 && cb == 0 ? 1000.0 : 0.0;
    if (a == 1 && b == 2) return ca == 1 && cb == 0 ? 1.0 : 0.0;
    return 0.0;
  };
  const auto r = local_repair(p, {0, 0, 0});
  EXPECT_EQ(r.result.conflicts, 0.0);
  EXPECT_EQ(r.repaired, (std::vector<int>{1, 2}));
  EXPECT_EQ(r.result.assignment, (std::vector<int>{0, 1, 1}));
  EXPECT_EQ(r.rounds, 2);
}

TEST(LocalRepair, NoConflictMeansNoChange) {
  TableProblem p = ring(5, 3);
  const std::vector<int> ok{0, 1, 0, 1, 2};
  const auto r = local_repair(p, ok);
  EXPECT_TRUE(r.repaired.empty());
  EXPECT_EQ(r.result.assignment, ok);
  EXPECT_EQ(r.rounds, 0);
}
