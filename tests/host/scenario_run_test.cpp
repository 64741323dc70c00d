// Whole scenario runs through the public C ABI, as the host flies them: tracking precision,
// determinism, replanning around an obstacle that moves onto the path, and multi-drone runs
// with no hard conflict at any frame (no slave in the master's shot, no two drones touching),
// each checked here independently of the planner and coordinator.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "sample_scenario.hpp"
#include "planning.hpp"
#include "run_loop.hpp"

using namespace host;

namespace {

namespace fs = std::filesystem;

using dctest::sample_scenario;

// Keeps every drone's every sample (the run itself keeps bounded summaries) and runs.
void run_to_end(ScenarioRun& run) {
  for (auto& d : run.drones()) d.samples.keep_history();
  while (!run.finished()) run.tick();
}

struct Track {
  double mean = 0, max = 0;
};
Track tracking(const RunDrone& d) {
  Track t;
  int n = 0;
  for (const auto& s : d.samples.history())
    if (s.tracking_error >= 0) {
      t.mean += s.tracking_error;
      t.max = std::max(t.max, s.tracking_error);
      ++n;
    }
  if (n) t.mean /= n;
  return t;
}

// Is p inside the view frustum of a camera at eye with yaw and tilt (no roll), horizontal
// FOV fov and aspect? Written from the conventions, not with the plugin's frustum code.
bool in_view(const dc_vec3& eye, double yaw, double tilt, double fov, double aspect, const dc_vec3& p) {
  const double cy = std::cos(yaw), sy = std::sin(yaw), ct = std::cos(tilt), st = std::sin(tilt);
  const double fx = -sy * ct, fy = cy * ct, fz = st;  // forward
  const double rx = cy, ry = sy;                        // right (horizontal)
  const double ux = -sy * -st * 0 + (ry * fz), uy = -(rx * fz), uz = rx * fy - ry * fx;  // right x forward
  const double vx = p.x - eye.x, vy = p.y - eye.y, vz = p.z - eye.z;
  const double depth = vx * fx + vy * fy + vz * fz;
  if (depth <= 0.05) return false;
  const double th = std::tan(fov / 2);
  const double x = (vx * rx + vy * ry) / depth / th;
  const double y = (vx * ux + vy * uy + vz * uz) / depth / (th / aspect);
  return std::abs(x) <= 1 && std::abs(y) <= 1;
}

double dist(const dc_vec3& a, const dc_vec3& b) { return std::hypot(a.x - b.x, a.y - b.y, a.z - b.z); }

// --plan-from-motion, planned on the stepping thread so each run is reproducible.
void plan_synchronously_from_motion(Context& ctx) {
  PlanningOption o;
  o.mode = "sync";
  o.from_motion = true;
  apply_planning(ctx, o);
}

}  // namespace

// --planning lockstep: plans on the library's workers (the asynchronous path an engine gets),
// each taken up in the step after it was asked for, so two runs give the same trajectory.
TEST(ScenarioRun, LockstepAsynchronousRunsAreDeterministic) {
  const Scenario sc = sample_scenario("default.json", "default");
  Context ctx1, ctx2;
  PlanningOption lockstep;
  lockstep.mode = "lockstep";
  apply_planning(ctx1, lockstep);
  apply_planning(ctx2, lockstep);
  ScenarioRun a(ctx1, sc, true), b(ctx2, sc, true);
  a.set_lockstep(true);
  b.set_lockstep(true);
  run_to_end(a);
  run_to_end(b);
  EXPECT_EQ(a.trajectory_hash(), b.trajectory_hash());
  int replans = 0;
  for (const auto& s : a.drones().front().samples.history()) replans += s.out.replanned;
  EXPECT_GE(replans, 1) << "the run planned on the workers";
}

TEST(ScenarioRun, DefaultScenarioFollowsWithinThePapersPrecisionAndIsDeterministic) {
  const Scenario sc = sample_scenario("default.json", "default");
  Context ctx1, ctx2;
  ScenarioRun a(ctx1, sc, true), b(ctx2, sc, true);
  run_to_end(a);
  run_to_end(b);
  EXPECT_EQ(a.trajectory_hash(), b.trajectory_hash()) << "same scenario and seed, same trajectory";
  const RunDrone& d = a.drones().front();
  const Track t = tracking(d);
  EXPECT_LT(t.mean, 0.1) << "mean distance to the trajectory";
  EXPECT_LT(t.max, 0.4) << "the paper's real drone stayed under 0.4 m";
  int framed = 0, visible = 0, replans = 0;
  for (const auto& s : d.samples.history()) {
    EXPECT_GT(s.clearance, d.settings.radius - 0.05) << "t=" << s.t;
    if (s.framed) {
      ++framed;
      visible += s.targets_visible == s.out.framed_count;
    }
    replans += s.out.replanned;
  }
  EXPECT_GT(framed, static_cast<int>(d.samples.history().size() * 0.9));
  EXPECT_GT(visible, framed * 0.95) << "both actors on screen and unoccluded";
  EXPECT_GE(replans, 3) << "three requests, and the actors walk";
}

