// The four headline calls as an engine makes them (only dronecine.h): drones and targets,
// requests, dc_step and its results. Where planning on workers could change the answer, each
// test runs in both modes (synchronous and asynchronous).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "director_flight.hpp"
#include "dronecine/dronecine.h"

using namespace dctest;

namespace {

enum class Planning { Sync, Async };

std::string mode_name(const testing::TestParamInfo<Planning>& p) { return p.param == Planning::Sync ? "Sync" : "Async"; }

class DirectorApiModes : public testing::TestWithParam<Planning> {
 protected:
  void SetUp() override { set_synchronous(ctx.c, GetParam() == Planning::Sync); }
  // Steps n frames, flying the drones, waiting out pending plans at the end. Asynchronous
  // mode steps in lockstep with the workers, so a plan lands in the step after its request
  // whatever the load (the racing case is DirectorAsync's).
  void fly_for(std::vector<dc_tracked_drone>& tracked, int n) {
    for (int k = 0; k < n; ++k) {
      ASSERT_EQ(lockstep(ctx.c, tracked), DC_OK) << dc_last_error(ctx.c);
      fly(ctx.c, tracked);
    }
    settle(ctx.c, tracked);
  }
  Ctx ctx;
};

int32_t result_count(dc_context* c) {
  const dc_drone_output* out = nullptr;
  int32_t n = -1;
  EXPECT_EQ(dc_step_results(c, &out, &n), DC_OK);
  return n;
}

}  // namespace

TEST_P(DirectorApiModes, AStaleDroneIdToStepIsRefusedAndChangesNothing) {
  load_studio(ctx.c);
  auto s = two_shot(ctx.c);
  const auto v = view_of(s.a, s.b);
  ASSERT_EQ(dc_drone_request_framing(ctx.c, s.drone, &v), DC_OK);
  fly_for(s.tracked, 5);
  const dc_drone_output before = output_of(ctx.c, s.drone);

  const auto ds = dc_default_drone_settings();
  const auto st = at(5, 1.2, 1.4);
  dc_drone_id gone{};
  ASSERT_EQ(dc_drone_add(ctx.c, &ds, &st, &gone), DC_OK);
  ASSERT_EQ(dc_drone_remove(ctx.c, gone), DC_OK);
  EXPECT_EQ(dc_drone_is_valid(ctx.c, gone), 0);
  // The stale id comes after a valid one: the valid drone's state must not be taken either.
  auto tracked = s.tracked;
  tracked[0].state.position = {1, 1, 1};
  tracked.push_back({gone, st, 0});
  EXPECT_EQ(dc_step(ctx.c, kDt, tracked.data(), static_cast<int32_t>(tracked.size())), DC_ERROR_UNKNOWN_ID);
  const std::string why = dc_last_error(ctx.c);
  EXPECT_NE(why.find("drone"), std::string::npos) << why;
  // A refused step leaves the last results as they were.
  const dc_drone_output& after = output_of(ctx.c, s.drone);
  EXPECT_EQ(after.goal.x, before.goal.x);
  EXPECT_EQ(after.goal.y, before.goal.y);
  EXPECT_EQ(after.goal.z, before.goal.z);
  EXPECT_EQ(result_count(ctx.c), 1);
  // A reused slot gets a new generation: the old id stays stale.
  dc_drone_id reused{};
  ASSERT_EQ(dc_drone_add(ctx.c, &ds, &st, &reused), DC_OK);
  EXPECT_EQ(reused.index, gone.index);
  EXPECT_NE(reused.generation, gone.generation);
  EXPECT_EQ(dc_step(ctx.c, kDt, tracked.data(), static_cast<int32_t>(tracked.size())), DC_ERROR_UNKNOWN_ID);
  dc_last_error(ctx.c);
  // The context keeps working, and the tracked state was not half-applied.
  ASSERT_EQ(step(ctx.c, s.tracked), DC_OK) << dc_last_error(ctx.c);
  EXPECT_GT(dist(output_of(ctx.c, s.drone).goal, {1, 1, 1}), 0.5) << "the refused step's position was not used";
  EXPECT_EQ(result_count(ctx.c), 2);
  // Other bad inputs to dc_step, each named.
  EXPECT_EQ(dc_step(ctx.c, 0.0, s.tracked.data(), 1), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(dc_last_error(ctx.c)).find("dt"), std::string::npos);
  EXPECT_EQ(dc_step(ctx.c, kDt, nullptr, 1), DC_ERROR_NULL_ARGUMENT);
  dc_last_error(ctx.c);
  EXPECT_EQ(dc_step(ctx.c, kDt, s.tracked.data(), -1), DC_ERROR_INVALID_ARGUMENT);
  dc_last_error(ctx.c);
  auto nan_state = s.tracked;
  nan_state[0].state.velocity.x = NAN;
  EXPECT_EQ(dc_step(ctx.c, kDt, nan_state.data(), 1), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(dc_last_error(ctx.c)).find("not finite"), std::string::npos);
  EXPECT_EQ(dc_step(ctx.c, kDt, s.tracked.data(), 1), DC_OK) << dc_last_error(ctx.c);
}

