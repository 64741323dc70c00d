// Riccati solution, closed-loop stability, sign conventions and saturation of the tracker.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "common/error.hpp"
#include "control/lqr.hpp"
#include "control/tracking_controller.hpp"

using namespace dronecine::control;

namespace {

class DareSweep : public ::testing::TestWithParam<unsigned> {};

TEST_P(DareSweep, SolutionSatisfiesTheRiccatiEquationAndStabilises) {
  std::mt19937_64 rng(GetParam());
  std::uniform_real_distribution<double> d(-1, 1);
  const int n = 2 + static_cast<int>(GetParam() % 4), m = 1 + static_cast<int>(GetParam() % 2);
  Eigen::MatrixXd Ac(n, n), Bc(n, m);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) Ac(i, j) = d(rng);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) Bc(i, j) = d(rng);
  const auto sys = discretise(Ac, Bc, 0.05);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n), R = Eigen::MatrixXd::Identity(m, m) * 0.5;
  const Eigen::MatrixXd P = solve_dare(sys.A, sys.B, Q, R);
  const Eigen::MatrixXd S = R + sys.B.transpose() * P * sys.B;
  const Eigen::MatrixXd residual =
      Q + sys.A.transpose() * P * sys.A - sys.A.transpose() * P * sys.B * S.inverse() * sys.B.transpose() * P * sys.A - P;
  EXPECT_LT(residual.norm(), 1e-8 * P.norm());
  const Eigen::MatrixXd K = lqr_gain(sys, Q, R);
  const Eigen::VectorXcd ev = (sys.A - sys.B * K).eigenvalues();
  for (int i = 0; i < n; ++i) EXPECT_LT(std::abs(ev(i)), 1.0) << "closed-loop pole " << i;
}

INSTANTIATE_TEST_SUITE_P(Seeds, DareSweep, ::testing::Range(1u, 13u));

TEST(Discretise, MatchesTheDoubleIntegratorClosedForm) {
  Eigen::Matrix2d A;
  A << 0, 1, 0, 0;
  const auto sys = discretise(A, Eigen::Vector2d(0, 1), 0.1);
  EXPECT_NEAR(sys.A(0, 1), 0.1, 1e-14);
  EXPECT_NEAR(sys.B(0, 0), 0.005, 1e-14);
  EXPECT_NEAR(sys.B(1, 0), 0.1, 1e-14);
}

TEST(TrackingController, HorizontalLoopIsStableOnItsDesignModel) {
  const TrackingController c{ControllerSettings{}};
  const auto& m = c.settings().model;
  Eigen::Matrix3d A;
  A << 0, 1, 0, 0, -m.drag, 9.80665, 0, 0, -1 / m.attitude_time_constant;
  const auto sys = discretise(A, Eigen::Vector3d(0, 0, m.max_tilt / m.attitude_time_constant), c.settings().period);
  const Eigen::VectorXcd ev = (sys.A - sys.B * c.horizontal_gain()).eigenvalues();
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(ev(i)), 1.0);
}

DroneState at(double x, double y, double z, double yaw) {
  DroneState s;
  s.position = {x, y, z};
  s.yaw = yaw;
  return s;
}

class YawSweep : public ::testing::TestWithParam<double> {};

TEST_P(YawSweep, CommandsPointTowardsTheReferenceInTheBodyFrame) {
  const double yaw = GetParam();
  const TrackingController c{ControllerSettings{}};
  const Vec3 right(std::cos(yaw), std::sin(yaw), 0), forward(-std::sin(yaw), std::cos(yaw), 0);
  Reference r;
  r.yaw = yaw;
  r.position = 0.3 * right;
  auto cmd = c.command(at(0, 0, 0, yaw), r);
  EXPECT_GT(cmd.roll, 0.05) << "reference to the right: tilt right";
  EXPECT_NEAR(cmd.pitch, 0, 1e-9);
  r.position = 0.3 * forward;
  cmd = c.command(at(0, 0, 0, yaw), r);
  EXPECT_LT(cmd.pitch, -0.05) << "reference ahead: nose down (AT*PCMD pitch < 0)";
  EXPECT_NEAR(cmd.roll, 0, 1e-9);
  r.position = Vec3(0, 0, 0.5);
  EXPECT_GT(c.command(at(0, 0, 0, yaw), r).vertical_speed, 0.05);
  r.position = Vec3::Zero();
  r.yaw = yaw + 0.3;  // counter-clockwise of the drone
  EXPECT_LT(c.command(at(0, 0, 0, yaw), r).yaw_rate, -0.05) << "turn counter-clockwise: AT*PCMD yaw < 0";
}