// The actors walk, so the director replans every half second while the drone flies. A
// replan whose new curve leaves in the direction the drone is already flying must not brake
// it: the follower takes up the drone's speed along the curve (it used to start at rest,
// which cost up to 40% of the speed at each replan).
void expect_replans_keep_the_speed(const Scenario& sc) {
  Context ctx;
  ScenarioRun run(ctx, sc, true);
  run_to_end(run);
  dc_director_settings ds = dc_default_director_settings();
  ASSERT_EQ(dc_director_get_settings(ctx.get(), &ds), DC_OK);
  const RunDrone& d = run.drones().front();
  const auto speed = [](const Sample& s) { return std::hypot(s.state.velocity.x, s.state.velocity.y, s.state.velocity.z); };
  int checked = 0;
  size_t curve = 0;
  const std::vector<Sample>& samples = d.samples.history();
  for (size_t i = 0; i < samples.size(); ++i) {
    if (!samples[i].out.replanned) continue;
    const std::vector<dc_vec3>& c = d.curves.at(curve++);
    const Sample& s = samples[i];
    const double v = speed(s);
    if (v < 0.3 || c.size() < 10) continue;
    // Direction of the new curve's start (it starts at rest: take a point ~3% along).
    const dc_vec3 a = c.front(), b = c[c.size() / 30];
    const double len = dist(a, b);
    if (len < 1e-6) continue;
    const double cos_turn = ((b.x - a.x) * s.state.velocity.x + (b.y - a.y) * s.state.velocity.y +
                             (b.z - a.z) * s.state.velocity.z) / (len * v);
    if (cos_turn < std::cos(30 * M_PI / 180)) continue;  // a real change of direction may slow it
    double lowest = v;
    bool safety_acted = false;  // braking for an obstacle is the safety layer's job, not a replan's
    for (size_t j = i; j < samples.size() && samples[j].t < s.t + 0.5; ++j) {
      lowest = std::min(lowest, speed(samples[j]));
      safety_acted |= samples[j].out.safety_flags != 0;
    }
    if (safety_acted) continue;
    // A drone above the framing cruise speed (catching up with its goal) is slowed to it by the
    // follower on any curve, replanned or not: the replan must keep min(v, cruise). Measured
    // lowest ratio 0.90 (t = 13.2 s); issue 17's 0.6 bound was the 1.27 m/s catch-up at 9.5 s.
    const double cruise = ds.framing_speed_fraction * d.settings.max_speed;
    EXPECT_GT(lowest, 0.85 * std::min(v, cruise)) << "replan at t=" << s.t << ": " << v << " m/s dropped to " << lowest;
    ++checked;
  }
  EXPECT_GE(checked, 3) << "the scenario replans in flight along the way it flies";
}

TEST(ScenarioRun, AReplanInFlightKeepsTheSpeed) { expect_replans_keep_the_speed(sample_scenario("default.json", "replan_speed")); }

// With anticipation (2 s) and roll-aware viewpoints (view_tolerance 0.3), the opt-in held
// framing configuration: the goal's horizon used to be re-derived at every replan (arrival time
// then, minus the time since), so each replan moved the goal by the walkers' speed times the
// change and the new curve turned: a replan's speed fell from 0.99 to 0.56 m/s. The horizon
// now follows the arrival estimate at a bounded rate (anticipation.cpp).
TEST(ScenarioRun, AReplanInFlightKeepsTheSpeedWithAnticipation) {
  Scenario sc = sample_scenario("default.json", "replan_speed_anticipation");
  sc.doc["director"]["anticipation_horizon"] = 2.0;
  int framings = 0;
  for (auto& e : sc.doc["timeline"])
    if (e.contains("framing")) {
      e["framing"]["view_tolerance"] = 0.3;
      ++framings;
    }
  ASSERT_GE(framings, 2);
  expect_replans_keep_the_speed(sc);
}

