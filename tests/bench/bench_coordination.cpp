// Paper table 2 (section 8, Multi-drone) for our implementation: the initial assignment of
// 2, 3 and 4 drones around two actors in the studio (CoordinationProblem construction and
// min-conflict search, timed separately), local repair per frame (after the actors moved
// 2 cm, and after a slave was put into the master's shot) and Director::step for 4 drones
// with the roadmap. Issue targets: 4 drones <= 50 ms initial assignment, repair <= 1 ms per
// frame, dc_step for 4 drones <= 1 ms median. docs/benchmarks.md has the measured table.
#include <benchmark/benchmark.h>

#include <optional>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "coordinate/coordinator.hpp"
#include "coordinate/min_conflict.hpp"
#include "director/director.hpp"
#include "framing/framing_library.hpp"
#include "orientation/feasible_orientation.hpp"
#include "plan/planner.hpp"
#include "roadmap/dynamic_tags.hpp"
#include "roadmap/roadmap.hpp"
#include "scene/scene.hpp"

using namespace dronecine;
using namespace dronecine::coordinate;
using geometry::Vec3;

namespace {

constexpr double kDeg = geometry::kPi / 180;

// The studio (14 x 12 x 4 m), its roadmap and the 17-framing library, built once.
struct Studio {
  std::unique_ptr<scene::Scene> scene;
  roadmap::Roadmap map;
  framing::FramingLibrary library;
};

const Studio& studio() {
  static const std::unique_ptr<Studio> s = [] {
    auto w = std::make_unique<Studio>();
    scene::SceneSettings st;
    st.floor_z = 0.0;
    st.ceiling_z = 4.0;
    w->scene = std::make_unique<scene::Scene>(
        scene::load_mesh_file(std::string(DC_SAMPLES_DIR) + "/scenes/studio.obj", st.import), st);
    w->map = roadmap::build_roadmap(*w->scene, roadmap::BuildParams{});
    w->library = framing::load_framing_library(std::string(DC_SAMPLES_DIR) + "/framings.json");
    return w;
  }();
  return *s;
}

// Two actors 2 m apart in the middle of the studio, facing +Y.
std::array<TargetPose, 2> actors(double dx = 0) {
  return {TargetPose{Vec3(6 + dx, 6, 1.6), 0.0}, TargetPose{Vec3(8 + dx, 6, 1.6), 0.0}};
}

// samples/scenarios/four_drones.json's drones: 78 deg lens, gimbal -30..10 deg, d_S 1.2 m.
geometry::DroneModel model() {
  geometry::DroneModel m;
  m.camera.fov_h = 78.0 * kDeg;
  m.tilt = {-30 * kDeg, 10 * kDeg};
  m.safety_distance = 1.2;
  return m;
}

const Vec3 kSlaveStarts[] = {Vec3(1.5, 1.5, 1.5), Vec3(12.5, 1.5, 1.5), Vec3(12.5, 10.5, 1.5)};

// Drone 0 is the master filming the apex two-shot from its region's centre (as in
// tests/coordinate/coordinator_test.cpp); the slaves wait at the scenario's start positions.
std::vector<CoordDrone> drones(int n) {
  const Studio& w = studio();
  std::vector<CoordDrone> d(n);
  const FramingInstance apex(w.library.framings[w.library.find("apex two-shot")], actors(), model().safety_distance);
  d[0].master = true;
  d[0].model = model();
  d[0].position = d[0].master_pose.position = apex.centre();
  const std::vector<Vec3> pts{actors()[0].position, actors()[1].position};
  const std::vector<geometry::Vec2> want{{-0.33, 0.1}, {0.33, 0.1}};
  const auto o = orientation::solve_orientation(apex.centre(), pts, want, d[0].model.camera, d[0].model.tilt);
  d[0].master_pose.yaw = o.orientation.yaw;
  d[0].master_pose.tilt = o.orientation.tilt;
  for (int i = 1; i < n; ++i) {
    d[i].model = model();
    d[i].position = kSlaveStarts[(i - 1) % 3];
  }
  return d;
}

CoordinationProblem problem(const std::vector<CoordDrone>& d, const std::array<TargetPose, 2>& t,
                            const PathCost& cost = {}) {
  return CoordinationProblem(studio().library, d, t, 2, studio().scene.get(), cost, CoordinationSettings{});
}

// Delegates to a CoordinationProblem and counts what min-conflict asks of it: every pair
// evaluation runs one distance test, two frustum (visibility) tests and one angle test on
// valid candidates; a pair that conflicts is broken down by kind. Used in one untimed pass.
class Counting : public AssignmentProblem {
 public:
  explicit Counting(const CoordinationProblem& p) : p_(p) {}
  int drone_count() const override { return p_.drone_count(); }
  int candidate_count(int d) const override { return p_.candidate_count(d); }
  bool fixed(int d) const override { return p_.fixed(d); }
  double pair_conflict(int a, int ca, int b, int cb) const override {
    ++pairs;
    if (p_.candidate(a, ca).valid && p_.candidate(b, cb).valid) ++valid_pairs;
    const double w = p_.pair_conflict(a, ca, b, cb);
    if (w > 0) {
      std::vector<int> only(p_.drone_count(), -1);
      only[a] = ca;
      only[b] = cb;
      for (const auto& c : p_.conflicts(only))
        if (c.b >= 0) ++found[static_cast<int>(c.kind)];
    }
    return w;
  }
  double unary_conflict(int a, int ca) const override {
    ++unaries;
    const double w = p_.unary_conflict(a, ca);
    unary_found += w >= CoordinationSettings{}.hard_weight;  // not the stand-by penalty
    return w;
  }
  double cost(int a, int ca) const override { return p_.cost(a, ca); }

