// Video rendering speed: frames per second of a drone camera at 640x360 on the studio
// (the default scenario, overlay on), by rendering thread count. Each iteration renders a
// batch of frames at distinct times, as `run --video` does between writes to ffmpeg.
// Encoding is not included: ffmpeg runs in its own process alongside.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <thread>

#include "run_loop.hpp"
#include "scenario.hpp"
#include "video.hpp"

namespace {

struct Fixture {
  host::Scenario sc;
  host::Context ctx;
  std::unique_ptr<host::ScenarioRun> run;
  Fixture() {
    sc = host::load_scenario(std::string(DC_SAMPLES_DIR) + "/scenarios/default.json");
    const auto dir = std::filesystem::temp_directory_path() / "dronecine_bench_video";
    std::filesystem::create_directories(dir);
    sc.doc["roadmap"]["cache"] = (dir / "roadmap.dcrm").string();
    sc.doc["duration"] = 4.0;
    sc.doc["shots"] = nlohmann::json::array();
    run = std::make_unique<host::ScenarioRun>(ctx, sc, true);
    while (!run->finished()) run->tick();
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_RenderFrames640x360(benchmark::State& state) {
  Fixture& f = fixture();
  host::VideoOptions o;
  o.threads = static_cast<int>(state.range(0));
  host::FrameRenderer renderer(f.ctx, *f.run, o);
  double fps = 0;
  const auto all = host::frame_times(*f.run, 0, &fps);
  std::vector<double> batch;
  for (size_t i = 0; i < 8; ++i) batch.push_back(all[i * (all.size() - 1) / 7]);
  size_t frames = 0;
  for (auto _ : state) {
    auto out = renderer.render(batch);
    benchmark::DoNotOptimize(out);
    frames += out.size();
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrames640x360)->Arg(1)->Arg(2)->Arg(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())))
    ->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
