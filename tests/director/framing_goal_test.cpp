// Roll-aware viewpoints, feasibility and anticipation in the director (issue 13).
#include <gtest/gtest.h>

#include "test_rng.hpp"

#include <random>

#include "director/director.hpp"
#include "director/framing_goal.hpp"
#include "orientation/feasible_orientation.hpp"
#include "scene/scene.hpp"
#include "scene/triangle_mesh.hpp"
#include "toric/drone_toric_space.hpp"
#include "toric/toric_surface.hpp"

using namespace dronecine;
using namespace dronecine::director;
using geometry::CameraModel;
using geometry::TiltInterval;

namespace {


double zero_roll_error(const toric::TwoTargets& t, double alpha, double phi, double theta, const Vec2 screen[2],
                       const CameraModel& cam, const TiltInterval& tilt) {
  const Vec3 eye = toric::dts_to_world(t, {alpha, phi, theta});
  const Vec3 pts[2] = {t.a, t.b};
  return orientation::solve_orientation(eye, pts, {screen, 2}, cam, tilt).mean_screen_error;
}

}  // namespace

// Random studio-like compositions: the chosen view (inside the tolerance) never has a larger
// violation than the asked one, and when its violation is ~0 the exact solver places both
// targets there.
TEST(RollAwareView, RealisesTheCompositionWithinTheTolerance) {
  Rng r(5);
  CameraModel cam;
  cam.fov_h = 78 * geometry::kPi / 180;
  const TiltInterval tilt{-0.52, 0.17};
  int improved = 0, exact = 0, n = 0;
  for (int i = 0; i < 300; ++i) {
    toric::TwoTargets t{Vec3(r.uni(3, 6), r.uni(4, 7), r.uni(1.5, 1.8)), Vec3(r.uni(7, 10), r.uni(4, 7), r.uni(1.5, 1.8)), 1.2};
    const Vec2 screen[2] = {Vec2(r.uni(-0.5, -0.2), r.uni(-0.2, 0.2)), Vec2(r.uni(0.2, 0.5), r.uni(-0.2, 0.2))};
    const double alpha = toric::alpha_from_screen(screen[0], screen[1], cam.fov_h, cam.aspect);
    if (alpha >= toric::max_alpha(t)) continue;
    const double phi = r.uni(-0.1, 0.3), theta = r.uni(0.3, 0.8), tol = 0.3;
    const ZeroRollView v = roll_aware_view(t, alpha, phi, theta, tol, screen, cam, tilt, nullptr);
    ++n;
    EXPECT_LE(std::hypot(v.phi - phi, v.theta - theta), tol + 1e-9);
    EXPECT_GE(v.theta, 0.0) << "theta keeps its side";
    const double before = zero_roll_error(t, alpha, phi, theta, screen, cam, tilt);
    const double after = zero_roll_error(t, alpha, v.phi, v.theta, screen, cam, tilt);
    // The search minimises the violation, not the screen error (the director compares the
    // two views' errors before it takes one: update_framing_goal).
    EXPECT_LE(v.violation, zero_roll_violation(t, alpha, phi, theta, screen, cam, tilt) + 1e-12) << "case " << i;
    if (v.violation < 1e-6) {
      EXPECT_LT(after, 1e-5) << "case " << i;
      ++exact;
    }
    improved += after < before - 1e-3;
    // Zero tolerance is the paper's viewpoint.
    const ZeroRollView same = roll_aware_view(t, alpha, phi, theta, 0.0, screen, cam, tilt, nullptr);
    EXPECT_EQ(same.phi, phi);
    EXPECT_EQ(same.theta, theta);
  }
  EXPECT_GT(n, 200);
  EXPECT_GT(exact, n / 2) << "most studio compositions are realisable within 0.3";
  EXPECT_GT(improved, n / 4);
}