  mutable double pairs = 0, valid_pairs = 0, unaries = 0, unary_found = 0;
  mutable double found[3] = {0, 0, 0};

  void report(benchmark::State& st) const {
    st.counters["pair_evals"] = pairs;
    st.counters["coll_eval"] = valid_pairs + unaries;  // drone-drone distance + drone-scene
    st.counters["vis_eval"] = 2 * valid_pairs;         // frustum tests
    st.counters["angle_eval"] = valid_pairs;
    st.counters["coll_hit"] = found[0] + unary_found;
    st.counters["vis_hit"] = found[1];
    st.counters["angle_hit"] = found[2];
  }

 private:
  const CoordinationProblem& p_;
};

// No slave assigned yet: min-conflict starts each on its cheapest candidate. (Built by hand:
// current_assignment() maps a slave's framing -1 onto its stand-by candidate, framing -1.)
std::vector<int> unassigned(const CoordinationProblem& p) {
  std::vector<int> a(p.drone_count(), -1);
  for (int d = 0; d < p.drone_count(); ++d)
    if (p.fixed(d)) a[d] = 0;
  return a;
}

void report_assignment(benchmark::State& st, const CoordinationProblem& p, const std::vector<int>& a) {
  double hard = 0, soft = 0;
  for (const auto& c : p.conflicts(a)) (c.hard ? hard : soft) += 1;
  st.counters["hard_left"] = hard;
  st.counters["soft_left"] = soft;
}

// ---------------------------------------------------------------- (1) initial assignment

// Candidates: 17 framing instances per slave, feasible orientation, frustum, region vs the
// master's (widened) frustum, scene collision, Euclidean move cost (the director's default).
void BM_InitialConstruction(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const auto d = drones(n);
  const auto t = actors();
  for (auto _ : st) {
    const CoordinationProblem p = problem(d, t);
    benchmark::DoNotOptimize(p.candidate_count(n - 1));
  }
  const CoordinationProblem p = problem(d, t);
  double cands = 0, valid = 0, collides = 0, full = 0, partial = 0;
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < p.candidate_count(i); ++c) {
      const Candidate& k = p.candidate(i, c);
      if (p.fixed(i) || k.framing < 0) continue;  // the master's pose, stand-by candidates
      cands += 1;
      valid += k.valid;
      collides += k.valid && k.collides;
      full += k.in_master_view == Visibility::Full;
      partial += k.in_master_view == Visibility::Partial;
    }
  st.counters["candidates"] = cands;
  st.counters["valid"] = valid;
  st.counters["scene_coll"] = collides;
  st.counters["master_full"] = full;
  st.counters["master_partial"] = partial;
}

