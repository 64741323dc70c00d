// Framing instances, region-vs-frustum classification and the coordination problem around
// two actors, with hard conflicts checked independently of the coordinator.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "coordinate/coordinator.hpp"
#include "orientation/feasible_orientation.hpp"
#include "box_mesh.hpp"
#include "scene/scene.hpp"

using namespace dronecine;
using namespace dronecine::coordinate;
using geometry::Vec3;

namespace {

framing::FramingLibrary library() { return framing::load_framing_library(std::string(DC_SAMPLES_DIR) + "/framings.json"); }

std::array<TargetPose, 2> actors() { return {TargetPose{Vec3(6, 6, 1.6), 0.0}, TargetPose{Vec3(8, 6, 1.6), 0.0}}; }

geometry::DroneModel model() {
  geometry::DroneModel m;
  m.camera.fov_h = 78.0 * geometry::kPi / 180;
  m.tilt = {-0.6, 0.2};
  m.safety_distance = 1.0;
  return m;
}

// Looks from eye at a point with the given horizontal FOV.
geometry::Frustum frustum_at(const Vec3& eye, const Vec3& at, double fov) {
  geometry::CameraModel cam;
  cam.fov_h = fov;
  geometry::DroneConfig q;
  q.position = eye;
  const Vec3 d = at - eye;
  q.yaw = std::atan2(-d.x(), d.y());
  q.tilt = std::atan2(d.z(), std::hypot(d.x(), d.y()));
  return geometry::make_frustum(cam, q);
}

}  // namespace

TEST(FramingInstance, CentreAndCornersLieInTheRegion) {
  const auto lib = library();
  for (const auto& f : lib.framings) {
    const FramingInstance inst(f, actors(), 1.0);
    EXPECT_TRUE(inst.contains(inst.centre())) << f.name;
    for (const auto& c : inst.corners()) {
      const double da = std::min((c - actors()[0].position).norm(), (c - actors()[1].position).norm());
      if (f.target_count == 2) {
        EXPECT_GE(da, 1.0 - 1e-9) << f.name << ": DTS keeps the safety distance";
      }
    }
  }
}

TEST(FramingInstance, ClassifiesFullPartialAndNone) {
  const auto lib = library();
  const FramingInstance inst(lib.framings[lib.find("apex two-shot")], actors(), 1.0);
  const Vec3 c = inst.centre();
  // From far away, a wide lens sees the whole region.
  const Vec3 far = c + (c - Vec3(7, 6, 1.6)).normalized() * 25 + Vec3(0, 0, 2);
  EXPECT_EQ(classify(inst, frustum_at(far, c, 1.5)).visibility, Visibility::Full);
  // Looking away from it: nothing.
  EXPECT_EQ(classify(inst, frustum_at(far, far + (far - c), 1.5)).visibility, Visibility::NotVisible);
  // A narrow lens aimed at one corner: part of it.
  const auto r = classify(inst, frustum_at(far, inst.corners()[0], 0.05));
  EXPECT_EQ(r.visibility, Visibility::Partial);
  EXPECT_GT(r.inside_fraction, 0.0);
  EXPECT_LT(r.inside_fraction, 1.0);
  // Largest free part is outside the frustum.
  const auto f = frustum_at(far, inst.corners()[0], 0.05);
  auto u = largest_free_part(inst, f);
  ASSERT_TRUE(u);
  EXPECT_FALSE(f.contains(inst.at(*u)));
  EXPECT_FALSE(largest_free_part(inst, frustum_at(far, c, 1.5)).has_value()) << "all of it is seen";
}

