// The last-line safety filter: it leaves a safe command alone, never makes any condition worse,
// keeps the command within the drone's limits, and in closed loop with the autopilot's design
// model (tilt lag, drag) stops a drone flown flat out at a wall or a moving obstacle outside
// its radius.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include "safety/prediction.hpp"
#include "safety/safety_filter.hpp"
#include "scene/scene.hpp"

namespace dronecine::safety {
namespace {

constexpr double kTol = 1e-7;

double excess(const Condition& c, const Vec3& u) { return c.b - c.g.dot(u); }

struct Random {
  std::mt19937 rng;
  explicit Random(int seed) : rng(seed) {}
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  Vec3 unit() {
    Vec3 v(uni(-1, 1), uni(-1, 1), uni(-1, 1));
    return v.norm() > 1e-3 ? Vec3(v.normalized()) : Vec3::UnitX();
  }
};

std::vector<Hazard> random_hazards(Random& r, int n, double gap_lo, double gap_hi) {
  std::vector<Hazard> hs;
  for (int i = 0; i < n; ++i) {
    Hazard h;
    h.kind = static_cast<HazardKind>(i % kHazardKinds);
    h.normal = r.unit();
    h.gap = r.uni(gap_lo, gap_hi);
    h.velocity = r.uni(0, 1) < 0.5 ? Vec3::Zero() : Vec3(r.unit() * r.uni(0, 2));
    hs.push_back(h);
  }
  return hs;
}

control::Command random_command(Random& r) {
  control::Command c;
  c.roll = r.uni(-1, 1);
  c.pitch = r.uni(-1, 1);
  c.vertical_speed = r.uni(-1, 1);
  c.yaw_rate = r.uni(-1, 1);
  c.gimbal_tilt = r.uni(-0.5, 0.2);
  return c;
}

class FilterProperties : public ::testing::TestWithParam<int> {};

TEST_P(FilterProperties, NeverIncreasesAViolationAndStaysWithinLimits) {
  Random r(GetParam());
  const control::QuadrotorModel m;
  const SafetySettings s;
  for (int trial = 0; trial < 200; ++trial) {
    FilterState x{Vec3(r.uni(-5, 5), r.uni(-5, 5), r.uni(0, 4)), r.unit() * r.uni(0, 3), r.uni(-3, 3)};
    const auto hazards = random_hazards(r, 1 + trial % 7, -0.2, 2.0);
    const auto wanted = random_command(r);
    const auto res = filter_command(x, wanted, m, 1.0 / 30, 0.35, hazards, s);
    const auto conds = conditions(x, m, 1.0 / 30, 0.35, hazards, s);
    const Vec3 u0 = command_vector(wanted, x.yaw), u1 = command_vector(res.command, x.yaw);
    for (size_t i = 0; i < conds.size(); ++i)
      ASSERT_LE(excess(conds[i], u1), std::max(0.0, excess(conds[i], u0)) + 1e-6)
          << "condition " << i << " got worse, trial " << trial;
    for (double v : {res.command.roll, res.command.pitch, res.command.vertical_speed}) {
      ASSERT_LE(std::abs(v), 1.0 + kTol);
    }
    // The yaw is the filter's only while it binds (then it turns the tilt box towards the most
    // binding condition's direction); the gimbal never is.
    if (res.worst_before <= 0) EXPECT_EQ(res.command.yaw_rate, wanted.yaw_rate);
    ASSERT_LE(std::abs(res.command.yaw_rate), 1.0);
    EXPECT_EQ(res.command.gimbal_tilt, wanted.gimbal_tilt);
    EXPECT_LE(res.worst_excess, res.worst_before + 1e-6);
  }
}

TEST_P(FilterProperties, LeavesASafeCommandUnchanged) {
  Random r(GetParam());
  const control::QuadrotorModel m;
  const SafetySettings s;
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    FilterState x{Vec3::Zero(), r.unit() * r.uni(0, 1), r.uni(-3, 3)};
    const auto hazards = random_hazards(r, 4, 1.0, 6.0);
    const auto wanted = random_command(r);
    const auto conds = conditions(x, m, 1.0 / 30, 0.35, hazards, s);
    const Vec3 u0 = command_vector(wanted, x.yaw);
    bool safe = true;
    for (const auto& c : conds) safe &= excess(c, u0) <= 0;
    if (!safe) continue;
    ++checked;
    const auto res = filter_command(x, wanted, m, 1.0 / 30, 0.35, hazards, s);
    EXPECT_FALSE(res.changed);
    EXPECT_EQ(res.command.roll, wanted.roll);
    EXPECT_EQ(res.command.pitch, wanted.pitch);
    EXPECT_EQ(res.command.vertical_speed, wanted.vertical_speed);
  }
  EXPECT_GT(checked, 20) << "the sweep must contain safe commands";
}

TEST_P(FilterProperties, ChangesTheCommandAsLittleAsPossible) {
  // Against random feasible commands: none meets every condition closer to the wanted one.
  Random r(GetParam());
  const control::QuadrotorModel m;
  const SafetySettings s;
  for (int trial = 0; trial < 40; ++trial) {
    FilterState x{Vec3::Zero(), r.unit() * r.uni(0, 2), 0};
    const auto hazards = random_hazards(r, 3, 0.8, 2.0);
    const auto wanted = random_command(r);
    const auto res = filter_command(x, wanted, m, 1.0 / 30, 0.35, hazards, s);
    if (res.worst_excess > kTol) continue;  // relaxed solution: not a projection
    const auto conds = conditions(x, m, 1.0 / 30, 0.35, hazards, s);
    const Vec3 u0 = command_vector(wanted, 0), u1 = command_vector(res.command, 0);
    for (int k = 0; k < 2000; ++k) {
      const Vec3 c(r.uni(-1, 1), r.uni(-1, 1), r.uni(-1, 1));
      bool ok = true;
      for (const auto& cd : conds) ok &= excess(cd, c) <= 0;
      if (ok) ASSERT_GE((c - u0).norm(), (u1 - u0).norm() - 1e-6);
    }
  }
}

// The filter's solver before it cached its row sets' factorisations and skipped the sets it
// can prove do not matter (sessions 5 and 6): a verbatim copy of its projection (every set of
// at most 3 rows) and of filter_command's search, kept to check that the faster one decides
// the same, bit for bit.
namespace reference {
constexpr double kFeasibilityTol = 1e-9;
constexpr size_t kMaxConditions = 10;
struct Row {
  Vec3 g;
  double b;
};
bool feasible(const std::vector<Row>& rows, const Vec3& u) {
  for (const Row& r : rows)
    if (r.g.dot(u) < r.b - kFeasibilityTol) return false;
  return true;
}
std::optional<Vec3> project(const std::vector<Row>& rows, const Vec3& u0) {
  if (feasible(rows, u0)) return u0;
  std::optional<Vec3> best;
  double best_d = INFINITY;
  const size_t n = rows.size();
  const auto consider = [&](const std::vector<size_t>& idx) {
    const int k = static_cast<int>(idx.size());
    Eigen::MatrixXd A(k, 3);
    Eigen::VectorXd b(k);
    for (int i = 0; i < k; ++i) {
      A.row(i) = rows[idx[i]].g.transpose();
      b[i] = rows[idx[i]].b;
    }
    const Eigen::MatrixXd AAt = A * A.transpose();
    Eigen::FullPivLU<Eigen::MatrixXd> lu(AAt);
    if (lu.rank() < k) return;
    const Eigen::VectorXd lambda = lu.solve(b - A * u0);
    const Vec3 u = u0 + A.transpose() * lambda;
    const double d = (u - u0).squaredNorm();
    if (d < best_d && feasible(rows, u)) best_d = d, best = u;
  };
  for (size_t i = 0; i < n; ++i) {
    consider({i});
    for (size_t j = i + 1; j < n; ++j) {
      consider({i, j});
      for (size_t l = j + 1; l < n; ++l) consider({i, j, l});
    }
  }
  return best;
}
std::vector<Row> limit_rows(double yaw) {
  const Vec3 r(std::cos(yaw), std::sin(yaw), 0), f(-std::sin(yaw), std::cos(yaw), 0), z = Vec3::UnitZ();
  return {{r, -1}, {-r, -1}, {f, -1}, {-f, -1}, {z, -1}, {-z, -1}};
}
FilterResult filter_command(const FilterState& x, const control::Command& wanted, const control::QuadrotorModel& m,
                            double period, double radius, const std::vector<Hazard>& hazards, const SafetySettings& s) {
  FilterResult res;
  res.command = wanted;
  const Vec3 u0 = command_vector(wanted, x.yaw);
  const auto all = conditions(x, m, period, radius, hazards, s);
  res.conditions = static_cast<int>(all.size());
  const auto excess = [&](const Vec3& u) {
    double e = 0;
    for (const auto& c : all) e = std::max(e, c.b - c.g.dot(u));
    return e;
  };
  res.worst_before = excess(u0);
  if (all.empty() || res.worst_before <= kFeasibilityTol) return res;
  std::vector<size_t> order(all.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return all[a].b - all[a].g.dot(u0) > all[b].b - all[b].g.dot(u0);
  });
  std::vector<size_t> used(order.begin(), order.begin() + std::min(order.size(), kMaxConditions));
  const auto bound = [&](const Condition& c, double relax) { return std::min(c.b, std::max(c.b - relax, c.g.dot(u0))); };
  const auto rows_at = [&](double relax) {
    std::vector<Row> rows = limit_rows(x.yaw);
    for (size_t i : used) rows.push_back({all[i].g, bound(all[i], relax)});
    return rows;
  };
  const auto solve = [&]() -> Vec3 {
    if (auto p = project(rows_at(0), u0)) return *p;
    double lo = 0, hi = res.worst_before;
    Vec3 best = u0;
    for (int it = 0; it < 30 && hi - lo > 1e-4; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (auto p = project(rows_at(mid), u0)) best = *p, hi = mid;
      else lo = mid;
    }
    const double settled = std::min(res.worst_before, hi + std::max(5e-3, 0.02 * hi));
    std::vector<Row> rows = rows_at(hi);
    const size_t first = rows.size() - used.size();
    for (size_t k = 0; k < used.size(); ++k) {
      Row& r = rows[first + k];
      if (r.g.dot(best) - r.b < 1e-3) r.b = bound(all[used[k]], settled);
    }
    if (auto p = project(rows, u0)) best = *p;
    return best;
  };
  Vec3 sol = solve();
  for (size_t round = 0; round < all.size() && used.size() < all.size(); ++round) {
    bool added = false;
    for (size_t i = 0; i < all.size(); ++i)
      if (std::find(used.begin(), used.end(), i) == used.end() && all[i].g.dot(sol) < bound(all[i], res.worst_before) - kFeasibilityTol) {
        used.push_back(i);
        added = true;
      }
    if (!added) break;
    sol = solve();
  }
  std::optional<Vec3> u = sol;
  res.command = with_vector(wanted, *u, x.yaw);
  res.command.yaw_rate = escape_yaw_rate(all[order[0]].g, x.yaw, m);
  res.changed = (*u - u0).norm() > 1e-12 || res.command.yaw_rate != wanted.yaw_rate;
  res.worst_excess = excess(command_vector(res.command, x.yaw));
  return res;
}
}  // namespace reference

