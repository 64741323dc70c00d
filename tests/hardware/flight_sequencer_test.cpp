// The whole fleet flight on loopback: emulators, links, emulator tracking, the safety
// supervisor and the sequencer, all on one fake clock.
#include <gtest/gtest.h>

#include <memory>

#include "dronecine_hw/ardrone_emulator.hpp"
#include "dronecine_hw/clock.hpp"
#include "dronecine_hw/emulator_tracker.hpp"
#include "dronecine_hw/flight_sequencer.hpp"

using namespace dronecine::hw;

namespace {

constexpr double kDt = 0.02;  // the host's 50 Hz loop

SafetyConfig studio_fence() {
  SafetyConfig c;
  c.geofence.min = {0, 0, 0};
  c.geofence.max = {10, 8, 4};
  return c;
}

struct Fleet {
  FakeClock clock;
  std::vector<std::unique_ptr<ArDroneEmulator>> emus;
  std::vector<std::unique_ptr<ArDroneLink>> links;
  std::unique_ptr<EmulatorTrackerSource> tracker;
  SafetySupervisor safety{studio_fence()};
  std::unique_ptr<FlightSequencer> seq;
  bool tracking = true;

  Fleet(int n, SequencerConfig sc) {
    std::vector<const ArDroneEmulator*> raw;
    std::vector<ArDroneLink*> lp;
    for (int i = 0; i < n; ++i) {
      EmulatorConfig ec;
      ec.start_position = {2.0 + 2 * i, 3.0, 0};
      emus.push_back(std::make_unique<ArDroneEmulator>(ec));
      LinkConfig lc;
      lc.drone_ip = lc.local_ip = "127.0.0.1";
      lc.at_port = emus.back()->at_port();
      lc.navdata_port = emus.back()->navdata_port();
      links.push_back(std::make_unique<ArDroneLink>(lc));
      raw.push_back(emus.back().get());
      lp.push_back(links.back().get());
    }
    tracker = std::make_unique<EmulatorTrackerSource>(raw);
    seq = std::make_unique<FlightSequencer>(lp, safety, *tracker, sc);
  }
  bool fly(double max_seconds) {
    seq->start(clock.now());
    return run(max_seconds);
  }
  bool run(double max_seconds) {
    for (int i = 0; i < static_cast<int>(max_seconds / kDt) && !seq->finished(); ++i) {
      clock.advance(kDt);
      if (tracking) tracker->poll(clock.now());
      seq->tick(clock.now());
      for (auto& e : emus) e->tick(clock.now());
    }
    return seq->finished();
  }
};

SequencerConfig short_flight(double seconds) {
  SequencerConfig c;
  c.fly_duration = seconds;
  return c;
}

}  // namespace

TEST(FlightSequencer, TwoDronesTakeOffFlyAndLand) {
  Fleet f(2, short_flight(3.0));
  std::vector<double> seen_t;
  f.seq->set_director([&](double t, const std::vector<DroneView>& drones) {
    seen_t.push_back(t);
    std::vector<std::optional<Motion>> out(drones.size());
    if (t < 1.0) out[0] = Motion{0, -0.4, 0, 0};  // drone 0 forward (+Y), drone 1 hovers
    return out;
  });
  const double y0 = f.emus[0]->truth().position.y(), x1 = f.emus[1]->truth().position.x();
  ASSERT_TRUE(f.fly(40.0));
  EXPECT_EQ(f.seq->phase(), FlightPhase::Done) << f.seq->error();
  EXPECT_TRUE(f.seq->error().empty()) << f.seq->error();
  ASSERT_FALSE(seen_t.empty());
  EXPECT_NEAR(seen_t.back(), 3.0, 2 * kDt);
  for (auto& e : f.emus) {
    EXPECT_TRUE(e->truth().on_ground);
    EXPECT_TRUE(e->trimmed());
    EXPECT_EQ(e->stats().out_of_sequence, 0);
    EXPECT_EQ(e->stats().malformed, 0);
  }
  EXPECT_GT(f.emus[0]->truth().position.y(), y0 + 0.3);
  EXPECT_NEAR(f.emus[1]->truth().position.x(), x1, 0.1) << "the hovering drone stayed put";
  EXPECT_TRUE(f.seq->safety_events().empty()) << f.seq->safety_events().front();
}

