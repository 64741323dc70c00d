// Planners: A* optimality, collision-freedom, statuses, dynamic invalidation, sketch loops.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <queue>
#include <random>

#include "sample_scene.hpp"
#include "common/error.hpp"
#include "plan/planner.hpp"
#include "roadmap/roadmap.hpp"
#include "scene/scene.hpp"
#include "toric/drone_toric_space.hpp"

using namespace dronecine;
using namespace dronecine::plan;
using geometry::Vec3;

namespace {

using dctest::load_sample_scene;

struct World {
  std::unique_ptr<scene::Scene> scene;
  roadmap::Roadmap map;
  roadmap::Tags tags;
  Planner planner;
  PlanInputs in() { return {map, tags, *scene}; }
};

World& studio() {
  static World* w = [] {
    auto* x = new World;
    x->scene = load_sample_scene("studio.obj");
    roadmap::BuildParams p;
    p.visibility_rays = 4;
    x->map = roadmap::build_roadmap(*x->scene, p);
    x->tags = roadmap::Tags(x->map);
    return x;
  }();
  return *w;
}

// A free drone centre drawn at random, with margin.
Vec3 free_point(World& w, std::mt19937_64& rng, double margin = 0.2) {
  std::uniform_real_distribution<double> u(0, 1);
  const auto& b = w.scene->bounds();
  for (;;) {
    const Vec3 p = b.min + b.size().cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
    if (!w.scene->sphere_collides(p, w.map.params().drone_radius + margin)) return p;
  }
}

// Independent collision check: dense samples along each segment against Scene::clearance.
void expect_collision_free(World& w, const Path& path) {
  const double r = w.map.params().drone_radius - 1e-6;
  for (size_t i = 0; i + 1 < path.points.size(); ++i) {
    const Vec3 a = path.points[i], b = path.points[i + 1];
    const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.02));
    for (int k = 0; k <= steps; ++k) {
      const Vec3 p = a + (b - a) * (static_cast<double>(k) / steps);
      ASSERT_GE(w.scene->clearance(p), r) << "segment " << i << " at " << p.transpose();
      ASSERT_TRUE(w.scene->bounds().contains(p, r)) << p.transpose();
    }
  }
}

FramingRequest request(const Vec3& s, const Vec3& g, Metric m) {
  FramingRequest r;
  r.start = s;
  r.goal = g;
  r.metric = m;
  r.target_a = Vec3(6, 5, 1.6);
  r.target_b = Vec3(8, 6, 1.6);
  return r;
}

// D_tau recomputed from the paper's formulas, independently of the planner.
double tau_distance(const FramingRequest& r, const scene::Scene& sc, double dr, const Vec3& p, const Vec3& q) {
  const toric::TwoTargets t{r.target_a, r.target_b, r.safety_distance};
  const auto a = toric::world_to_dts(t, p), b = toric::world_to_dts(t, q);
  const double two_pi = 2 * geometry::kPi;
  double dth = std::abs(a.theta - b.theta);
  dth = std::min(dth, 2 - dth);
  const double ds2 = std::pow((a.alpha - b.alpha) / two_pi, 2) + std::pow((a.phi - b.phi) / two_pi, 2) +
                     std::pow(dth / two_pi, 2);
  const double dh2 = std::pow((p.z() - q.z()) / (sc.ceiling_z() - sc.floor_z() - 2 * dr), 2);
  return std::sqrt(ds2 + dh2);
}