TEST_P(FilterProperties, DecidesExactlyAsTheSolverThatTriesEveryRowSet) {
  // Fresh seeds, crowded and close hazards (many relaxed solves, conditions added in rounds);
  // every third trial has near-copies of its hazards (nearly parallel rows: ill-conditioned
  // row sets, which the pruning must always compute).
  Random r(1000 + GetParam());
  const control::QuadrotorModel m;
  const SafetySettings s;
  int relaxed = 0, changed = 0;
  long projections = 0, certified = 0, enumerated = 0, candidates = 0, every_set = 0;
  for (int trial = 0; trial < 150; ++trial) {
    FilterState x{Vec3(r.uni(-5, 5), r.uni(-5, 5), r.uni(0, 4)), r.unit() * r.uni(0, 3), r.uni(-3, 3),
                  Vec3(r.uni(-0.2, 0.2), r.uni(-0.2, 0.2), 0)};
    auto hazards = random_hazards(r, 1 + trial % 16, -0.3, 1.5);
    for (auto& h : hazards)
      if (r.uni(0, 1) < 0.3) h.time = r.uni(0.1, 3.0), h.index = static_cast<int32_t>(r.uni(0, 3));
    if (trial % 3 == 2) {
      const size_t n = hazards.size();
      for (size_t i = 0; i < n; ++i) {
        Hazard h = hazards[i];
        h.normal = (h.normal + r.unit() * r.uni(0, 1e-5)).normalized();
        h.gap += r.uni(-1e-4, 1e-4);
        hazards.push_back(h);
      }
    }
    const auto wanted = random_command(r);
    const auto want = reference::filter_command(x, wanted, m, 1.0 / 30, 0.35, hazards, s);
    const auto got = filter_command(x, wanted, m, 1.0 / 30, 0.35, hazards, s);
    ASSERT_EQ(got.command.roll, want.command.roll) << "trial " << trial;
    ASSERT_EQ(got.command.pitch, want.command.pitch) << "trial " << trial;
    ASSERT_EQ(got.command.vertical_speed, want.command.vertical_speed) << "trial " << trial;
    ASSERT_EQ(got.command.yaw_rate, want.command.yaw_rate) << "trial " << trial;
    ASSERT_EQ(got.changed, want.changed);
    ASSERT_EQ(got.worst_excess, want.worst_excess);
    ASSERT_EQ(got.worst_before, want.worst_before);
    relaxed += want.worst_excess > 1e-7;
    changed += want.changed;
    projections += got.projections;
    // What trying every set would have cost these projections (at least: rounds add rows).
    const long rows = 6 + std::min(got.conditions, 10);
    every_set += (got.projections - got.certified_infeasible - got.enumerated) * (rows + rows * (rows - 1) / 2 + rows * (rows - 1) * (rows - 2) / 6);
    certified += got.certified_infeasible;
    enumerated += got.enumerated;
    candidates += got.candidates;
  }
  EXPECT_GT(relaxed, 5) << "the sweep must reach the relaxed solves";
  EXPECT_GT(changed, 30);
  // The equality above must not come from enumerating everything: most projections are
  // decided by the certificate or a few candidates.
  EXPECT_GT(certified, projections / 10) << "infeasible projections proved so";
  EXPECT_LT(enumerated, projections / 10) << "projections that fell back to every row set";
  EXPECT_LT(candidates, every_set / 4) << "candidates the pruned projections looked at";
  RecordProperty("projections", std::to_string(projections));
  RecordProperty("certified_infeasible", std::to_string(certified));
  RecordProperty("enumerated", std::to_string(enumerated));
  RecordProperty("candidates", std::to_string(candidates));
  RecordProperty("every_set", std::to_string(every_set));
}

