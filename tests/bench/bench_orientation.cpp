// Orientation solvers side by side: the exact zero-roll solver against the paper's Algorithm 1,
// on requests with an exact answer (built from a random zero-roll pose) and on random ones
// (mostly without). Counters: mean screen error, the share solved exactly, iterations. And the
// director's per-frame solve with and without the warm start.
#include <benchmark/benchmark.h>

#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "orientation/feasible_orientation.hpp"

using namespace dronecine;
using geometry::Vec2;
using geometry::Vec3;

namespace {

struct Request {
  Vec3 eye;
  Vec3 targets[2];
  Vec2 want[2];
};

const geometry::CameraModel kCam{1.36, 16.0 / 9.0, 0.05, 1000};
const geometry::TiltInterval kTilt{-0.52, 0.17};  // the sample scenarios' gimbal, -30..10 degrees

std::vector<Request> requests(bool feasible, size_t n) {
  std::mt19937_64 g(feasible ? 1 : 2);
  std::uniform_real_distribution<double> u(0, 1);
  const auto uni = [&](double a, double b) { return a + (b - a) * u(g); };
  std::vector<Request> out(n);
  for (auto& r : out) {
    r.eye = Vec3(uni(-3, 3), uni(-3, 3), uni(0.5, 3));
    const geometry::Mat3 R = geometry::camera_rotation(0, 0, uni(-3.14, 3.14), uni(kTilt.min, kTilt.max));
    for (int k = 0; k < 2; ++k) {
      r.want[k] = Vec2(uni(-0.8, 0.8), uni(-0.8, 0.8));
      r.targets[k] = feasible ? Vec3(r.eye + uni(2, 10) * geometry::view_ray(kCam, R, r.want[k]).normalized())
                              : Vec3(uni(-8, 8), uni(-8, 8), uni(0.5, 2));
    }
  }
  return out;
}

void run(benchmark::State& s, orientation::Method m, bool feasible) {
  const auto rs = requests(feasible, 512);
  orientation::OrientationSettings st;
  st.method = m;
  size_t i = 0;
  double err = 0, exact = 0, n = 0, evals = 0;
  for (auto _ : s) {
    const Request& r = rs[i++ & 511];
    const auto res = orientation::solve_orientation(r.eye, r.targets, r.want, kCam, kTilt, st);
    err += res.mean_screen_error;
    exact += res.exact;
    evals += res.iterations;
    ++n;
  }
  s.counters["mean_error"] = err / n;
  s.counters["exact_share"] = exact / n;
  s.counters["iterations"] = evals / n;  // Exact: error evaluations; Algorithm 1: alternations
  s.SetItemsProcessed(s.iterations());
}

void BM_ExactFeasible(benchmark::State& s) { run(s, orientation::Method::Exact, true); }
void BM_Algorithm1Feasible(benchmark::State& s) { run(s, orientation::Method::Algorithm1, true); }
void BM_ExactRandom(benchmark::State& s) { run(s, orientation::Method::Exact, false); }
void BM_Algorithm1Random(benchmark::State& s) { run(s, orientation::Method::Algorithm1, false); }
// The director's per-frame use: a drone 0.3 m off the viewpoint of a composition (so no
// exact pose exists) while two actors walk at 1.2 m/s and the drone drifts, 30 Hz frames,
// solved from scratch (range 0 = 0) or warm-started from the previous frame's answer with a
// full search every 15th frame as the director does (range 0 = 1). Counter warm_share: frames
// the warm local search answered; extra_error: mean error above the from-scratch answer.
void BM_PerFrame(benchmark::State& s) {
  const bool warm = s.range(0) != 0;
  constexpr int kFrames = 600;
  struct Frame {
    Vec3 eye, targets[2];
  };
  std::vector<Frame> frames(kFrames);
  std::vector<double> cold_error(kFrames);
  const Vec2 want[2] = {Vec2(-0.33, 0.1), Vec2(0.33, 0.1)};
  for (int f = 0; f < kFrames; ++f) {
    const double t = f / 30.0;
    Frame& fr = frames[f];
    fr.targets[0] = Vec3(4 + 1.2 * t * 0.5, 6 + std::sin(0.4 * t), 1.7);
    fr.targets[1] = Vec3(7 + 0.8 * std::cos(0.3 * t), 6.5 + 0.6 * t * 0.2, 1.6);
    const Vec3 mid = 0.5 * (fr.targets[0] + fr.targets[1]);
    fr.eye = mid + Vec3(0.3 * std::sin(1.1 * t), -3.5, 0.4 + 0.3 * std::cos(0.7 * t));
    cold_error[f] = orientation::solve_orientation(fr.eye, fr.targets, want, kCam, kTilt).mean_screen_error;
  }
  int f = 0, since_full = 0;
  std::optional<orientation::WarmStart> ws;
  double warm_frames = 0, exact_frames = 0, extra = 0, n = 0;
  for (auto _ : s) {
    const Frame& fr = frames[f];
    const bool full = !warm || !ws || ++since_full >= 15;
    if (full) since_full = 0;
    const auto r = orientation::solve_orientation(fr.eye, fr.targets, want, kCam, kTilt, {}, full ? nullptr : &*ws);
    ws = orientation::WarmStart{r.orientation, r.mean_screen_error};
    warm_frames += r.warm;
    exact_frames += r.exact;
    extra += r.mean_screen_error - cold_error[f];
    ++n;
    if (++f == kFrames) f = 0, ws.reset();
  }
  s.counters["warm_share"] = warm_frames / n;
  // Of the frames the closed form did not answer exactly: what the warm start is for.
  s.counters["warm_share_inexact"] = n > exact_frames ? warm_frames / (n - exact_frames) : 0;
  s.counters["exact_share"] = exact_frames / n;
  s.counters["extra_error"] = extra / n;
  s.SetItemsProcessed(s.iterations());
}

BENCHMARK(BM_ExactFeasible);
BENCHMARK(BM_Algorithm1Feasible);
BENCHMARK(BM_ExactRandom);
BENCHMARK(BM_Algorithm1Random);
BENCHMARK(BM_PerFrame)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
