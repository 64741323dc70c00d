// The simulator's quadrotor behind the AR.Drone emulator: ground contact, take-off, the
// firmware's hover, PCMD signs, cut motors, and that it flies like the emulator's own
// first-order airframe where both model the same thing.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/sim_airframe.hpp"

using namespace dronecine;

namespace {

sim::QuadrotorParams factory_like() {
  auto p = sim::params_from(dc_default_controller_settings());
  const hw::FirstOrderQuadrotorParams f;
  p.max_tilt = f.max_tilt, p.max_vertical_speed = f.max_vertical_speed, p.max_yaw_rate = f.max_yaw_rate;
  return p;
}

void run(hw::Airframe& a, const hw::AirframeCommand& c, double seconds) {
  for (double t = 0; t < seconds - 1e-9; t += 0.02) a.step(0.02, c);
}

// From the origin, climbing at full gaz for `seconds`; returns the flying command (gaz 0).
hw::AirframeCommand take_off(hw::Airframe& a, double seconds) {
  a.reset({0, 0, 0}, 0);
  hw::AirframeCommand c;
  c.motors_on = true;
  c.hover = false;
  c.gaz = 1;
  run(a, c, seconds);
  c.gaz = 0;
  return c;
}

}  // namespace

TEST(SimAirframe, RestsOnTheGroundUntilItClimbs) {
  sim::SimAirframe a(factory_like());
  a.reset({1, 2, 0}, 0.3);
  EXPECT_TRUE(a.state().on_ground);
  hw::AirframeCommand c;
  c.motors_on = true;
  c.hover = false;
  c.roll = 1;  // tilting on the ground must not slide it
  run(a, c, 1.0);
  EXPECT_TRUE(a.state().on_ground);
  EXPECT_LT((a.state().position - Eigen::Vector3d(1, 2, 0)).norm(), 1e-12);
  c.roll = 0;
  c.gaz = 1;
  run(a, c, 2.0);
  EXPECT_FALSE(a.state().on_ground);
  EXPECT_NEAR(a.state().velocity.z(), 0.7, 0.01) << "climbs at the factory 0.7 m/s";
  EXPECT_NEAR(a.state().yaw, 0.3, 1e-12);
}

TEST(SimAirframe, HoverBrakesToAStopAndHoldsAltitude) {
  sim::SimAirframe a(factory_like());
  hw::AirframeCommand c = take_off(a, 2.0);
  c.pitch = -1;  // nose down: forward, +Y at yaw 0
  run(a, c, 2.0);
  EXPECT_GT(a.state().velocity.y(), 1.0);
  EXPECT_NEAR(a.state().velocity.x(), 0, 1e-9);
  const double z = a.state().position.z();
  c = hw::AirframeCommand{};
  c.motors_on = true;  // hover
  run(a, c, 4.0);
  EXPECT_LT(a.state().velocity.head<2>().norm(), 0.05) << "braked";
  EXPECT_NEAR(a.state().position.z(), z, 0.05) << "held its altitude";
}

TEST(SimAirframe, CutMotorsFallToTheGround) {
  sim::SimAirframe a(factory_like());
  take_off(a, 3.0);
  ASSERT_GT(a.state().position.z(), 1.5);
  run(a, hw::AirframeCommand{}, 1.0);  // motors off
  EXPECT_TRUE(a.state().on_ground);
  EXPECT_EQ(a.state().position.z(), 0.0);
}

// Same PCMD, same response where the two models agree (tilt lag, drag): within 2% after 1 s.
TEST(SimAirframe, FliesLikeTheFirstOrderAirframe) {
  sim::SimAirframe a(factory_like());
  hw::FirstOrderQuadrotor b;
  hw::AirframeCommand c = take_off(a, 2.0);
  take_off(b, 2.0);
  c.roll = 0.5;
  run(a, c, 1.0);
  run(b, c, 1.0);
  EXPECT_NEAR(a.state().velocity.x(), b.state().velocity.x(), 0.02 * b.state().velocity.x());
  EXPECT_NEAR(a.state().roll, b.state().roll, 0.02 * b.state().roll);
  EXPECT_GT(a.state().velocity.x(), 0.5) << "roll > 0 banks right";
}

TEST(SimAirframe, BadStepIsRefused) {
  sim::SimAirframe a(factory_like());
  EXPECT_THROW(a.step(0, hw::AirframeCommand{}), std::invalid_argument);
  EXPECT_THROW(a.step(NAN, hw::AirframeCommand{}), std::invalid_argument);
  EXPECT_THROW(a.step(10, hw::AirframeCommand{}), std::invalid_argument);
}