TEST(DirectorApi, ResultsFollowTheDocumentedValidityRules) {
  Ctx ctx;
  load_studio(ctx.c, false);
  EXPECT_EQ(result_count(ctx.c), 0) << "no step yet: no results";
  const dc_drone_output* out = nullptr;
  int32_t n = 0;
  EXPECT_EQ(dc_step_results(ctx.c, nullptr, &n), DC_ERROR_NULL_ARGUMENT);
  dc_last_error(ctx.c);
  EXPECT_EQ(dc_step_results(ctx.c, &out, nullptr), DC_ERROR_NULL_ARGUMENT);
  dc_last_error(ctx.c);

  std::vector<dc_tracked_drone> tracked;
  const auto ds = dc_default_drone_settings();
  for (double x : {3.0, 6.0, 9.0}) {
    dc_drone_id id{};
    const auto st = at(x, 2, 1.5);
    ASSERT_EQ(dc_drone_add(ctx.c, &ds, &st, &id), DC_OK);
    tracked.push_back({id, st, 0});
  }
  // Only the first drone is tracked: the others keep their last state and still get outputs.
  ASSERT_EQ(dc_step(ctx.c, kDt, tracked.data(), 1), DC_OK) << dc_last_error(ctx.c);
  ASSERT_EQ(dc_step_results(ctx.c, &out, &n), DC_OK);
  ASSERT_EQ(n, 3);
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(out[i].id.index, tracked[i].id.index) << "results come in drone index order";
    EXPECT_EQ(out[i].id.generation, tracked[i].id.generation);
    EXPECT_EQ(out[i].mode, DC_MODE_IDLE);
    EXPECT_EQ(out[i].plan_pending, 0);
  }
  EXPECT_EQ(out[0].role, DC_ROLE_MASTER) << "the first drone is the master";
  EXPECT_EQ(out[1].role, DC_ROLE_SLAVE);
  // Read-only calls in between leave the pointer and its contents alone.
  const dc_drone_output* again = nullptr;
  int32_t m = 0;
  const dc_vec3* pts = nullptr;
  int32_t np = 0;
  ASSERT_EQ(dc_drone_get_path(ctx.c, tracked[0].id, &pts, &np), DC_OK);
  ASSERT_EQ(dc_step_results(ctx.c, &again, &m), DC_OK);
  EXPECT_EQ(again, out);
  EXPECT_EQ(m, n);
  EXPECT_EQ(again[2].goal.x, 9.0);
  // The next dc_step describes the drones as they are then.
  ASSERT_EQ(dc_drone_remove(ctx.c, tracked[1].id), DC_OK);
  tracked.erase(tracked.begin() + 1);
  ASSERT_EQ(dc_step(ctx.c, kDt, tracked.data(), static_cast<int32_t>(tracked.size())), DC_OK) << dc_last_error(ctx.c);
  ASSERT_EQ(dc_step_results(ctx.c, &out, &n), DC_OK);
  ASSERT_EQ(n, 2);
  EXPECT_EQ(out[0].id.index, tracked[0].id.index);
  EXPECT_EQ(out[1].id.index, tracked[1].id.index);
}

