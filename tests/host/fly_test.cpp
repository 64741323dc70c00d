// Issue 8's last test: a full emulated flight of a sample scenario on loopback, through the
// director. The fleet is built as `dronecine-host fly --emulate` builds it (emulators on the
// scene's fence, links, emulator tracking, the safety supervisor, the FlightSequencer with
// make_director() over ScenarioRun with external drones), but time is a FakeClock stepped
// at the host's 50 Hz, over real UDP sockets on 127.0.0.1, in bounded loops.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sample_scenario.hpp"
#include "dronecine_hw/ardrone_emulator.hpp"
#include "dronecine_hw/clock.hpp"
#include "dronecine_hw/emulator_tracker.hpp"
#include "dronecine_hw/flight_sequencer.hpp"
#include "fly_director.hpp"
#include "run_loop.hpp"

using namespace host;

namespace {

namespace fs = std::filesystem;

constexpr double kPeriod = 1.0 / 50;  // `fly`'s default --rate

using dctest::sample_scenario;

double dist(const Eigen::Vector3d& a, const dc_vec3& b) { return std::hypot(a.x() - b.x, a.y() - b.y, a.z() - b.z); }

// What one drone did while the sequencer was Flying.
struct FlyingTrace {
  int ticks = 0;           // Flying ticks
  int commanded = 0;       // ... in which the director's motion passed the supervisor
  int pitch_saturated = 0; // ... in which the director asked for full pitch
  double first_distance = -1, last_distance = -1, min_distance = INFINITY;  // truth to viewpoint
};

struct EmulatedFlight {
  Scenario sc;
  Context ctx;
  ScenarioRun run;
  hw::SafetyConfig fence;
  hw::FakeClock clock;
  std::vector<std::unique_ptr<hw::ArDroneEmulator>> emulators;
  std::vector<std::unique_ptr<hw::ArDroneLink>> links;
  std::unique_ptr<hw::EmulatorTrackerSource> tracker;
  std::unique_ptr<hw::SafetySupervisor> safety;
  std::unique_ptr<hw::FlightSequencer> seq;
  hw::SequencerConfig cfg;
  std::vector<FlyingTrace> trace;
  std::vector<std::string> phases;  // the phases seen, in order

  // first_order: the emulator's own airframe instead of the simulator's quadrotor.
  EmulatedFlight(const std::string& file, const std::string& tag, double fly_seconds, bool first_order = false)
      : sc(sample_scenario(file, tag)), run(ctx, sc, /*quiet=*/true, /*simulate=*/false), fence(fence_from_scene(ctx)) {
    // As cmd_fly's make_fleet: one emulator per scenario drone, started where `fly --emulate`
    // starts them, each on its own pair of loopback ports.
    std::vector<const hw::ArDroneEmulator*> raw;
    std::vector<hw::ArDroneLink*> lp;
    for (auto& d : run.drones()) d.samples.keep_history();  // the checks below walk every tick
    for (int i = 0; i < static_cast<int>(run.drones().size()); ++i) {
      emulators.push_back(make_emulator(fence, i, first_order));
      links.push_back(std::make_unique<hw::ArDroneLink>(loopback_link(*emulators.back(), drone_limits(run, i, fence, false))));
      raw.push_back(emulators.back().get());
      lp.push_back(links.back().get());
    }
    tracker = std::make_unique<hw::EmulatorTrackerSource>(raw);
    safety = std::make_unique<hw::SafetySupervisor>(fence);
    cfg.fly_duration = fly_seconds;
    seq = std::make_unique<hw::FlightSequencer>(lp, *safety, *tracker, cfg);
    seq->set_director(make_director(run));
    trace.resize(links.size());
  }

  // cmd_fly's loop, on fake time and bounded by the same budget.
  bool fly() {
    const double budget = cfg.connect_timeout + cfg.trim_settle + cfg.takeoff_timeout + cfg.fly_duration + cfg.land_timeout + 5;
    seq->start(clock.now());
    phases.push_back(to_string(seq->phase()));
    for (int i = 0; i < static_cast<int>(budget / kPeriod) && !seq->finished(); ++i) {
      clock.advance(kPeriod);
      const double now = clock.now();
      tracker->poll(now);
      const bool flying_before = seq->phase() == hw::FlightPhase::Flying;
      seq->tick(now);
      for (auto& e : emulators) e->tick(now);
      if (phases.back() != to_string(seq->phase())) phases.push_back(to_string(seq->phase()));
      if (flying_before) observe();
    }
    return seq->finished();
  }

