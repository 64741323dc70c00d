// The documented way to build a roadmap off the engine thread (docs/director.md, "Roadmap
// builds off the engine thread"): a second context on a worker thread builds it into a cache
// file while the engine's context keeps calling dc_step on its previous roadmap; the engine
// then takes it up with dc_roadmap_build on the same cache, a load. The test makes the build
// wait inside its progress callback until the engine thread has stepped, so the overlap is
// certain, not a matter of timing.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include <unistd.h>

#include "director_flight.hpp"
#include "dronecine/dronecine.h"

using namespace dctest;

namespace {

struct BuildGate {
  std::atomic<int> engine_steps{0};  // dc_step calls the engine thread made so far
  std::atomic<int> steps_seen{-1};   // engine steps made while the build waited
  std::atomic<bool> done{false};     // the worker's build returned
};

// Holds the build at its first progress call until the engine has stepped 10 more times (or 20 s).
int32_t hold_until_engine_steps(double, const char*, void* user) {
  auto* g = static_cast<BuildGate*>(user);
  if (g->steps_seen >= 0) return 0;
  const int entered = g->engine_steps;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (g->engine_steps < entered + 10 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  g->steps_seen = g->engine_steps - entered;
  return 0;
}

}  // namespace

TEST(RoadmapOffThread, TheEngineStepsOnItsRoadmapWhileAnotherContextBuildsTheNextOne) {
  const std::string cache =
      (std::filesystem::temp_directory_path() / ("dronecine_off_thread_" + std::to_string(::getpid()) + ".dcrm")).string();
  std::filesystem::remove(cache);
  Ctx engine;
  engine.load_cube();
  auto coarse = dc_default_roadmap_settings();
  coarse.seed = 1;
  ASSERT_EQ(dc_roadmap_build(engine.c, &coarse, nullptr, nullptr, nullptr), DC_OK) << engine.error();
  dc_roadmap_stats before{};
  before.size = sizeof before;
  ASSERT_EQ(dc_roadmap_get_stats(engine.c, &before), DC_OK);

  const auto ds = dc_default_drone_settings();
  const auto st = at(2, 2, 1.5);
  dc_drone_id drone{};
  ASSERT_EQ(dc_drone_add(engine.c, &ds, &st, &drone), DC_OK);
  dc_target_id actor{};
  ASSERT_EQ(dc_target_add(engine.c, {8, 8, 1.6}, 0, &actor), DC_OK);
  auto v = dc_default_view_request();
  v.target_count = 1;
  v.targets[0] = actor;
  v.distance = 2.5;
  ASSERT_EQ(dc_drone_request_framing(engine.c, drone, &v), DC_OK);
  std::vector<dc_tracked_drone> tracked{{drone, st, 0}};

  // The worker: its own context, the same scene, another seed, into the cache.
  BuildGate gate;
  auto next = dc_default_roadmap_settings();
  next.seed = 7;
  dc_status built = DC_ERROR_INTERNAL;
  dc_roadmap_stats worker_stats{};
  worker_stats.size = sizeof worker_stats;
  std::thread worker([&] {
    Ctx w;
    w.load_cube();
    built = dc_roadmap_build(w.c, &next, cache.c_str(), hold_until_engine_steps, &gate);
    dc_roadmap_get_stats(w.c, &worker_stats);
    gate.done = true;
  });
  // The engine thread: dc_step every frame on the roadmap it has, build or no build.
  while (gate.steps_seen < 0 && !gate.done) {
    ASSERT_EQ(step(engine.c, tracked), DC_OK) << engine.error();
    fly(engine.c, tracked);
    ++gate.engine_steps;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  worker.join();
  ASSERT_EQ(built, DC_OK);
  EXPECT_GE(gate.steps_seen.load(), 10) << "the engine stepped 10 times while the build was under way";
  dc_roadmap_stats mid{};
  mid.size = sizeof mid;
  ASSERT_EQ(dc_roadmap_get_stats(engine.c, &mid), DC_OK);
  EXPECT_EQ(mid.node_count, before.node_count) << "the engine's roadmap is untouched by the other context";
  EXPECT_EQ(worker_stats.cache_outcome, DC_CACHE_BUILT_SAVED);

  // Taking it up: the engine's dc_roadmap_build on the cache is a load, not a build.
  ASSERT_EQ(dc_roadmap_build(engine.c, &next, cache.c_str(), nullptr, nullptr), DC_OK) << engine.error();
  dc_roadmap_stats after{};
  after.size = sizeof after;
  ASSERT_EQ(dc_roadmap_get_stats(engine.c, &after), DC_OK);
  EXPECT_EQ(after.cache_outcome, DC_CACHE_LOADED);
  EXPECT_EQ(after.node_count, worker_stats.node_count);
  EXPECT_EQ(after.edge_count, worker_stats.edge_count);
  // And the flight goes on, on the new roadmap.
  for (int k = 0; k < 150; ++k) {
    ASSERT_EQ(step(engine.c, tracked), DC_OK) << engine.error();
    fly(engine.c, tracked);
  }
  settle(engine.c, tracked);
  EXPECT_GE(output_of(engine.c, drone).replans, 1);
  std::filesystem::remove(cache);
}
