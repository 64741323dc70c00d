// Soak: four drones for one simulated hour in the 18 x 18 m hall (four_drones.json) with the
// actors walking in loops, two obstacles crossing the hall back and forth and a master
// switch every simulated minute, through the host's run loop (ScenarioRun, CSV streamed to
// a scratch folder as `run` does). The process RSS is sampled each simulated minute; issue
// 19 asks that it stays flat: <= 5% growth after the first minute. DC_SOAK_SECONDS shortens
// the run (default 3600). Counters: rss_first_min_mib, rss_end_mib, rss_max_mib,
// growth_pct (end over first minute) and max_growth_pct (worst minute over the first).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "run_loop.hpp"

namespace {

namespace fs = std::filesystem;

double rss_mib() {
  std::ifstream in("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  in >> pages_total >> pages_resident;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

host::Scenario soak_scenario(double seconds, const fs::path& dir) {
  host::Scenario sc = host::load_scenario(std::string(DC_SAMPLES_DIR) + "/scenarios/four_drones.json");
  auto& d = sc.doc;
  d["duration"] = seconds;
  d["shots"] = nlohmann::json::array();
  d["roadmap"]["cache"] = (dir / "roadmap.dcrm").string();
  for (auto& t : d["targets"]) t["loop"] = true;
  d["obstacles"] = nlohmann::json::parse(R"([
    {"shape": "sphere", "radius": 0.4, "loop": true,
     "waypoints": [{"p": [2, 14, 1.2], "t": 0}, {"p": [16, 14, 1.2], "speed": 0.8}]},
    {"shape": "box", "half_extents": [0.3, 0.3, 0.8], "yaw_deg": 30, "loop": true,
     "waypoints": [{"p": [16, 5.5, 0.8], "t": 0}, {"p": [12, 16, 0.8], "speed": 0.6}]}])");
  nlohmann::json timeline = nlohmann::json::array();
  timeline.push_back(d["timeline"][0]);
  const char* names[] = {"cam1", "cam2", "cam3", "cam4"};
  for (int minute = 1; minute * 60.0 < seconds; ++minute) timeline.push_back({{"t", minute * 60.0}, {"make_master", names[minute % 4]}});
  d["timeline"] = timeline;
  return sc;
}

void BM_SoakFourDronesOneHour(benchmark::State& state) {
  const char* env = std::getenv("DC_SOAK_SECONDS");
  const double seconds = env ? std::atof(env) : 3600.0;
  const fs::path dir = fs::temp_directory_path() / ("dc_soak_" + std::to_string(getpid()));
  fs::create_directories(dir);
  for (auto _ : state) {
    const host::Scenario sc = soak_scenario(seconds, dir);
    host::Context ctx;
    host::ScenarioRun run(ctx, sc, /*quiet=*/true);
    for (auto& dr : run.drones()) dr.samples.stream_csv((dir / (dr.name + "_trajectory.csv")).string());
    std::vector<double> rss;
    double next_sample = 60;
    while (!run.finished()) {
      run.tick();
      if (run.time() + 1e-9 >= next_sample) {
        rss.push_back(rss_mib());
        std::fprintf(stderr, "soak: t = %5.0f s  rss %.1f MiB\n", run.time(), rss.back());
        next_sample += 60;
      }
    }
    rss.push_back(rss_mib());
    const double first = rss.front(), last = rss.back(), peak = *std::max_element(rss.begin(), rss.end());
    state.counters["rss_first_min_mib"] = first;
    state.counters["rss_end_mib"] = last;
    state.counters["rss_max_mib"] = peak;
    state.counters["growth_pct"] = 100 * (last - first) / first;
    state.counters["max_growth_pct"] = 100 * (peak - first) / first;
    state.counters["simulated_s"] = run.time();
  }
  fs::remove_all(dir);
}
BENCHMARK(BM_SoakFourDronesOneHour)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