// Plain Dijkstra over the roadmap plus start/goal links, using the same arc definition.
double dijkstra(World& w, const FramingRequest& r) {
  auto in = w.in();
  Endpoint s, g;
  if (connect_endpoint(in, r.start, s) != EndpointState::Ok || connect_endpoint(in, r.goal, g) != EndpointState::Ok)
    return INFINITY;
  const int32_t n = w.map.node_count(), S = n, G = n + 1;
  auto pos = [&](int32_t i) { return i == S ? r.start : i == G ? r.goal : w.map.portals()[i].centre; };
  const int32_t ta = w.map.nearest_sphere(r.target_a), tb = w.map.nearest_sphere(r.target_b);
  auto arc = [&](int32_t i, int32_t j, int32_t sphere) {
    const double occ = 1.0 - 0.5 * (w.map.visibility(sphere, ta) + w.map.visibility(sphere, tb));
    const double d = r.metric == Metric::Tau ? tau_distance(r, *w.scene, w.map.params().drone_radius, pos(i), pos(j))
                                             : (pos(i) - pos(j)).norm();
    return (1 + r.occlusion_weight * occ) * d;
  };
  std::map<int32_t, std::pair<double, int32_t>> goal_links;
  for (const Link& l : g.links) goal_links[l.node] = {l.length, l.sphere >= 0 ? l.sphere : g.occlusion_sphere};
  std::vector<double> dist(n + 2, INFINITY);
  using Item = std::pair<double, int32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  dist[S] = 0;
  q.push({0, S});
  while (!q.empty()) {
    // Not a structured binding: clang 14 (the fuzz build) cannot capture one in the lambda.
    const double d = q.top().first;
    const auto u = q.top().second;
    q.pop();
    if (d > dist[u]) continue;
    if (u == G) return d;
    auto push = [&](int32_t v, double c) {
      if (d + c < dist[v]) dist[v] = d + c, q.push({d + c, v});
    };
    if (u == S) {
      for (const Link& l : s.links) push(l.node, arc(S, l.node, l.sphere >= 0 ? l.sphere : s.occlusion_sphere));
      if (direct_link(in, s, g)) push(G, arc(S, G, s.spheres.front()));
      continue;
    }
    for (auto* e = w.map.edges_begin(u); e != w.map.edges_end(u); ++e) push(e->to, arc(u, e->to, e->sphere));
    if (auto it = goal_links.find(u); it != goal_links.end()) push(G, arc(u, G, it->second.second));
  }
  return INFINITY;
}

}  // namespace

// ---- generic A* against Dijkstra on random graphs -------------------------------------------
class RandomGraphs : public ::testing::TestWithParam<int> {};

TEST_P(RandomGraphs, AStarWithEuclideanHeuristicEqualsDijkstra) {
  std::mt19937_64 rng(GetParam());
  std::uniform_real_distribution<double> u(0, 10);
  const int n = 40;
  std::vector<Vec3> p(n);
  for (auto& x : p) x = Vec3(u(rng), u(rng), u(rng));
  std::vector<std::vector<std::pair<int, double>>> adj(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j && (p[i] - p[j]).norm() < 4.0)
        adj[i].push_back({j, (p[i] - p[j]).norm() * (1 + u(rng) / 10)});  // >= distance: h stays admissible
  SearchSpace ws;
  for (int goal = 1; goal < n; goal += 7) {
    auto expand = [&](int64_t v, auto&& relax) {
      for (auto [to, c] : adj[v]) relax(to, c);
    };
    ws.reset(n);
    const auto a = astar(ws, {{0, 0.0}}, [&](int64_t v) { return v == goal; }, expand,
                         [&](int64_t v) { return (p[v] - p[goal]).norm(); }, 1 << 20);
    const double ga = a.goal >= 0 ? ws.g(a.goal) : INFINITY;
    ws.reset(n);
    const auto d = astar(ws, {{0, 0.0}}, [&](int64_t v) { return v == goal; }, expand,
                         [](int64_t) { return 0.0; }, 1 << 20);
    const double gd = d.goal >= 0 ? ws.g(d.goal) : INFINITY;
    if (std::isinf(gd)) {
      EXPECT_TRUE(std::isinf(ga));
    } else {
      EXPECT_NEAR(ga, gd, 1e-9);
      EXPECT_LE(a.expansions, d.expansions);
    }
  }
}
INSTANTIATE_TEST_SUITE_P(Seeds, RandomGraphs, ::testing::Range(1, 9));

