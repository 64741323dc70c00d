// Manipulations per second (an interactive tool needs >= 1000/s on one core): each kind in
// free space, and a position drag whose desired points fall inside a wall (push/pull).
#include <benchmark/benchmark.h>

#include <cmath>

#include "box_mesh.hpp"
#include "manipulate/manipulate.hpp"

using namespace dronecine;
using namespace dronecine::manipulate;
using geometry::Vec2;
using geometry::Vec3;

namespace {

scene::Scene room() {
  dctest::Soup s;
  s.box(0, 0, -0.1, 20, 20, 0);
  s.box(13.5, 8, 0, 14.5, 12, 3.5);
  scene::SceneSettings st;
  st.ceiling_z = 5.0;
  return scene::Scene(scene::mesh_from_arrays(s.xyz.data(), s.vertex_count(), s.indices.data(), s.triangle_count(), st.import), st);
}

Request base(Kind k) {
  Request r;
  r.kind = k;
  r.targets = {Vec3(8, 10, 1.7), Vec3(12, 10, 1.7)};
  r.drone.tilt = {-1.0, 0.5};
  const Vec3 p(10, 5, 2.5), d = (Vec3(10, 10, 1.7) - p).normalized();
  r.start.position = p;
  r.start.yaw = std::atan2(-d.x(), d.y());
  r.start.tilt = std::asin(d.z());
  r.previous = r.start;
  return r;
}

void run(benchmark::State& state, Kind k, Vec2 amplitude) {
  const auto sc = room();
  Request r = base(k);
  const Vec2 home = k == Kind::Position ? geometry::project(r.drone.camera, r.start, r.targets[0]).xy
                                         : (k == Kind::Dolly ? Vec2(1, 0) : Vec2::Zero());
  int i = 0;
  for (auto _ : state) {
    r.value = home + amplitude * std::sin(0.01 * i++);
    benchmark::DoNotOptimize(manipulate::manipulate(sc, r));
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

BENCHMARK_CAPTURE(run, position, Kind::Position, Vec2(0.2, 0.1));
BENCHMARK_CAPTURE(run, view_angle, Kind::ViewAngle, Vec2(0.2, 0.2));
BENCHMARK_CAPTURE(run, dolly, Kind::Dolly, Vec2(0.5, 0));
BENCHMARK_CAPTURE(run, forward, Kind::Forward, Vec2(2, 0));
BENCHMARK_CAPTURE(run, gimbal_tilt, Kind::GimbalTilt, Vec2(0.4, 0));

static void push_pull_into_wall(benchmark::State& state) {
  const auto sc = room();
  const Vec3 targets[] = {Vec3(8, 10, 1.7), Vec3(12, 10, 1.7)};
  int i = 0;
  for (auto _ : state) {
    const Vec3 desired(14, 10 + std::sin(0.01 * i++), 1.7);
    benchmark::DoNotOptimize(push_pull(sc, targets, Clearances{}, targets[1], desired, Vec3(13, 10, 1.7)));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(push_pull_into_wall);

BENCHMARK_MAIN();