INSTANTIATE_TEST_SUITE_P(Seeds, FilterProperties, ::testing::Values(1, 2, 3, 4, 5));

// The design model of the controller, integrated finely: tilt follows the command with the
// attitude time constant, acceleration g tan(tilt) - drag v; vertical speed relaxes to its
// command.
struct ModelDrone {
  control::QuadrotorModel m;
  Vec3 p = Vec3::Zero(), v = Vec3::Zero(), tilt = Vec3::Zero();
  void advance(const control::Command& c, double dt) {
    const Vec3 want(c.roll * m.max_tilt, -c.pitch * m.max_tilt, 0);  // yaw 0: right = +x, forward = +y
    for (int k = 0; k < 10; ++k) {
      const double h = dt / 10;
      tilt += (want - tilt) * (h / m.attitude_time_constant);
      Vec3 a(9.80665 * std::tan(tilt.x()) - m.drag * v.x(), 9.80665 * std::tan(tilt.y()) - m.drag * v.y(), 0);
      a.z() = (c.vertical_speed * m.max_vertical_speed - v.z()) / m.vertical_time_constant;
      v += a * h;
      p += v * h;
    }
  }
};

control::Command full_ahead() {
  control::Command c;
  c.pitch = -1;  // nose down: accelerate along +y at yaw 0
  return c;
}

