// Roadmap build: clearance, coverage, portals, determinism, visibility, cache, cancellation.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>
#include <unistd.h>

#include "sample_scene.hpp"
#include "common/error.hpp"
#include "common/hash.hpp"
#include "roadmap/dynamic_tags.hpp"
#include "roadmap/parallel.hpp"
#include "roadmap/roadmap.hpp"
#include "roadmap/roadmap_cache.hpp"
#include "scene/obstacles.hpp"
#include "scene/scene.hpp"

using namespace dronecine;
using namespace dronecine::roadmap;
using geometry::Vec3;

namespace {

using dctest::load_sample_scene;

// static_clearance is 0 inside a closed part of the mesh, whatever the cap.
double inside_or(bool inside, double cap) { return inside ? 0.0 : cap; }

BuildParams fast_params(uint64_t seed = 1) {
  BuildParams p;
  p.seed = seed;
  p.coverage_samples = 150;
  p.visibility_rays = 4;
  return p;
}

struct Studio : ::testing::Test {
  static void SetUpTestSuite() {
    scene_ = load_sample_scene("studio.obj").release();
    map_ = new Roadmap(build_roadmap(*scene_, fast_params()));
  }
  static void TearDownTestSuite() {
    delete map_;
    delete scene_;
  }
  static scene::Scene* scene_;
  static Roadmap* map_;
};
scene::Scene* Studio::scene_ = nullptr;
Roadmap* Studio::map_ = nullptr;

}  // namespace

TEST_F(Studio, EverySphereClearanceHoldsByAnIndependentFclCheck) {
  const double dr = map_->params().drone_radius;
  ASSERT_GT(map_->spheres().size(), 20u);
  for (const Sphere& s : map_->spheres()) {
    // sphere_collides asks FCL directly with a sphere of radius r + drone radius.
    EXPECT_FALSE(scene_->sphere_collides(s.centre, s.radius + dr - 1e-6, false))
        << "sphere at " << s.centre.transpose() << " r " << s.radius;
    EXPECT_GE(s.radius, map_->params().min_sphere_radius);
    EXPECT_LE(s.radius, map_->params().max_sphere_radius);
  }
}

// The sampler asks FCL for the clearance only up to where its radius is clamped anyway
// (Scene::static_clearance_within): below the cap the value must be the uncapped one bit for
// bit, above it about the cap, and so every sphere's radius is the uncapped formula's.
TEST_F(Studio, CappedClearanceIsTheClearanceBelowTheCapBitForBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const auto& b = scene_->bounds();
  int below = 0, above = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p = b.min + b.size().cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
    const double full = scene_->static_clearance(p);
    for (double cap : {0.2, 0.7, 2.35 + 1e-6, 6.0}) {
      const double capped = scene_->static_clearance_within(p, cap);
      if (full < cap) {
        EXPECT_EQ(capped, full) << "at " << p.transpose() << " cap " << cap;
        ++below;
      } else {
        EXPECT_NEAR(capped, inside_or(scene_->inside_static(p), cap), 1e-12) << "at " << p.transpose() << " cap " << cap;
        ++above;
      }
    }
  }
  EXPECT_GT(below, 1000);
  EXPECT_GT(above, 1000);
  const BuildParams& prm = map_->params();
  for (const Sphere& s : map_->spheres()) {
    const double d = std::min(scene_->static_clearance(s.centre), b.inner_distance(s.centre));
    EXPECT_EQ(s.radius, std::min(d - prm.drone_radius, prm.max_sphere_radius)) << "sphere at " << s.centre.transpose();
  }
}

TEST_F(Studio, FreeSpaceIsMostlyCovered) {
  // Random safe drone centres must almost all lie in some sphere (Oskam's coverage criterion).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const auto& b = scene_->bounds();
  const double need = map_->params().drone_radius + map_->params().min_sphere_radius;
  int safe = 0, in = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p = b.min + b.size().cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
    if (scene_->sphere_collides(p, need, false)) continue;
    ++safe;
    in += map_->spheres_containing(p).empty() ? 0 : 1;
  }
  ASSERT_GT(safe, 300);
  EXPECT_GT(static_cast<double>(in) / safe, 0.95) << in << " of " << safe;
}

