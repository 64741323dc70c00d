// The C ABI as an engine sees it: statuses, sentences, stale ids, no exception or crash.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "api_context.hpp"
#include "box_mesh.hpp"
#include "dronecine/dronecine.h"

namespace {

using dctest::Ctx;

}  // namespace

TEST(ApiCore, VersionAndStatusNames) {
  EXPECT_EQ(dc_abi_version(), DC_ABI_VERSION);
  EXPECT_STREQ(dc_status_name(DC_ERROR_IO), "DC_ERROR_IO");
  EXPECT_STREQ(dc_status_name(999), "DC_STATUS_UNKNOWN");
  EXPECT_STREQ(dc_status_name(-1), "DC_STATUS_UNKNOWN");
  EXPECT_STREQ(dc_status_name(INT32_MIN), "DC_STATUS_UNKNOWN");
  EXPECT_STREQ(dc_plan_status_name(-1), "unknown");
  EXPECT_STREQ(dc_manipulation_kind_name(INT32_MAX), "unknown");
  EXPECT_EQ(DC_ABI_VERSION, 8);
  EXPECT_EQ(dc_context_create(nullptr), DC_ERROR_NULL_ARGUMENT);
  dc_context_destroy(nullptr);  // accepted and ignored
}

TEST(ApiCore, FirstErrorIsKeptUntilRead) {
  Ctx x;
  const dc_scene_settings st = dc_default_scene_settings();
  EXPECT_EQ(dc_scene_load_file(x.c, "/no/such/first.obj", &st), DC_ERROR_IO);
  EXPECT_EQ(dc_scene_load_file(x.c, "/no/such/second.obj", &st), DC_ERROR_IO);
  EXPECT_EQ(dc_last_status(x.c), DC_ERROR_IO);
  const std::string e = x.error();
  EXPECT_NE(e.find("first.obj"), std::string::npos) << e;
  EXPECT_NE(e.find("dc_scene_load_file"), std::string::npos) << "the sentence names the call: " << e;
  EXPECT_EQ(x.error(), "") << "reading clears it";
  EXPECT_EQ(dc_last_status(x.c), DC_OK);
}

TEST(ApiCore, NullPointersAreStatusesNotCrashes) {
  Ctx x;
  x.load_cube();
  const dc_scene_settings st = dc_default_scene_settings();
  EXPECT_EQ(dc_scene_load_file(x.c, nullptr, &st), DC_ERROR_NULL_ARGUMENT);
  EXPECT_NE(x.error().find("path"), std::string::npos);
  EXPECT_EQ(dc_scene_load_file(x.c, "x.obj", nullptr), DC_ERROR_NULL_ARGUMENT);
  x.error();
  EXPECT_EQ(dc_scene_load_arrays(x.c, nullptr, 3, nullptr, 1, &st), DC_ERROR_NULL_ARGUMENT);
  x.error();
  EXPECT_EQ(dc_scene_clearance(x.c, {1, 1, 1}, nullptr, nullptr), DC_ERROR_NULL_ARGUMENT);
  x.error();
  EXPECT_EQ(dc_scene_raycast(x.c, nullptr, nullptr, 1, 10, nullptr), DC_ERROR_NULL_ARGUMENT);
  x.error();
  EXPECT_EQ(dc_scene_get_info(x.c, nullptr), DC_ERROR_NULL_ARGUMENT);
  x.error();
  EXPECT_EQ(dc_scene_clearance(nullptr, {1, 1, 1}, nullptr, nullptr), DC_ERROR_NULL_ARGUMENT);
  double d = -1;
  EXPECT_EQ(dc_scene_clearance(x.c, {2, 2, 1.5}, &d, nullptr), DC_OK) << "still usable";
  EXPECT_NEAR(d, 1.5, 1e-6);
}