// The open list must pop in (priority, state id) order, as the pairs in std::priority_queue
// did: the expansion order, and so which of two equal-cost paths is returned, depends on it.
TEST(SearchSpace, OpenListPopsInPriorityThenIdOrderWithDecreasesAndTies) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> pick(0, 499), level(0, 30);  // few levels: many ties
  SearchSpace ws;
  for (int round = 0; round < 3; ++round) {  // reuse across resets, as the planners do
    ws.reset(500);
    std::map<int, double> best;
    for (int k = 0; k < 3000; ++k) {
      const int i = pick(rng);
      const double f = level(rng) * 0.25;
      if (ws.relax(static_cast<size_t>(i), f, -1, f)) best[i] = f;
      EXPECT_EQ(ws.g(static_cast<size_t>(i)), best[i]);
    }
    std::vector<std::pair<double, int>> want;
    for (auto [i, f] : best) want.push_back({f, i});
    std::sort(want.begin(), want.end());
    std::vector<std::pair<double, int>> got;
    for (int64_t i = ws.pop(); i >= 0; i = ws.pop()) got.push_back({ws.g(static_cast<size_t>(i)), static_cast<int>(i)});
    EXPECT_EQ(got, want);
    for (auto [f, i] : want) EXPECT_TRUE(ws.closed(static_cast<size_t>(i)));
  }
}

// ---- framing mode on the studio ---------------------------------------------------------------
class FramingSweep : public ::testing::TestWithParam<std::tuple<int, Metric>> {};

TEST_P(FramingSweep, OptimalCollisionFreeAndEndsAtTheEndpoints) {
  auto& w = studio();
  std::mt19937_64 rng(std::get<0>(GetParam()));
  int found = 0;
  for (int trial = 0; trial < 6; ++trial) {
    auto r = request(free_point(w, rng), free_point(w, rng), std::get<1>(GetParam()));
    const Path path = w.planner.plan_framing(w.in(), r);
    const double ref = dijkstra(w, r);
    if (!path.found()) {
      EXPECT_TRUE(std::isinf(ref)) << status_name(path.status);
      continue;
    }
    EXPECT_EQ(path.status, PlanStatus::Exact);
    EXPECT_EQ(path.points.front(), r.start);
    EXPECT_EQ(path.points.back(), r.goal);
    EXPECT_NEAR(path.cost, ref, 1e-9 * std::max(1.0, ref));
    expect_collision_free(w, path);
    ++found;
  }
  EXPECT_GE(found, 4);
}
INSTANTIATE_TEST_SUITE_P(Seeds, FramingSweep,
                         ::testing::Combine(::testing::Values(11, 12, 13), ::testing::Values(Metric::Tau, Metric::Euclidean)));

TEST(Framing, StartOrGoalInsideAnObstacleIsReported) {
  auto& w = studio();
  std::mt19937_64 rng(4);
  const Vec3 a = free_point(w, rng), b = free_point(w, rng);
  scene::Shape s;
  s.centre = a;
  s.radius = 0.3;
  const auto id = w.scene->obstacles().add(s);
  EXPECT_EQ(w.planner.plan_framing(w.in(), request(a, b, Metric::Tau)).status, PlanStatus::InvalidStart);
  EXPECT_EQ(w.planner.plan_framing(w.in(), request(b, a, Metric::Tau)).status, PlanStatus::InvalidGoal);
  w.scene->obstacles().remove(id);
  EXPECT_EQ(w.planner.plan_framing(w.in(), request(Vec3(-50, 0, 1), b, Metric::Tau)).status, PlanStatus::InvalidStart);
}

