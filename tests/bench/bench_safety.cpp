// The safety layer's per-drone cost inside dc_step (docs/safety.md): the hazards seen from the
// drone, the closest approaches of everything moving over the horizon, and the last-line
// filter, with three other drones and two actors about (no scene: static geometry is one FCL
// query more). "free": nothing near, the command passes unchanged; "binding": a hazard
// crossing 0.1 m beside the drone, the filter solves its QP.
#include <benchmark/benchmark.h>

#include "safety/prediction.hpp"
#include "safety/safety_filter.hpp"

namespace dronecine::safety {
namespace {

Surroundings crowd(bool near) {
  Surroundings env;
  env.drones.push_back({Vec3(near ? -3.0 : -8.0, near ? 0.0 : 6.0, 1.5), Vec3(3.0, 0, 0), 0.35, 1});
  env.drones.push_back({Vec3(4, 4, 2.0), Vec3(0, -0.5, 0), 0.35, 2});
  env.drones.push_back({Vec3(-4, 5, 1.2), Vec3(0.3, 0.3, 0), 0.35, 3});
  env.targets.push_back({Vec3(2, -3, 1.6), Vec3(0.8, 0.2, 0), 0, 1});
  env.targets.push_back({Vec3(-2, -4, 1.7), Vec3(-0.4, 0.9, 0), 0, 2});
  return env;
}

// The drone both benchmarks ask about: flying slowly, leaning a little, as a flying drone is
// (the closest approaches follow its coasting path, as in the director).
struct Asker {
  SafetySettings s;
  control::QuadrotorModel m;
  Vec3 p{0, 0.1, 1.5}, v{0.2, 0.1, 0};
  FilterState x{p, v, 0, Vec3(0.02, -0.01, 0)};
};

void BM_SafetyStep(benchmark::State& st) {
  const bool near = st.range(0) != 0;
  const Surroundings env = crowd(near);
  const Asker a;
  const auto& [s, m, p, v, x] = a;
  control::Command wanted;
  wanted.pitch = -0.3;
  int changed = 0;
  const auto drone_at = [&](double t) { return coasting(x, m, t); };
  for (auto _ : st) {
    auto hazards = hazards_at(env, p, p + v * 0.5, INFINITY, s);
    for (const Hazard& h : closest_approaches(env, drone_at, v, s.horizon, INFINITY)) hazards.push_back(h);
    const auto res = filter_command(x, wanted, m, 1.0 / 30, 0.35, hazards, s);
    changed += res.changed;
    benchmark::DoNotOptimize(res.command);
  }
  st.SetLabel(near ? "binding (hazard crossing beside the drone)" : "free (nothing near)");
  st.counters["filtered"] = benchmark::Counter(changed, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_SafetyStep)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The held-escape fallback on a binding step (docs/safety.md, "Held escapes"): the filtered
// command's held flight alone (arg 0: a previous escape is being checked against it, the
// common case once one is under way) or the whole search over the 51 constant commands
// (arg 1: the filter's command is predicted inside radius + margin). No scene: no FCL queries.
void BM_HeldEscape(benchmark::State& st) {
  const bool search = st.range(0) != 0;
  const Surroundings env = crowd(true);
  const Asker a;
  // A command straight into the crossing drone's line (predicted inside), or one far out of it.
  const Vec3 filtered = search ? Vec3::Zero() : Vec3(0, 1, 1);
  int flown = 0;
  for (auto _ : st) {
    const auto u = held_escape(env, a.x, a.m, filtered, true, std::nullopt, 0.35 + a.s.margin, a.s.horizon);
    flown += u.has_value();
    benchmark::DoNotOptimize(u);
  }
  st.SetLabel(search ? "search (filtered command predicted inside)" : "check (filtered command keeps clear)");
  st.counters["flown"] = benchmark::Counter(flown, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_HeldEscape)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace dronecine::safety

BENCHMARK_MAIN();