TEST(FilterClosedLoop, StopsAFlatOutDroneBeforeAWall) {
  const SafetySettings s;
  for (double start_speed : {0.0, 1.0, 2.0, 3.0}) {
    ModelDrone d;
    d.v = Vec3(0, start_speed, 0);
    const double wall_y = 6.0, radius = 0.35;
    double min_gap = INFINITY;
    for (int i = 0; i < 300; ++i) {
      Hazard wall{HazardKind::Static, Vec3(0, -1, 0), wall_y - d.p.y(), Vec3::Zero(), -1};
      const auto res = filter_command({d.p, d.v, 0, d.tilt}, full_ahead(), d.m, 1.0 / 30, radius, {wall}, s);
      d.advance(res.command, 1.0 / 30);
      min_gap = std::min(min_gap, wall_y - d.p.y());
    }
    EXPECT_GE(min_gap, radius) << "start speed " << start_speed;
    EXPECT_GE(min_gap, radius + 0.5 * s.margin) << "most of the margin kept, start speed " << start_speed;
    EXPECT_LE(min_gap, radius + s.margin + 0.5) << "and it does get close: the filter is not a wall of its own";
  }
}

TEST(FilterClosedLoop, BacksAwayFromAnObstacleSlowerThanTheDrone) {
  const SafetySettings s;
  for (double speed : {0.5, 1.0, 1.5}) {
    ModelDrone d;
    d.p = Vec3(0, 5, 1.5);
    Vec3 centre(0, 0, 1.5);
    const double r_obs = 0.3, radius = 0.35;
    double min_gap = INFINITY;
    for (int i = 0; i < 150; ++i) {  // 5 s: the sphere comes straight at the hovering drone
      centre.y() += speed / 30;
      const Vec3 d_vec = d.p - centre;
      Hazard h{HazardKind::Obstacle, d_vec.normalized(), d_vec.norm() - r_obs, Vec3(0, speed, 0), 1};
      const auto res = filter_command({d.p, d.v, 0, d.tilt}, control::Command{}, d.m, 1.0 / 30, radius, {h}, s);
      d.advance(res.command, 1.0 / 30);
      min_gap = std::min(min_gap, (d.p - centre).norm() - r_obs);
    }
    EXPECT_GE(min_gap, radius) << "obstacle speed " << speed;
  }
}

// A hazard crossing at 3 m/s, faster than the drone can flee along its line in time, aimed
// 0.1 m beside a hovering drone: the nearest-point condition alone would have it flee straight
// ahead (and be caught); the closest-approach condition steps it out of the line instead.
TEST(FilterClosedLoop, StepsOutOfTheLineOfAHazardFasterThanItCanFlee) {
  const SafetySettings s;
  const double radius = 0.35, r_obs = 0.3, speed = 3.0;
  ModelDrone d;
  d.p = Vec3(0, 0.1, 1.5);
  Surroundings env;
  env.drones.push_back({Vec3(-3.0, 0, 1.5), Vec3(speed, 0, 0), r_obs, 1});
  double min_gap = INFINITY;
  for (int i = 0; i < 75; ++i) {  // 2.5 s: it passes after 1 s
    const FilterState x{d.p, d.v, 0, d.tilt};
    auto hazards = hazards_at(env, d.p, d.p, INFINITY, s);
    const auto drone_at = [&](double t) { return coasting(x, d.m, t); };
    for (const Hazard& h : closest_approaches(env, drone_at, d.v, s.horizon, INFINITY)) hazards.push_back(h);
    const auto res = filter_command(x, control::Command{}, d.m, 1.0 / 30, radius, hazards, s);
    d.advance(res.command, 1.0 / 30);
    env.drones[0].position.x() += speed / 30;
    min_gap = std::min(min_gap, (d.p - env.drones[0].position).norm() - r_obs);
  }
  EXPECT_GE(min_gap, radius) << "caught by the crossing hazard";
  EXPECT_GT(std::abs(d.p.y() - 0.1), std::abs(d.p.x())) << "out of its line, not along it";
  EXPECT_GT(d.p.y(), 0.1) << "on the side it already was";
}

// A drone flying at 2 m/s at an actor standing in its way (stress seed 1 episode 0, whose
// scenario no longer comes to this since its dodge point is kept clear of the actor): stepping
// out of the actor's line in time is out of reach, braking is not, so only the braking
// condition is kept and the filtered command meets it. While the braking condition was dropped
// whenever a closest approach lay ahead, the drone stepped aside too late: 0.2 m inside.
TEST(FilterWaysOut, BrakesWhereSteppingAsideComesTooLate) {
  const control::QuadrotorModel m;
  const SafetySettings s;
  const FilterState x{Vec3::Zero(), Vec3(2, 0, 0), 0, Vec3::Zero()};
  Hazard now;
  now.kind = HazardKind::Target;
  now.index = 1;
  now.normal = Vec3(-1, 0, 0);
  now.gap = 1.95;  // room to brake from 2 m/s at 70 % of the tilt, not without a command
  Hazard ahead = now;
  ahead.normal = Vec3(0, 1, 0);
  ahead.gap = -0.3;  // the drone's path runs through it
  ahead.time = 0.6;
  const auto kept = conditions(x, m, 1.0 / 30, 0.35, {now, ahead}, s);
  ASSERT_EQ(kept.size(), 1u) << "one way out is reachable, the other not";
  EXPECT_NEAR(kept[0].g.normalized().x(), -1.0, 1e-9) << "the braking one";
  const auto res = filter_command(x, control::Command{}, m, 1.0 / 30, 0.35, {now, ahead}, s);
  EXPECT_LE(res.worst_excess, 1e-9) << "braking meets it";
  EXPECT_LT(command_vector(res.command, 0).x(), -0.3) << "it brakes";
}