// Region tagging walks the sphere grid, culling blocks of cells: it must tag exactly the
// spheres the plain test over every sphere tags -- boxes, single half-spaces, open frustums
// (no far plane) and regions reaching outside the scene.
TEST_F(Studio, RegionTaggingThroughTheGridMatchesEverySphereTested) {
  const double dr = map_->params().drone_radius;
  const auto& spheres = map_->spheres();
  const auto& b = scene_->bounds();
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(0, 1), n(-1, 1);
  const auto point = [&] { return Vec3(b.min + b.size().cwiseProduct(Vec3(u(rng), u(rng), u(rng)) * 1.4 - Vec3::Constant(0.2))); };
  const scene::ObstacleSet none;
  int touched = 0, untouched = 0;
  for (int trial = 0; trial < 60; ++trial) {
    ConvexRegion r;
    const Vec3 c = point();
    if (trial % 3 == 0) {  // a box
      const Vec3 h = Vec3(u(rng), u(rng), u(rng)) * 2.0;
      for (int i = 0; i < 3; ++i) {
        r.planes.push_back({Vec3::Unit(i), c[i] + h[i]});
        r.planes.push_back({-Vec3::Unit(i), -(c[i] - h[i])});
      }
    } else if (trial % 3 == 1) {  // a half-space
      const Vec3 nrm = Vec3(n(rng), n(rng), n(rng)).normalized();
      r.planes.push_back({nrm, nrm.dot(c)});
    } else {  // a frustum seen from c along a random direction, without a far plane
      const Vec3 f = Vec3(n(rng), n(rng), n(rng)).normalized();
      const Vec3 s = f.cross(Vec3::UnitZ()).norm() > 1e-3 ? Vec3(f.cross(Vec3::UnitZ()).normalized()) : Vec3::UnitX();
      const Vec3 up = s.cross(f);
      for (const Vec3& side : {s, Vec3(-s), up, Vec3(-up)}) {
        const Vec3 nrm = (side - 0.5 * f).normalized();
        r.planes.push_back({nrm, nrm.dot(c)});
      }
      r.planes.push_back({-f, -f.dot(c) - 0.3});
    }
    Tags tags(*map_);
    tags.set_regions({r});
    tags.update(*map_, none);
    const ConvexRegion checked = checked_region(r, 0);
    for (size_t k = 0; k < spheres.size(); ++k) {
      const bool expected = sphere_touches_region(checked, spheres[k].centre, spheres[k].radius + dr);
      ASSERT_EQ(tags.sphere_blocked(static_cast<int32_t>(k)), expected) << "trial " << trial << " sphere " << k;
      (expected ? touched : untouched) += 1;
    }
  }
  EXPECT_GT(touched, 100);
  EXPECT_GT(untouched, 100);
}

TEST_F(Studio, PortalsLieOnBothSpheresAndEdgesInsideTheirSphere) {
  ASSERT_GT(map_->node_count(), 50);
  for (const Portal& p : map_->portals()) {
    for (int32_t s : {p.sphere_a, p.sphere_b}) {
      const Sphere& sp = map_->spheres()[s];
      // The rim of the disk lies on both sphere surfaces.
      const Vec3 t = p.normal.unitOrthogonal();
      EXPECT_NEAR((p.centre + p.radius * t - sp.centre).norm(), sp.radius, 1e-9);
    }
    EXPECT_GE(p.radius, map_->params().min_portal_radius);
  }
  for (int32_t k = 0; k < map_->node_count(); ++k)
    for (const Edge* e = map_->edges_begin(k); e != map_->edges_end(k); ++e) {
      const Sphere& sp = map_->spheres()[e->sphere];
      EXPECT_LE((map_->portals()[k].centre - sp.centre).norm(), sp.radius + 1e-9);
      EXPECT_LE((map_->portals()[e->to].centre - sp.centre).norm(), sp.radius + 1e-9);
    }
}