// dc_director_settings.plan_from_motion (host --plan-from-motion): each replan in flight
// starts its curve with the drone's velocity, so the new curve leaves the way the drone flies
// (at rest it may leave at any angle: 58-169 degrees in the emulated flight) and the drone
// tracks it closely: mean 0.067 -> 0.018 m, max 0.30 -> 0.23 m in this run. Where that curve's
// turn would leave free space the plan starts at rest; nothing comes closer than the radius.
TEST(ScenarioRun, ReplansFromTheDronesMotionLeaveAlongItsVelocity) {
  const Scenario sc = sample_scenario("default.json", "from_motion");
  Context ctx;
  plan_synchronously_from_motion(ctx);
  ScenarioRun run(ctx, sc, true);
  run_to_end(run);
  const RunDrone& d = run.drones().front();
  const std::vector<Sample>& samples = d.samples.history();
  int in_flight = 0, at_rest = 0;
  size_t curve = 0;
  for (const Sample& s : samples) {
    EXPECT_GT(s.clearance, d.settings.radius - 0.05) << "t=" << s.t;
    if (!s.out.replanned) continue;
    const std::vector<dc_vec3>& c = d.curves.at(curve++);
    const double v = std::hypot(s.state.velocity.x, s.state.velocity.y, s.state.velocity.z);
    if (v < 0.3 || c.size() < 3) continue;
    const dc_vec3 a = c[0], b = c[2];
    const double len = dist(a, b);
    ++in_flight;
    if (len < 1e-3) {  // started at rest: its first segments would have left free space
      ++at_rest;
      continue;
    }
    const double cos_turn =
        ((b.x - a.x) * s.state.velocity.x + (b.y - a.y) * s.state.velocity.y + (b.z - a.z) * s.state.velocity.z) / (len * v);
    EXPECT_GT(cos_turn, std::cos(5 * M_PI / 180)) << "replan at t=" << s.t << " leaves " << std::acos(std::min(1.0, cos_turn)) * 180 / M_PI << " deg off";
  }
  EXPECT_GE(in_flight, 10) << "the scenario replans in flight";
  // Three replans (10.3-11.3 s, while the capsule crosses) start at rest: the first segments
  // of their curve from the motion did not stay clear.
  EXPECT_LE(at_rest, 3);
  const Track t = tracking(d);
  EXPECT_LT(t.mean, 0.035);
  EXPECT_LT(t.max, 0.25);
}

// four_drones.json from the drones' motion: a start state once made the durations re-timing
// settled on singular for the C4 system, and dc_step failed with DC_ERROR_DEGENERATE at
// about 6 s. That plan now falls back to the curve at rest; the run ends and no drone is ever
// inside its radius.
TEST(ScenarioRun, FourDronesFromTheirMotionRunToTheEnd) {
  const Scenario sc = sample_scenario("four_drones.json", "from_motion4");
  Context ctx;
  plan_synchronously_from_motion(ctx);
  ScenarioRun run(ctx, sc, true);
  ASSERT_NO_THROW(run_to_end(run));
  for (const RunDrone& d : run.drones())
    for (const Sample& s : d.samples.history()) ASSERT_GT(s.clearance, d.settings.radius) << d.name << " t=" << s.t;
}

TEST(ScenarioRun, ReplansAroundAnObstacleThatMovesOntoThePath) {
  Scenario sc = sample_scenario("default.json", "obstacle");
  auto& doc = sc.doc;
  doc["duration"] = 16.0;
  doc["targets"] = nlohmann::json::parse(R"([
    {"name": "A", "waypoints": [{"p": [6.0, 10.0, 1.6], "t": 0}]},
    {"name": "B", "waypoints": [{"p": [8.0, 10.0, 1.6], "t": 0}]}])");
  doc["drones"][0]["start"] = {7.0, 1.0, 1.6};
  // The viewpoint is straight ahead (+Y); from 0.5 s a 0.7 m ball rolls onto the line
  // between and stops there at 2.5 s, ahead of the drone.
  doc["obstacles"] = nlohmann::json::parse(R"([{"shape": "sphere", "radius": 0.7, "waypoints": [
    {"p": [2.0, 4.5, 1.6], "t": 0}, {"p": [2.0, 4.5, 1.6], "t": 0.5}, {"p": [7.0, 4.5, 1.6], "t": 2.5}]}])");
  doc["timeline"] = nlohmann::json::parse(R"([{"t": 0, "drone": "master",
    "framing": {"targets": ["A", "B"], "phi": 0.1, "theta": 0.5}}])");
  doc["shots"] = nlohmann::json::array();
  Context ctx;
  ScenarioRun run(ctx, sc, true);
  int replans_after = 0;
  double closest = INFINITY;
  while (!run.finished()) {
    run.tick();
    const Sample& s = run.drones().front().samples.back();
    if (s.t > 0.5) replans_after += s.out.replanned;
    const double t = std::min(s.t, 2.5);
    const double bx = t <= 0.5 ? 2.0 : 2.0 + 5.0 * (t - 0.5) / 2.0;
    closest = std::min(closest, dist(s.state.position, {bx, 4.5, 1.6}) - 0.7);
  }
  EXPECT_GE(replans_after, 1) << "the path through the ball's new place is replanned";
  EXPECT_GT(closest, 0.25) << "the drone never touches the ball";
  const Sample& last = run.drones().front().samples.back();
  EXPECT_LT(dist(last.state.position, last.out.viewpoint), 0.5) << "and still reaches the shot";
}