TEST(Framing, TinyExpansionBudgetTimesOut) {
  auto& w = studio();
  std::mt19937_64 rng(8);
  Vec3 a, b;
  do {
    a = free_point(w, rng);
    b = free_point(w, rng);
  } while ((a - b).norm() < 6);
  auto r = request(a, b, Metric::Euclidean);
  r.max_expansions = 1;
  EXPECT_EQ(w.planner.plan_framing(w.in(), r).status, PlanStatus::Timeout);
}

// The planner keeps tau coordinates across plans while the targets are unchanged. A reused
// planner must give exactly what a fresh one gives: same targets with new endpoints, targets
// changed and changed back, one-target requests in between, and another roadmap of the same
// scene (whose node ids mean other positions).
TEST(Framing, TauCacheAcrossPlansGivesTheFreshPlannersResults) {
  auto& w = studio();
  roadmap::BuildParams p;
  p.visibility_rays = 4;
  p.seed = 7;
  roadmap::Roadmap other_map = roadmap::build_roadmap(*w.scene, p);
  roadmap::Tags other_tags(other_map);
  ASSERT_NE(other_map.node_count(), w.map.node_count());
  std::mt19937_64 rng(31);
  Planner reused;
  int found = 0;
  for (int trial = 0; trial < 24; ++trial) {
    auto r = request(free_point(w, rng), free_point(w, rng), Metric::Tau);
    if (trial % 6 == 3) r.target_b = Vec3(9, 4, 1.5);    // targets change, then change back
    if (trial % 6 == 5) r.target_count = 1, r.target_yaw = 0.4 * trial;
    if (trial % 8 == 7) r.metric = Metric::Euclidean;
    const bool other = trial % 5 == 4;
    const PlanInputs in = other ? PlanInputs{other_map, other_tags, *w.scene} : w.in();
    const Path a = reused.plan_framing(in, r);
    Planner fresh;
    const Path b = fresh.plan_framing(in, r);
    ASSERT_EQ(a.status, b.status) << "trial " << trial;
    EXPECT_EQ(a.nodes, b.nodes) << "trial " << trial;
    EXPECT_EQ(a.cost, b.cost) << "trial " << trial;
    EXPECT_EQ(a.expansions, b.expansions) << "trial " << trial;
    found += a.found() ? 1 : 0;
  }
  EXPECT_GE(found, 16);
}

// Visibility rows are traced on demand; plans must be those of the full matrix the roadmap
// used to carry (the reference roadmap is given that matrix, traced one ray at a time).
TEST(Framing, OnDemandVisibilityGivesTheFullMatrixPlans) {
  auto& w = studio();
  const roadmap::Roadmap fresh = roadmap::build_roadmap(*w.scene, w.map.params());
  const roadmap::Roadmap reference(w.map.params(), w.scene->content_hash(), w.scene->bounds(), fresh.spheres(),
                                   roadmap::sphere_visibility_matrix(*w.scene->static_rays(), fresh.spheres(),
                                                                     fresh.params()));
  roadmap::Tags tags_a(fresh), tags_b(reference);
  std::mt19937_64 rng(41);
  Planner pa, pb;
  int found = 0;
  for (int trial = 0; trial < 24; ++trial) {
    auto r = request(free_point(w, rng), free_point(w, rng), trial % 3 == 2 ? Metric::Euclidean : Metric::Tau);
    r.target_a = free_point(w, rng);  // targets all over the scene: many different rows
    r.target_b = r.target_a + Vec3(2, 0, 0);
    const Path a = pa.plan_framing({fresh, tags_a, *w.scene}, r);
    const Path b = pb.plan_framing({reference, tags_b, *w.scene}, r);
    ASSERT_EQ(a.status, b.status) << "trial " << trial;
    EXPECT_EQ(a.nodes, b.nodes) << "trial " << trial;
    EXPECT_EQ(a.cost, b.cost) << "trial " << trial;
    found += a.found() ? 1 : 0;
  }
  EXPECT_GE(found, 16);
  EXPECT_GT(fresh.visibility_rows_ready(), 0);
  EXPECT_LT(fresh.visibility_rows_ready(), static_cast<int32_t>(fresh.spheres().size()));
}