TEST(ApiCore, NaNAndRangeErrorsNameTheArgument) {
  Ctx x;
  x.load_cube();
  double d;
  EXPECT_EQ(dc_scene_clearance(x.c, {NAN, 1, 1}, &d, nullptr), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("p is not finite"), std::string::npos);
  int32_t c;
  EXPECT_EQ(dc_scene_sphere_collides(x.c, {1, 1, 1}, -2, &c), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("radius"), std::string::npos);
  dc_vec3 o{1, 1, 1}, zero{0, 0, 0};
  dc_ray_hit h;
  EXPECT_EQ(dc_scene_raycast(x.c, &o, &zero, 1, 10, &h), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("zero length"), std::string::npos);
  EXPECT_EQ(dc_scene_free_volume(x.c, 0, &d), DC_ERROR_INVALID_ARGUMENT);
  x.error();
  dc_scene_settings st = dc_default_scene_settings();
  st.up_axis = 7;
  EXPECT_EQ(dc_scene_load_file(x.c, DC_SAMPLES_DIR "/scenes/studio.obj", &st), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("up_axis"), std::string::npos);
}

TEST(ApiCore, SettingsNotFromDefaultsAreRefused) {
  Ctx x;
  dc_scene_settings st{};  // size 0: hand-initialised
  EXPECT_EQ(dc_scene_load_file(x.c, DC_SAMPLES_DIR "/scenes/studio.obj", &st), DC_ERROR_BAD_SETTINGS);
  EXPECT_NE(x.error().find("dc_default"), std::string::npos);
  dc_obstacle_desc d = dc_default_obstacle_desc();
  d.size = 3;
  x.load_cube();
  dc_obstacle_id id;
  EXPECT_EQ(dc_obstacle_add(x.c, &d, &id), DC_ERROR_BAD_SETTINGS);
}

TEST(ApiCore, NoSceneIsAClearStatus) {
  Ctx x;
  double d;
  EXPECT_EQ(dc_scene_clearance(x.c, {0, 0, 0}, &d, nullptr), DC_ERROR_NO_SCENE);
  EXPECT_NE(x.error().find("no scene"), std::string::npos);
  dc_obstacle_desc desc = dc_default_obstacle_desc();
  dc_obstacle_id id;
  EXPECT_EQ(dc_obstacle_add(x.c, &desc, &id), DC_ERROR_NO_SCENE);
}

TEST(ApiCore, FailedLoadKeepsThePreviousScene) {
  Ctx x;
  x.load_cube();
  const dc_scene_settings st = dc_default_scene_settings();
  EXPECT_EQ(dc_scene_load_file(x.c, "/no/such.obj", &st), DC_ERROR_IO);
  dc_scene_info info{};
  info.size = sizeof info;
  ASSERT_EQ(dc_scene_get_info(x.c, &info), DC_OK);
  EXPECT_EQ(info.triangle_count, 24);
}

TEST(ApiObstacles, GenerationsCatchStaleIds) {
  Ctx x;
  x.load_cube();
  dc_obstacle_desc d = dc_default_obstacle_desc();
  d.centre = {2, 2, 2};
  dc_obstacle_id a, b;
  ASSERT_EQ(dc_obstacle_add(x.c, &d, &a), DC_OK);
  EXPECT_GT(a.index, 0);
  EXPECT_GT(a.generation, 0u);
  ASSERT_EQ(dc_obstacle_remove(x.c, a), DC_OK);
  ASSERT_EQ(dc_obstacle_add(x.c, &d, &b), DC_OK);
  EXPECT_EQ(dc_obstacle_set_pose(x.c, a, {3, 3, 2}, 0, {0, 0, 0}), DC_ERROR_UNKNOWN_ID);
  EXPECT_NE(x.error().find("stale"), std::string::npos);
  EXPECT_EQ(dc_obstacle_set_pose(x.c, dc_obstacle_id{}, {3, 3, 2}, 0, {0, 0, 0}), DC_ERROR_UNKNOWN_ID) << "all-zero id is none";
  x.error();
  EXPECT_EQ(dc_obstacle_set_pose(x.c, b, {3, 3, NAN}, 0, {0, 0, 0}), DC_ERROR_INVALID_ARGUMENT);
  x.error();
  EXPECT_EQ(dc_obstacle_set_pose(x.c, b, {3, 3, 2}, 0, {0, NAN, 0}), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("velocity"), std::string::npos);
  EXPECT_EQ(dc_obstacle_set_pose(x.c, b, {3, 3, 2}, 0, {1.1, 0, 0}), DC_OK);
  int32_t n = 0;
  EXPECT_EQ(dc_obstacle_count(x.c, &n), DC_OK);
  EXPECT_EQ(n, 1);
  d.kind = 9;
  EXPECT_EQ(dc_obstacle_add(x.c, &d, &b), DC_ERROR_INVALID_ARGUMENT);
}