namespace {

// The director owns worker threads, so it is set up in place.
void studio(Director& d, Id& drone, Id& a, Id& b, double tilt_min = -0.52, double tilt_max = 0.17) {
  DroneSpec spec;
  spec.model.camera.fov_h = 78 * geometry::kPi / 180;
  spec.model.tilt = {tilt_min, tilt_max};
  spec.model.safety_distance = 1.2;
  DroneState s;
  s.position = Vec3(7, 1.2, 1.4);
  drone = d.add_drone(spec, s);
  a = d.add_target({Vec3(6, 6.6, 1.7), 0, Vec3::Zero()});
  b = d.add_target({Vec3(8.2, 6.8, 1.6), 0, Vec3::Zero()});
}

}  // namespace

// The request that default.json makes at t = 8 (A above B) is realised with zero roll once the
// viewpoint may move, and reported infeasible when it may not.
TEST(Feasibility, ReportedAtRequestTime) {
  Id drone, a, b;
  Director d;
  studio(d, drone, a, b);
  ViewRequest v;
  v.targets[0] = a;
  v.targets[1] = b;
  v.screen[0] = Vec2(-0.4, 0.15);
  v.screen[1] = Vec2(0.3, 0.05);
  v.phi = 0.2;
  v.theta = 0.8;
  v.view_tolerance = 0;
  d.request_framing(drone, v);
  const double fixed_residual = d.drone(drone).out.framing_best_residual;
  v.view_tolerance = 0.3;
  d.request_framing(drone, v);
  const double moved_residual = d.drone(drone).out.framing_best_residual;
  EXPECT_LT(moved_residual, fixed_residual);
  EXPECT_TRUE(d.drone(drone).out.framing_feasible);
  // A fixed camera level with the drone cannot put two targets at different heights on the
  // same screen row from everywhere: asking the impossible is said, not hidden.
  Id drone2, a2, b2;
  Director fixed;
  studio(fixed, drone2, a2, b2, 0, 0);
  ViewRequest w = v;
  w.targets[0] = a2;
  w.targets[1] = b2;
  w.screen[0] = Vec2(-0.3, 0.9);
  w.screen[1] = Vec2(0.3, -0.9);
  w.view_tolerance = 0.05;
  fixed.request_framing(drone2, w);
  EXPECT_FALSE(fixed.drone(drone2).out.framing_feasible);
  EXPECT_GT(fixed.drone(drone2).out.framing_best_residual, kFeasibleResidual);
}

// Targets walking at constant velocity: the viewpoint predicted over a horizon is the current
// one moved by about velocity x horizon, and a target set with zero velocity gets one
// estimated from its poses.
TEST(Anticipation, PredictsAndEstimates) {
  Id drone, a, b;
  Director d;
  studio(d, drone, a, b);
  ViewRequest v;
  v.targets[0] = a;
  v.targets[1] = b;
  d.request_framing(drone, v);
  const Vec3 vel(0.8, 0.2, 0);
  Vec3 pa(6, 6.6, 1.7), pb(8.2, 6.8, 1.6);
  const double dt = 1.0 / 30;
  for (int k = 0; k < 60; ++k) {
    pa += vel * dt;
    pb += vel * dt;
    d.set_target(a, {pa, 0, Vec3::Zero()});  // velocity not given: estimated
    d.set_target(b, {pb, 0, vel});
    d.step(World{}, dt, {});
  }
  EXPECT_NEAR((d.target_velocity(a) - vel).norm(), 0.0, 0.02);
  EXPECT_EQ(d.target_velocity(b), vel);
  const Vec3 now = d.viewpoint(d.drone(drone)), ahead = d.viewpoint(d.drone(drone), 1.0);
  EXPECT_NEAR((ahead - now - vel).norm(), 0.0, 0.05);
  EXPECT_NEAR((d.viewpoint_velocity(d.drone(drone)) - vel).norm(), 0.0, 0.05);
}