INSTANTIATE_TEST_SUITE_P(Headings, YawSweep, ::testing::Values(0.0, 0.7, 2.0, -2.5, 3.1));

TEST(TrackingController, YawErrorTakesTheShortWayAcrossPi) {
  const TrackingController c{ControllerSettings{}};
  Reference r;
  r.yaw = 3.04;
  // The drone at -3.04 is 0.2 rad counter-clockwise of the reference: turn clockwise.
  EXPECT_GT(c.command(at(0, 0, 0, -3.04), r).yaw_rate, 0.05);
}

TEST(TrackingController, CommandsAreSaturatedAndTheGimbalClamped) {
  const TrackingController c{ControllerSettings{}};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> d(-1000, 1000);
  for (int i = 0; i < 200; ++i) {
    Reference r;
    r.position = {d(rng), d(rng), d(rng)};
    r.velocity = {d(rng), d(rng), d(rng)};
    r.acceleration = {d(rng), d(rng), d(rng)};
    r.yaw = d(rng);
    r.gimbal_tilt = d(rng);
    const auto cmd = c.command(at(d(rng), d(rng), d(rng), d(rng)), r);
    for (double v : {cmd.roll, cmd.pitch, cmd.vertical_speed, cmd.yaw_rate}) {
      EXPECT_LE(std::abs(v), 1.0);
      EXPECT_TRUE(std::isfinite(v));
    }
    EXPECT_GE(cmd.gimbal_tilt, c.settings().model.gimbal_min);
    EXPECT_LE(cmd.gimbal_tilt, c.settings().model.gimbal_max);
  }
}

TEST(TrackingController, ZeroErrorGivesExactlyTheFeedForward) {
  // At zero error the command is pure feed-forward: the tilt for a = 1 m/s^2 against drag,
  // plus tau times the tilt rate that the changing velocity (drag * a) needs.
  const TrackingController c{ControllerSettings{}};
  Reference r;
  r.velocity = {1, 0, 0};
  r.acceleration = {0, 1, 0};
  DroneState s = at(0, 0, 0, 0);
  s.velocity = r.velocity;
  const Vec3 tilt = (r.acceleration + c.settings().model.drag * r.velocity) / 9.80665;
  s.roll = std::atan(tilt.x());
  s.pitch = -std::atan(tilt.y() * std::cos(s.roll));
  const auto cmd = c.command(s, r);
  EXPECT_NEAR(cmd.roll * c.settings().model.max_tilt, tilt.x(), 1e-9);
  const auto& m = c.settings().model;
  EXPECT_NEAR(-cmd.pitch * m.max_tilt, tilt.y() + m.attitude_time_constant * m.drag * r.acceleration.y() / 9.80665, 1e-9);
}

TEST(TrackingController, BadSettingsAndInputsAreRefused) {
  ControllerSettings s;
  s.model.max_tilt = -1;
  EXPECT_THROW(TrackingController{s}, dronecine::Error);
  s = {};
  s.period = 0;
  EXPECT_THROW(TrackingController{s}, dronecine::Error);
  s = {};
  s.model.gimbal_min = 1, s.model.gimbal_max = 0;
  EXPECT_THROW(TrackingController{s}, dronecine::Error);
  const TrackingController c{ControllerSettings{}};
  Reference r;
  r.velocity.x() = NAN;
  EXPECT_THROW(c.command(DroneState{}, r), dronecine::Error);
}

}  // namespace
