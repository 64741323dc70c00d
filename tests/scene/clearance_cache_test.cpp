// StaticClearanceCache: the memo the safety layer asks instead of FCL must give FCL's answers.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "plan/endpoints.hpp"
#include "scene/clearance_cache.hpp"
#include "scene/scene.hpp"

using namespace dronecine;
using namespace dronecine::scene;
using geometry::Vec3;

namespace {

Scene load(const std::string& name) {
  return Scene(load_mesh_file(std::string(DC_SAMPLES_DIR) + "/scenes/" + name, {UpAxis::Z, 1.0}), SceneSettings{});
}

// Points the way the safety layer asks: a drone's random walk (0-6 cm a frame, the odd jump
// of a metre, as a replan or the lookahead point gives) through the whole flight volume,
// inside geometry and on it included.
struct Walk {
  std::mt19937_64 rng;
  Vec3 p;
  const geometry::Aabb box;
  Walk(const geometry::Aabb& b, uint64_t seed) : rng(seed), box(b) { p = 0.5 * (b.min + b.max); }
  Vec3 next() {
    std::uniform_real_distribution<double> u(-1, 1), pick(0, 1);
    const double step = pick(rng) < 0.05 ? 1.0 : 0.06 * pick(rng);
    p += step * Vec3(u(rng), u(rng), u(rng)).normalized();
    for (int a = 0; a < 3; ++a) p[a] = std::clamp(p[a], box.min[a] - 0.5, box.max[a] + 0.5);
    return p;
  }
};

void expect_same_as_fcl(const Scene& s, StaticClearanceCache& cache, Walk& walk, int n) {
  for (int i = 0; i < n; ++i) {
    const Vec3 p = walk.next();
    Vec3 want_at, got_at;
    const double want = s.static_clearance(p, &want_at);
    const double got = cache.static_clearance(s, p, &got_at);
    // The same FCL routine on the same vertices: equal, not merely close.
    ASSERT_EQ(got, want) << "at " << p.transpose() << " query " << i;
    // Two triangles can tie (a shared edge): the nearest point is then the same up to rounding.
    ASSERT_LT((got_at - want_at).norm(), 1e-12) << "at " << p.transpose() << " query " << i;
    ASSERT_EQ(cache.static_clearance(s, p), want);
  }
}

}  // namespace

class ClearanceCacheScenes : public ::testing::TestWithParam<std::string> {};

TEST_P(ClearanceCacheScenes, AgreesWithFclOnRandomWalks) {
  const Scene s = load(GetParam());
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    StaticClearanceCache cache;
    Walk walk(s.bounds(), seed);
    expect_same_as_fcl(s, cache, walk, 3000);
    // What makes it worth having: most queries reuse a centre's triangles.
    EXPECT_LT(cache.stats().refreshes * 3, cache.stats().queries) << GetParam();
    // As many centres as the director's drones keep: the same answers.
    StaticClearanceCache many(12);
    Walk again(s.bounds(), seed);
    expect_same_as_fcl(s, many, again, 3000);
    EXPECT_LE(many.stats().refreshes, cache.stats().refreshes) << GetParam();
  }
}

INSTANTIATE_TEST_SUITE_P(Samples, ClearanceCacheScenes,
                         ::testing::Values("studio.obj", "bench_low_18x18x4.obj", "bench_high_30x30x5.obj"));

TEST(ClearanceCache, TwoPointsAlternatingKeepTheirCentres) {
  // The drone and its lookahead point, asked in turn: each keeps its own centre.
  const Scene s = load("studio.obj");
  StaticClearanceCache cache;
  Walk a(s.bounds(), 7), b(s.bounds(), 8);
  for (int i = 0; i < 500; ++i) {
    expect_same_as_fcl(s, cache, a, 1);
    expect_same_as_fcl(s, cache, b, 1);
  }
  EXPECT_LT(cache.stats().refreshes, cache.stats().queries / 4);
}

TEST(ClearanceCache, FollowsASceneChange) {
  // A centre gathered on one scene is never used on another, even at the same point.
  StaticClearanceCache cache;
  const Vec3 p(5, 5, 1.5);
  for (int round = 0; round < 3; ++round) {
    for (const char* name : {"studio.obj", "bench_low_18x18x4.obj"}) {
      const Scene s = load(name);
      Vec3 want_at, got_at;
      EXPECT_EQ(cache.static_clearance(s, p, &got_at), s.static_clearance(p, &want_at)) << name;
      EXPECT_LT((got_at - want_at).norm(), 1e-12);
    }
  }
  // A copy shares the FCL model: its centres stay valid.
  const Scene s = load("studio.obj");
  const Scene copy(s);
  (void)cache.static_clearance(s, p);
  const auto before = cache.stats().refreshes;
  EXPECT_EQ(cache.static_clearance(copy, p + Vec3(0.01, 0, 0)), s.static_clearance(p + Vec3(0.01, 0, 0)));
  EXPECT_EQ(cache.stats().refreshes, before);
}

TEST(ClearanceCache, FarAndNonFinitePointsFallBackToFcl) {
  const Scene s = load("studio.obj");
  StaticClearanceCache cache;
  for (const Vec3& p : {Vec3(400, 300, 200), Vec3(-40, 3, 2), Vec3(NAN, 0, 1)}) {
    const double want = s.static_clearance(p), got = cache.static_clearance(s, p);
    if (std::isnan(want)) EXPECT_TRUE(std::isnan(got));
    else EXPECT_EQ(got, want) << p.transpose();
  }
}

// plan::segment_free with a memo must trace the same points and answer the same as without:
// the director's chase check (director_motion.cpp) asks it every frame, the segment a few
// centimetres from the last, and a different answer would change the flight.
TEST(ClearanceCache, CachedSegmentTraceAnswersAsTheSceneDoes) {
  for (const char* name : {"studio.obj", "bench_low_18x18x4.obj"}) {
    Scene s = load(name);
    // Moving obstacles too: the trace's clearance is the lower of static and dynamic.
    Shape ball;
    ball.kind = ShapeKind::Sphere;
    ball.radius = 0.4;
    ball.centre = 0.5 * (s.bounds().min + s.bounds().max);
    s.obstacles().add(ball);
    StaticClearanceCache cache(4), two;
    Walk from(s.bounds(), 11), offset_walk(s.bounds(), 12);
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> u(-1, 1);
    Vec3 offset(0.6, 0, 0);
    int free = 0, blocked = 0;
    for (int i = 0; i < 4000; ++i) {
      const Vec3 a = from.next();
      // The far end drifts about the near one: 0-1.1 m away, as the chase's viewpoint is.
      offset += 0.05 * Vec3(u(rng), u(rng), u(rng));
      if (offset.norm() > 1.1) offset *= 1.1 / offset.norm();
      const Vec3 b = a + offset;
      const bool want = plan::segment_free(s, a, b, 0.2);
      ASSERT_EQ(plan::segment_free(s, a, b, 0.2, cache), want) << name << " query " << i;
      ASSERT_EQ(plan::segment_free(s, a, b, 0.2, two), want) << name << " query " << i;
      (want ? free : blocked) += 1;
    }
    // Both answers were exercised.
    EXPECT_GT(free, 400) << name;
    EXPECT_GT(blocked, 400) << name;
    // Four centres hold a trace along a metre better than two.
    EXPECT_LT(cache.stats().refreshes, two.stats().refreshes) << name;
  }
}