// Where construction time goes: each stage of add_candidates on its own, for the 17 library
// framings of one slave (the master's widened frustum as in the problem). range(0): 0 framing
// instances, 1 region vs frustum classification, 2 largest free part (regions the master
// sees, else skipped), 3 feasible orientation at the destination, 4 candidate frustum,
// 5 scene sphere collision.
void BM_CandidateStages(benchmark::State& st) {
  static const char* kStage[] = {"framing instance", "classify vs master frustum", "largest free part",
                                 "feasible orientation", "frustum", "scene collision"};
  const Studio& w = studio();
  const auto d = drones(2);
  const auto t = actors();
  const auto master = geometry::make_frustum(widened(d[0].model.camera, CoordinationSettings{}.master_view_margin),
                                             d[0].master_pose);
  std::vector<FramingInstance> inst;
  for (const auto& f : w.library.framings) inst.emplace_back(f, t, model().safety_distance);
  std::vector<Vec3> dest;
  std::vector<geometry::Frustum> fr;
  std::vector<int> seen;
  for (size_t i = 0; i < inst.size(); ++i) {
    Vec3 u = Vec3::Constant(0.5);
    if (classify(inst[i], master).visibility != Visibility::NotVisible) {
      seen.push_back(static_cast<int>(i));
      if (auto free = largest_free_part(inst[i], master)) u = *free;
    }
    dest.push_back(inst[i].at(u));
  }
  const auto cam = model().camera;
  const auto tilt = model().tilt;
  for (auto _ : st) {
    switch (st.range(0)) {
      case 0:
        for (const auto& f : w.library.framings) benchmark::DoNotOptimize(FramingInstance(f, t, model().safety_distance).centre());
        break;
      case 1:
        for (const auto& r : inst) benchmark::DoNotOptimize(classify(r, master).inside_fraction);
        break;
      case 2:
        for (int i : seen) benchmark::DoNotOptimize(largest_free_part(inst[i], master));
        break;
      case 3:
        for (size_t i = 0; i < inst.size(); ++i) {
          const auto& f = w.library.framings[i];
          std::vector<Vec3> pts;
          if (f.target_count == 1) pts.push_back(t[f.subject].position);
          else pts = {t[0].position, t[1].position};
          const double x = std::min(0.9, std::tan(0.5 * f.alpha.centre()) / geometry::tan_half_fov_h(cam));
          const std::vector<geometry::Vec2> want =
              f.target_count == 1 ? std::vector<geometry::Vec2>{{0, 0.15}} : std::vector<geometry::Vec2>{{-x, 0}, {x, 0}};
          benchmark::DoNotOptimize(orientation::solve_orientation(dest[i], pts, want, cam, tilt).orientation.yaw);
        }
        break;
      case 4:
        for (const Vec3& p : dest) {
          geometry::DroneConfig q;
          q.position = p;
          benchmark::DoNotOptimize(geometry::make_frustum(cam, q).planes[0].d);
        }
        break;
      default:
        for (const Vec3& p : dest) benchmark::DoNotOptimize(w.scene->sphere_collides(p, 0.35));
    }
  }
  st.counters["framings"] = static_cast<double>(st.range(0) == 2 ? seen.size() : inst.size());
  st.SetLabel(kStage[st.range(0)]);
}

// Min-conflict from no assignment (every slave starts on its cheapest candidate).
void BM_InitialSearch(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const CoordinationProblem p = problem(drones(n), actors());
  const auto start = unassigned(p);
  MinConflictResult r;
  for (auto _ : st) {
    r = min_conflict(p, start);
    benchmark::DoNotOptimize(r.conflicts);
  }
  Counting counting(p);
  const auto rc = min_conflict(counting, start);
  counting.report(st);
  st.counters["iterations"] = rc.iterations;
  report_assignment(st, p, r.assignment);
}

// Both together: what the director spends when a slave has no framing yet.
void BM_InitialAssignment(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const auto d = drones(n);
  const auto t = actors();
  for (auto _ : st) {
    const CoordinationProblem p = problem(d, t);
    const auto r = min_conflict(p, unassigned(p));
    benchmark::DoNotOptimize(r.conflicts);
  }
}