TEST(Framing, BadRequestsAreRefusedByName) {
  auto& w = studio();
  auto r = request(Vec3(1, 1, 1), Vec3(2, 2, 2), Metric::Tau);
  r.occlusion_weight = 2;
  EXPECT_THROW(w.planner.plan_framing(w.in(), r), Error);
  r = request(Vec3(NAN, 1, 1), Vec3(2, 2, 2), Metric::Tau);
  EXPECT_THROW(w.planner.plan_framing(w.in(), r), Error);
  r = request(Vec3(1, 1, 1), Vec3(2, 2, 2), Metric::Tau);
  r.target_b = r.target_a;
  try {
    w.planner.plan_framing(w.in(), r);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::Degenerate);
  }
}

class Dynamic : public ::testing::TestWithParam<int> {};

TEST_P(Dynamic, ObstacleOnThePathInvalidatesItAndTheReplanAvoidsIt) {
  auto& w = studio();
  std::mt19937_64 rng(GetParam());
  Path path;
  FramingRequest r;
  // Random free pairs until one gives a long enough path; capped so a bad seed fails, not hangs.
  constexpr int kAttempts = 200;
  int attempt = 0;
  for (; attempt < kAttempts; ++attempt) {
    r = request(free_point(w, rng), free_point(w, rng), Metric::Euclidean);
    path = w.planner.plan_framing(w.in(), r);
    if (path.found() && path.points.size() >= 4 && path.length >= 5) break;
  }
  ASSERT_LT(attempt, kAttempts) << "no path of >= 4 points and >= 5 m in " << kAttempts << " random pairs";
  ASSERT_TRUE(check_path(w.in(), path).valid);
  const size_t k = path.points.size() / 2;
  scene::Shape s;
  s.centre = 0.5 * (path.points[k] + path.points[k - 1]);
  s.radius = 0.25;
  const auto id = w.scene->obstacles().add(s);
  const auto v = check_path(w.in(), path);
  EXPECT_FALSE(v.valid);
  EXPECT_GE(v.first_bad_segment, 0);
  EXPECT_LE(v.first_bad_segment, static_cast<int32_t>(k - 1));
  // The claim: the studio is open enough that a 0.25 m ball never cuts the only way, so the
  // replan finds a path, and that path keeps clear of the ball.
  const Path again = w.planner.plan_framing(w.in(), r);
  ASSERT_TRUE(again.found()) << "the replan around the obstacle found nothing";
  EXPECT_TRUE(check_path(w.in(), again).valid);
  expect_collision_free(w, again);
  w.scene->obstacles().remove(id);
  EXPECT_TRUE(check_path(w.in(), path).valid);
}
INSTANTIATE_TEST_SUITE_P(Seeds, Dynamic, ::testing::Range(20, 26));

TEST(Dynamic, CallerRegionIsAvoided) {
  auto& w = studio();
  std::mt19937_64 rng(31);
  Path path;
  FramingRequest r;
  do {
    r = request(free_point(w, rng), free_point(w, rng), Metric::Euclidean);
    path = w.planner.plan_framing(w.in(), r);
  } while (!path.found() || path.points.size() < 4);
  // An axis-aligned 1 m box around a middle waypoint, as six planes.
  const Vec3 c = path.points[path.points.size() / 2];
  roadmap::ConvexRegion box;
  for (int i = 0; i < 3; ++i) {
    Vec3 n = Vec3::Zero();
    n[i] = 1;
    box.planes.push_back({n, c[i] + 0.5});
    box.planes.push_back({-n, -(c[i] - 0.5)});
  }
  w.tags.set_regions({box});
  EXPECT_FALSE(check_path(w.in(), path).valid);
  const Path again = w.planner.plan_framing(w.in(), r);
  if (again.found()) {
    for (size_t i = 0; i + 1 < again.points.size(); ++i)
      EXPECT_FALSE(roadmap::segment_touches_region(box, again.points[i], again.points[i + 1], w.map.params().drone_radius - 1e-6));
  }
  w.tags.set_regions({});
  EXPECT_TRUE(check_path(w.in(), path).valid);
}