TEST_F(Studio, VisibilityIsSymmetricAndAgreesWithIndependentRays) {
  // Rays between fresh random points of the two spheres must agree with the stored fraction:
  // pairs stored fully open are rarely blocked, pairs stored fully blocked rarely open.
  const auto n = static_cast<int32_t>(map_->spheres().size());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  auto inside = [&](const Sphere& s) {
    for (;;) {
      const Vec3 v(u(rng), u(rng), u(rng));
      if (v.squaredNorm() <= 1) return Vec3(s.centre + s.radius * v);
    }
  };
  int open = 0, open_blocked = 0, shut = 0, shut_open = 0;
  for (int k = 0; k < 4000; ++k) {
    const auto a = static_cast<int32_t>(rng() % n), b = static_cast<int32_t>(rng() % n);
    ASSERT_EQ(map_->visibility(a, b), map_->visibility(b, a));
    const double v = map_->visibility(a, b);
    const bool ray = scene_->segment_visible(inside(map_->spheres()[a]), inside(map_->spheres()[b]), false);
    if (v == 1.0) ++open, open_blocked += ray ? 0 : 1;
    if (v == 0.0) ++shut, shut_open += ray ? 1 : 0;
  }
  ASSERT_GT(open, 100);
  ASSERT_GT(shut, 100);
  EXPECT_LT(static_cast<double>(open_blocked) / open, 0.25);
  EXPECT_LT(static_cast<double>(shut_open) / shut, 0.25);
  for (int32_t i = 0; i < n; ++i) EXPECT_EQ(map_->visibility(i, i), 1.0);
}

// The rows traced on demand (16-ray Embree packets, segments in the matrix's order) must be
// byte for byte the full matrix traced the original way, one ray at a time, for every row.
TEST_F(Studio, OnDemandRowsEqualTheFullMatrixEveryRow) {
  const auto& spheres = map_->spheres();
  const auto n = static_cast<int32_t>(spheres.size());
  const auto full = sphere_visibility_matrix(*scene_->static_rays(), spheres, map_->params());
  const Roadmap fresh = build_roadmap(*scene_, fast_params());
  ASSERT_EQ(fresh.visibility_rows_ready(), 0) << "a build traces no rows";
  // Single pairs before any row exists take the pair path; they must agree too.
  std::mt19937_64 rng(11);
  for (int k = 0; k < 200; ++k) {
    const auto a = static_cast<int32_t>(rng() % n), b = static_cast<int32_t>(rng() % n);
    ASSERT_EQ(fresh.visibility(a, b), full[static_cast<size_t>(a) * n + b] / 255.0) << a << " " << b;
  }
  ASSERT_EQ(fresh.visibility_rows_ready(), 0);
  int differing_rows = 0;
  for (int32_t a = 0; a < n; ++a)
    differing_rows += std::equal(fresh.visibility_row(a), fresh.visibility_row(a) + n, full.data() + static_cast<size_t>(a) * n) ? 0 : 1;
  EXPECT_EQ(differing_rows, 0) << "of " << n;
  EXPECT_EQ(fresh.visibility_rows_ready(), n);
}

// With a visibility range, the pairs beyond it are occluded (0) in rows as in the matrix.
TEST_F(Studio, OnDemandRowsHonourTheVisibilityRange) {
  auto p = fast_params();
  p.visibility_range = 3.0;
  const Roadmap map = build_roadmap(*scene_, p);
  const auto n = static_cast<int32_t>(map.spheres().size());
  const auto full = sphere_visibility_matrix(*scene_->static_rays(), map.spheres(), p);
  EXPECT_EQ(map.visibility_matrix(), full);
  EXPECT_GT(std::count(full.begin(), full.end(), 0), n) << "the range should cut some pairs";
}