// The paper's variant: the move cost of every candidate is a path in the roadmap (its
// "Planning" row), here Euclidean A* from the drone to the candidate's destination.
void BM_InitialConstructionRoadmapCost(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const Studio& w = studio();
  roadmap::Tags tags(w.map);
  plan::Planner planner;
  const auto t = actors();
  double plans = 0, found = 0;
  const PathCost cost = [&](int, const Vec3& from, const Vec3& to) {
    plan::FramingRequest req;
    req.start = from;
    req.goal = to;
    req.metric = plan::Metric::Euclidean;
    req.target_a = t[0].position;
    req.target_b = t[1].position;
    req.safety_distance = model().safety_distance;
    const auto path = planner.plan_framing(plan::PlanInputs{w.map, tags, *w.scene}, req);
    plans += 1;
    found += path.found();
    return path.found() ? path.length : std::numeric_limits<double>::infinity();
  };
  const auto d = drones(n);
  for (auto _ : st) {
    const CoordinationProblem p = problem(d, t, cost);
    benchmark::DoNotOptimize(p.candidate_count(n - 1));
  }
  st.counters["plans"] = benchmark::Counter(plans, benchmark::Counter::kAvgIterations);
  st.counters["found"] = plans > 0 ? found / plans : 0;
}

// ---------------------------------------------------------------- (2) local repair

// A conflict-free assignment (min-conflict at the actors' start) with every slave arrived at
// its destination; the CoordDrones carry the assigned framings.
std::vector<CoordDrone> settled(int n) {
  auto d = drones(n);
  const CoordinationProblem p = problem(d, actors());
  const auto r = min_conflict(p, unassigned(p));
  for (int i = 1; i < n; ++i) {
    d[i].framing = p.candidate(i, r.assignment[i]).framing;
    d[i].position = p.candidate(i, r.assignment[i]).destination;
  }
  return d;
}

void repair_counters(benchmark::State& st, const CoordinationProblem& p, const RepairResult& r) {
  const auto before = p.current_assignment();
  double hard = 0, soft = 0;
  for (const auto& c : p.conflicts(before)) (c.hard ? hard : soft) += 1;
  st.counters["hard_before"] = hard;
  st.counters["soft_before"] = soft;
  st.counters["reassigned"] = r.result.reassigned;
  st.counters["rounds"] = r.rounds;
  st.counters["repaired"] = static_cast<double>(r.repaired.size());
  report_assignment(st, p, r.result.assignment);
}

// Per frame as the director does it: the candidates for the actors' new poses (+2 cm in x),
// then local repair from the current assignment. Frames alternate between +2 cm and +4 cm
// so no two consecutive frames see the same poses.
void BM_RepairMovedFrame(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const auto d = settled(n);
  const std::array<std::array<TargetPose, 2>, 2> poses{actors(0.02), actors(0.04)};
  size_t i = 0;
  for (auto _ : st) {
    const CoordinationProblem p = problem(d, poses[i++ & 1]);
    const auto r = local_repair(p, p.current_assignment());
    benchmark::DoNotOptimize(r.result.conflicts);
  }
  const CoordinationProblem p = problem(d, poses[0]);
  repair_counters(st, p, local_repair(p, p.current_assignment()));
}

// The same frames as the director does them now: the actors moved together, so each frame's
// problem is the last one moved along (CoordinationProblem::moved: the regions' samples
// tested against the master's frustum again, destinations and poses carried over where the
// free part's centre stayed), then local repair. moved_share: frames that took that path.
void BM_RepairMovedUpdate(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const auto d = settled(n);
  const std::array<std::array<TargetPose, 2>, 2> poses{actors(0.02), actors(0.04)};
  const Studio& w = studio();
  std::optional<CoordinationProblem> cur = problem(d, poses[1]);
  size_t i = 0;
  double moved = 0, frames = 0;
  for (auto _ : st) {
    auto next = CoordinationProblem::moved(*cur, w.library, d, poses[i++ & 1], 2, w.scene.get(), {}, CoordinationSettings{});
    moved += next.has_value();
    ++frames;
    if (!next) next = problem(d, poses[(i - 1) & 1]);
    const auto r = local_repair(*next, next->current_assignment());
    benchmark::DoNotOptimize(r.result.conflicts);
    cur = std::move(next);
  }
  st.counters["moved_share"] = frames > 0 ? moved / frames : 0;
  repair_counters(st, *cur, local_repair(*cur, cur->current_assignment()));
}