TEST(Reachability, NodesBehindTheDroneWithinBrakingDistanceAreTagged) {
  auto& w = studio();
  roadmap::MotionState m;
  m.position = Vec3(7, 6, 2);
  m.velocity = Vec3(3, 0, 0);
  m.max_acceleration = 1.0;  // braking distance 4.5 m
  w.tags.tag_reachability(w.map, &m);
  int tagged = 0;
  for (int32_t k = 0; k < w.map.node_count(); ++k) {
    const Vec3 rel = w.map.portals()[k].centre - m.position;
    const bool expect = rel.norm() < 4.5 && rel.x() < 0;
    EXPECT_EQ((w.tags.flags(k) & roadmap::kUnreachable) != 0, expect);
    tagged += expect;
  }
  EXPECT_GT(tagged, 0);
  w.tags.tag_reachability(w.map, nullptr);
  EXPECT_EQ(w.tags.unreachable_nodes(), 0);
}

// ---- sketch mode -------------------------------------------------------------------------------
TEST(Sketch, ResamplingKeepsEndsAndSpacing) {
  const std::vector<Vec3> s{{0, 0, 1}, {3, 0, 1}, {3, 2.2, 1}};
  const auto r = resample_sketch(s, 0.5);
  EXPECT_EQ(r.front(), s.front());
  EXPECT_EQ(r.back(), s.back());
  for (size_t i = 1; i + 1 < r.size(); ++i) EXPECT_LE((r[i] - r[i - 1]).norm(), 0.5 + 1e-9);
  EXPECT_EQ(r.size(), 12u);
}

TEST(Sketch, LoopIsKeptAndIndicesOnlyGrow) {
  auto w = std::make_unique<World>();
  w->scene = load_sample_scene("bench_low_18x18x4.obj");
  roadmap::BuildParams p;
  p.visibility_rays = 2;
  w->map = roadmap::build_roadmap(*w->scene, p);
  w->tags = roadmap::Tags(w->map);
  // Find an open disc of radius 2.5 m for the loop.
  std::mt19937_64 rng(2);
  Vec3 c;
  for (;;) {
    c = free_point(*w, rng);
    c.z() = 1.5;
    bool open = true;
    for (int k = 0; k < 16 && open; ++k) {
      const double a = k * geometry::kPi / 8;
      open = !w->scene->sphere_collides(c + 2.0 * Vec3(std::cos(a), std::sin(a), 0), 0.9);
    }
    if (open && !w->scene->sphere_collides(c, 0.9)) break;
  }
  // In at the centre, round the circle once, out again: a self-intersecting sketch.
  std::vector<Vec3> sketch{c - Vec3(2, 0, 0)};
  for (int k = 0; k <= 32; ++k) {
    const double a = -geometry::kPi / 2 + k * 2 * geometry::kPi / 32;
    sketch.push_back(c + 2.0 * Vec3(std::cos(a), std::sin(a) + 1, 0) - Vec3(0, 2, 0));
  }
  sketch.push_back(c + Vec3(2, 0, 0));
  const Path path = w->planner.plan_sketch(w->in(), sketch, SketchRequest{});
  ASSERT_TRUE(path.found()) << status_name(path.status);
  for (size_t i = 1; i < path.sketch_index.size(); ++i) EXPECT_GT(path.sketch_index[i], path.sketch_index[i - 1]);
  for (int k = 0; k < 32; k += 4) {
    double best = INFINITY;
    for (const Vec3& q : path.points) best = std::min(best, (q - sketch[k + 1]).norm());
    EXPECT_LT(best, 1.5) << "loop point " << k << " skipped";
  }
  expect_collision_free(*w, path);
}