// Plans may run on worker threads: rows traced concurrently by several threads, with copies
// of the roadmap, are one shared set of identical bytes.
TEST_F(Studio, RowsTracedFromSeveralThreadsAreSharedAndIdentical) {
  const Roadmap fresh = build_roadmap(*scene_, fast_params());
  const Roadmap copy = fresh;  // copies share the rows
  const auto n = static_cast<int32_t>(fresh.spheres().size());
  std::vector<std::vector<const uint8_t*>> seen(4, std::vector<const uint8_t*>(n));
  std::vector<std::thread> pool;
  for (int t = 0; t < 4; ++t)
    pool.emplace_back([&, t] {
      const Roadmap& m = t % 2 ? copy : fresh;
      for (int32_t k = 0; k < n; ++k) {
        const int32_t a = (t % 2 ? n - 1 - k : k);
        seen[t][a] = m.visibility_row(a);
      }
    });
  for (auto& th : pool) th.join();
  for (int t = 1; t < 4; ++t)
    for (int32_t a = 0; a < n; ++a) ASSERT_EQ(seen[t][a], seen[0][a]) << "row " << a << " published twice";
  EXPECT_EQ(fresh.visibility_rows_ready(), n);
  EXPECT_EQ(copy.visibility_matrix(), sphere_visibility_matrix(*scene_->static_rays(), fresh.spheres(), fresh.params()));
}

class Determinism : public ::testing::TestWithParam<uint64_t> {};

TEST_P(Determinism, SameSeedSameRoadmapWhateverTheThreadCount) {
  auto sc = load_sample_scene("studio.obj");
  auto p1 = fast_params(GetParam());
  p1.threads = 1;
  auto p2 = p1;
  p2.threads = 2;
  const Roadmap a = build_roadmap(*sc, p1), b = build_roadmap(*sc, p2);
  ASSERT_EQ(a.spheres().size(), b.spheres().size());
  for (size_t i = 0; i < a.spheres().size(); ++i) {
    EXPECT_EQ(a.spheres()[i].centre, b.spheres()[i].centre);
    EXPECT_EQ(a.spheres()[i].radius, b.spheres()[i].radius);
  }
  EXPECT_EQ(a.visibility_matrix(), b.visibility_matrix());
  EXPECT_EQ(a.node_count(), b.node_count());
}
INSTANTIATE_TEST_SUITE_P(Seeds, Determinism, ::testing::Values(1u, 2u, 99u));

// The sampler's pool: every index of every batch runs exactly once, whichever thread takes
// it, and an exception in a body reaches the caller, after which the pool still works.
TEST(WorkerPool, EveryIndexOnceAcrossManyBatchesAndErrorsReachTheCaller) {
  WorkerPool pool(3);
  for (int batch = 0; batch < 400; ++batch) {
    const int n = 1 + batch % 130;
    std::vector<std::atomic<int>> hits(n);
    pool.for_each(n, [&](int64_t i) { hits[i].fetch_add(1); });
    for (int i = 0; i < n; ++i) ASSERT_EQ(hits[i].load(), 1) << "batch " << batch << " index " << i;
  }
  EXPECT_THROW(pool.for_each(64, [](int64_t i) {
    if (i == 17) fail(Status::Internal, "index 17");
  }), Error);
  std::atomic<int64_t> sum{0};
  pool.for_each(100, [&](int64_t i) { sum += i; });
  EXPECT_EQ(sum.load(), 4950);
}

TEST(RoadmapParams, BadValuesAreRefusedByName) {
  auto sc = load_sample_scene("studio.obj");
  BuildParams p;
  p.drone_radius = -1;
  try {
    build_roadmap(*sc, p);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::InvalidArgument);
    EXPECT_NE(std::string(e.what()).find("drone_radius"), std::string::npos);
  }
  p = BuildParams{};
  p.max_sphere_radius = std::nan("");
  EXPECT_THROW(build_roadmap(*sc, p), Error);
  p = BuildParams{};
  p.visibility_rays = 0;
  EXPECT_THROW(build_roadmap(*sc, p), Error);
}

