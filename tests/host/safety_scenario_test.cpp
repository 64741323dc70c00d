// The crossing-capsule case of issue 12 as whole scenario runs: a person-sized capsule walks
// at 1.1 m/s straight through the point the drone holds, and through the viewpoint a framing
// drone films from. The drone must see it coming and never be inside its radius; the run's
// safety tally (what report.json and the exit status come from) must say so.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "run_loop.hpp"
#include "safety_report.hpp"

using namespace host;

namespace {

namespace fs = std::filesystem;

Scenario sample(const std::string& name, const std::string& tag) {
  Scenario sc = load_scenario(std::string(DC_SAMPLES_DIR) + "/scenarios/" + name);
  const fs::path dir = fs::temp_directory_path() / ("dronecine_test_" + tag);
  fs::create_directories(dir);
  sc.doc["roadmap"]["cache"] = (dir / "roadmap.dcrm").string();
  return sc;
}

struct Outcome {
  double min_gap = INFINITY;  // m, drone centre to the capsule's surface, from the sim's truth
  int dodging = 0;
  SafetyTally tally;
};

Outcome fly(Scenario& sc) {
  Context ctx;
  ScenarioRun run(ctx, sc, true);
  const auto& o = sc.doc["obstacles"][0];
  const double r = o["radius"].get<double>(), hh = o["half_height"].get<double>();
  const auto& w = o["waypoints"];
  const double x0 = w[1]["p"][0], y = w[1]["p"][1], z = w[1]["p"][2], t0 = w[1]["t"], speed = w[2]["speed"];
  const double x1 = w[2]["p"][0];
  Outcome out;
  while (!run.finished()) {
    run.tick();
    const double t = run.time();
    const double cx = std::min(x1, x0 + std::max(0.0, t - t0) * speed);  // the capsule after this tick
    const auto p = run.drones()[0].quad->state().position;
    const double dz = std::clamp(p.z(), z - hh, z + hh);
    out.min_gap = std::min(out.min_gap, std::sqrt((p.x() - cx) * (p.x() - cx) + (p.y() - y) * (p.y() - y) + (p.z() - dz) * (p.z() - dz)) - r);
    out.dodging += (run.drones()[0].samples.back().out.safety_flags & DC_SAFETY_DODGING) != 0;
  }
  out.tally = tally_safety(run.drones()[0]);  // margin: the default 0.2 m
  return out;
}

}  // namespace

TEST(SafetyScenario, CapsuleThroughTheHoldPointNeverTouches) {
  Scenario sc = sample("crossing_capsule.json", "safety_hold");
  const Outcome o = fly(sc);
  const double radius = 0.35;
  EXPECT_GT(o.dodging, 0) << "the capsule was seen coming";
  EXPECT_GE(o.min_gap, radius) << "inside the drone's radius";
  EXPECT_EQ(o.tally.contact_ticks(), 0);
  EXPECT_GE(o.tally.kind[DC_HAZARD_OBSTACLE].min_clearance, radius);
  EXPECT_LT(o.tally.kind[DC_HAZARD_OBSTACLE].min_clearance, 2.0) << "the capsule did come by";
}

TEST(SafetyScenario, CapsuleThroughTheFramingViewpointNeverTouches) {
  // First find where the framing puts the drone, then send the capsule through that point.
  Scenario probe = sample("crossing_capsule.json", "safety_frame");
  probe.doc["timeline"] = {{{"t", 0.0}, {"drone", "master"},
                            {"framing", {{"targets", {"A", "B"}}, {"phi", 0.2}, {"theta", 0.8}}}}};
  probe.doc["duration"] = 0.1;
  dc_vec3 vp{};
  {
    Context ctx;
    ScenarioRun run(ctx, probe, true);
    run.tick();
    vp = run.drones()[0].samples.back().out.viewpoint;
  }
  Scenario sc = probe;
  sc.doc["duration"] = 16.0;
  sc.doc["drones"][0]["start"] = {vp.x, vp.y - 1.5, vp.z};
  auto& w = sc.doc["obstacles"][0]["waypoints"];
  const double zc = vp.z - 0.5;  // capsule top (zc + 0.9) above the viewpoint
  w[0]["p"] = {1.5, vp.y, zc};
  w[1]["p"] = {1.5, vp.y, zc};
  w[1]["t"] = 6.0;  // the drone has arrived and holds the shot by then
  w[2]["p"] = {12.5, vp.y, zc};
  const Outcome o = fly(sc);
  EXPECT_GT(o.dodging, 0);
  EXPECT_GE(o.min_gap, 0.35);
  EXPECT_EQ(o.tally.contact_ticks(), 0);
}