class MultiDrone : public ::testing::TestWithParam<const char*> {};

// A master switch (the scenarios make one at 10 s) can find a slave inside the new master's
// shot, and no drone leaves a shot instantly: such a slave must be out of it within
// kLeaveShot, by the nearest side; outside those windows no slave is ever in the shot.
TEST_P(MultiDrone, NoHardConflictAtAnyFrame) {
  constexpr double kLeaveShot = 2.5;  // s
  const Scenario sc = sample_scenario(GetParam(), std::string("multi_") + GetParam());
  Context ctx;
  ScenarioRun run(ctx, sc, true);
  int checked = 0, in_shot = 0, too_close = 0, switches = 0, leaving = 0;
  double min_pair = INFINITY, switched_at = -INFINITY, last_in_shot = -INFINITY;
  int last_master = -1;
  while (!run.finished()) {
    run.tick();
    auto& drones = run.drones();
    // Pairwise distance is a hard constraint at every tick, transit included.
    for (size_t i = 0; i < drones.size(); ++i)
      for (size_t j = i + 1; j < drones.size(); ++j) {
        const double dd = dist(drones[i].samples.back().state.position, drones[j].samples.back().state.position);
        min_pair = std::min(min_pair, dd);
        too_close += dd < drones[i].settings.radius + drones[j].settings.radius;
      }
    int master = -1;
    for (size_t i = 0; i < drones.size(); ++i)
      if (drones[i].samples.back().out.role == DC_ROLE_MASTER) master = static_cast<int>(i);
    ASSERT_GE(master, 0);
    const Sample& m = drones[master].samples.back();
    if (last_master >= 0 && master != last_master) switched_at = m.t, ++switches;
    last_master = master;
    for (size_t i = 0; i < drones.size(); ++i) {
      if (static_cast<int>(i) == master) continue;
      ++checked;
      const bool seen = in_view(m.state.position, m.state.yaw, m.gimbal_tilt, drones[master].settings.fov_h,
                                drones[master].settings.aspect, drones[i].samples.back().state.position);
      if (!seen) continue;
      if (m.t - switched_at <= kLeaveShot) {
        ++leaving;
        last_in_shot = std::max(last_in_shot, m.t - switched_at);
      } else {
        ++in_shot;
      }
    }
  }
  EXPECT_GT(checked, 0);
  EXPECT_EQ(too_close, 0) << "closest pair " << min_pair << " m";
  EXPECT_EQ(in_shot, 0) << "slave seen by the master in " << in_shot << " of " << checked << " checks";
  if (leaving > 0) {
    std::printf("%s: a slave was in the new master's shot for %.2f s after the switch\n", GetParam(), last_in_shot);
    EXPECT_GE(switches, 1) << "only a switch may put a slave in the shot";
  }
}
INSTANTIATE_TEST_SUITE_P(Scenarios, MultiDrone, ::testing::Values("two_drones.json", "three_drones.json", "four_drones.json"));

// Anticipation from a scenario (docs/host.md): director.anticipation_horizon reaches the
// library, a value outside [0, 10] s is refused naming the key, and where the actors run
// faster than the drone flies (run_stop_turn: 2.5 and 2.0 m/s, the drone 1.5 m/s) the
// director reports the viewpoint outpacing the drone and the run counts it.
TEST(ScenarioRun, AnticipationFromTheScenarioAndAViewpointFasterThanTheDrone) {
  Scenario sc = sample_scenario("run_stop_turn.json", "anticipation");
  sc.doc["duration"] = 6.0;
  sc.doc["director"] = {{"anticipation_horizon", 2.0}};
  {
    Scenario bad = sc;
    bad.doc["director"]["anticipation_horizon"] = 11.0;
    Context ctx;
    try {
      ScenarioRun run(ctx, bad, true);
      ADD_FAILURE() << "an 11 s horizon was accepted";
    } catch (const HostError& e) {
      EXPECT_NE(std::string(e.what()).find("anticipation_horizon"), std::string::npos) << e.what();
    }
  }
  Context ctx;
  ScenarioRun run(ctx, sc, true);
  dc_director_settings s = dc_default_director_settings();
  ASSERT_EQ(dc_director_get_settings(ctx.get(), &s), DC_OK);
  EXPECT_DOUBLE_EQ(s.anticipation_horizon, 2.0);
  run_to_end(run);
  const RunDrone& d = run.drones().front();
  double fastest = 0;
  for (const Sample& x : d.samples.history()) fastest = std::max(fastest, x.out.viewpoint_speed);
  EXPECT_GT(fastest, d.settings.max_speed) << "the runners move the viewpoint faster than the drone";
  EXPECT_GT(d.outpaced_s, kOutpacedWarnTime);
}
