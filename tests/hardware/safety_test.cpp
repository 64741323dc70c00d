#include <gtest/gtest.h>

#include <cmath>

#include "dronecine_hw/clock.hpp"
#include "dronecine_hw/safety.hpp"

using namespace dronecine::hw;

namespace {

SafetyConfig studio() {
  SafetyConfig c;
  c.geofence.min = {0, 0, 0};
  c.geofence.max = {10, 8, 4};
  c.fence_margin = 0.3;
  return c;
}

DroneObservation obs_at(double x, double y, double z, double t, Eigen::Vector3d v = Eigen::Vector3d::Zero()) {
  DroneObservation o;
  o.position = {x, y, z};
  o.velocity = v;
  o.last_pose_time = t;
  return o;
}

}  // namespace

TEST(Safety, InsideTheFenceWithFreshTrackingPasses) {
  SafetySupervisor s(studio());
  const auto d = s.check(0, obs_at(5, 4, 1.5, 1.0), 1.0);
  EXPECT_EQ(d.action, SafetyAction::Pass);
}

TEST(Safety, PredictedBreachHovers) {
  SafetySupervisor s(studio());
  // 1 m from the +x wall, flying at it at 2 m/s: in 0.5 s it would be past the margin.
  const auto d = s.check(0, obs_at(9.0, 4, 1.5, 1.0, {2, 0, 0}), 1.0);
  EXPECT_EQ(d.action, SafetyAction::Hover);
  EXPECT_EQ(d.reason, SafetyReason::PredictedFenceBreach);
  // Flying away from the same wall is fine.
  EXPECT_EQ(s.check(0, obs_at(9.0, 4, 1.5, 1.01, {-2, 0, 0}), 1.01).action, SafetyAction::Pass);
}

TEST(Safety, MarginHoversThenLandsIfItStaysThere) {
  SafetySupervisor s(studio());
  FakeClock clock(2.0);
  auto d = s.check(0, obs_at(5, 7.85, 1.5, clock.now()), clock.now());
  EXPECT_EQ(d.action, SafetyAction::Hover);
  EXPECT_EQ(d.reason, SafetyReason::FenceMargin);
  clock.advance(0.9);
  EXPECT_EQ(s.check(0, obs_at(5, 7.85, 1.5, clock.now()), clock.now()).action, SafetyAction::Hover);
  clock.advance(0.2);
  d = s.check(0, obs_at(5, 7.85, 1.5, clock.now()), clock.now());
  EXPECT_EQ(d.action, SafetyAction::Land);
  // Latched: back in the middle it still lands.
  clock.advance(0.1);
  EXPECT_EQ(s.check(0, obs_at(5, 4, 1.5, clock.now()), clock.now()).action, SafetyAction::Land);
  s.reset(0);
  EXPECT_EQ(s.check(0, obs_at(5, 4, 1.5, clock.now()), clock.now()).action, SafetyAction::Pass);
}

TEST(Safety, OutsideTheBoundsLandsAtOnce) {
  SafetySupervisor s(studio());
  const auto d = s.check(0, obs_at(5, 4, 4.2, 1.0), 1.0);
  EXPECT_EQ(d.action, SafetyAction::Land);
  EXPECT_EQ(d.reason, SafetyReason::OutsideFence);
  EXPECT_NE(d.message.find("4.2"), std::string::npos) << d.message;
}

TEST(Safety, StaleTrackingHoversAfter100msAndLandsWhenLost) {
  SafetySupervisor s(studio());
  FakeClock clock(10.0);
  const double seen = clock.now();
  EXPECT_EQ(s.check(0, obs_at(5, 4, 1.5, seen), clock.now()).action, SafetyAction::Pass);
  clock.advance(0.09);
  EXPECT_EQ(s.check(0, obs_at(5, 4, 1.5, seen), clock.now()).action, SafetyAction::Pass);
  clock.advance(0.02);  // 110 ms since the last pose
  auto d = s.check(0, obs_at(5, 4, 1.5, seen), clock.now());
  EXPECT_EQ(d.action, SafetyAction::Hover);
  EXPECT_EQ(d.reason, SafetyReason::TrackingStale);
  // A fresh pose brings it back: hovering for stale tracking does not latch.
  EXPECT_EQ(s.check(0, obs_at(5, 4, 1.5, clock.now()), clock.now()).action, SafetyAction::Pass);
  const double last = clock.now();
  clock.advance(1.05);
  d = s.check(0, obs_at(5, 4, 1.5, last), clock.now());
  EXPECT_EQ(d.action, SafetyAction::Land);
  EXPECT_EQ(d.reason, SafetyReason::TrackingLost);
}

TEST(Safety, NeverTrackedDroneIsTreatedAsLost) {
  SafetySupervisor s(studio());
  DroneObservation o;  // no pose at all
  EXPECT_EQ(s.check(3, o, 0.0).action, SafetyAction::Hover);
  EXPECT_EQ(s.check(3, o, 0.5).action, SafetyAction::Hover);
  EXPECT_EQ(s.check(3, o, 1.5).action, SafetyAction::Land);
}

TEST(Safety, LinkLossAndPanicLand) {
  SafetySupervisor s(studio());
  auto o = obs_at(5, 4, 1.5, 1.0);
  o.link_ok = false;
  EXPECT_EQ(s.check(0, o, 1.0).reason, SafetyReason::LinkLost);
  EXPECT_EQ(s.check(1, obs_at(5, 4, 1.5, 1.0), 1.0).action, SafetyAction::Pass);
  s.panic("operator pressed panic");
  EXPECT_TRUE(s.panicked());
  for (int drone : {1, 2, 3}) {
    const auto d = s.check(drone, obs_at(5, 4, 1.5, 1.0), 1.0);
    EXPECT_EQ(d.action, SafetyAction::Land);
    EXPECT_EQ(d.reason, SafetyReason::Panic);
  }
}

TEST(Safety, NonFiniteStateLands) {
  SafetySupervisor s(studio());
  EXPECT_EQ(s.check(0, obs_at(std::nan(""), 4, 1.5, 1.0), 1.0).action, SafetyAction::Land);
}

TEST(Safety, BadFenceIsRejected) {
  SafetyConfig c = studio();
  c.geofence.max = {0.4, 8, 4};  // narrower than twice the margin
  EXPECT_THROW(SafetySupervisor{c}, std::invalid_argument);
  c = studio();
  c.stale_hover_after = 0;
  EXPECT_THROW(SafetySupervisor{c}, std::invalid_argument);
}