// The search alone on the same problem (candidates already built).
void BM_RepairMovedSearch(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const CoordinationProblem p = problem(settled(n), actors(0.02));
  const auto a = p.current_assignment();
  RepairResult r;
  for (auto _ : st) {
    r = local_repair(p, a);
    benchmark::DoNotOptimize(r.result.conflicts);
  }
  Counting counting(p);
  (void)local_repair(counting, a);
  counting.report(st);
  repair_counters(st, p, r);
}

// Slave 1 put on a framing whose destination the master sees (hard visibility conflict):
// a repair that has to move it.
std::vector<CoordDrone> slave_in_shot(int n) {
  auto d = settled(n);
  const CoordinationProblem probe = problem(d, actors());
  const auto master = geometry::make_frustum(d[0].model.camera, d[0].master_pose);
  for (int c = 0; c < probe.candidate_count(1); ++c) {
    const Candidate& k = probe.candidate(1, c);
    if (k.valid && !k.collides && master.contains(k.destination)) {
      d[1].framing = k.framing;
      return d;
    }
  }
  throw std::runtime_error("no framing of slave 1 lies in the master's shot");
}

void BM_RepairMasterViewFrame(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const auto d = slave_in_shot(n);
  const auto t = actors();
  for (auto _ : st) {
    const CoordinationProblem p = problem(d, t);
    const auto r = local_repair(p, p.current_assignment());
    benchmark::DoNotOptimize(r.result.conflicts);
  }
  const CoordinationProblem p = problem(d, t);
  repair_counters(st, p, local_repair(p, p.current_assignment()));
}

void BM_RepairMasterViewSearch(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const CoordinationProblem p = problem(slave_in_shot(n), actors());
  const auto a = p.current_assignment();
  RepairResult r;
  for (auto _ : st) {
    r = local_repair(p, a);
    benchmark::DoNotOptimize(r.result.conflicts);
  }
  Counting counting(p);
  (void)local_repair(counting, a);
  counting.report(st);
  repair_counters(st, p, r);
}

// ---------------------------------------------------------------- (3) Director::step

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