// A prop crossing at a drone that hovers radius + margin from a wall, its sideways way out
// pointing into the wall (stress seed 1 episode 351): the sideways closest approach cannot be
// met with the wall's condition, the way over the prop's top can, so the filter climbs and meets
// every condition it keeps. Without the way over it could only relax the conditions (and
// chattered in the vertical, 0.145 m inside).
Hazard wall_at(double gap) {
  Hazard wall;
  wall.kind = HazardKind::Static;
  wall.normal = Vec3::UnitX();
  wall.gap = gap;
  return wall;
}
Hazard crossing_prop() {
  Hazard side;
  side.kind = HazardKind::Obstacle;
  side.index = 0;
  side.normal = Vec3(-0.892, 0.452, 0).normalized();  // into the wall
  side.gap = -0.3;
  side.velocity = Vec3(-0.84, -1.66, 0);
  side.time = 1.5;
  return side;
}
Hazard over_of(const Hazard& side, double below_top) {
  Hazard over = side;
  over.normal = Vec3::UnitZ();
  over.gap = -below_top;
  over.over = true;
  return over;
}

TEST(FilterOverTheTop, ClimbsOverAPropWhenTheWayOutSidewaysIsIntoAWall) {
  const control::QuadrotorModel m;
  const SafetySettings s;
  const FilterState x{Vec3(0.55, 7.44, 1.07), Vec3(0, -0.3, 0), 0, Vec3::Zero()};
  const Hazard wall = wall_at(0.35 + s.margin), side = crossing_prop(), over = over_of(side, 0.3);
  const auto res0 = filter_command(x, control::Command{}, m, 1.0 / 30, 0.35, {wall, side}, s);
  ASSERT_GT(res0.worst_excess, 0) << "the set-up must leave no way out sideways";
  const auto res = filter_command(x, control::Command{}, m, 1.0 / 30, 0.35, {wall, side, over}, s);
  EXPECT_LE(res.worst_excess, 1e-9) << "the climb meets every condition kept";
  EXPECT_GT(res.command.vertical_speed, 0.5) << "it climbs over the prop";
  const auto kept = conditions(x, m, 1.0 / 30, 0.35, {wall, side, over}, s);
  EXPECT_EQ(kept.size(), 2u) << "the wall and the climb";
  for (const auto& c : kept) EXPECT_LT(std::abs(c.g.normalized().dot(side.normal)), 0.99) << "the sideways one is replaced";
}

// The sideways way out ends in a wall the filter does not see yet (the prediction marks it,
// Hazard::side_blocked): the climb replaces it although the sideways one alone is reachable.
TEST(FilterOverTheTop, AWayOutBlockedByStaticGeometryGivesWayToTheClimb) {
  const control::QuadrotorModel m;
  const SafetySettings s;
  const FilterState x{Vec3(0.9, 7.44, 1.07), Vec3::Zero(), 0, Vec3::Zero()};
  Hazard side = crossing_prop();
  side.side_blocked = true;
  const Hazard over = over_of(side, 0.3);
  const auto res = filter_command(x, control::Command{}, m, 1.0 / 30, 0.35, {side, over}, s);
  EXPECT_GT(res.command.vertical_speed, 0.5) << "up, not into the wall";
  side.side_blocked = false;
  const auto res2 = filter_command(x, control::Command{}, m, 1.0 / 30, 0.35, {side, over}, s);
  EXPECT_LT(res2.command.vertical_speed, 0.1) << "not blocked and within reach: sideways, as before";
  const Hazard out_of_reach = over_of(side, 3.0);  // 3 m to climb in 1.5 s
  side.side_blocked = true;
  const auto kept = conditions(x, m, 1.0 / 30, 0.35, {side, out_of_reach}, s);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_GT(std::abs(kept[0].g.normalized().dot(side.normal)), 0.99) << "a climb out of reach replaces nothing";
}

TEST(FilterOverTheTop, TheWaySidewaysGovernsWhileItIsReachable) {
  const control::QuadrotorModel m;
  const SafetySettings s;
  const FilterState x{Vec3(3, 3, 1.07), Vec3::Zero(), 0, Vec3::Zero()};
  Hazard side;
  side.kind = HazardKind::Obstacle;
  side.index = 2;
  side.normal = Vec3(-1, 0, 0);
  side.gap = 0.2;
  side.velocity = Vec3(0, -1.5, 0);
  side.time = 1.5;
  Hazard over = side;
  over.normal = Vec3::UnitZ();
  over.gap = -0.5;
  over.over = true;
  Random r(3);
  for (int trial = 0; trial < 50; ++trial) {
    const auto wanted = random_command(r);
    const auto a = filter_command(x, wanted, m, 1.0 / 30, 0.35, {side}, s);
    const auto b = filter_command(x, wanted, m, 1.0 / 30, 0.35, {side, over}, s);
    EXPECT_EQ(a.command.roll, b.command.roll) << "trial " << trial;
    EXPECT_EQ(a.command.pitch, b.command.pitch) << "trial " << trial;
    EXPECT_EQ(a.command.vertical_speed, b.command.vertical_speed) << "no climb while sideways suffices, trial " << trial;
  }
}