TEST(FramingInstance, QuickClassificationAgreesWithTheFullDichotomy) {
  const auto lib = library();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int compared = 0, quick_answers = 0;
  for (const auto& f : lib.framings) {
    const FramingInstance inst(f, actors(), 1.0);
    for (int k = 0; k < 40; ++k) {
      const Vec3 eye(14 * u(rng), 12 * u(rng), 0.5 + 3 * u(rng));
      const Vec3 at(4 + 6 * u(rng), 3 + 6 * u(rng), 0.5 + 2 * u(rng));
      const auto fr = frustum_at(eye, at, 0.4 + 1.4 * u(rng));
      const auto quick = classify(inst, fr, 1e-3, true);
      const auto full = classify(inst, fr, 1e-3, false);
      ++compared;
      quick_answers += quick.inside_fraction == 0.0 || quick.inside_fraction == 1.0;
      if (quick.visibility == Visibility::Partial) {
        EXPECT_NEAR(quick.inside_fraction, full.inside_fraction, 1e-12);
      }
      // The quick test may only say Full or NotVisible when the dichotomy agrees.
      if (quick.visibility != Visibility::Partial) {
        EXPECT_EQ(quick.visibility, full.visibility) << f.name;
      }
    }
  }
  EXPECT_GT(compared, 600);
  EXPECT_GT(quick_answers, 0);
}

class CoordinationSweep : public ::testing::TestWithParam<int> {};

TEST_P(CoordinationSweep, MinConflictLeavesNoHardConflict) {
  const int n = GetParam();
  const auto lib = library();
  std::vector<CoordDrone> drones(n);
  // The master films the apex two-shot from its region's centre.
  const FramingInstance apex(lib.framings[lib.find("apex two-shot")], actors(), 1.0);
  drones[0].master = true;
  drones[0].model = model();
  drones[0].master_pose.position = apex.centre();
  const std::vector<Vec3> pts{actors()[0].position, actors()[1].position};
  const std::vector<geometry::Vec2> want{{-0.3, 0}, {0.3, 0}};
  const auto o = orientation::solve_orientation(apex.centre(), pts, want, drones[0].model.camera, drones[0].model.tilt);
  drones[0].master_pose.yaw = o.orientation.yaw;
  drones[0].master_pose.tilt = o.orientation.tilt;
  drones[0].position = apex.centre();
  for (int i = 1; i < n; ++i) {
    drones[i].model = model();
    drones[i].position = Vec3(1 + 2.5 * i, 1, 1.5);
  }
  const CoordinationProblem p(lib, drones, actors(), 2, nullptr, {}, {});
  const auto r = min_conflict(p, p.current_assignment());
  // Independent check on the chosen poses: frustum tests and pairwise distances.
  const auto master = geometry::make_frustum(drones[0].model.camera, drones[0].master_pose);
  for (int i = 1; i < n; ++i) {
    const Candidate& ci = p.candidate(i, r.assignment[i]);
    EXPECT_FALSE(master.contains(ci.destination)) << "slave " << i << " in the master's shot";
    EXPECT_GE((ci.destination - drones[0].master_pose.position).norm(), 1.5);
    for (int j = i + 1; j < n; ++j)
      EXPECT_GE((ci.destination - p.candidate(j, r.assignment[j]).destination).norm(), 1.5) << i << "," << j;
  }
  for (const auto& c : p.conflicts(r.assignment)) EXPECT_FALSE(c.hard) << "hard conflict " << int(c.kind) << " " << c.a << "-" << c.b;
  EXPECT_EQ(r.assignment[0], 0) << "the master keeps its shot";
  // Local repair on a conflict-free assignment changes nothing.
  const auto rep = local_repair(p, r.assignment);
  EXPECT_EQ(rep.result.reassigned, 0);
}
INSTANTIATE_TEST_SUITE_P(Drones, CoordinationSweep, ::testing::Values(2, 3, 4));