TEST_P(DirectorApiModes, AFlightWithoutARoadmapFliesStraightWhenTheWayIsFree) {
  load_studio(ctx.c, false);
  auto s = two_shot(ctx.c);
  const auto v = view_of(s.a, s.b);
  ASSERT_EQ(dc_drone_request_framing(ctx.c, s.drone, &v), DC_OK);
  fly_for(s.tracked, 1);
  const auto& o = output_of(ctx.c, s.drone);
  EXPECT_EQ(o.plan_status, DC_PLAN_EXACT) << "the straight line to the viewpoint is free";
  const dc_vec3* pts = nullptr;
  int32_t n = 0;
  ASSERT_EQ(dc_drone_get_path(ctx.c, s.drone, &pts, &n), DC_OK);
  ASSERT_EQ(n, 2) << "no roadmap: start and viewpoint only";
  EXPECT_LT(dist(pts[1], o.viewpoint), 1e-9);
  fly_for(s.tracked, 240);
  EXPECT_LT(dist(s.tracked[0].state.position, output_of(ctx.c, s.drone).viewpoint), 0.3) << "it got there";
  // No scene either: still a straight line, nothing to collide with.
  Ctx bare;
  set_synchronous(bare.c, GetParam() == Planning::Sync);
  auto b = two_shot(bare.c);
  ASSERT_EQ(dc_drone_request_framing(bare.c, b.drone, &v), DC_OK);
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(step(bare.c, b.tracked), DC_OK) << dc_last_error(bare.c);
    fly(bare.c, b.tracked);
  }
  settle(bare.c, b.tracked);
  EXPECT_EQ(output_of(bare.c, b.drone).plan_status, DC_PLAN_EXACT);
  EXPECT_EQ(output_of(bare.c, b.drone).replans, 1);
}

TEST_P(DirectorApiModes, MasterSwitchingMovesTheRoleAndTheSlavesPlanAroundTheNewMaster) {
  load_studio(ctx.c);
  ASSERT_EQ(dc_framing_library_load(ctx.c, DC_SAMPLES_DIR "/framings.json"), DC_OK) << dc_last_error(ctx.c);
  auto s = two_shot(ctx.c);
  const auto ds = dc_default_drone_settings();
  const auto st = at(11, 2, 1.5);
  dc_drone_id second{};
  ASSERT_EQ(dc_drone_add(ctx.c, &ds, &st, &second), DC_OK);
  s.tracked.push_back({second, st, 0});
  const auto v = view_of(s.a, s.b);
  ASSERT_EQ(dc_drone_request_framing(ctx.c, s.drone, &v), DC_OK);
  fly_for(s.tracked, 60);
  EXPECT_EQ(output_of(ctx.c, s.drone).role, DC_ROLE_MASTER);
  EXPECT_EQ(output_of(ctx.c, second).role, DC_ROLE_SLAVE);
  EXPECT_GE(output_of(ctx.c, second).framing, 0) << "the coordinator gave the slave a library framing";
  EXPECT_EQ(output_of(ctx.c, second).framed_count, 2) << "the slave frames the master's targets";

  ASSERT_EQ(dc_drone_make_master(ctx.c, second), DC_OK) << dc_last_error(ctx.c);
  fly_for(s.tracked, 60);
  EXPECT_EQ(output_of(ctx.c, second).role, DC_ROLE_MASTER);
  EXPECT_EQ(output_of(ctx.c, second).framing, -1) << "a master flies its own shot, not a library framing";
  EXPECT_EQ(output_of(ctx.c, s.drone).role, DC_ROLE_SLAVE);
  int masters = 0;
  const dc_drone_output* out = nullptr;
  int32_t n = 0;
  ASSERT_EQ(dc_step_results(ctx.c, &out, &n), DC_OK);
  for (int i = 0; i < n; ++i) masters += out[i].role == DC_ROLE_MASTER;
  EXPECT_EQ(masters, 1);
  // The drones never came within their two radii of each other.
  EXPECT_GT(dist(s.tracked[0].state.position, s.tracked[1].state.position), 2 * ds.radius);
  // A stale id is refused and the master stays.
  ASSERT_EQ(dc_drone_remove(ctx.c, s.drone), DC_OK);
  EXPECT_EQ(dc_drone_make_master(ctx.c, s.drone), DC_ERROR_UNKNOWN_ID);
  dc_last_error(ctx.c);
  s.tracked.erase(s.tracked.begin());
  ASSERT_EQ(step(ctx.c, s.tracked), DC_OK);
  EXPECT_EQ(output_of(ctx.c, second).role, DC_ROLE_MASTER);
}