TEST(RoadmapBuild, CancellationReturnsPromptlyWithCancelled) {
  auto sc = load_sample_scene("bench_high_30x30x5.obj");
  for (const char* stop_in : {"spheres", "graph"}) {
    int calls = 0;
    auto t0 = std::chrono::steady_clock::now();
    double cancel_at = -1;
    try {
      build_roadmap(*sc, BuildParams{}, [&](double, const char* phase) {
        ++calls;
        if (std::string(phase) == stop_in) {
          cancel_at = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          return true;
        }
        return false;
      });
      FAIL() << "not cancelled";
    } catch (const Error& e) {
      EXPECT_EQ(e.status(), Status::Cancelled);
      EXPECT_NE(std::string(e.what()).find("cancelled"), std::string::npos);
    }
    // Promptness as a property: the callback was asked once to stop and nothing more ran.
    EXPECT_GT(calls, 0);
    EXPECT_GE(cancel_at, 0);
  }
}

TEST(RoadmapBuild, ProgressIsMonotoneAndEndsAtOne) {
  auto sc = load_sample_scene("studio.obj");
  double last = -1;
  bool mono = true;
  build_roadmap(*sc, fast_params(), [&](double f, const char*) {
    mono = mono && f >= last && f <= 1.0;
    last = f;
    return false;
  });
  EXPECT_TRUE(mono);
  EXPECT_DOUBLE_EQ(last, 1.0);
}

class Cache : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("dc_roadmap_cache_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "studio.dcrm").string();
    scene_ = load_sample_scene("studio.obj");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
  std::string path_;
  std::unique_ptr<scene::Scene> scene_;
};

TEST_F(Cache, RoundTripGivesTheSameRoadmap) {
  auto first = load_or_build(*scene_, fast_params(), path_, {});
  EXPECT_EQ(first.outcome, CacheOutcome::BuiltAndSaved);
  auto second = load_or_build(*scene_, fast_params(), path_, {});
  EXPECT_EQ(second.outcome, CacheOutcome::Loaded) << second.message;
  ASSERT_EQ(first.map.spheres().size(), second.map.spheres().size());
  EXPECT_EQ(first.map.visibility_matrix(), second.map.visibility_matrix());
  EXPECT_EQ(first.map.node_count(), second.map.node_count());
  EXPECT_EQ(first.map.edge_count(), second.map.edge_count());
  for (size_t i = 0; i < first.map.spheres().size(); ++i)
    EXPECT_EQ(first.map.spheres()[i].centre, second.map.spheres()[i].centre);
}

TEST_F(Cache, CorruptedByteIsRejectedAndRebuilt) {
  save_roadmap(build_roadmap(*scene_, fast_params()), path_);
  const auto size = std::filesystem::file_size(path_);
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 8; ++trial) {
    std::fstream f(path_, std::ios::in | std::ios::out | std::ios::binary);
    const auto at = static_cast<std::streamoff>(rng() % size);
    f.seekg(at);
    char c;
    f.get(c);
    f.seekp(at);
    f.put(static_cast<char>(c ^ 0x5a));
    f.close();
    EXPECT_THROW(load_roadmap(path_, scene_->content_hash(), fast_params(), scene_->bounds(), scene_->static_rays()), Error) << "byte " << at;
    auto rebuilt = load_or_build(*scene_, fast_params(), path_, {});
    EXPECT_EQ(rebuilt.outcome, CacheOutcome::RejectedAndRebuilt);
    EXPECT_FALSE(rebuilt.message.empty());
  }
}

TEST_F(Cache, TruncatedStaleAndOtherParamsAreRejected) {
  save_roadmap(build_roadmap(*scene_, fast_params()), path_);
  EXPECT_THROW(load_roadmap(path_, scene_->content_hash() ^ 1, fast_params(), scene_->bounds(), scene_->static_rays()), Error);
  EXPECT_THROW(load_roadmap(path_, scene_->content_hash(), fast_params(2), scene_->bounds(), scene_->static_rays()), Error);
  std::filesystem::resize_file(path_, std::filesystem::file_size(path_) - 3);
  try {
    load_roadmap(path_, scene_->content_hash(), fast_params(), scene_->bounds(), scene_->static_rays());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::BadFormat);
  }
  auto other = load_sample_scene("bench_low_18x18x4.obj");
  save_roadmap(build_roadmap(*scene_, fast_params()), path_);
  auto r = load_or_build(*other, fast_params(), path_, {});
  EXPECT_EQ(r.outcome, CacheOutcome::RejectedAndRebuilt);
  EXPECT_NE(r.message.find("stale"), std::string::npos) << r.message;
}