namespace {

// Walks both targets at vel for n frames, the drone standing where studio() put it.
void walk(Director& d, Id a, Id b, const Vec3& vel, int n, const World& w = World{}) {
  Vec3 pa = d.target(a).position, pb = d.target(b).position;
  const double dt = 1.0 / 30;
  for (int k = 0; k < n; ++k) {
    pa += vel * dt;
    pb += vel * dt;
    d.set_target(a, {pa, 0, vel});
    d.set_target(b, {pb, 0, vel});
    d.step(w, dt, {});
  }
}

void anticipate(Director& d, double horizon) {
  DirectorSettings s = d.settings();
  s.anticipation_horizon = horizon;
  d.set_settings(s);
}

}  // namespace

// The horizon is the time the drone needs to meet its viewpoint: walkers it can catch are
// anticipated, runners faster than it even at its top speed are not (the goal 2 s ahead of
// them was never reached: run_stop_turn's master held 5% of its ticks within 0.1).
TEST(Anticipation, HorizonFallsToZeroForTargetsTheDroneCannotCatch) {
  // A fresh studio, anticipation 2 s, the two actors framed and walked at `velocity` for 60 steps.
  const auto framed_walk = [](Director& d, Id& drone, const Vec3& velocity) {
    Id a, b;
    studio(d, drone, a, b);
    anticipate(d, 2);
    ViewRequest v;
    v.view_tolerance = 0;
    v.targets[0] = a;
    v.targets[1] = b;
    d.request_framing(drone, v);
    walk(d, a, b, velocity, 60);
  };
  {
    Id drone;
    Director d;
    framed_walk(d, drone, Vec3(0.5, 0, 0));
    EXPECT_GT(d.drone(drone).horizon, 1.0) << "walkers at 0.5 m/s, the drone 5 m away at 1.2 m/s cruise";
  }
  {
    Id drone;
    Director d;
    framed_walk(d, drone, Vec3(0, 4, 0));  // away from the drone at twice its top speed
    EXPECT_EQ(d.drone(drone).horizon, 0.0);
    const Drone& dr = d.drone(drone);
    EXPECT_LT((dr.out.viewpoint - d.viewpoint(dr, 0)).norm(), 1e-9) << "the goal is where they are";
  }
}

// Targets walking at a wall: the viewpoint predicted 2 s ahead lies beyond the flight volume,
// where no plan can end (Fly.TwoDroneScenario... planned to an invalid goal). The horizon is
// shortened so the goal stays where the drone fits.
TEST(Anticipation, PredictedGoalStaysInsideTheFlightVolume) {
  // A floor slab x, y in [0, 14], the flight volume above it up to 3 m.
  const double xyz[] = {0, 0, -0.1, 14, 0, -0.1, 14, 14, -0.1, 0, 14, -0.1, 0, 0, 0, 14, 0, 0, 14, 14, 0, 0, 14, 0};
  const int32_t tri[] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                         1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
  scene::SceneSettings ss;
  ss.floor_z = 0;
  ss.ceiling_z = 3;
  const scene::Scene sc(scene::mesh_from_arrays(xyz, 8, tri, 12, ss.import), ss);
  World w;
  w.scene = &sc;
  Id drone, a, b;
  Director d;
  studio(d, drone, a, b);
  anticipate(d, 2);
  ViewRequest v;
  v.targets[0] = a;
  v.targets[1] = b;
  v.view_tolerance = 0;
  d.request_framing(drone, v);
  // Towards the drone's side wall (y = 0) at 1 m/s: the viewpoint, on the drone's side of the
  // pair, would leave the volume within the horizon.
  walk(d, a, b, Vec3(0, -1, 0), 45, w);
  const Drone& dr = d.drone(drone);
  const double radius = dr.spec.radius;
  ASSERT_TRUE(sc.sphere_collides(d.viewpoint(dr, 2.0), radius)) << "the test's walk puts the 2 s prediction outside";
  EXPECT_FALSE(sc.sphere_collides(dr.out.viewpoint, radius)) << "goal " << dr.out.viewpoint.transpose();
  EXPECT_GT(dr.horizon, 0.0) << "shortened, not dropped";
  EXPECT_LT(dr.horizon, 2.0);
}