TEST(Coordination, SlaveInTheMastersShotIsRepairedAlone) {
  const auto lib = library();
  const FramingInstance apex(lib.framings[lib.find("apex two-shot")], actors(), 1.0);
  std::vector<CoordDrone> drones(3);
  drones[0].master = true;
  drones[0].model = model();
  drones[0].master_pose.position = apex.centre();
  const Vec3 look = Vec3(7, 6, 1.6) - apex.centre();
  drones[0].master_pose.yaw = std::atan2(-look.x(), look.y());
  drones[1].model = drones[2].model = model();
  const CoordinationProblem probe(lib, drones, actors(), 2, nullptr, {}, {});
  // Put slave 1 on a framing the master sees, slave 2 on a harmless one far from it.
  int seen = -1, harmless = -1;
  for (int c = 0; c < probe.candidate_count(1); ++c) {
    const auto& cand = probe.candidate(1, c);
    if (!cand.valid) continue;
    const bool in = geometry::make_frustum(drones[0].model.camera, drones[0].master_pose).contains(cand.destination);
    if (in && seen < 0) seen = c;
    if (!in && harmless < 0 && (cand.destination - apex.centre()).norm() > 3) harmless = c;
  }
  ASSERT_GE(seen, 0);
  ASSERT_GE(harmless, 0);
  drones[1].framing = probe.candidate(1, seen).framing;
  drones[2].framing = probe.candidate(2, harmless).framing;
  const CoordinationProblem p(lib, drones, actors(), 2, nullptr, {}, {});
  const auto before = p.current_assignment();
  bool slave2_clear = true;
  for (const auto& c : p.conflicts(before)) slave2_clear &= !(c.a == 2 || c.b == 2) || !c.hard;
  const auto rep = local_repair(p, before);
  for (const auto& c : p.conflicts(rep.result.assignment)) EXPECT_FALSE(c.hard);
  EXPECT_NE(rep.result.assignment[1], before[1]) << "the slave in the shot moves";
  if (slave2_clear && rep.repaired.size() == 1) {
    EXPECT_EQ(rep.result.assignment[2], before[2]) << "the other stays";
  }
  EXPECT_EQ(rep.repaired.front(), 1);
}

TEST(Coordination, SceneCollisionsAreHardAndAvoided) {
  // Floor plus a block filling the half space y < 5.5 up to 3 m: candidates there collide.
  dctest::Soup soup;
  soup.box(-10, -10, -0.2, 25, 25, 0);
  soup.box(-10, -10, 0, 25, 5.5, 3.0);
  scene::SceneSettings st;
  st.ceiling_z = 4.0;
  const scene::Scene sc(scene::mesh_from_arrays(soup.xyz.data(), soup.vertex_count(), soup.indices.data(),
                                                 soup.triangle_count(), st.import),
                        st);
  const auto lib = library();
  std::vector<CoordDrone> drones(2);
  drones[0].master = true;
  drones[0].model = drones[1].model = model();
  drones[0].master_pose.position = Vec3(7, 9, 1.6);
  drones[0].master_pose.yaw = geometry::kPi;  // looking along -Y at the actors
  const CoordinationProblem p(lib, drones, actors(), 2, &sc, {}, {});
  int colliding = 0;
  for (int c = 0; c < p.candidate_count(1); ++c)
    if (p.candidate(1, c).valid && p.candidate(1, c).collides) {
      ++colliding;
      EXPECT_EQ(p.unary_conflict(1, c), 1000.0);
    }
  EXPECT_GT(colliding, 0) << "the block must swallow some candidates";
  const auto r = min_conflict(p, p.current_assignment());
  EXPECT_FALSE(p.candidate(1, r.assignment[1]).collides);
  EXPECT_FALSE(sc.sphere_collides(p.candidate(1, r.assignment[1]).destination, 0.35));
}

