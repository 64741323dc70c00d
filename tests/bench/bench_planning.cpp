// Paper Table (section 8, Performance): spheres, nodes, path length in nodes and planning
// time for framing mode (tau-space and Euclidean A*) and sketch mode on the four sample
// environments. Each benchmark cycles through 32 fixed random queries of its scene.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>

#include "plan/planner.hpp"
#include "roadmap/roadmap.hpp"
#include "scene/scene.hpp"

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
  std::vector<std::vector<Vec3>> sketches;
};

Vec3 free_point(const World& w, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const auto& b = w.scene->bounds();
  for (;;) {
    const Vec3 p = b.min + b.size().cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
    if (!w.map.spheres_containing(p).empty() && !w.scene->sphere_collides(p, w.map.params().drone_radius)) return p;
  }
}

// Queries like the paper's: a viewpoint change around two actors standing 2 m apart, and
// sketches of four points across the scene.
void make_queries(World& w) {
  std::mt19937_64 rng(2024);
  for (int i = 0; i < 32; ++i) {
    plan::FramingRequest r;
    Vec3 a = free_point(w, rng);
    a.z() = 1.6;
    r.target_a = a;
    r.target_b = a + Vec3(2, 0, 0);
    r.start = free_point(w, rng);
    r.goal = free_point(w, rng);
    w.framing.push_back(r);
    std::vector<Vec3> s;
    for (int k = 0; k < 4; ++k) s.push_back(free_point(w, rng));
    w.sketches.push_back(s);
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

void counters(benchmark::State& st, const World& w, double nodes, double found, double plans, double expansions) {
  st.counters["expansions"] = plans > 0 ? expansions / plans : 0;
  st.counters["spheres"] = static_cast<double>(w.map.spheres().size());
  st.counters["nodes"] = w.map.node_count();
  st.counters["path_nodes"] = found > 0 ? nodes / found : 0;
  st.counters["found"] = plans > 0 ? found / plans : 0;
  st.SetLabel(kScenes[st.range(0)]);
}

// same_targets: every query keeps the targets of the first one (only start and goal change),
// as in the coordinator's tentative plans; the planner then reuses its tau coordinates.
void BM_Framing(benchmark::State& st, plan::Metric metric, bool same_targets) {
  World& w = world(static_cast<int>(st.range(0)));
  size_t i = 0;
  double nodes = 0, found = 0, plans = 0, expansions = 0;
  for (auto _ : st) {
    auto r = w.framing[i++ % w.framing.size()];
    r.metric = metric;
    if (same_targets) r.target_a = w.framing[0].target_a, r.target_b = w.framing[0].target_b;
    const plan::Path p = w.planner.plan_framing({w.map, w.tags, *w.scene}, r);
    benchmark::DoNotOptimize(p.cost);
    plans += 1;
    expansions += static_cast<double>(p.expansions);
    if (p.found()) found += 1, nodes += static_cast<double>(p.points.size());
  }
  counters(st, w, nodes, found, plans, expansions);
}

void BM_Sketch(benchmark::State& st) {
  World& w = world(static_cast<int>(st.range(0)));
  size_t i = 0;
  double nodes = 0, found = 0, plans = 0, expansions = 0;
  for (auto _ : st) {
    const plan::Path p = w.planner.plan_sketch({w.map, w.tags, *w.scene}, w.sketches[i++ % w.sketches.size()], {});
    benchmark::DoNotOptimize(p.cost);
    plans += 1;
    expansions += static_cast<double>(p.expansions);
    if (p.found()) found += 1, nodes += static_cast<double>(p.points.size());
  }
  counters(st, w, nodes, found, plans, expansions);
}

void BM_RoadmapBuild(benchmark::State& st) {
  World& w = world(static_cast<int>(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(roadmap::build_roadmap(*w.scene, roadmap::BuildParams{}).node_count());
  st.SetLabel(kScenes[st.range(0)]);
}

}  // namespace

BENCHMARK_CAPTURE(BM_Framing, tau, plan::Metric::Tau, false)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Framing, euclidean, plan::Metric::Euclidean, false)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Framing, tau_same_targets, plan::Metric::Tau, true)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sketch)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RoadmapBuild)->DenseRange(0, 3)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_MAIN();