// Where the composition cannot be realised exactly within the tolerance, the least-residual
// search never ends worse than the view it started from and stays inside the disc.
TEST(LeastResidualView, NeverWorseThanItsStart) {
  Rng r(11);
  CameraModel cam;
  cam.fov_h = 78 * geometry::kPi / 180;
  const TiltInterval tilt{-0.52, 0.17};
  int better = 0, n = 0;
  for (int i = 0; i < 40; ++i) {
    toric::TwoTargets t{Vec3(r.uni(3, 6), r.uni(4, 7), r.uni(1.5, 1.8)), Vec3(r.uni(7, 10), r.uni(4, 7), r.uni(1.5, 1.8)), 1.2};
    // A above B by a lot: mostly not realisable with zero roll.
    const Vec2 screen[2] = {Vec2(r.uni(-0.5, -0.3), r.uni(0.3, 0.5)), Vec2(r.uni(0.2, 0.4), r.uni(-0.4, -0.2))};
    const double alpha = toric::alpha_from_screen(screen[0], screen[1], cam.fov_h, cam.aspect);
    if (alpha >= toric::max_alpha(t)) continue;
    const double phi = r.uni(0.0, 0.3), theta = r.uni(0.3, 0.8), tol = 0.3;
    const double start = zero_roll_error(t, alpha, phi, theta, screen, cam, tilt);
    const ZeroRollView v = least_residual_view(t, alpha, phi, theta, tol, screen, cam, tilt, Vec2(phi, theta), 0.08, 60);
    ++n;
    EXPECT_TRUE(v.by_residual);
    EXPECT_LE(std::hypot(v.phi - phi, v.theta - theta), tol + 1e-9);
    EXPECT_NEAR(v.residual, zero_roll_error(t, alpha, v.phi, v.theta, screen, cam, tilt), 1e-9);
    EXPECT_LE(v.residual, start + 1e-9) << "case " << i;
    better += v.residual < start - 0.005;
  }
  EXPECT_GT(n, 20);
  EXPECT_GT(better, n / 3) << "moving the viewpoint pays off for most such requests";
}

// The director's per-frame orientation (warm-started, full search every 15 frames): a drone
// held off its viewpoint while the pair walks gets the same camera error as a full solve
// would give, within the warm start's slack.
TEST(PerFrameOrientation, WarmStartMatchesFullSearch) {
  Id drone, a, b;
  Director d;
  studio(d, drone, a, b);
  ViewRequest v;
  v.targets[0] = a;
  v.targets[1] = b;
  v.screen[0] = Vec2(-0.4, 0.15);
  v.screen[1] = Vec2(0.3, 0.05);
  d.request_framing(drone, v);
  Vec3 pa(6, 6.6, 1.7), pb(8.2, 6.8, 1.6);
  const double dt = 1.0 / 30;
  double worst = 0;
  for (int k = 0; k < 90; ++k) {
    pa += Vec3(0.9, 0.3, 0) * dt;
    pb += Vec3(0.5, -0.2, 0) * dt;
    d.set_target(a, {pa, 0, Vec3::Zero()});
    d.set_target(b, {pb, 0, Vec3::Zero()});
    Tracked tr;
    tr.id = drone;
    tr.state.position = Vec3(7 + 0.01 * k, 1.2, 1.4);  // the drone does not move where it is told
    d.step(World{}, dt, {tr});
    const auto& o = d.drone(drone).out;
    const Vec3 pts[2] = {pa, pb};
    const DroneSpec& spec = d.drone(drone).spec;
    const double full = orientation::solve_orientation(tr.state.position, pts, {v.screen, 2}, spec.model.camera, spec.model.tilt)
                            .mean_screen_error;
    worst = std::max(worst, o.orientation_residual - full);
  }
  EXPECT_LE(worst, orientation::kWarmErrorSlack + 1e-9);
}