// 4 drones: the master frames the two actors (the scenario's two-shot), 3 slaves get
// framings from the library. range(0) = 0: the actors stand still; 1: they walk side by
// side along x at 0.6 m/s (2 cm per 30 Hz frame), turning back every 1.5 m.
// range(1) = 0: synchronous planning (plans and smoothing inside the step); 1: planning on a
// worker thread, and the loop paced at 30 Hz of wall time as an engine's frames are, so plans
// land while the engine thread waits for its next frame (and compete with it for the cores).
void BM_DirectorStep(benchmark::State& st) {
  const bool walking = st.range(0) != 0;
  const bool async = st.range(1) != 0;
  const Studio& w = studio();
  roadmap::Tags tags(w.map);
  const director::World world{w.scene.get(), &w.map, &tags};
  director::Director dir;
  director::DirectorSettings ds;
  ds.synchronous = !async;
  // range(2) = 1: asynchronous paths re-checked every step (path_check_interval 0), to
  // compare with the default interval.
  if (st.range(2) != 0) ds.path_check_interval = 0;
  dir.set_settings(ds);
  dir.set_framing_library(w.library);
  const auto t = actors();
  const director::Id a = dir.add_target({t[0].position, t[0].yaw, Vec3::Zero()});
  const director::Id b = dir.add_target({t[1].position, t[1].yaw, Vec3::Zero()});
  director::DroneSpec spec;
  spec.model = model();
  spec.limits.max_speed = 1.5;
  spec.limits.max_acceleration = 1.0;
  std::vector<director::Id> ids;
  director::DroneState s0;
  s0.position = Vec3(7.0, 1.2, 1.4);
  spec.role = director::Role::Master;
  ids.push_back(dir.add_drone(spec, s0));
  spec.role = director::Role::Slave;
  for (const Vec3& p : kSlaveStarts) {
    s0.position = p;
    ids.push_back(dir.add_drone(spec, s0));
  }
  director::ViewRequest v;
  v.target_count = 2;
  v.targets[0] = a;
  v.targets[1] = b;
  v.screen[0] = {-0.33, 0.1};
  v.screen[1] = {0.33, 0.1};
  v.phi = 0.12;
  v.theta = 0.5;
  dir.request_framing(ids[0], v);

  // Perfect-tracking stand-in for the drones and the motion-capture tracker: each step every
  // drone is reported exactly at the reference its controller was told to track (position,
  // velocity, yaw and gimbal tilt of DroneOutput), level. The step's own work (coordination,
  // tagging, checks, follower, orientation, LQR command) is what is timed, not a simulator.
  std::vector<director::Tracked> tracked;
  const auto track = [&] {
    tracked.clear();
    dir.for_each_drone([&](director::Id id, const director::Drone& d) {
      director::DroneState s;
      s.position = d.out.goal;
      s.velocity = d.out.goal_velocity;
      s.yaw = d.out.goal_yaw;
      s.tilt = d.out.goal_tilt;
      tracked.push_back({id, s});
    });
  };
  const double dt = 1.0 / 30;
  double warm_plan_ms = 0;
  auto next_frame = std::chrono::steady_clock::now();
  const auto pace = [&] {
    if (!async) return;
    next_frame += std::chrono::microseconds(static_cast<int64_t>(dt * 1e6));
    std::this_thread::sleep_until(next_frame);
  };
  for (int k = 0; k < 8 * 30; ++k) {  // 8 s: the slaves reach their framings
    pace();
    dir.step(world, dt, tracked);
    dir.for_each_drone([&](director::Id, const director::Drone& d) { warm_plan_ms += d.out.planning_ms + d.out.smoothing_ms; });
    track();
  }

  // The per-frame orientation solves and static-clearance queries of the timed frames.
  struct Tally {
    double solves = 0, exact = 0, warm = 0, full_new = 0, full_scheduled = 0, full_refused = 0;
    double clearance = 0, refreshes = 0, fallbacks = 0;
  };
  const auto tally = [&dir] {
    Tally t;
    dir.for_each_drone([&](director::Id, const director::Drone& d) {
      for (const auto* m : {&d.camera_memo, &d.goal_memo, &d.asked_memo}) {
        t.solves += m->counts.solves;
        t.exact += m->counts.exact;
        t.warm += m->counts.warm;
        t.full_new += m->counts.full_new;
        t.full_scheduled += m->counts.full_scheduled;
        t.full_refused += m->counts.full_refused;
      }
      t.clearance += d.clearance_cache.stats().queries;
      t.refreshes += d.clearance_cache.stats().refreshes;
      t.fallbacks += d.clearance_cache.stats().fallbacks;
    });
    return t;
  };
  const Tally before = tally();
  double offset = 0, dir_x = 1;
  const double speed = 0.6;
  std::vector<double> frame_ms, frame_cpu_ms, coord_ms;
  double replans = 0, plan_ms = 0, hard = 0;
  for (auto _ : st) {
    if (walking) {
      offset += dir_x * speed * dt;
      if (offset > 1.5 || offset < 0) dir_x = -dir_x;
      const auto p = actors(offset);
      dir.set_target(a, {p[0].position, 0.0, Vec3(dir_x * speed, 0, 0)});
      dir.set_target(b, {p[1].position, 0.0, Vec3(dir_x * speed, 0, 0)});
    }
    st.PauseTiming();
    pace();
    st.ResumeTiming();
    const double c0 = thread_cpu_ms();
    const auto t0 = std::chrono::steady_clock::now();
    dir.step(world, dt, tracked);
    frame_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    frame_cpu_ms.push_back(thread_cpu_ms() - c0);
    coord_ms.push_back(dir.coordination_stats().last_ms);
    dir.for_each_drone([&](director::Id, const director::Drone& d) {
      replans += d.out.replanned;
      plan_ms += d.out.planning_ms + d.out.smoothing_ms;
    });
    hard += dir.coordination_stats().hard_conflicts;
    track();
  }
  const double frames = static_cast<double>(frame_ms.size());
  st.counters["frame_p50_ms"] = percentile(frame_ms, 0.5);
  st.counters["frame_p90_ms"] = percentile(frame_ms, 0.9);
  st.counters["frame_p99_ms"] = percentile(frame_ms, 0.99);
  // The engine thread's own CPU time per step: on a shared, loaded machine the wall-clock
  // tail above is mostly time the thread was preempted, not work the step did.
  st.counters["cpu_p50_ms"] = percentile(frame_cpu_ms, 0.5);
  st.counters["cpu_p99_ms"] = percentile(frame_cpu_ms, 0.99);
  st.counters["cpu_max_ms"] = percentile(frame_cpu_ms, 1.0);
  st.counters["frame_max_ms"] = percentile(frame_ms, 1.0);
  st.counters["coord_p50_ms"] = percentile(coord_ms, 0.5);
  st.counters["replans_per_s"] = frames > 0 ? replans / (frames * dt) : 0;
  st.counters["plan_ms_per_frame"] = frames > 0 ? plan_ms / frames : 0;
  st.counters["hard_per_frame"] = frames > 0 ? hard / frames : 0;
  st.counters["assignments"] = dir.coordination_stats().assignments;
  st.counters["coordinations_moved"] = dir.coordination_stats().moved;
  double framing_slaves = 0;
  dir.for_each_drone([&](director::Id, const director::Drone& d) {
    framing_slaves += d.spec.role == director::Role::Slave && d.out.framing >= 0 && d.mode == director::Mode::Framing;
  });
  st.counters["slaves_framing"] = framing_slaves;
  st.counters["warmup_plan_ms"] = warm_plan_ms;
  const Tally after = tally();
  const double solves = std::max(1.0, after.solves - before.solves);
  st.counters["orient_solves_per_frame"] = frames > 0 ? (after.solves - before.solves) / frames : 0;
  st.counters["orient_exact_share"] = (after.exact - before.exact) / solves;
  st.counters["orient_warm_share"] = (after.warm - before.warm) / solves;
  st.counters["orient_full_new_share"] = (after.full_new - before.full_new) / solves;
  st.counters["orient_full_scheduled_share"] = (after.full_scheduled - before.full_scheduled) / solves;
  st.counters["orient_full_refused_share"] = (after.full_refused - before.full_refused) / solves;
  const double queries = std::max(1.0, after.clearance - before.clearance);
  st.counters["clearance_refresh_share"] = (after.refreshes - before.refreshes) / queries;
  st.counters["clearance_fallback_share"] = (after.fallbacks - before.fallbacks) / queries;
  st.counters["plans_superseded"] = static_cast<double>(dir.planning_stats().superseded);
  st.SetLabel(std::string(walking ? "actors walking 0.6 m/s" : "actors standing") +
              (async ? ", async planning at 30 Hz" : ", synchronous planning") +
              (st.range(2) ? ", path checked every step" : ""));
}

}  // namespace

BENCHMARK(BM_InitialConstruction)->DenseRange(2, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CandidateStages)->DenseRange(0, 5)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_InitialSearch)->DenseRange(2, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InitialAssignment)->DenseRange(2, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InitialConstructionRoadmapCost)->DenseRange(2, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RepairMovedFrame)->DenseRange(2, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RepairMovedUpdate)->DenseRange(2, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RepairMovedSearch)->DenseRange(2, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RepairMasterViewFrame)->DenseRange(2, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RepairMasterViewSearch)->DenseRange(2, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DirectorStep)->Args({0, 0, 0})->Args({1, 0, 0})->Unit(benchmark::kMillisecond);
// 20 s of 30 Hz frames each: enough frames for a p99 (6 above it) in a short run.
BENCHMARK(BM_DirectorStep)->Args({0, 1, 0})->Args({1, 1, 0})->Args({1, 1, 1})->Iterations(600)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
