// Paper Table (section 8, Performance): spheres, nodes, path length in nodes and planning
// time for framing mode (tau-space and Euclidean A*) and sketch mode on the four sample
// environments. Each benchmark cycles through 32 fixed random queries of its scene.
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <random>

#include "plan/planner.hpp"
#include "roadmap/roadmap.hpp"
#include "scene/scene.hpp"
#include "toric/drone_toric_space.hpp"
#include "planning_queries.hpp"

using namespace dronecine;
using geometry::Vec3;

namespace {

const char* kScenes[] = {"bench_medium_12x18x4.obj", "bench_low_18x18x4.obj", "bench_high_18x18x4.obj",
                         "bench_high_30x30x5.obj"};

struct World {
  std::unique_ptr<scene::Scene> scene;
  roadmap::Roadmap map;
  roadmap::Tags tags;
  plan::Planner planner;
  std::vector<plan::FramingRequest> framing;
  std::vector<plan::FramingRequest> viewpoint;
  std::vector<plan::FramingRequest> viewpoint_same;  // all around the actors of viewpoint[0]
  std::vector<std::vector<Vec3>> sketches;
};

using test::framing_viewpoint;

// Two query sets per scene. framing: the paper's framing-mode task, a viewpoint change around
// two actors standing 2 m apart (start and goal both frame them, as when the director moves
// from one framing to the next). random: start and goal anywhere in the scene, the actors
// anywhere -- long cross-scene paths, the worst case for the planner. And sketches of four
// points across the scene.
void make_queries(World& w) {
  std::mt19937_64 rng(2024);
  for (int i = 0; i < 32; ++i) {
    test::RandomQuery q = test::random_query(w, rng);
    w.framing.push_back(q.framing);
    if (q.viewpoint) w.viewpoint.push_back(*q.viewpoint);
    w.sketches.push_back(q.sketch);
  }
  for (int i = 0; i < 32 && !w.viewpoint.empty(); ++i) {
    plan::FramingRequest v = w.viewpoint.front();
    const toric::TwoTargets t{v.target_a, v.target_b, v.safety_distance};
    if (framing_viewpoint(w, t, rng, v.start) && framing_viewpoint(w, t, rng, v.goal)) w.viewpoint_same.push_back(v);
  }
}

World& world(int index) {
  static std::map<int, std::unique_ptr<World>> cache;
  auto& w = cache[index];
  if (!w) {
    w = std::make_unique<World>();
    scene::SceneSettings s;
    s.floor_z = 0.0;
    w->scene = std::make_unique<scene::Scene>(
        scene::load_mesh_file(std::string(DC_SAMPLES_DIR) + "/scenes/" + kScenes[index], s.import), s);
    w->map = roadmap::build_roadmap(*w->scene, roadmap::BuildParams{});
    w->tags = roadmap::Tags(w->map);
    make_queries(*w);
  }
  return *w;
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Per-plan CPU times, for the tail: the mean hides the few long cross-scene queries that
// decide whether a director's replan arrives in time.
struct Latencies {
  std::vector<double> ms;
  double started = 0;
  void start() { started = thread_cpu_seconds(); }
  void stop() { ms.push_back(1e3 * (thread_cpu_seconds() - started)); }
  void report(benchmark::State& st) {
    if (ms.empty()) return;
    std::sort(ms.begin(), ms.end());
    const auto at = [&](double q) { return ms[std::min(ms.size() - 1, static_cast<size_t>(q * static_cast<double>(ms.size())))]; };
    st.counters["p50_ms"] = at(0.5);
    st.counters["p99_ms"] = at(0.99);
    st.counters["max_ms"] = ms.back();
  }
};

void counters(benchmark::State& st, const World& w, double nodes, double found, double plans, double expansions) {
  st.counters["expansions"] = plans > 0 ? expansions / plans : 0;
  st.counters["spheres"] = static_cast<double>(w.map.spheres().size());
  st.counters["nodes"] = w.map.node_count();
  st.counters["path_nodes"] = found > 0 ? nodes / found : 0;
  st.counters["found"] = plans > 0 ? found / plans : 0;
  st.SetLabel(kScenes[st.range(0)]);
}

enum class Queries { Viewpoint, ViewpointSameActors, Random };

// The A* heuristic at the start, computed here from the paper's definitions (not by the
// planner): D_tau(start, goal), or metres. cost / bound says how loose the heuristic is,
// which sets how many nodes A* must expand.
double start_bound(const World& w, const plan::FramingRequest& r) {
  if (r.metric == plan::Metric::Euclidean) return (r.goal - r.start).norm();
  const toric::TwoTargets t{r.target_a, r.target_b, r.safety_distance};
  const auto a = toric::world_to_dts(t, r.start), b = toric::world_to_dts(t, r.goal);
  const double z_span = w.scene->ceiling_z() - w.scene->floor_z() - 2 * w.map.params().drone_radius;
  double dt = std::abs(a.theta - b.theta);
  if (dt > 1) dt = 2 - dt;  // theta is periodic
  const double two_pi = 2 * geometry::kPi;
  const double ds = std::hypot((a.alpha - b.alpha) / two_pi, (a.phi - b.phi) / two_pi, dt / two_pi);
  return std::hypot(ds, (r.start.z() - r.goal.z()) / z_span);
}

// ViewpointSameActors: the actors stay (only start and goal change), as in the coordinator's
// tentative plans; the planner then reuses its tau coordinates across plans.
void BM_Framing(benchmark::State& st, plan::Metric metric, Queries set) {
  World& w = world(static_cast<int>(st.range(0)));
  const auto& queries = set == Queries::Random ? w.framing : set == Queries::Viewpoint ? w.viewpoint : w.viewpoint_same;
  if (queries.empty()) {
    st.SkipWithError("no framing viewpoint is free in this scene");
    return;
  }
  size_t i = 0;
  double nodes = 0, found = 0, plans = 0, expansions = 0;
  Latencies latency;
  for (auto _ : st) {
    auto r = queries[i++ % queries.size()];
    r.metric = metric;
    latency.start();
    const plan::Path p = w.planner.plan_framing({w.map, w.tags, *w.scene}, r);
    latency.stop();
    benchmark::DoNotOptimize(p.cost);
    plans += 1;
    expansions += static_cast<double>(p.expansions);
    if (p.found()) found += 1, nodes += static_cast<double>(p.points.size());
  }
  counters(st, w, nodes, found, plans, expansions);
  latency.report(st);
  st.counters["queries"] = static_cast<double>(queries.size());
  // Outside the timed loop: mean optimal cost over the heuristic at the start.
  // cost_mean and max_query_expansions (over the query set, once each) let runs of two
  // builds be compared: equal plans give equal figures to the last digit.
  double ratio = 0, cost = 0, most = 0;
  int n = 0, costed = 0;
  for (auto r : queries) {
    r.metric = metric;
    const plan::Path p = w.planner.plan_framing({w.map, w.tags, *w.scene}, r);
    const double bound = start_bound(w, r);
    if (p.found() && bound > 0) ratio += p.cost / bound, ++n;
    if (p.found()) cost += p.cost, ++costed;
    most = std::max(most, static_cast<double>(p.expansions));
  }
  st.counters["cost_per_bound"] = n > 0 ? ratio / n : 0;
  st.counters["cost_mean"] = costed > 0 ? cost / costed : 0;
  st.counters["max_query_expansions"] = most;
}

void BM_Sketch(benchmark::State& st) {
  World& w = world(static_cast<int>(st.range(0)));
  size_t i = 0;
  double nodes = 0, found = 0, plans = 0, expansions = 0;
  Latencies latency;
  for (auto _ : st) {
    latency.start();
    const plan::Path p = w.planner.plan_sketch({w.map, w.tags, *w.scene}, w.sketches[i++ % w.sketches.size()], {});
    latency.stop();
    benchmark::DoNotOptimize(p.cost);
    plans += 1;
    expansions += static_cast<double>(p.expansions);
    if (p.found()) found += 1, nodes += static_cast<double>(p.points.size());
  }
  counters(st, w, nodes, found, plans, expansions);
  latency.report(st);
  double cost = 0, most = 0;
  int costed = 0;
  for (const auto& sketch : w.sketches) {
    const plan::Path p = w.planner.plan_sketch({w.map, w.tags, *w.scene}, sketch, {});
    if (p.found()) cost += p.cost, ++costed;
    most = std::max(most, static_cast<double>(p.expansions));
  }
  st.counters["cost_mean"] = costed > 0 ? cost / costed : 0;
  st.counters["max_query_expansions"] = most;
}

// Build time per sphere should stay flat across the scenes (visibility is traced later, by
// row): wall ms per sphere, and the first framing plan's extra cost of tracing its two rows.
void BM_RoadmapBuild(benchmark::State& st) {
  World& w = world(static_cast<int>(st.range(0)));
  double wall = 0, cpu = 0, spheres = 0;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = process_cpu_seconds();
    const roadmap::Roadmap map = roadmap::build_roadmap(*w.scene, roadmap::BuildParams{});
    cpu += process_cpu_seconds() - c0;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    spheres += static_cast<double>(map.spheres().size());
    benchmark::DoNotOptimize(map.node_count());
  }
  st.counters["spheres"] = static_cast<double>(w.map.spheres().size());
  st.counters["wall_ms_per_sphere"] = spheres > 0 ? 1e3 * wall / spheres : 0;
  // Every thread's CPU (sampling runs on BuildParams::threads workers): on an idle machine
  // with that many cores the wall time approaches cpu / threads.
  st.counters["cpu_ms_per_sphere"] = spheres > 0 ? 1e3 * cpu / spheres : 0;
  st.counters["cpu_s"] = cpu / std::max<double>(1, static_cast<double>(st.iterations()));
  // One visibility row on a fresh roadmap, the cost a plan pays the first time a target
  // stands in a sphere (median of 16 spheres spread over the scene).
  const roadmap::Roadmap fresh = roadmap::build_roadmap(*w.scene, roadmap::BuildParams{});
  const auto n = static_cast<int32_t>(fresh.spheres().size());
  std::vector<double> row_ms;
  for (int k = 0; k < 16; ++k) {
    const double t0 = thread_cpu_seconds();
    benchmark::DoNotOptimize(fresh.visibility_row(static_cast<int32_t>(static_cast<int64_t>(k) * n / 16)));
    row_ms.push_back(1e3 * (thread_cpu_seconds() - t0));
  }
  std::sort(row_ms.begin(), row_ms.end());
  st.counters["row_ms"] = row_ms[row_ms.size() / 2];
  st.SetLabel(kScenes[st.range(0)]);
}

}  // namespace

BENCHMARK_CAPTURE(BM_Framing, tau, plan::Metric::Tau, Queries::Viewpoint)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Framing, euclidean, plan::Metric::Euclidean, Queries::Viewpoint)
    ->DenseRange(0, 3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Framing, tau_same_actors, plan::Metric::Tau, Queries::ViewpointSameActors)
    ->DenseRange(0, 3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Framing, random_tau, plan::Metric::Tau, Queries::Random)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Framing, random_euclidean, plan::Metric::Euclidean, Queries::Random)
    ->DenseRange(0, 3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sketch)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RoadmapBuild)->DenseRange(0, 3)->Unit(benchmark::kSecond)->Iterations(1)->MeasureProcessCPUTime();
BENCHMARK_MAIN();