  // After a Flying tick: the director has just recorded one sample per drone.
  void observe() {
    for (std::size_t i = 0; i < trace.size(); ++i) {
      auto& tr = trace[i];
      const auto& samples = run.drones()[i].samples;
      if (samples.empty()) continue;
      ++tr.ticks;
      tr.commanded += seq->commands()[i].has_value();
      tr.pitch_saturated += seq->commands()[i] && std::abs(seq->commands()[i]->pitch) >= 0.999;
      const double d = dist(emulators[i]->truth().position, samples.back().out.viewpoint);
      if (tr.first_distance < 0) tr.first_distance = d;
      tr.last_distance = d;
      tr.min_distance = std::min(tr.min_distance, d);
    }
  }
};

// max_saturated: the largest fraction of Flying ticks a drone may ask for full pitch on.
void expect_clean_flight(EmulatedFlight& f, double max_saturated) {
  ASSERT_TRUE(f.fly()) << "the flight did not finish within the budget";
  std::string seen;
  for (const auto& p : f.phases) seen += p + " ";
  EXPECT_EQ(seen, "connecting trimming taking-off flying landing done ");
  EXPECT_EQ(f.seq->phase(), hw::FlightPhase::Done) << f.seq->error();
  EXPECT_TRUE(f.seq->error().empty()) << f.seq->error();

  // The link's side of the protocol: every emulator saw strictly increasing sequence
  // numbers (the firmware drops any other), nothing malformed, and it is back on the floor.
  for (std::size_t i = 0; i < f.emulators.size(); ++i) {
    const auto& e = *f.emulators[i];
    EXPECT_GT(e.stats().commands, 0) << "drone " << i;
    EXPECT_EQ(e.stats().out_of_sequence, 0) << "drone " << i;
    EXPECT_EQ(e.stats().malformed, 0) << "drone " << i;
    EXPECT_EQ(e.stats().oversized_datagrams, 0) << "drone " << i;
    EXPECT_EQ(e.stats().watchdog_trips, 0) << "drone " << i << ": 50 Hz keeps the COM watchdog quiet";
    EXPECT_TRUE(e.trimmed()) << "drone " << i;
    EXPECT_TRUE(e.truth().on_ground) << "drone " << i;
    EXPECT_FALSE(e.emergency()) << "drone " << i;
    uint32_t last = 0;
    int out_of_order = 0;
    for (const auto& c : e.log()) {
      out_of_order += c.command.seq <= last && c.command.seq != 1;  // 1 resets, as on the drone
      last = c.command.seq;
    }
    EXPECT_EQ(out_of_order, 0) << "drone " << i << ": the emulator's own log";
  }

  // Expected safety events: none. Emulator tracking is perfect and every tick (no staleness),
  // the links never drop, and the director's paths keep the fence's stopping distance (at the
  // scenario's max_speed of 1.5 m/s: 0.45 m of reaction plus 0.56 m of braking) from the walls.
  EXPECT_TRUE(f.seq->safety_events().empty()) << f.seq->safety_events().front();

  // The director flew them: its motion reached the drone on every Flying tick (nothing to
  // filter, see above), its plans were exact (below), and each drone closed on its viewpoint.
  for (std::size_t i = 0; i < f.trace.size(); ++i) {
    const auto& tr = f.trace[i];
    const RunDrone& d = f.run.drones()[i];
    SCOPED_TRACE(d.name);
    ASSERT_GT(tr.ticks, 0);
    EXPECT_NEAR(tr.ticks, f.cfg.fly_duration / kPeriod, 2);
    EXPECT_EQ(tr.commanded, tr.ticks) << "the director's commands reached the drone";
    // default.json's master: 211 of 376 while Flying began with the drone still climbing out
    // of its take-off and the LQR's tilt state was navdata 15 Hz old; 74 with both fixed, 165
    // once the safety layer and the banded smoother merged; 40 since the follower takes the
    // path's bends at the speed max_acceleration allows (it asked for 12 m/s^2 in a 7 cm
    // bend). Most of the rest follows replans whose path leaves at a large angle to the
    // drone's flight (docs/hardware.md, "The pitch saturation").
    std::printf("[ note     ] %s: pitch saturated on %d of %d flying ticks\n", d.name.c_str(), tr.pitch_saturated, tr.ticks);
    EXPECT_LT(tr.pitch_saturated, max_saturated * tr.ticks);
    EXPECT_EQ(static_cast<int>(d.samples.size()), tr.ticks) << "one director sample per Flying tick";
    // Plan statuses. A master plans to the viewpoint its request asks for, in free space:
    // every plan it made is exact. A slave's viewpoint is a library framing the coordinator
    // assigned, and some of those lie where no drone fits (above the ceiling less the drone's
    // radius; in the simulated two_drones run its slave has four "no path" samples too); the
    // slave then holds while the assignment moves on. So for slaves: every path it was given
    // is exact, a failure is only ever the goal's (never an invalid start: the tracked pose
    // after take-off is always free space), the drone is not sent anywhere on a failed plan,
    // and it ends on an exact plan.
    int replans = 0, failed = 0;
    const bool master = d.settings.role == DC_ROLE_MASTER;
    for (const auto& s : d.samples.history()) {
      replans += s.out.replanned;
      if (master) {
        EXPECT_EQ(s.out.plan_status, DC_PLAN_EXACT) << "t=" << s.t << ": " << dc_plan_status_name(s.out.plan_status);
        EXPECT_EQ(s.out.mode, DC_MODE_FRAMING) << "t=" << s.t;
        continue;
      }
      if (s.out.plan_status == DC_PLAN_EXACT) continue;
      ++failed;
      EXPECT_TRUE(s.out.plan_status == DC_PLAN_INVALID_GOAL || s.out.plan_status == DC_PLAN_NO_PATH)
          << "t=" << s.t << ": " << dc_plan_status_name(s.out.plan_status);
      EXPECT_EQ(s.out.replanned, 0) << "t=" << s.t << ": a failed plan is not flown";
    }
    EXPECT_EQ(d.samples.back().out.plan_status, DC_PLAN_EXACT) << "the flight ends on an exact plan";
    if (failed) std::printf("[ note     ] %s (slave): %d of %d samples on a failed plan (goal not plannable)\n", d.name.c_str(), failed, tr.ticks);
    EXPECT_GE(replans, 1);
    // Towards the framing. The emulated drones take off from the fence's corner, 5 to 7 m
    // from where the framings put them, and the viewpoints move with the walking actors
    // (the default master's by about 3 m in 7.5 s). At the scenario's max_speed of 1.5 m/s,
    // accelerating at 1 m/s^2 on a path that keeps clear of the actors, and with a 1 s climb
    // of the emulator's take-off altitude to the viewpoint's, the drones cover 4 to 5 m in
    // 7.5 s: not enough to end within 1 m of a viewpoint that walks away. What the physics
    // allows, with margin, is a clear approach: the distance shrinks by at least a metre.
    std::printf("[ note     ] %s: %.2f m -> %.2f m from its viewpoint (closest %.2f m), %d/%d ticks commanded, %d replans\n", d.name.c_str(),
                tr.first_distance, tr.last_distance, tr.min_distance, tr.commanded, tr.ticks, replans);
    EXPECT_LT(tr.last_distance, tr.first_distance - 1.0)
        << "from " << tr.first_distance << " m to " << tr.last_distance << " m (closest " << tr.min_distance << " m)";
  }
}

}  // namespace