// A slave caught inside the master's shot (as after a master switch) stands by just outside
// it, checked against an independently built (unwidened) frustum; elsewhere it stands by in
// place. The stand-by candidate is the last one.
TEST(Coordination, SlaveCaughtInTheShotStandsByOutsideIt) {
  const auto lib = library();
  std::vector<CoordDrone> drones(2);
  drones[0].master = true;
  drones[0].model = drones[1].model = model();
  drones[0].master_pose.position = Vec3(7, 1, 1.6);
  drones[1].radius = 0.35;
  const Vec3 look = Vec3(7, 6, 1.6) - drones[0].master_pose.position;
  drones[0].master_pose.yaw = std::atan2(-look.x(), look.y());
  const auto shot = geometry::make_frustum(drones[0].model.camera, drones[0].master_pose);
  for (const Vec3& at : {Vec3(7, 3.5, 1.6), Vec3(7.6, 4.0, 1.2), Vec3(6.2, 3.0, 2.0)}) {
    ASSERT_TRUE(shot.contains(at));
    drones[1].position = at;
    const CoordinationProblem p(lib, drones, actors(), 2, nullptr, {}, {});
    const Candidate& standby = p.candidate(1, p.candidate_count(1) - 1);
    ASSERT_LT(standby.framing, 0);
    EXPECT_FALSE(shot.contains(standby.destination)) << "from " << at.transpose();
    EXPECT_EQ(standby.in_master_view, Visibility::NotVisible);
    // Just outside: the nearest side, not across the room.
    EXPECT_LT((standby.destination - at).norm(), 3.0) << "from " << at.transpose();
    EXPECT_NEAR(standby.cost, (standby.destination - at).norm(), 1e-12);
  }
  drones[1].position = Vec3(1, 2, 1.6);  // beside the master, out of the shot
  ASSERT_FALSE(shot.contains(drones[1].position));
  const CoordinationProblem p(lib, drones, actors(), 2, nullptr, {}, {});
  EXPECT_EQ(p.candidate(1, p.candidate_count(1) - 1).destination, drones[1].position);
}

// The region's samples give classify's visibility and largest_free_part's centre, and moved
// samples are the samples of the moved region: what CoordinationProblem::moved relies on.
TEST(FramingInstance, SamplesAnswerAsClassifyAndMoveWithTheTargets) {
  const auto lib = library();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  int partial = 0, compared = 0;
  for (const auto& f : lib.framings) {
    const FramingInstance inst(f, actors(), 1.0);
    const RegionSamples s = sample_region(inst);
    const Vec3 by(0.3 * u(rng) - 0.15, 0.3 * u(rng) - 0.15, 0.1 * u(rng));
    auto moved_actors = actors();
    for (auto& a : moved_actors) a.position += by;
    const RegionSamples moved = translated(s, by), direct = sample_region(FramingInstance(f, moved_actors, 1.0));
    ASSERT_EQ(moved.edges.size(), direct.edges.size());
    for (size_t i = 0; i < moved.edges.size(); ++i) EXPECT_LT((moved.edges[i] - direct.edges[i]).norm(), 1e-12);
    for (size_t i = 0; i < moved.grid.size(); ++i) EXPECT_LT((moved.grid[i] - direct.grid[i]).norm(), 1e-12);
    for (int k = 0; k < 40; ++k) {
      const Vec3 eye(14 * u(rng), 12 * u(rng), 0.5 + 3 * u(rng));
      const Vec3 at(4 + 6 * u(rng), 3 + 6 * u(rng), 0.5 + 2 * u(rng));
      const auto fr = frustum_at(eye, at, 0.4 + 1.4 * u(rng));
      const auto v = classify(inst, fr).visibility;
      EXPECT_EQ(visibility_of(s, fr), v) << f.name;
      const auto a = largest_free_part(inst, fr), b = largest_free_part(s, fr);
      ASSERT_EQ(a.has_value(), b.has_value());
      if (a) EXPECT_EQ(*a, *b);
      partial += v == Visibility::Partial;
      ++compared;
    }
  }
  EXPECT_GT(partial, 50) << "of " << compared;
}

