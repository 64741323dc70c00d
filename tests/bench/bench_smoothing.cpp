// Section 6.3 smoothing time against the number of segments: the portal-constrained Ipopt
// solve (paper: 58-78 ms; target <= 10 ms at 40 segments) and the unconstrained closed-form
// C4 solve on the same key points, for the ratio.
#include <benchmark/benchmark.h>

#include <random>

#include "trajectory/c4_system.hpp"
#include "trajectory/smoother.hpp"

using namespace dronecine::trajectory;

namespace {

struct Path {
  std::vector<Vec3> keys;
  std::vector<Portal> portals;
};

Path planner_like(int segments) {
  std::mt19937_64 rng(1234);
  std::uniform_real_distribution<double> turn(-1.2, 1.2), climb(-0.3, 0.3), radius(0.1, 0.8);
  Path p;
  Vec3 at(0, 0, 1.5);
  double heading = 0;
  p.keys.push_back(at);
  for (int i = 0; i < segments; ++i) {
    heading += turn(rng);
    at += Vec3(1.5 * std::cos(heading), 1.5 * std::sin(heading), climb(rng));
    p.keys.push_back(at);
  }
  p.portals.resize(p.keys.size());
  for (size_t i = 1; i + 1 < p.keys.size(); ++i)
    p.portals[i] = Portal{p.keys[i], (p.keys[i + 1] - p.keys[i - 1]).normalized(), radius(rng)};
  return p;
}

void BM_SmoothPortals(benchmark::State& state) {
  const Path p = planner_like(static_cast<int>(state.range(0)));
  int iterations = 0;
  for (auto _ : state) {
    auto r = smooth(p.keys, p.portals, SmoothSettings{});
    iterations = r.iterations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["ipopt_iterations"] = iterations;
}

void BM_ClosedFormInterpolation(benchmark::State& state) {
  const Path p = planner_like(static_cast<int>(state.range(0)));
  KeyMatrix K(static_cast<int>(p.keys.size()), 3);
  for (size_t i = 0; i < p.keys.size(); ++i) K.row(static_cast<int>(i)) = p.keys[i].transpose();
  const auto T = allocate_times(K, TimeAllocation{}, DynamicLimits{});
  for (auto _ : state) {
    auto c = C4System(T).interpolate(K);
    benchmark::DoNotOptimize(c);
  }
}

}  // namespace

BENCHMARK(BM_SmoothPortals)->Arg(10)->Arg(20)->Arg(40)->Arg(80)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClosedFormInterpolation)->Arg(10)->Arg(20)->Arg(40)->Arg(80)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