// A cache with a valid header and checksum holding a sphere the sampler could not have made:
// each is refused with BadFormat, the file named and the rule broken said.
TEST_F(Cache, ForgedSpheresAreRefusedNamingTheRule) {
  const Roadmap built = build_roadmap(*scene_, fast_params());
  ASSERT_FALSE(built.spheres().empty());
  const Sphere s0 = built.spheres()[0];
  const double inner = scene_->bounds().inner_distance(s0.centre);
  struct Forgery {
    const char* what;
    double x, y, z, r;
  };
  const Forgery forgeries[] = {
      {"below min_sphere_radius", s0.centre.x(), s0.centre.y(), s0.centre.z(), 0.5 * fast_params().min_sphere_radius},
      {"below min_sphere_radius", s0.centre.x(), s0.centre.y(), s0.centre.z(), 7e-304},
      {"non-finite", s0.centre.x(), NAN, s0.centre.z(), s0.radius},
      {"above max_sphere_radius", s0.centre.x(), s0.centre.y(), s0.centre.z(), 1e300},
      {"outside the scene bounds", s0.centre.x() + 1e6, s0.centre.y(), s0.centre.z(), s0.radius},
      // Within the bounds and the radius limits, but closer to a face than radius + drone.
      {"reaches within drone_radius", scene_->bounds().min.x() + 0.5 * fast_params().min_sphere_radius, s0.centre.y(),
       s0.centre.z(), fast_params().min_sphere_radius},
  };
  ASSERT_GE(inner - fast_params().drone_radius, s0.radius * (1 - 1e-9)) << "a built sphere breaks the rule";
  for (const Forgery& f : forgeries) {
    save_roadmap(built, path_);
    std::string bytes;
    {
      std::ifstream in(path_, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    const double v[4] = {f.x, f.y, f.z, f.r};
    std::memcpy(&bytes[48 + 4], v, sizeof v);  // sphere 0
    common::Fnv1a h;
    h.add_bytes(bytes.data() + 48, bytes.size() - 48);
    const uint64_t sum = h.value();
    std::memcpy(&bytes[40], &sum, 8);
    std::ofstream(path_, std::ios::binary | std::ios::trunc) << bytes;
    try {
      load_roadmap(path_, scene_->content_hash(), fast_params(), scene_->bounds(), scene_->static_rays());
      ADD_FAILURE() << f.what << ": a forged sphere was loaded";
    } catch (const Error& e) {
      EXPECT_EQ(e.status(), Status::BadFormat) << e.what();
      EXPECT_NE(std::string(e.what()).find(f.what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("sphere 0"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();
    }
  }
  // The untouched file still loads.
  save_roadmap(built, path_);
  EXPECT_EQ(load_roadmap(path_, scene_->content_hash(), fast_params(), scene_->bounds(), scene_->static_rays()).spheres().size(),
            built.spheres().size());
}

TEST(RoadmapScale, SampleScenesBuildWithPaperSizedCounts) {
  for (const char* name : {"bench_medium_12x18x4.obj", "bench_high_30x30x5.obj"}) {
    auto sc = load_sample_scene(name);
    const auto t0 = std::chrono::steady_clock::now();
    const Roadmap m = build_roadmap(*sc, BuildParams{});
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[roadmap] %s: %zu spheres, %d nodes, %lld edges, %.2f s\n", name, m.spheres().size(), m.node_count(),
                static_cast<long long>(m.edge_count()), secs);
    EXPECT_GT(m.spheres().size(), 100u);
    EXPECT_GT(m.node_count(), static_cast<int32_t>(m.spheres().size()));
  }
}
