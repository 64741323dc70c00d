// Drone Toric Space conversions and feasible-orientation solves per second.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "orientation/feasible_orientation.hpp"
#include "toric/drone_toric_space.hpp"
#include "toric/toric_surface.hpp"

using namespace dronecine;
using geometry::Vec2;
using geometry::Vec3;

namespace {

const toric::TwoTargets kTargets{{0, 0, 1.7}, {3, 1, 1.6}, 1.0};

std::vector<toric::DtsCoord> coords(size_t n) {
  std::mt19937_64 g(1);
  std::uniform_real_distribution<double> u(-1, 1);
  const double hi = toric::max_alpha(kTargets);
  std::vector<toric::DtsCoord> out(n);
  for (auto& c : out) c = {hi * (0.05 + 0.95 * (u(g) + 1) / 2), u(g), u(g)};
  return out;
}

void BM_DtsToWorld(benchmark::State& s) {
  const auto cs = coords(1024);
  size_t i = 0;
  for (auto _ : s) benchmark::DoNotOptimize(toric::dts_to_world(kTargets, cs[i++ & 1023]));
  s.SetItemsProcessed(s.iterations());
}
BENCHMARK(BM_DtsToWorld);

void BM_WorldToDts(benchmark::State& s) {
  std::vector<Vec3> ps;
  for (const auto& c : coords(1024)) ps.push_back(toric::dts_to_world(kTargets, c));
  size_t i = 0;
  for (auto _ : s) benchmark::DoNotOptimize(toric::world_to_dts(kTargets, ps[i++ & 1023]));
  s.SetItemsProcessed(s.iterations());
}
BENCHMARK(BM_WorldToDts);

// The same positions through a frame prepared once (what the framing planner does per plan).
void BM_WorldToDtsPrepared(benchmark::State& s) {
  std::vector<Vec3> ps;
  for (const auto& c : coords(1024)) ps.push_back(toric::dts_to_world(kTargets, c));
  const toric::DtsFrame frame(kTargets);
  size_t i = 0;
  for (auto _ : s) benchmark::DoNotOptimize(frame.to_dts(ps[i++ & 1023]));
  s.SetItemsProcessed(s.iterations());
}
BENCHMARK(BM_WorldToDtsPrepared);

// The original per-call solve (both candidates on freshly built surfaces), for comparison.
void BM_WorldToDtsReference(benchmark::State& s) {
  std::vector<Vec3> ps;
  for (const auto& c : coords(1024)) ps.push_back(toric::dts_to_world(kTargets, c));
  size_t i = 0;
  for (auto _ : s) benchmark::DoNotOptimize(toric::reference_world_to_dts(kTargets, ps[i++ & 1023]));
  s.SetItemsProcessed(s.iterations());
}
BENCHMARK(BM_WorldToDtsReference);

void BM_OrientationTwoTargets(benchmark::State& s) {
  geometry::CameraModel cam;
  const Vec3 targets[2] = {kTargets.a, kTargets.b};
  const Vec2 want[2] = {{-0.3, 0.1}, {0.35, -0.05}};
  std::vector<Vec3> eyes;
  for (const auto& c : coords(256)) eyes.push_back(toric::dts_to_world(kTargets, c));
  size_t i = 0;
  for (auto _ : s)
    benchmark::DoNotOptimize(orientation::solve_orientation(eyes[i++ & 255], targets, want, cam, geometry::TiltInterval{}));
  s.SetItemsProcessed(s.iterations());
}
BENCHMARK(BM_OrientationTwoTargets);

}  // namespace

BENCHMARK_MAIN();