TEST(ApiObstacles, SurviveASceneReload) {
  Ctx x;
  x.load_cube();
  dc_obstacle_desc d = dc_default_obstacle_desc();
  d.centre = {2, 2, 2};
  dc_obstacle_id a;
  ASSERT_EQ(dc_obstacle_add(x.c, &d, &a), DC_OK);
  x.load_cube();
  EXPECT_EQ(dc_obstacle_set_pose(x.c, a, {3, 3, 2}, 0, {0, 0, 0}), DC_OK) << x.error();
}

// A ball on the floor, in front of the cube, in the rays' way along +Y from x = 2.
static dc_obstacle_desc ball_before_the_cube() {
  dc_obstacle_desc d = dc_default_obstacle_desc();
  d.centre = {2, 5, 0.5};
  d.radius = 0.25;
  return d;
}

TEST(ApiScene, RaycastBatchReportsKinds) {
  Ctx x;
  x.load_cube();
  const dc_obstacle_desc d = ball_before_the_cube();
  dc_obstacle_id id;
  ASSERT_EQ(dc_obstacle_add(x.c, &d, &id), DC_OK);
  const dc_vec3 o[3] = {{5, 1, 0.5}, {2, 1, 0.5}, {5, 1, 2}};
  const dc_vec3 dir[3] = {{0, 1, 0}, {0, 1, 0}, {0, 0, 1}};
  dc_ray_hit h[3];
  ASSERT_EQ(dc_scene_raycast(x.c, o, dir, 3, 50, h), DC_OK);
  EXPECT_EQ(h[0].hit, 1);
  EXPECT_EQ(h[0].kind, DC_HIT_MESH);
  EXPECT_NEAR(h[0].distance, 3.5, 1e-5);
  EXPECT_GE(h[0].triangle, 0);
  EXPECT_TRUE(DC_ID_IS_NULL(h[0].obstacle));
  EXPECT_EQ(h[1].hit, 1);
  EXPECT_EQ(h[1].kind, DC_HIT_OBSTACLE);
  EXPECT_NEAR(h[1].distance, 3.75, 1e-9);
  EXPECT_EQ(h[1].triangle, -1);
  EXPECT_EQ(h[1].obstacle.index, id.index) << "the id the caller was handed, not a slot";
  EXPECT_EQ(h[1].obstacle.generation, id.generation);
  EXPECT_EQ(h[2].hit, 0);
  EXPECT_EQ(h[2].kind, DC_HIT_NONE);
  EXPECT_EQ(h[2].triangle, -1);
}

