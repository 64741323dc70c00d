// Plans on the 22k-node roadmap of bench_high_30x30x5 against a recorded file: the speed work
// on the planners (issue 18) must leave every plan as it was, to the last bit of its cost and
// node for node. The queries are bench_planning's (seed 2024: the random framing set and the
// sketches whose tails the issue is about) and a second set the work was not tuned on (seed 7).
//
// The file was written by the planners before that work (main at e56b683). To write it again
// (only when a plan is meant to change): DC_PLAN_GOLDEN_WRITE=1 build/tests/test_plan
// --gtest_filter='PlanGolden.*'. It holds a fingerprint of the roadmap; a build whose roadmap
// differs (another compiler's rounding of the sampler) cannot be compared and is skipped.
#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "plan/planner.hpp"
#include "roadmap/roadmap.hpp"
#include "sample_scene.hpp"
#include "scene/scene.hpp"
#include "toric/drone_toric_space.hpp"
#include "planning_queries.hpp"

using namespace dronecine;
using geometry::Vec3;

namespace {

const std::string kGoldenFile = std::string(DC_SAMPLES_DIR) + "/../tests/plan/plans_bench_high_30x30x5.txt";

struct World {
  std::unique_ptr<scene::Scene> scene;
  roadmap::Roadmap map;
  roadmap::Tags tags;
  plan::Planner planner;
};

World& high30() {
  static World* w = [] {
    auto* x = new World;
    x->scene = dctest::load_sample_scene("bench_high_30x30x5.obj");
    x->map = roadmap::build_roadmap(*x->scene, roadmap::BuildParams{});
    x->tags = roadmap::Tags(x->map);
    return x;
  }();
  return *w;
}

uint64_t fnv(uint64_t h, const void* p, size_t n) {
  const auto* b = static_cast<const unsigned char*>(p);
  for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  return h;
}

uint64_t roadmap_fingerprint(const roadmap::Roadmap& map) {
  uint64_t h = 1469598103934665603ull;
  for (const auto& s : map.spheres()) {
    const double v[4] = {s.centre.x(), s.centre.y(), s.centre.z(), s.radius};
    h = fnv(h, v, sizeof(v));
  }
  return h;
}


// One line per plan: what must not change (status, cost bits, nodes, sketch indices).
std::string describe(const plan::Path& p) {
  std::ostringstream o;
  uint64_t bits = 0;
  std::memcpy(&bits, &p.cost, sizeof(bits));
  char cost[64];
  std::snprintf(cost, sizeof(cost), "%.17g", p.cost);
  o << static_cast<int>(p.status) << ' ' << cost << ' ' << std::hex << bits << std::dec << " n";
  for (int32_t n : p.nodes) o << ' ' << n;
  if (!p.sketch_index.empty()) {
    o << " m";
    for (int32_t m : p.sketch_index) o << ' ' << m;
  }
  return o.str();
}

std::vector<std::string> plan_all(World& w) {
  std::vector<std::string> out;
  const plan::PlanInputs in{w.map, w.tags, *w.scene};
  for (const unsigned seed : {2024u, 7u}) {
    std::mt19937_64 rng(seed);
    std::vector<plan::FramingRequest> framing;
    std::vector<std::vector<Vec3>> sketches;
    for (int i = 0; i < 32; ++i) {
      test::RandomQuery q = test::random_query(w, rng);  // its viewpoints unused here
      framing.push_back(q.framing);
      sketches.push_back(q.sketch);
    }
    for (int i = 0; i < 32; ++i) {
      for (const auto metric : {plan::Metric::Tau, plan::Metric::Euclidean}) {
        auto r = framing[i];
        r.metric = metric;
        out.push_back("framing " + std::to_string(seed) + ' ' + std::to_string(i) + ' ' +
                      (metric == plan::Metric::Tau ? "tau " : "euclidean ") + describe(w.planner.plan_framing(in, r)));
      }
      // The same targets as the previous query: the tau cache is reused across plans.
      auto same = framing[i];
      same.start = framing[(i + 1) % 32].start;
      out.push_back("framing " + std::to_string(seed) + ' ' + std::to_string(i) + " tau_again " +
                    describe(w.planner.plan_framing(in, same)));
    }
    for (int i = 0; i < 32; ++i)
      out.push_back("sketch " + std::to_string(seed) + ' ' + std::to_string(i) + ' ' +
                    describe(w.planner.plan_sketch(in, sketches[i], {})));
  }
  return out;
}

TEST(PlanGolden, PlansOnTheBenchRoadmapAreThoseRecorded) {
  World& w = high30();
  char fp[32];
  std::snprintf(fp, sizeof(fp), "%016" PRIx64, roadmap_fingerprint(w.map));
  const std::vector<std::string> plans = plan_all(w);
  if (std::getenv("DC_PLAN_GOLDEN_WRITE")) {
    std::ofstream f(kGoldenFile);
    f << "roadmap " << fp << '\n';
    for (const auto& l : plans) f << l << '\n';
    ASSERT_TRUE(f.good()) << "cannot write " << kGoldenFile;
    GTEST_SKIP() << "wrote " << plans.size() << " plans to " << kGoldenFile;
  }
  std::ifstream f(kGoldenFile);
  ASSERT_TRUE(f.good()) << "cannot read " << kGoldenFile;
  std::string line;
  std::getline(f, line);
  if (line != std::string("roadmap ") + fp)
    GTEST_SKIP() << "the roadmap differs from the recorded one (" << line << ", this build: " << fp
                 << "): plans cannot be compared";
  std::vector<std::string> recorded;
  while (std::getline(f, line)) recorded.push_back(line);
  ASSERT_EQ(recorded.size(), plans.size());
  int differ = 0;
  for (size_t i = 0; i < plans.size(); ++i)
    if (plans[i] != recorded[i] && ++differ <= 5)
      ADD_FAILURE() << "plan " << i << " changed\n  was: " << recorded[i] << "\n  now: " << plans[i];
  EXPECT_EQ(differ, 0);
}

}  // namespace