TEST(FlightSequencer, LostTrackingHoversThenLands) {
  Fleet f(1, short_flight(10.0));
  f.seq->set_director([](double, const std::vector<DroneView>& d) {
    return std::vector<std::optional<Motion>>(d.size(), Motion{0.2, 0, 0, 0});
  });
  f.seq->start(f.clock.now());
  // Fly until airborne, then stop feeding the tracker.
  for (int i = 0; i < 1000 && f.seq->phase() != FlightPhase::Flying; ++i) {
    f.clock.advance(kDt);
    f.tracker->poll(f.clock.now());
    f.seq->tick(f.clock.now());
    f.emus[0]->tick(f.clock.now());
  }
  ASSERT_EQ(f.seq->phase(), FlightPhase::Flying);
  f.tracking = false;
  for (int i = 0; i < 8; ++i) {  // 160 ms without poses
    f.clock.advance(kDt);
    f.seq->tick(f.clock.now());
    f.emus[0]->tick(f.clock.now());
  }
  EXPECT_EQ(f.seq->decisions()[0].action, SafetyAction::Hover);
  EXPECT_EQ(f.seq->decisions()[0].reason, SafetyReason::TrackingStale);
  EXPECT_FALSE(f.seq->commands()[0]) << "the director's motion must not pass while tracking is stale";
  ASSERT_TRUE(f.run(30.0));
  EXPECT_TRUE(f.emus[0]->truth().on_ground);
  ASSERT_GE(f.seq->safety_events().size(), 2u);
  EXPECT_NE(f.seq->safety_events().back().find("tracking-lost"), std::string::npos) << f.seq->safety_events().back();
}

TEST(FlightSequencer, GeofenceStopsADroneDrivenAtTheWall) {
  Fleet f(1, short_flight(12.0));
  // Full roll right: towards +x, 8 m of room before the fence at x = 10 - 0.3.
  f.seq->set_director([](double, const std::vector<DroneView>& d) {
    return std::vector<std::optional<Motion>>(d.size(), Motion{1.0, 0, 0, 0});
  });
  ASSERT_TRUE(f.fly(60.0));
  EXPECT_LT(f.emus[0]->truth().position.x(), 10.0) << "the drone left the geofence";
  bool fence_event = false;
  for (const auto& e : f.seq->safety_events()) fence_event = fence_event || e.find("fence") != std::string::npos;
  EXPECT_TRUE(fence_event);
}

TEST(FlightSequencer, PanicLandsEveryDrone) {
  Fleet f(2, short_flight(30.0));
  f.seq->start(f.clock.now());
  for (int i = 0; i < 2000 && f.seq->phase() != FlightPhase::Flying; ++i) {
    f.clock.advance(kDt);
    f.tracker->poll(f.clock.now());
    f.seq->tick(f.clock.now());
    for (auto& e : f.emus) e->tick(f.clock.now());
  }
  ASSERT_EQ(f.seq->phase(), FlightPhase::Flying);
  f.seq->panic("operator");
  EXPECT_EQ(f.seq->phase(), FlightPhase::Landing);
  ASSERT_TRUE(f.run(30.0));
  EXPECT_EQ(f.seq->phase(), FlightPhase::Aborted);
  EXPECT_NE(f.seq->error().find("panic"), std::string::npos);
  for (auto& e : f.emus) EXPECT_TRUE(e->truth().on_ground);
}

TEST(FlightSequencer, MissingDroneAbortsWithItsName) {
  FakeClock clock;
  UdpSocket nobody(Endpoint{"127.0.0.1", 0});
  LinkConfig lc;
  lc.drone_ip = lc.local_ip = "127.0.0.1";
  lc.at_port = lc.navdata_port = nobody.local_port();
  lc.connect_timeout = 1.0;
  ArDroneLink link(lc);
  EmulatorTrackerSource tracker({});
  SafetySupervisor safety(studio_fence());
  FlightSequencer seq({&link}, safety, tracker);
  seq.start(0);
  for (int i = 0; i < 200 && !seq.finished(); ++i) {
    clock.advance(kDt);
    seq.tick(clock.now());
    while (nobody.receive()) {
    }
  }
  EXPECT_EQ(seq.phase(), FlightPhase::Aborted);
  EXPECT_NE(seq.error().find("drone 0"), std::string::npos) << seq.error();
}

// The radio drops mid-flight: the link lands the drone, and the flight's record says so.
TEST(FlightSequencer, LinkLossIsASafetyEventAndTheAbortNamesIt) {
  Fleet f(1, short_flight(20.0));
  f.seq->start(f.clock.now());
  for (int i = 0; i < 1000 && f.seq->phase() != FlightPhase::Flying; ++i) {
    f.clock.advance(kDt);
    f.tracker->poll(f.clock.now());
    f.seq->tick(f.clock.now());
    f.emus[0]->tick(f.clock.now());
  }
  ASSERT_EQ(f.seq->phase(), FlightPhase::Flying);
  f.emus[0]->set_radio_silent(true);
  for (int i = 0; i < 100; ++i) {  // 2 s of silence
    f.clock.advance(kDt);
    f.tracker->poll(f.clock.now());
    f.seq->tick(f.clock.now());
    f.emus[0]->tick(f.clock.now());
  }
  f.emus[0]->set_radio_silent(false);
  ASSERT_TRUE(f.run(30.0));
  EXPECT_EQ(f.seq->phase(), FlightPhase::Aborted);
  bool link_event = false;
  for (const auto& e : f.seq->safety_events()) link_event = link_event || e.find("link-lost") != std::string::npos;
  EXPECT_TRUE(link_event) << "no link-lost safety event";
  EXPECT_NE(f.seq->error().find("link lost"), std::string::npos) << f.seq->error();
  EXPECT_TRUE(f.emus[0]->truth().on_ground);
}