// The filter's model of the airframe against the airframe integrated finely: the coasting path
// (zero command, the measured tilt relaxing) and the velocity a command gives after the
// response time, from a drone already leaning. A model that ignores the lean or has the tilt
// respond at once misses by decimetres per second here.
TEST(FilterModel, MatchesTheLaggedAirframe) {
  Random r(11);
  const control::QuadrotorModel m;
  const SafetySettings s;
  for (int trial = 0; trial < 20; ++trial) {
    ModelDrone d;
    d.v = Vec3(r.uni(-2, 2), r.uni(-2, 2), r.uni(-0.5, 0.5));
    d.tilt = Vec3(r.uni(-m.max_tilt, m.max_tilt), r.uni(-m.max_tilt, m.max_tilt), 0);
    const FilterState x{d.p, d.v, 0, d.tilt};
    ModelDrone coast = d;
    for (int k = 0; k < 30; ++k) coast.advance(control::Command{}, 1.0 / 30);  // 1 s, zero command
    EXPECT_LT((coasting(x, m, 1.0) - coast.p).norm(), 0.01) << "trial " << trial;
    // One condition on a wall ahead along +y: g . u >= b is "v_y after T <= allowed", so
    // g / B and b give back the model's predicted v_y for any u; compare with the airframe.
    Hazard wall{HazardKind::Static, Vec3(0, -1, 0), 3.0, Vec3::Zero(), -1};
    const auto c = conditions(x, m, 1.0 / 30, 0.35, {wall}, s);
    ASSERT_EQ(c.size(), 1u);
    control::Command cmd = random_command(r);
    cmd.yaw_rate = 0;
    const Vec3 u = command_vector(cmd, 0);
    // -n . v(T) = v_y(T) = c.b + c_max - c.g . u ... take two commands and difference them.
    ModelDrone a = d, b = d;
    control::Command zero;
    const double T = m.attitude_time_constant + 1.0 / 30;
    const int steps = static_cast<int>(std::round(T * 300));
    for (int k = 0; k < steps; ++k) a.advance(cmd, 1.0 / 300), b.advance(zero, 1.0 / 300);
    // The command's effect on v_y after T, model against airframe (the condition's g is -B n).
    EXPECT_NEAR(-c[0].g.dot(u), a.v.y() - b.v.y(), 0.02) << "trial " << trial;
  }
}

// A hazard running straight through the drone's position: sampled at 0.05 s, the gap's
// gradient at the sampled closest moment points along the track, with a sign that depends on
// the sampling phase. The closest approach's normal must be across the track, on one side,
// whatever the phase (it flipped from step to step before: stress seed 1 episode 405).
TEST(Prediction, ClosestApproachOfAHazardThroughTheDroneIsAcrossItsTrack) {
  double side = 0;
  for (double start = -3.0; start > -3.06; start -= 0.007) {
    Surroundings env;
    env.targets.push_back({Vec3(start, 0, 1.6), Vec3(2.3, 0, 0), 0, 1});
    env.target_radius = 0.3;
    const auto ahead = closest_approaches(env, Vec3(0, 0, 1.3), Vec3::Zero(), 2.5, INFINITY);
    ASSERT_EQ(ahead.size(), 1u);
    EXPECT_NEAR(ahead[0].normal.x(), 0.0, 1e-6) << "across the track, start " << start;
    EXPECT_NEAR(std::abs(ahead[0].normal.y()), 1.0, 1e-6) << "across the track, start " << start;
    if (side == 0) side = ahead[0].normal.y();
    EXPECT_EQ(ahead[0].normal.y(), side) << "one fixed side whatever the sampling phase, start " << start;
    EXPECT_LT(ahead[0].gap, 0) << "it runs through the drone";
  }
}

TEST(Prediction, ClosestApproachIsAcrossTheLineAtTheRightTime) {
  Surroundings env;
  env.drones.push_back({Vec3(-3.0, 0, 1.5), Vec3(3.0, 0, 0), 0.3, 4});
  const auto ahead = closest_approaches(env, Vec3(0, 0.5, 1.5), Vec3::Zero(), 2.5, INFINITY);
  ASSERT_EQ(ahead.size(), 1u);
  EXPECT_NEAR(ahead[0].time, 1.0, 0.051) << "3 m at 3 m/s";
  EXPECT_NEAR(ahead[0].gap, 0.2, 1e-6) << "0.5 m beside its line, less its 0.3 m radius";
  EXPECT_NEAR(ahead[0].normal.y(), 1.0, 1e-6) << "pointing out of its line, towards the drone";
  EXPECT_EQ(ahead[0].index, 4);
  env.drones[0].velocity = Vec3::Zero();
  EXPECT_TRUE(closest_approaches(env, Vec3(0, 0.5, 1.5), Vec3::Zero(), 2.5, INFINITY).empty())
      << "nothing moves: the nearest point now is the closest";
}

// A thin wall 0.6 m beside a drone, a hazard running along the drone's side of it: the nearest
// point out of its line with the end clear of the wall lies beyond the wall. The drone flies
// straight at its escape point, so the way there must be clear too (stress seed 4 episode 162:
// an escape goal across a wall, 0.064 m inside static geometry): it goes over the hazard instead.
TEST(Prediction, EscapeNeverLeadsThroughAWall) {
  // A closed slab x in [1, 1.05], y in [-5, 5], z in [0, 3], faces wound outwards.
  const double xyz[] = {1, -5, 0, 1.05, -5, 0, 1.05, 5, 0, 1, 5, 0, 1, -5, 3, 1.05, -5, 3, 1.05, 5, 3, 1, 5, 3};
  const int32_t tri[] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                         1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
  scene::SceneSettings ss;
  ss.floor_z = 0;
  ss.ceiling_z = 4;
  ss.bounds_margin = 5;
  const scene::Scene sc(scene::mesh_from_arrays(xyz, 8, tri, 12, ss.import), ss);
  Surroundings env;
  env.scene = &sc;
  env.drones.push_back({Vec3(0.2, -3, 1.5), Vec3(0, 2.0, 0), 0.3, 7});
  const Vec3 p(0.4, 0, 1.5);
  ASSERT_NEAR(sc.static_clearance(p), 0.6, 1e-6);
  const auto threat = predict_threat(env, p, 2.5, 0.8);
  ASSERT_TRUE(threat.has_value());
  const auto q = escape_point(env, p, *threat, 2.5, 0.8, 0.55);
  ASSERT_TRUE(q.has_value());
  EXPECT_LT(q->x(), 1.0 - 0.55 + 1e-9) << "on the drone's side of the wall";
  for (int k = 0; k <= 20; ++k) EXPECT_GE(sc.static_clearance(p + (*q - p) * (k / 20.0)), 0.6 - 0.011) << "the way there, " << k;
  EXPECT_GE(predicted_gap(env, *q, 2.5), 0.8);
  EXPECT_GT(q->z(), p.z() + 1.0) << "over the hazard: sideways ends beyond the wall";
}