TEST_P(DirectorApiModes, HoldStopsTheDroneWhereItIsAndDropsItsPath) {
  load_studio(ctx.c);
  auto s = two_shot(ctx.c);
  const auto v = view_of(s.a, s.b);
  ASSERT_EQ(dc_drone_request_framing(ctx.c, s.drone, &v), DC_OK);
  fly_for(s.tracked, 60);
  ASSERT_GT(dist(s.tracked[0].state.position, {7, 1.2, 1.4}), 0.05) << "it is under way";
  // The hold point is the drone's state as the director last saw it: the last tracked one.
  s.tracked[0].state.velocity = {0, 0, 0};
  ASSERT_EQ(step(ctx.c, s.tracked), DC_OK) << dc_last_error(ctx.c);
  const dc_vec3 held = s.tracked[0].state.position;
  ASSERT_EQ(dc_drone_request_hold(ctx.c, s.drone), DC_OK);
  for (int k = 0; k < 30; ++k) {
    ASSERT_EQ(step(ctx.c, s.tracked), DC_OK) << dc_last_error(ctx.c);
    const auto& o = output_of(ctx.c, s.drone);
    EXPECT_EQ(o.mode, DC_MODE_IDLE);
    EXPECT_EQ(o.replanned, 0);
    EXPECT_EQ(o.plan_pending, 0);
    EXPECT_LT(dist(o.goal, held), 1e-9) << "step " << k << ": holds where the request found it";
    fly(ctx.c, s.tracked);
  }
  const dc_vec3* pts = nullptr;
  int32_t n = -1;
  ASSERT_EQ(dc_drone_get_path(ctx.c, s.drone, &pts, &n), DC_OK);
  EXPECT_EQ(n, 0) << "the path is dropped";
  EXPECT_EQ(dc_drone_request_hold(ctx.c, dc_drone_id{}), DC_ERROR_UNKNOWN_ID) << "the null id is no drone";
  dc_last_error(ctx.c);
}

TEST_P(DirectorApiModes, SpeedInputSetsTheSpeedAlongASketch) {
  ctx.load_room();  // empty: nothing for the safety layer to steer around
  const auto ds = dc_default_drone_settings();
  const auto st = at(3, 3, 1.5);
  dc_drone_id id{};
  ASSERT_EQ(dc_drone_add(ctx.c, &ds, &st, &id), DC_OK);
  std::vector<dc_tracked_drone> tracked{{id, st, 0}};
  const dc_vec3 sketch[] = {{3, 3, 1.5}, {8, 3, 1.5}, {13, 3, 1.5}};
  // Progress over 2 s at each input: 0 stays put, more input goes further, beyond the
  // drone's max_speed it is clamped (as the paper clamps the user's input).
  std::vector<double> travelled;
  for (double speed : {0.0, 0.5, 1.0, 50.0}) {
    tracked[0].state = st;
    ASSERT_EQ(dc_drone_request_sketch(ctx.c, id, sketch, 3, nullptr), DC_OK) << dc_last_error(ctx.c);
    ASSERT_EQ(dc_drone_set_speed_input(ctx.c, id, speed), DC_OK);
    ASSERT_EQ(step(ctx.c, tracked), DC_OK) << dc_last_error(ctx.c);
    settle(ctx.c, tracked);
    const dc_vec3 from = tracked[0].state.position;
    for (int k = 0; k < 60; ++k) {
      ASSERT_EQ(step(ctx.c, tracked), DC_OK) << dc_last_error(ctx.c);
      fly(ctx.c, tracked);
    }
    travelled.push_back(dist(tracked[0].state.position, from));
  }
  EXPECT_LT(travelled[0], 0.05) << "speed 0 holds the drone on its path";
  EXPECT_GT(travelled[1], travelled[0] + 0.3);
  EXPECT_GT(travelled[2], travelled[1] + 0.3);
  EXPECT_LE(travelled[3], ds.max_speed * 2.0 + 0.1) << "clamped to max_speed over 2 s";
  EXPECT_GT(travelled[3], travelled[2]);
  EXPECT_EQ(dc_drone_set_speed_input(ctx.c, id, NAN), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(dc_last_error(ctx.c)).find("speed"), std::string::npos);
}