TEST(Fly, DefaultScenarioFliesThroughTheDirectorOnLoopback) {
  // 7.5 s of Flying: the scenario's first request (t = 0) throughout, before its t = 8 one.
  EmulatedFlight f("default.json", "fly", 7.5);
  ASSERT_EQ(f.emulators.size(), 1u);
  expect_clean_flight(f, 1.0 / 8);  // 40 of 376
}

// dc_director_settings.plan_from_motion: every replan's curve starts with the drone's velocity
// and acceleration, so less of the full-tilt braking after replans (40 -> 34 of 376). It was 23
// while re-timing could hand back curves above the limits (or run away to infinite durations,
// failing dc_step); such a start state now falls back to the curve at rest. The drone closes on
// its viewpoint more slowly (4.80 m left, not 3.43; docs/hardware.md, "The pitch saturation").
TEST(Fly, DefaultScenarioFliesFromTheDronesMotion) {
  EmulatedFlight f("default.json", "fly_motion", 7.5);
  dc_director_settings s = dc_default_director_settings();
  ASSERT_EQ(dc_director_get_settings(f.ctx.get(), &s), DC_OK);
  s.plan_from_motion = 1;
  ASSERT_EQ(dc_director_set_settings(f.ctx.get(), &s), DC_OK) << dc_last_error(f.ctx.get());
  expect_clean_flight(f, 1.0 / 10);  // 34 of 376
}

// The emulator's standalone first-order airframe (`fly --emulate --first-order-airframe`).
TEST(Fly, DefaultScenarioFliesOnTheFirstOrderAirframeToo) {
  EmulatedFlight f("default.json", "fly_first_order", 7.5, /*first_order=*/true);
  ASSERT_EQ(f.emulators.size(), 1u);
  expect_clean_flight(f, 1.0 / 8);  // 39 of 376
}

TEST(Fly, TwoDroneScenarioFliesThroughTheDirectorOnLoopback) {
  // 7.5 s of Flying: before the master switch at t = 10.
  EmulatedFlight f("two_drones.json", "fly", 7.5);
  ASSERT_EQ(f.emulators.size(), 2u);
  EXPECT_NE(f.emulators[0]->at_port(), f.emulators[1]->at_port());
  EXPECT_NE(f.emulators[0]->navdata_port(), f.emulators[1]->navdata_port());
  // The master's paths reverse at two replans here (the start links to a portal behind it).
  expect_clean_flight(f, 1.0 / 4);  // cam1 74 of 376
}