// A removed obstacle's slot is reused with a new generation: the hit names the new id.
TEST(ApiScene, RaycastNamesAReusedObstacleSlotByItsNewId) {
  Ctx x;
  x.load_cube();
  const dc_obstacle_desc d = ball_before_the_cube();
  dc_obstacle_id first{}, second{};
  ASSERT_EQ(dc_obstacle_add(x.c, &d, &first), DC_OK);
  ASSERT_EQ(dc_obstacle_remove(x.c, first), DC_OK);
  ASSERT_EQ(dc_obstacle_add(x.c, &d, &second), DC_OK);
  ASSERT_EQ(second.index, first.index);
  EXPECT_EQ(dc_obstacle_is_valid(x.c, first), 0);
  EXPECT_EQ(dc_obstacle_is_valid(x.c, second), 1);
  const dc_vec3 o{2, 1, 0.5}, dir{0, 1, 0};
  dc_ray_hit h{};
  ASSERT_EQ(dc_scene_raycast(x.c, &o, &dir, 1, 50, &h), DC_OK);
  ASSERT_EQ(h.kind, DC_HIT_OBSTACLE);
  EXPECT_EQ(h.obstacle.generation, second.generation);
  EXPECT_EQ(dc_obstacle_is_valid(x.c, h.obstacle), 1);
}

// Ids: index is 1-based, DC_NULL_ID is none and never live; is_valid follows add/remove and
// never fails, whatever it is given.
TEST(ApiCore, NullIdsAndValidity) {
  Ctx x;
  const dc_drone_id none_drone = DC_NULL_ID;
  EXPECT_TRUE(DC_ID_IS_NULL(none_drone));
  EXPECT_TRUE(DC_ID_IS_NULL(DC_NULL_TARGET_ID));
  EXPECT_TRUE(DC_ID_IS_NULL(DC_NULL_OBSTACLE_ID));
  EXPECT_TRUE(DC_ID_IS_NULL(DC_NULL_TRAJECTORY_ID));
  EXPECT_TRUE(DC_ID_IS_NULL(DC_NULL_FOLLOWER_ID));
  EXPECT_EQ(dc_drone_is_valid(x.c, none_drone), 0);
  EXPECT_EQ(dc_drone_is_valid(nullptr, none_drone), 0);
  EXPECT_EQ(dc_obstacle_is_valid(x.c, DC_NULL_OBSTACLE_ID), 0) << "no scene loaded: nothing is live";

  dc_target_id t{};
  ASSERT_EQ(dc_target_add(x.c, {1, 2, 1.6}, 0, &t), DC_OK) << x.error();
  EXPECT_GE(t.index, 1) << "index is 1-based";
  EXPECT_EQ(dc_target_is_valid(x.c, t), 1);
  EXPECT_EQ(dc_target_is_valid(x.c, DC_NULL_TARGET_ID), 0);
  dc_target_id forged = t;
  forged.generation += 1;
  EXPECT_EQ(dc_target_is_valid(x.c, forged), 0) << "a wrong generation is not live";
  forged = {t.index + 100, t.generation};
  EXPECT_EQ(dc_target_is_valid(x.c, forged), 0) << "never issued";
  forged = {-3, 1};
  EXPECT_EQ(dc_target_is_valid(x.c, forged), 0);
  ASSERT_EQ(dc_target_set_pose(x.c, t, {1, 3, 1.6}, 0.5, {0, 1, 0}), DC_OK) << x.error();
  ASSERT_EQ(dc_target_remove(x.c, t), DC_OK);
  EXPECT_EQ(dc_target_is_valid(x.c, t), 0);
  EXPECT_EQ(dc_target_set_pose(x.c, t, {1, 3, 1.6}, 0.5, {0, 1, 0}), DC_ERROR_UNKNOWN_ID);
  EXPECT_NE(x.error().find("dc_target_set_pose"), std::string::npos);

  const dc_drone_settings ds = dc_default_drone_settings();
  const dc_drone_state st{{1, 1, 1}, {0, 0, 0}, 0, 0, 0, 0};
  dc_drone_id d{};
  ASSERT_EQ(dc_drone_add(x.c, &ds, &st, &d), DC_OK) << x.error();
  EXPECT_EQ(dc_drone_is_valid(x.c, d), 1);
  ASSERT_EQ(dc_drone_remove(x.c, d), DC_OK);
  EXPECT_EQ(dc_drone_is_valid(x.c, d), 0);

  const dc_vec3 keys[2] = {{0, 0, 1}, {3, 0, 1}};
  const dc_trajectory_settings ts = dc_default_trajectory_settings();
  dc_trajectory_id tr = DC_NULL_TRAJECTORY_ID;
  ASSERT_EQ(dc_trajectory_smooth(x.c, keys, nullptr, 2, &ts, &tr), DC_OK) << x.error();
  const dc_follower_settings fs = dc_default_follower_settings();
  dc_follower_id f = DC_NULL_FOLLOWER_ID;
  ASSERT_EQ(dc_follower_create(x.c, tr, &fs, &f), DC_OK) << x.error();
  EXPECT_EQ(dc_trajectory_is_valid(x.c, tr), 1);
  EXPECT_EQ(dc_follower_is_valid(x.c, f), 1);
  ASSERT_EQ(dc_trajectory_destroy(x.c, tr), DC_OK);
  ASSERT_EQ(dc_follower_destroy(x.c, f), DC_OK);
  EXPECT_EQ(dc_trajectory_is_valid(x.c, tr), 0);
  EXPECT_EQ(dc_follower_is_valid(x.c, f), 0);
}