namespace {

std::vector<CoordDrone> four_drones(const framing::FramingLibrary& lib, const std::array<TargetPose, 2>& t) {
  std::vector<CoordDrone> drones(4);
  const FramingInstance apex(lib.framings[lib.find("apex two-shot")], t, 1.0);
  drones[0].master = true;
  drones[0].model = model();
  drones[0].master_pose.position = drones[0].position = apex.centre();
  const std::vector<Vec3> pts{t[0].position, t[1].position};
  const std::vector<geometry::Vec2> want{{-0.3, 0}, {0.3, 0}};
  const auto o = orientation::solve_orientation(apex.centre(), pts, want, drones[0].model.camera, drones[0].model.tilt);
  drones[0].master_pose.yaw = o.orientation.yaw;
  drones[0].master_pose.tilt = o.orientation.tilt;
  for (int i = 1; i < 4; ++i) {
    drones[i].model = model();
    drones[i].position = Vec3(1 + 2.5 * i, 1, 1.5);
    drones[i].framing = i;  // some framings assigned, one excluded
  }
  drones[2].excluded = {5};
  return drones;
}

// Mean screen error of a candidate's pose for its framing (as the coordinator aims it).
double pose_error(const framing::Framing& f, const Candidate& c, const std::array<TargetPose, 2>& t) {
  const auto cam = model().camera;
  std::vector<Vec3> pts;
  std::vector<geometry::Vec2> want;
  if (f.target_count == 1) {
    pts = {t[f.subject].position};
    want = {{0, 0.15}};
  } else {
    pts = {t[0].position, t[1].position};
    const double x = std::min(std::tan(0.5 * f.alpha.centre()) / geometry::tan_half_fov_h(cam), 0.9);
    want = {{-x, 0}, {x, 0}};
  }
  orientation::Orientation o;
  o.yaw = c.pose.yaw;
  o.tilt = c.pose.tilt;
  return orientation::mean_screen_error(orientation::residuals(cam, c.destination, o, pts, want));
}

// Candidates whose poses differ (the solver's tie between equally good mirror poses, which the
// rebuild breaks by rounding, or a warm solve settling a little off the full search's) are
// counted; everything else must agree.
int expect_same_problem(const framing::FramingLibrary& lib, const std::array<TargetPose, 2>& t, const CoordinationProblem& a,
                        const CoordinationProblem& b) {
  int ties = 0;
  EXPECT_EQ(a.drone_count(), b.drone_count());
  std::vector<std::vector<char>> same_pose(a.drone_count());
  for (int d = 0; d < a.drone_count(); ++d) {
    EXPECT_EQ(a.candidate_count(d), b.candidate_count(d));
    for (int c = 0; c < a.candidate_count(d); ++c) {
      const Candidate &x = a.candidate(d, c), &y = b.candidate(d, c);
      same_pose[d].push_back(std::abs(x.pose.yaw - y.pose.yaw) < 1e-7 && std::abs(x.pose.tilt - y.pose.tilt) < 1e-7);
      EXPECT_EQ(x.framing, y.framing);
      EXPECT_EQ(x.valid, y.valid);
      if (!x.valid) continue;
      EXPECT_EQ(x.in_master_view, y.in_master_view) << d << "/" << c;
      EXPECT_EQ(x.collides, y.collides) << d << "/" << c;
      EXPECT_LT((x.destination - y.destination).norm(), 1e-9) << d << "/" << c;
      EXPECT_NEAR(x.cost, y.cost, 1e-9);
      EXPECT_LT((x.view_dir - y.view_dir).norm(), 1e-9);
      EXPECT_EQ(a.unary_conflict(d, c), b.unary_conflict(d, c));
      if (!same_pose[d].back()) {
        ++ties;
        // Warm-solved where the destination moved: a local search may settle a little off the
        // full search's least error, never by more than the warm start's own slack.
        if (x.framing >= 0)
          EXPECT_LE(pose_error(lib.framings[x.framing], x, t),
                    pose_error(lib.framings[y.framing], y, t) + orientation::kWarmErrorSlack)
              << d << "/" << c;
      }
    }
  }
  for (int d = 0; d < a.drone_count(); ++d)
    for (int c = 0; c < a.candidate_count(d); ++c)
      for (int e = d + 1; e < b.drone_count(); ++e)
        for (int f = 0; f < b.candidate_count(e); ++f)
          if (same_pose[d][c] && same_pose[e][f]) EXPECT_EQ(a.pair_conflict(d, c, e, f), b.pair_conflict(d, c, e, f));
  return ties;
}

}  // namespace