TEST(Prediction, EscapeGoesSidewaysOffAMovingObstaclesLineNeverTowardsIt) {
  Surroundings env;  // no scene: only the moving drone-sized hazard
  env.drones.push_back({Vec3(0, 0, 1.5), Vec3(1.1, 0, 0), 0.3, 7});
  const Vec3 p(2.0, 0.05, 1.5);  // nearly on its line, ahead of it
  const auto threat = predict_threat(env, p, 2.5, 0.8);
  ASSERT_TRUE(threat.has_value());
  EXPECT_EQ(threat->kind, HazardKind::Drone);
  const auto q = escape_point(env, p, *threat, 2.5, 0.8, 0.55);
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR(q->x(), p.x(), 1e-9) << "sideways, not along its motion";
  EXPECT_GT(q->y(), p.y()) << "on the side the drone already is";
  EXPECT_GE(predicted_gap(env, *q, 2.5), 0.8);
}

}  // namespace
}  // namespace dronecine::safety

namespace dronecine::safety {
namespace {

// The most a command within the limits reaches along g: |g . right| + |g . forward| + |g_z|.
double reach_along(const Vec3& g, double yaw) {
  const Vec3 r(std::cos(yaw), std::sin(yaw), 0), f(-std::sin(yaw), std::cos(yaw), 0);
  return std::abs(g.dot(r)) + std::abs(g.dot(f)) + std::abs(g.z());
}

TEST(EscapeYaw, TurnsTheTiltBoxTowardsTheBindingDirection) {
  const control::QuadrotorModel m;
  Random r(7);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 g(r.uni(-1, 1), r.uni(-1, 1), r.uni(-0.2, 0.2));
    const double yaw = r.uni(-4, 4);
    const double c = escape_yaw_rate(g, yaw, m);
    ASSERT_LE(std::abs(c), 1.0);
    // AR.Drone sign: > 0 turns clockwise, i.e. lowers dronecine's yaw.
    const double turned = yaw - c * m.max_yaw_rate * 0.01;
    EXPECT_GE(reach_along(g, turned), reach_along(g, yaw) - 1e-12) << "trial " << trial;
  }
  // Along a body axis: the box reaches 1 there and sqrt 2 on the diagonal, so it turns.
  EXPECT_NE(escape_yaw_rate(Vec3(0, 1, 0), 0, m), 0);
  // On the diagonal already, or a vertical condition: no turn.
  EXPECT_NEAR(escape_yaw_rate(Vec3(1, 1, 0), 0, m), 0, 1e-12);
  EXPECT_EQ(escape_yaw_rate(Vec3(0, 0, 1), 0.3, m), 0);
}

TEST(EscapeYaw, ABindingFilterOwnsTheYawAndASafeCommandKeepsIt) {
  const control::QuadrotorModel m;
  const SafetySettings s;
  // A wall 0.6 m ahead along the body's forward axis, the drone flying at it at 1.5 m/s.
  Hazard wall;
  wall.kind = HazardKind::Static;
  wall.normal = Vec3(0, -1, 0);
  wall.gap = 0.6;
  const FilterState fast{Vec3::Zero(), Vec3(0, 1.5, 0), 0, Vec3::Zero()};
  control::Command c;
  c.yaw_rate = 0.4;
  const auto bound = filter_command(fast, c, m, 1.0 / 30, 0.35, {wall}, s);
  ASSERT_GT(bound.worst_before, 0);
  EXPECT_EQ(bound.command.yaw_rate, escape_yaw_rate(Vec3(0, -1, 0), 0, m));
  EXPECT_NE(bound.command.yaw_rate, c.yaw_rate);
  const FilterState still{Vec3::Zero(), Vec3::Zero(), 0, Vec3::Zero()};
  wall.gap = 3;
  const auto free = filter_command(still, c, m, 1.0 / 30, 0.35, {wall}, s);
  EXPECT_FALSE(free.changed);
  EXPECT_EQ(free.command.yaw_rate, c.yaw_rate);
}

TEST(ActorStandoff, AMovingActorLeavesLessRoomThanAStandingOneAndAPropDoesNot) {
  const control::QuadrotorModel m;
  const SafetySettings s;
  const FilterState x{Vec3::Zero(), Vec3(0, 0.5, 0), 0, Vec3::Zero()};
  // Ahead of the drone, 0.9 m away, moving across its path (no closing speed of its own).
  Hazard h;
  h.normal = Vec3(0, -1, 0);
  h.gap = 0.9;
  const auto bound_of = [&](HazardKind kind, double speed) {
    h.kind = kind;
    h.velocity = Vec3(speed, 0, 0);
    const auto c = conditions(x, m, 1.0 / 30, 0.35, {h}, s);
    EXPECT_EQ(c.size(), 1u);
    return c.empty() ? 0.0 : c[0].b;
  };
  const double standing = bound_of(HazardKind::Target, 0), running = bound_of(HazardKind::Target, 2.5);
  EXPECT_GT(running, standing + 0.05) << "a running actor may turn at the drone: less closing speed allowed";
  EXPECT_NEAR(bound_of(HazardKind::Obstacle, 2.5), bound_of(HazardKind::Obstacle, 0), 1e-12)
      << "a prop moves on its predicted line: its speed across the drone's path costs no room";
}

}  // namespace
}  // namespace dronecine::safety