// The size rule: output structs get size from the caller and a wrong one is refused before
// anything is written, with the struct named.
TEST(ApiCore, WrongSizeOnAnOutputStructIsRefusedNamingTheStruct) {
  Ctx x;
  x.load_cube();
  dc_scene_info info{};
  info.size = static_cast<int32_t>(sizeof info) - 8;
  info.triangle_count = -7;
  EXPECT_EQ(dc_scene_get_info(x.c, &info), DC_ERROR_BAD_SETTINGS);
  EXPECT_EQ(info.triangle_count, -7) << "nothing written";
  EXPECT_NE(x.error().find("dc_scene_info"), std::string::npos);
  info.size = sizeof info;
  ASSERT_EQ(dc_scene_get_info(x.c, &info), DC_OK) << x.error();
  EXPECT_GT(info.triangle_count, 0);
  dc_scene_settings st = dc_default_scene_settings();
  st.size = 4;
  EXPECT_EQ(dc_scene_load_file(x.c, "x.obj", &st), DC_ERROR_BAD_SETTINGS);
  EXPECT_NE(x.error().find("dc_scene_settings"), std::string::npos);
}

// A follower handed a curve in flight: initial_speed through the ABI, and its bad values named.
TEST(ApiFollower, InitialSpeedIsTakenUpAndBadValuesAreNamed) {
  Ctx x;
  const dc_vec3 keys[3] = {{0, 0, 1}, {3, 0, 1}, {6, 1, 1.5}};
  const dc_trajectory_settings ts = dc_default_trajectory_settings();
  dc_trajectory_id t{};
  ASSERT_EQ(dc_trajectory_smooth(x.c, keys, nullptr, 3, &ts, &t), DC_OK) << x.error();
  dc_follower_settings fs = dc_default_follower_settings();
  EXPECT_EQ(fs.initial_speed, 0.0);
  fs.initial_speed = 0.7;
  dc_follower_id f{};
  ASSERT_EQ(dc_follower_create(x.c, t, &fs, &f), DC_OK) << x.error();
  dc_follow_goal g{};
  ASSERT_EQ(dc_follower_step(x.c, f, 0.05, keys[0], 0.7, DC_FOLLOW_SPEED, &g), DC_OK) << x.error();
  EXPECT_NEAR(g.speed, 0.7, 1e-12) << "holds the speed it was handed";
  EXPECT_NEAR(g.goal_u, 0.7 * 0.05, 1e-9);
  fs.initial_speed = -0.5;
  EXPECT_EQ(dc_follower_create(x.c, t, &fs, &f), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("initial_speed"), std::string::npos) << x.error();
  fs.initial_speed = NAN;
  EXPECT_EQ(dc_follower_create(x.c, t, &fs, &f), DC_ERROR_INVALID_ARGUMENT);
  // The context still works afterwards.
  fs = dc_default_follower_settings();
  EXPECT_EQ(dc_follower_create(x.c, t, &fs, &f), DC_OK) << x.error();
}