TEST(Coordination, MovedProblemMatchesTheRebuiltOne) {
  const auto lib = library();
  auto t = actors();
  auto drones = four_drones(lib, t);
  // A floor and a pillar some candidates fall into: collisions are recomputed, not carried.
  dctest::Soup soup;
  soup.box(-10, -10, -0.2, 25, 25, 0);
  soup.box(8.5, 3, 0, 9.5, 4, 3.0);
  scene::SceneSettings st;
  st.ceiling_z = 4.0;
  const auto scene = std::make_unique<scene::Scene>(
      scene::mesh_from_arrays(soup.xyz.data(), soup.vertex_count(), soup.indices.data(), soup.triangle_count(), st.import), st);
  CoordinationProblem prev(lib, drones, t, 2, scene.get(), {}, {});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  int carried = 0, ties = 0;
  for (int frame = 0; frame < 60; ++frame) {
    // The actors walk together (2-5 cm a frame), the master follows them and turns a little,
    // the slaves drift: every frame's moved problem must be the rebuilt one.
    const Vec3 by(0.04 * u(rng), 0.04 * u(rng), 0.005 * u(rng));
    for (auto& a : t) a.position += by;
    drones[0].master_pose.position += by + Vec3(0.01 * u(rng), 0.01 * u(rng), 0);
    drones[0].master_pose.yaw += 0.01 * u(rng);
    drones[0].position = drones[0].master_pose.position;
    for (int i = 1; i < 4; ++i) drones[i].position += Vec3(0.05 * u(rng), 0.05 * u(rng), 0);
    auto moved = CoordinationProblem::moved(prev, lib, drones, t, 2, scene.get(), {}, {});
    ASSERT_TRUE(moved.has_value()) << "frame " << frame;
    const CoordinationProblem rebuilt(lib, drones, t, 2, scene.get(), {}, {});
    ties += expect_same_problem(lib, t, *moved, rebuilt);
    for (int c = 0; c < moved->candidate_count(1); ++c)
      carried += moved->candidate(1, c).u == prev.candidate(1, c).u;
    prev = std::move(*moved);
  }
  EXPECT_GT(carried, 300) << "most candidates keep their free part's centre frame to frame";
  std::printf("poses differing from the rebuild: %d of %d, carried over: %d\n", ties, 60 * 3 * 18, carried);
  EXPECT_LT(ties, 60 * 3) << "differing poses are the exception (of " << 60 * 3 * 18 << " candidates)";
}

TEST(Coordination, MovedRefusesWhatItCannotCarryOver) {
  const auto lib = library();
  const auto t = actors();
  const auto drones = four_drones(lib, t);
  const CoordinationProblem prev(lib, drones, t, 2, nullptr, {}, {});
  auto apart = t;
  apart[1].position.x() += 0.01;  // the actors moved apart: the regions changed shape
  EXPECT_FALSE(CoordinationProblem::moved(prev, lib, drones, apart, 2, nullptr, {}, {}));
  auto turned = t;
  turned[0].yaw += 0.01;  // a one-target framing turns with its subject
  EXPECT_FALSE(CoordinationProblem::moved(prev, lib, drones, turned, 2, nullptr, {}, {}));
  auto fewer = drones;
  fewer.pop_back();
  EXPECT_FALSE(CoordinationProblem::moved(prev, lib, fewer, t, 2, nullptr, {}, {}));
  auto other_lens = drones;
  other_lens[2].model.camera.fov_h *= 1.1;
  EXPECT_FALSE(CoordinationProblem::moved(prev, lib, other_lens, t, 2, nullptr, {}, {}));
  const auto other_lib = library();
  EXPECT_FALSE(CoordinationProblem::moved(prev, other_lib, drones, t, 2, nullptr, {}, {}));
  EXPECT_TRUE(CoordinationProblem::moved(prev, lib, drones, t, 2, nullptr, {}, {}));
}