TEST(Sketch, SketchThroughAWallGoesAroundIt) {
  auto& w = studio();
  std::mt19937_64 rng(17);
  int found = 0;
  for (int trial = 0; trial < 5; ++trial) {
    const Vec3 a = free_point(w, rng), b = free_point(w, rng);
    const std::vector<Vec3> sketch{a, 0.5 * (a + b) + Vec3(0, 0, 0.3), b};
    const Path path = w.planner.plan_sketch(w.in(), sketch, SketchRequest{});
    if (!path.found()) continue;
    EXPECT_EQ(path.points.front(), a);
    EXPECT_EQ(path.points.back(), b);
    EXPECT_EQ(path.status, PlanStatus::Exact);
    expect_collision_free(w, path);
    ++found;
  }
  EXPECT_GE(found, 3);
}

TEST(Sketch, BadSketchesAreRefused) {
  auto& w = studio();
  EXPECT_THROW(w.planner.plan_sketch(w.in(), {Vec3(1, 1, 1)}, SketchRequest{}), Error);
  EXPECT_THROW(w.planner.plan_sketch(w.in(), {Vec3(1, 1, 1), Vec3(1, 1, 1)}, SketchRequest{}), Error);
  EXPECT_THROW(w.planner.plan_sketch(w.in(), {Vec3(1, 1, 1), Vec3(NAN, 1, 1)}, SketchRequest{}), Error);
  SketchRequest bad;
  bad.window = 0;
  EXPECT_THROW(w.planner.plan_sketch(w.in(), {Vec3(1, 1, 1), Vec3(2, 1, 1)}, bad), Error);
}

// The director's asynchronous path check tests a path against the regions without tagging;
// it must agree with the tagged check, first bad segment included, on paths with obstacles
// and regions put across them, beside them and nowhere near.
TEST(Dynamic, DirectPathCheckAgreesWithTheTaggedOne) {
  auto& w = studio();
  std::mt19937_64 rng(47);
  std::uniform_real_distribution<double> off(-1.0, 1.0);
  int invalid = 0, valid = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Path path;
    do {
      path = w.planner.plan_framing(w.in(), request(free_point(w, rng), free_point(w, rng), Metric::Euclidean));
    } while (!path.found() || path.points.size() < 3);
    const Vec3 c = path.points[path.points.size() / 2] + Vec3(off(rng), off(rng), 0.5 * off(rng)) * (trial % 3);
    roadmap::ConvexRegion box;
    for (int i = 0; i < 3; ++i) {
      Vec3 n = Vec3::Zero();
      n[i] = 1;
      box.planes.push_back({n, c[i] + 0.4});
      box.planes.push_back({-n, -(c[i] - 0.4)});
    }
    std::vector<roadmap::ConvexRegion> regions;
    if (trial % 2) regions.push_back(box);
    scene::Shape s;
    s.centre = path.points[1] + Vec3(off(rng), off(rng), 0) * (trial % 4 == 0 ? 0.2 : 2.0);
    s.radius = 0.3;
    const auto id = w.scene->obstacles().add(s);
    w.tags.set_regions(regions);
    const auto tagged = check_path(w.in(), path);
    std::vector<roadmap::ConvexRegion> normalised;
    for (size_t i = 0; i < regions.size(); ++i) normalised.push_back(roadmap::checked_region(regions[i], static_cast<int>(i)));
    const auto direct = check_path(w.map, normalised, *w.scene, path);
    EXPECT_EQ(direct.valid, tagged.valid) << "trial " << trial;
    EXPECT_EQ(direct.first_bad_segment, tagged.first_bad_segment) << "trial " << trial;
    (tagged.valid ? valid : invalid)++;
    w.scene->obstacles().remove(id);
    w.tags.set_regions({});
  }
  EXPECT_GT(valid, 3);
  EXPECT_GT(invalid, 3);
}