// Seed 1 episode 0 of `dronecine-host stress` (samples/scenarios/stress_s1_e0.json): a drone
// dodging a crossing capsule flies at 2 m/s towards an actor walking its way. The filter has
// two ways out of a moving hazard (brake against it, step out of its line); while one of them
// dropped the braking condition whenever a closest approach lay ahead, the drone stepped
// sideways too late and went 0.2 m inside its radius. Braking is reachable, stepping aside is
// not: the reachable one is kept and the drone stays out.
TEST(SafetyScenario, StressEpisodeDroneFlyingAtAnActorBrakes) {
  Scenario sc = sample("stress_s1_e0.json", "safety_stress_s1_e0");
  Context ctx;
  ScenarioRun run(ctx, sc, true);
  while (!run.finished()) run.tick();
  const SafetyTally t = tally_safety(run.drones()[0]);  // margin: the default 0.2 m
  EXPECT_EQ(t.contact_ticks(), 0);
  EXPECT_GE(t.kind[DC_HAZARD_TARGET].min_clearance, t.radius);
  // Since 2026-12-25 the dodge point is kept clear of the actors' predictions too, and the drone
  // no longer flies at the actor (1.06 m from it at the closest; this asked for under 0.85 m): the
  // braking rule this scenario came to is tested on its own (tests/safety, FilterWaysOut).
  EXPECT_GE(t.kind[DC_HAZARD_TARGET].min_clearance, t.radius + 0.2) << "outside radius + margin of the actor";
  EXPECT_GT(t.filtered, 0) << "the filter acted";
}

// Two contacts of the 1000-episode stress run of 2026-12-15 (docs/safety.md), both framing
// drones against actors running at them faster than the drone can fly. Before the filter
// modelled the attitude lag from the measured tilt and stepped out of a hazard's line on a held
// command, the drone in each went inside its radius (exit status 3 from `run` on main before
// this change; both reproduce it).
struct StressCase {
  const char* file;
  const char* drone;
};

class StressRegression : public ::testing::TestWithParam<StressCase> {};

TEST_P(StressRegression, ActorRunningAtAFramingDroneNeverTouches) {
  const StressCase c = GetParam();
  const std::string file = c.file;
  Scenario sc = sample(file, "safety_" + file.substr(0, file.find('.')));
  Context ctx;
  ScenarioRun run(ctx, sc, true);
  while (!run.finished()) run.tick();
  bool found = false;
  for (const auto& d : run.drones()) {
    const SafetyTally t = tally_safety(d);
    EXPECT_EQ(t.contact_ticks(), 0) << d.name;
    if (d.name != c.drone) continue;
    found = true;
    EXPECT_GE(t.kind[DC_HAZARD_TARGET].min_clearance, t.radius);
    // Close: within radius + margin + the running actor's standoff (about 0.45 m at 2.5 m/s,
    // docs/safety.md) + 0.3 m; s1 e268's drone now keeps 1.02 m from its actor.
    EXPECT_LT(t.kind[DC_HAZARD_TARGET].min_clearance, t.radius + 0.2 + 0.45 + 0.3) << "the actor did come close";
    EXPECT_GT(t.filtered, 0) << "the filter acted";
  }
  EXPECT_TRUE(found) << c.drone;
}

INSTANTIATE_TEST_SUITE_P(Stress, StressRegression,
                         ::testing::Values(StressCase{"stress_s2_e451.json", "d2"}, StressCase{"stress_s1_e268.json", "d0"}));

// Stress seed 1 episode 351 (docs/safety.md): a box, its top at 1.57 m, crossing at 1.86 m/s
// towards the wall a framing drone hovers 0.8 m from. The way out square to the box's motion
// points into the wall; before the filter was offered the way over the top, the drone was
// pushed along the wall and went 0.145 m inside its radius (`run` exit status 3).
TEST(SafetyScenario, StressEpisodeBoxPinningADroneAgainstAWallIsClimbedOver) {
  Scenario sc = sample("stress_s1_e351.json", "safety_stress_s1_e351");
  Context ctx;
  ScenarioRun run(ctx, sc, true);
  double top_z = 0;
  while (!run.finished()) {
    run.tick();
    top_z = std::max(top_z, run.drones()[0].state.position.z);
  }
  const SafetyTally t = tally_safety(run.drones()[0]);
  EXPECT_EQ(t.contact_ticks(), 0);
  EXPECT_GE(t.kind[DC_HAZARD_OBSTACLE].min_clearance, t.radius + 0.2 - 0.02) << "outside radius + margin, give or take the tracking";
  EXPECT_GE(t.kind[DC_HAZARD_STATIC].min_clearance, t.radius);
  EXPECT_GT(top_z, 1.57 + t.radius) << "it went over the box";
}