namespace dronecine::safety {
namespace {

// The held flight against the airframe integrated finely with the same command held: from a
// drone already moving and leaning, 1 s of any command lands where the airframe does.
TEST(HeldFlight, MatchesTheLaggedAirframeWithTheCommandHeld) {
  Random r(17);
  const control::QuadrotorModel m;
  for (int trial = 0; trial < 20; ++trial) {
    ModelDrone d;
    d.v = Vec3(r.uni(-2, 2), r.uni(-2, 2), r.uni(-0.5, 0.5));
    d.tilt = Vec3(r.uni(-m.max_tilt, m.max_tilt), r.uni(-m.max_tilt, m.max_tilt), 0);
    const FilterState x{d.p, d.v, 0, d.tilt};
    control::Command c = random_command(r);
    c.yaw_rate = 0;
    const Vec3 u = command_vector(c, 0);
    for (int k = 0; k < 30; ++k) d.advance(c, 1.0 / 30);
    // The design model is linear in the tilt, the airframe accelerates with its tangent: 1.5%
    // more at full tilt, about 1.5 cm of the metre a second of full tilt moves it.
    EXPECT_LT((held_flight(x, m, u, 1.0) - d.p).norm(), 0.005 + 0.02 * (d.p - coasting(x, m, 1.0)).norm()) << "trial " << trial;
  }
  const FilterState x{Vec3(1, 2, 3), Vec3(0.5, -0.5, 0.2), 0, Vec3(0.1, 0, 0)};
  EXPECT_LT((held_flight(x, m, Vec3::Zero(), 0.7) - coasting(x, m, 0.7)).norm(), 1e-12) << "coasting is the zero command held";
}

// Between two walking actors, the nearer running at the drone at 2.6 m/s (stress seed 6
// episode 417, rotated to yaw 0): stepping out of the runner's line leads towards the other
// actor, braking against that one keeps it in the line, and the least relaxation of the two
// conditions leaned at half tilt between them and was caught (0.30 m inside). The held escape
// flies the constant command whose predicted flight keeps clear of both.
struct TwoActors {
  Surroundings env;
  ModelDrone d;
  TwoActors() {
    env.target_radius = 0.3;
    env.targets.push_back({Vec3(7.64, 7.92, 1.6), Vec3(-0.38, -1.19, 0), 0, 0});
    env.targets.push_back({Vec3(6.23, 7.96, 1.6), Vec3(-0.50, -2.51, 0), 0, 1});
    d.p = Vec3(5.86, 5.45, 1.35);
  }
  // The smallest gap to either actor over 2 s of closed loop, with or without the held escape.
  double fly(bool escape) {
    const SafetySettings s;
    const double radius = 0.35, dt = 1.0 / 30;
    std::optional<Vec3> held;
    double min_gap = INFINITY;
    int escaping = 0;
    for (int i = 0; i < 60; ++i) {
      const FilterState x{d.p, d.v, 0, d.tilt};
      auto hazards = hazards_at(env, d.p, d.p, INFINITY, s);
      const auto drone_at = [&](double t) { return coasting(x, d.m, t); };
      for (const Hazard& h : closest_approaches(env, drone_at, d.v, s.horizon, INFINITY, radius + s.margin)) hazards.push_back(h);
      auto res = filter_command(x, control::Command{}, d.m, dt, radius, hazards, s);
      if (escape && (res.changed || held)) {
        held = held_escape(env, x, d.m, command_vector(res.command, 0), res.worst_excess <= 1e-3, held, radius + s.margin, s.horizon);
        if (held) res.command = with_vector(res.command, *held, 0), ++escaping;
      }
      d.advance(res.command, dt);
      for (auto& t : env.targets) t.position += t.velocity * dt;
      for (const auto& t : env.targets) min_gap = std::min(min_gap, actor_gap(t.position, 0, env.target_radius, d.p));
    }
    if (escape) EXPECT_GT(escaping, 0) << "the held escape was flown";
    return min_gap;
  }
};

TEST(HeldEscape, LeavesBetweenTwoActorsWhereTheRelaxedFilterIsCaught) {
  const double radius = 0.35;
  EXPECT_LT(TwoActors().fly(false), radius) << "the case needs the fallback: the filter alone is caught";
  EXPECT_GE(TwoActors().fly(true), radius) << "the held escape keeps the drone outside its radius";
}

// A drone the filter leaves alone (nothing near) never flies a held escape, and one whose
// filtered command already keeps clear over the horizon keeps it.
TEST(HeldEscape, LeavesACommandThatKeepsClearAlone) {
  Surroundings env;
  env.targets.push_back({Vec3(0, 6, 1.6), Vec3(0, -0.5, 0), 0, 0});
  const control::QuadrotorModel m;
  const FilterState x{Vec3(0, 0, 1.5), Vec3::Zero(), 0, Vec3::Zero()};
  EXPECT_FALSE(held_escape(env, x, m, Vec3::Zero(), true, std::nullopt, 0.55, 2.5).has_value());
  EXPECT_FALSE(held_escape(env, x, m, Vec3::Zero(), true, Vec3(1, 0, 0), 0.55, 2.5).has_value())
      << "a previous escape ends once the filter's command is safe";
}

}  // namespace
}  // namespace dronecine::safety
