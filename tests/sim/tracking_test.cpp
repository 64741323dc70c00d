// The LQR (through the C ABI) flying the simulated quadrotor along smoothed trajectories:
// tracking error and determinism.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "api_context.hpp"
#include "common/hash.hpp"
#include "dronecine/dronecine.h"
#include "sim/quadrotor.hpp"

using dronecine::sim::Quadrotor;
using dronecine::sim::QuadrotorParams;
using dronecine::sim::QuadrotorState;

namespace {

using dctest::Ctx;

// A planner-like wandering path at flying height with portals facing along it.
void random_path(int segments, unsigned seed, std::vector<dc_vec3>& keys, std::vector<dc_portal>& portals) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> turn(-1.3, 1.3), climb(-0.4, 0.4), radius(0.1, 0.8);
  double x = 0, y = 0, z = 1.5, heading = 0;
  keys.assign(1, {x, y, z});
  for (int i = 0; i < segments; ++i) {
    heading += turn(rng);
    x += 1.5 * std::cos(heading), y += 1.5 * std::sin(heading), z = std::clamp(z + climb(rng), 0.8, 3.0);
    keys.push_back({x, y, z});
  }
  portals.assign(keys.size(), dc_portal{});
  for (size_t i = 1; i + 1 < keys.size(); ++i)
    portals[i] = {keys[i], {keys[i + 1].x - keys[i - 1].x, keys[i + 1].y - keys[i - 1].y, keys[i + 1].z - keys[i - 1].z},
                  radius(rng), -1, -1};
}

struct Flight {
  double mean_error = 0, max_error = 0;
  uint64_t hash = 0;
};

Flight fly(dc_context* ctx, dc_trajectory_id id, const QuadrotorParams& params, const dc_controller_settings& cs) {
  dc_trajectory_info info{};
  info.size = sizeof info;
  EXPECT_EQ(dc_trajectory_get_info(ctx, id, &info), DC_OK);
  dc_trajectory_sample start{};
  dc_trajectory_evaluate(ctx, id, 0, &start);
  QuadrotorState init;
  init.position = {start.position.x, start.position.y, start.position.z};
  Quadrotor drone(params, init);
  dronecine::common::Fnv1a h;
  Flight f;
  int n = 0;
  for (double t = 0; t <= info.duration + 2.0; t += cs.period) {
    dc_trajectory_sample s{};
    EXPECT_EQ(dc_trajectory_evaluate(ctx, id, t, &s), DC_OK);
    const auto& p = drone.state().position;
    const double e = (p - Eigen::Vector3d(s.position.x, s.position.y, s.position.z)).norm();
    f.mean_error += e, f.max_error = std::max(f.max_error, e), ++n;
    dc_reference ref{s.position, s.velocity, s.acceleration, s.jerk, 0.0, 0.0, 0.0};
    const dc_drone_state m = drone.measured();
    dc_command cmd{};
    EXPECT_EQ(dc_controller_step(ctx, &cs, &m, &ref, &cmd), DC_OK) << dc_last_error(ctx);
    drone.advance(cmd, cs.period);
    h.add_span(drone.state().position.data(), 3);
    h.add(drone.state().roll);
    h.add(drone.state().pitch);
  }
  f.mean_error /= n;
  f.hash = h.value();
  return f;
}

class TrackingSweep : public ::testing::TestWithParam<std::tuple<int, unsigned>> {};

TEST_P(TrackingSweep, SimulatedDroneStaysWithinPaperErrorBounds) {
  const auto [segments, seed] = GetParam();
  Ctx c;
  std::vector<dc_vec3> keys;
  std::vector<dc_portal> portals;
  random_path(segments, seed, keys, portals);
  const auto ts = dc_default_trajectory_settings();
  dc_trajectory_id id{};
  ASSERT_EQ(dc_trajectory_smooth(c.c, keys.data(), portals.data(), static_cast<int32_t>(keys.size()), &ts, &id), DC_OK)
      << dc_last_error(c.c);
  const auto cs = dc_default_controller_settings();
  QuadrotorParams p = dronecine::sim::params_from(cs);
  p.gust_stddev = 0.05;  // light indoor air movement
  p.seed = seed;
  const Flight f = fly(c.c, id, p, cs);
  EXPECT_LT(f.mean_error, 0.1);
  EXPECT_LT(f.max_error, 0.4);
  RecordProperty("mean_error_mm", static_cast<int>(f.mean_error * 1000));
  RecordProperty("max_error_mm", static_cast<int>(f.max_error * 1000));
}

TEST_P(TrackingSweep, ModelMismatchStillTracks) {
  const auto [segments, seed] = GetParam();
  Ctx c;
  std::vector<dc_vec3> keys;
  std::vector<dc_portal> portals;
  random_path(segments, seed, keys, portals);
  const auto ts = dc_default_trajectory_settings();
  dc_trajectory_id id{};
  ASSERT_EQ(dc_trajectory_smooth(c.c, keys.data(), portals.data(), static_cast<int32_t>(keys.size()), &ts, &id), DC_OK);
  const auto cs = dc_default_controller_settings();
  QuadrotorParams p = dronecine::sim::params_from(cs);
  // The real drone differs from the design model: slower attitude, more drag.
  p.attitude_time_constant *= 1.3;
  p.drag *= 1.4;
  p.vertical_time_constant *= 1.3;
  const Flight f = fly(c.c, id, p, cs);
  EXPECT_LT(f.mean_error, 0.1);
  EXPECT_LT(f.max_error, 0.4);
}

TEST_P(TrackingSweep, SameInputsAndSeedGiveSameTrajectoryHash) {
  const auto [segments, seed] = GetParam();
  Ctx c;
  std::vector<dc_vec3> keys;
  std::vector<dc_portal> portals;
  random_path(segments, seed, keys, portals);
  const auto ts = dc_default_trajectory_settings();
  dc_trajectory_id a{}, b{};
  ASSERT_EQ(dc_trajectory_smooth(c.c, keys.data(), portals.data(), static_cast<int32_t>(keys.size()), &ts, &a), DC_OK);
  ASSERT_EQ(dc_trajectory_smooth(c.c, keys.data(), portals.data(), static_cast<int32_t>(keys.size()), &ts, &b), DC_OK);
  const auto cs = dc_default_controller_settings();
  QuadrotorParams p = dronecine::sim::params_from(cs);
  p.gust_stddev = 0.2;
  p.seed = seed;
  const Flight f1 = fly(c.c, a, p, cs), f2 = fly(c.c, b, p, cs);
  EXPECT_EQ(f1.hash, f2.hash);
  p.seed = seed + 1;
  EXPECT_NE(fly(c.c, a, p, cs).hash, f1.hash) << "the seed must matter when gusts are on";
}

INSTANTIATE_TEST_SUITE_P(Paths, TrackingSweep, ::testing::Combine(::testing::Values(3, 8, 20), ::testing::Values(1u, 2u, 3u)));

}  // namespace