TEST_P(DirectorApiModes, RemovingADroneInFlightLeavesTheOthersFlying) {
  load_studio(ctx.c);
  auto s = two_shot(ctx.c);
  const auto ds = dc_default_drone_settings();
  const auto st = at(11, 2, 1.5);
  dc_drone_id other{};
  ASSERT_EQ(dc_drone_add(ctx.c, &ds, &st, &other), DC_OK);
  s.tracked.push_back({other, st, 0});
  const auto v = view_of(s.a, s.b);
  const auto w = view_of(s.a, s.b, 0.8);
  ASSERT_EQ(dc_drone_request_framing(ctx.c, s.drone, &v), DC_OK);
  ASSERT_EQ(dc_drone_request_framing(ctx.c, other, &w), DC_OK);
  for (int k = 0; k < 10; ++k) {
    ASSERT_EQ(lockstep(ctx.c, s.tracked), DC_OK) << dc_last_error(ctx.c);
    fly(ctx.c, s.tracked);
  }
  // Removed mid-flight, perhaps with a plan still running on a worker.
  ASSERT_EQ(dc_drone_remove(ctx.c, s.drone), DC_OK);
  EXPECT_EQ(dc_drone_remove(ctx.c, s.drone), DC_ERROR_UNKNOWN_ID) << "removing twice is an error";
  dc_last_error(ctx.c);
  const dc_vec3* pts = nullptr;
  int32_t n = 0;
  EXPECT_EQ(dc_drone_get_path(ctx.c, s.drone, &pts, &n), DC_ERROR_UNKNOWN_ID);
  dc_last_error(ctx.c);
  s.tracked.erase(s.tracked.begin());
  fly_for(s.tracked, 30);
  EXPECT_EQ(result_count(ctx.c), 1);
  // Its flying time: the path it flies at the framing cruise, plus 3 s to accelerate and
  // settle. A fixed 200 frames was too short once a roll-aware viewpoint (view_tolerance 0.3)
  // put the shot 9 m of path away: the drone was 2.7 m short and still flying steadily.
  ASSERT_EQ(dc_drone_get_path(ctx.c, other, &pts, &n), DC_OK);
  double length = 0;
  for (int32_t i = 1; i < n; ++i) length += dist(pts[i], pts[i - 1]);
  const auto set = dc_default_director_settings();
  const double budget = length / (set.framing_speed_fraction * ds.max_speed) + 3.0;
  fly_for(s.tracked, static_cast<int>(budget / kDt));
  const auto& o = output_of(ctx.c, other);
  EXPECT_GE(o.replans, 1);
  EXPECT_LT(dist(s.tracked[0].state.position, o.viewpoint), 0.5)
      << "the remaining drone reached its shot within " << budget << " s (path " << length << " m)";
}

INSTANTIATE_TEST_SUITE_P(BothModes, DirectorApiModes, testing::Values(Planning::Sync, Planning::Async), mode_name);