// A trajectory for a drone already flying: the start state through the ABI, its bad values named.
TEST(ApiTrajectory, StartStateIsKeptAndBadValuesAreNamed) {
  Ctx x;
  const dc_vec3 keys[3] = {{0, 0, 1}, {3, 0, 1}, {6, 1, 1.5}};
  dc_trajectory_settings ts = dc_default_trajectory_settings();
  EXPECT_EQ(ts.start_velocity.x, 0.0);
  ts.start_velocity = {0.0, 0.8, 0.0};
  ts.start_acceleration = {0.2, 0.0, 0.0};
  dc_trajectory_id t{};
  ASSERT_EQ(dc_trajectory_smooth(x.c, keys, nullptr, 3, &ts, &t), DC_OK) << x.error();
  dc_trajectory_sample s{};
  ASSERT_EQ(dc_trajectory_evaluate(x.c, t, 0, &s), DC_OK) << x.error();
  EXPECT_NEAR(s.velocity.y, 0.8, 1e-9);
  EXPECT_NEAR(s.acceleration.x, 0.2, 1e-9);
  ts.start_velocity = {0.0, NAN, 0.0};
  EXPECT_EQ(dc_trajectory_smooth(x.c, keys, nullptr, 3, &ts, &t), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("start_velocity"), std::string::npos) << x.error();
  ts.start_velocity = {0.0, 0.0, 0.0};
  ts.start_acceleration = {0.0, 0.0, 10 * ts.max_acceleration};
  EXPECT_EQ(dc_trajectory_smooth(x.c, keys, nullptr, 3, &ts, &t), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("start_acceleration"), std::string::npos) << x.error();
}

// The portal optimiser is selectable; both reach the same optimum, and a bad value is named.
TEST(ApiTrajectory, SolverIsSelectableAndBothAgree) {
  Ctx x;
  const dc_vec3 keys[5] = {{0, 0, 1.5}, {2, 1, 1.5}, {4, -1, 2}, {6, 1, 1.5}, {8, 0, 1.5}};
  dc_portal portals[5] = {};
  for (int i = 0; i < 5; ++i) portals[i] = {keys[i], {1, 0, 0}, 0.6, -1, -1};
  dc_trajectory_settings ts = dc_default_trajectory_settings();
  EXPECT_EQ(ts.solver, DC_SMOOTH_SOLVER_INTERIOR_POINT);
  dc_trajectory_info info[2];
  for (int k = 0; k < 2; ++k) {
    ts.solver = k == 0 ? DC_SMOOTH_SOLVER_INTERIOR_POINT : DC_SMOOTH_SOLVER_IPOPT;
    dc_trajectory_id t{};
    ASSERT_EQ(dc_trajectory_smooth(x.c, keys, portals, 5, &ts, &t), DC_OK) << x.error();
    info[k].size = sizeof(dc_trajectory_info);
    ASSERT_EQ(dc_trajectory_get_info(x.c, t, &info[k]), DC_OK) << x.error();
    EXPECT_EQ(info[k].status, DC_SMOOTH_OPTIMAL);
  }
  EXPECT_LT(info[0].jerk_optimised, info[0].jerk_interpolating);
  // Ipopt at its default tolerance stops within 1e-4 (relative) above the optimum.
  EXPECT_NEAR(info[0].jerk_optimised, info[1].jerk_optimised, 1e-4 * info[1].jerk_optimised);
  EXPECT_LE(info[0].jerk_optimised, info[1].jerk_optimised * (1 + 1e-9));
  ts.solver = 7;
  dc_trajectory_id t{};
  EXPECT_EQ(dc_trajectory_smooth(x.c, keys, portals, 5, &ts, &t), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("solver"), std::string::npos) << x.error();
}
