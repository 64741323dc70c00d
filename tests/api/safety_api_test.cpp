// The director keeps the caller's no-fly regions and the safety layer's C ABI, used as an
// engine would: only dronecine.h.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "dronecine/dronecine.h"

namespace {

struct Ctx {
  dc_context* c = nullptr;
  Ctx() { dc_context_create(&c); }
  ~Ctx() { dc_context_destroy(c); }
  std::string error() { return dc_last_error(c); }
};

void load_studio(dc_context* c) {
  auto s = dc_default_scene_settings();
  s.has_floor = 1;
  s.floor_z = 0;
  ASSERT_EQ(dc_scene_load_file(c, DC_SAMPLES_DIR "/scenes/studio.obj", &s), DC_OK) << dc_last_error(c);
}

int32_t blocked(dc_context* c) {
  dc_roadmap_stats s{};
  s.size = sizeof s;
  EXPECT_EQ(dc_roadmap_get_stats(c, &s), DC_OK) << dc_last_error(c);
  return s.blocked_nodes;
}

// A wall-like box x in [4, 10], y in [2.6, 3.4], floor to ceiling, across the way from the
// drone's start to the actors.
struct Box {
  double lo[3] = {4, 2.6, 0}, hi[3] = {10, 3.4, 4};
  std::vector<dc_plane> planes() const {
    std::vector<dc_plane> p;
    for (int a = 0; a < 3; ++a) {
      dc_vec3 n{0, 0, 0};
      (&n.x)[a] = 1;
      p.push_back({n, hi[a]});
      (&n.x)[a] = -1;
      p.push_back({n, -lo[a]});
    }
    return p;
  }
  bool contains(const dc_vec3& q) const {
    const double v[3] = {q.x, q.y, q.z};
    for (int a = 0; a < 3; ++a)
      if (v[a] < lo[a] || v[a] > hi[a]) return false;
    return true;
  }
};

}  // namespace

TEST(SafetyApi, CallerRegionsSurviveStepAndPlansAvoidThem) {
  Ctx x;
  load_studio(x.c);
  auto rs = dc_default_roadmap_settings();
  rs.visibility_rays = 4;
  ASSERT_EQ(dc_roadmap_build(x.c, &rs, nullptr, nullptr, nullptr), DC_OK) << x.error();
  const Box box;
  const auto planes = box.planes();
  const int32_t counts[1] = {static_cast<int32_t>(planes.size())};
  ASSERT_EQ(dc_roadmap_set_regions(x.c, planes.data(), counts, 1), DC_OK) << x.error();
  const int32_t before = blocked(x.c);
  ASSERT_GT(before, 0);

  dc_drone_state st{};
  st.position = {7, 1.2, 1.4};
  auto ds = dc_default_drone_settings();
  dc_drone_id drone;
  ASSERT_EQ(dc_drone_add(x.c, &ds, &st, &drone), DC_OK) << x.error();
  dc_target_id a, b;
  ASSERT_EQ(dc_target_add(x.c, {6, 7, 1.6}, 0, &a), DC_OK);
  ASSERT_EQ(dc_target_add(x.c, {8.2, 7, 1.6}, 0, &b), DC_OK);
  auto v = dc_default_view_request();
  v.targets[0] = a;
  v.targets[1] = b;
  v.theta = 0.1;  // in front of the actors: beyond the wall from the start
  ASSERT_EQ(dc_drone_request_framing(x.c, drone, &v), DC_OK) << x.error();
  const dc_tracked_drone tracked{drone, st, 0};
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(dc_step(x.c, 1.0 / 30, &tracked, 1), DC_OK) << x.error();
    ASSERT_EQ(blocked(x.c), before) << "dc_step changed the caller's tags at step " << i;
  }
  const dc_drone_output* out = nullptr;
  int32_t n = 0;
  ASSERT_EQ(dc_step_results(x.c, &out, &n), DC_OK);
  ASSERT_EQ(n, 1);
  // The plan runs on a worker (the default): step on until it landed.
  for (int i = 0; i < 2000 && out[0].plan_pending; ++i) {
    ASSERT_EQ(dc_step(x.c, 1.0 / 30, &tracked, 1), DC_OK) << x.error();
    ASSERT_EQ(dc_step_results(x.c, &out, &n), DC_OK);
  }
  ASSERT_TRUE(out[0].plan_status == 0 || out[0].plan_status == 1) << "plan status " << out[0].plan_status;
  EXPECT_GT(out[0].viewpoint.y, box.hi[1]) << "the shot is beyond the wall";
  std::vector<dc_vec3> samples(400);
  int32_t written = 0;
  ASSERT_EQ(dc_drone_sample_trajectory(x.c, drone, 400, samples.data(), &written), DC_OK) << x.error();
  ASSERT_EQ(written, 400);
  for (const auto& p : samples) EXPECT_FALSE(box.contains(p)) << "trajectory through the region at " << p.x << ", " << p.y << ", " << p.z;
  // The region counts for the safety layer too.
  EXPECT_NEAR(out[0].clearance[DC_HAZARD_REGION], box.lo[1] - 1.2, 1e-9);
}

TEST(SafetyApi, SettingsAreCheckedAndKept) {
  Ctx x;
  auto s = dc_default_safety_settings();
  EXPECT_EQ(s.size, static_cast<int32_t>(sizeof s));
  EXPECT_GE(s.horizon, 2.0);
  EXPECT_GT(s.margin, 0.0);
  s.margin = 0.5;
  ASSERT_EQ(dc_safety_set(x.c, &s), DC_OK) << x.error();
  s.horizon = NAN;
  EXPECT_EQ(dc_safety_set(x.c, &s), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("horizon"), std::string::npos);
  s = dc_default_safety_settings();
  s.filter = 2;
  EXPECT_EQ(dc_safety_set(x.c, &s), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("filter"), std::string::npos);
  dc_safety_settings raw{};
  EXPECT_EQ(dc_safety_set(x.c, &raw), DC_ERROR_BAD_SETTINGS);
  x.error();
  auto got = dc_default_safety_settings();
  ASSERT_EQ(dc_safety_get(x.c, &got), DC_OK);
  EXPECT_DOUBLE_EQ(got.margin, 0.5) << "refused settings leave the last good ones";
}

// A capsule walking through the point a drone holds: the director sees it coming (prediction)
// and the drone, flown by the simulator-free kinematics of the command (tilt -> acceleration),
// is never inside its radius.
TEST(SafetyApi, HoldingDroneDodgesACapsuleWalkingThroughIt) {
  Ctx x;
  load_studio(x.c);
  dc_drone_state st{};
  st.position = {6, 3.0, 1.4};
  auto ds = dc_default_drone_settings();
  dc_drone_id drone;
  ASSERT_EQ(dc_drone_add(x.c, &ds, &st, &drone), DC_OK) << x.error();
  auto od = dc_default_obstacle_desc();
  od.kind = DC_SHAPE_CAPSULE;
  od.radius = 0.3;
  od.half_height = 0.6;
  od.centre = {1.5, 3.0, 0.9};
  dc_obstacle_id ob;
  ASSERT_EQ(dc_obstacle_add(x.c, &od, &ob), DC_OK) << x.error();
  const double dt = 1.0 / 30, speed = 1.1;
  double min_gap = INFINITY;
  bool dodged = false;
  dc_vec3 vel{0, 0, 0};
  for (int i = 0; i < 300; ++i) {
    const double t = i * dt;
    ASSERT_EQ(dc_obstacle_set_pose(x.c, ob, {1.5 + speed * t, 3.0, 0.9}, 0, {speed, 0, 0}), DC_OK) << x.error();
    st.velocity = vel;
    const dc_tracked_drone tracked{drone, st, 0};
    ASSERT_EQ(dc_step(x.c, dt, &tracked, 1), DC_OK) << x.error();
    const dc_drone_output* out = nullptr;
    int32_t n = 0;
    ASSERT_EQ(dc_step_results(x.c, &out, &n), DC_OK);
    min_gap = std::min(min_gap, out[0].clearance[DC_HAZARD_OBSTACLE]);
    dodged |= (out[0].safety_flags & DC_SAFETY_DODGING) != 0;
    // The autopilot's design model: yaw 0, roll right = +x, pitch nose up = -y, 12 degree tilt.
    const double g_tilt = 9.80665 * std::tan(12.0 * M_PI / 180);
    vel.x += (g_tilt * out[0].command.roll - 0.5 * vel.x) * dt;
    vel.y += (-g_tilt * out[0].command.pitch - 0.5 * vel.y) * dt;
    vel.z = out[0].command.vertical_speed * 1.0;
    st.position = {st.position.x + vel.x * dt, st.position.y + vel.y * dt, st.position.z + vel.z * dt};
  }
  EXPECT_TRUE(dodged);
  EXPECT_GE(min_gap, ds.radius) << "the capsule touched the drone";
  EXPECT_GE(min_gap, ds.radius + 0.1) << "and kept most of the margin";
}

// Two framed actors passing through one point (stress seed 3 episode 76: both random paths
// clamped into the same corner) leave the Drone Toric Space without a camera position. The
// step does not fail: the drone keeps its last viewpoint, the output carries the warning flag,
// and the framing resumes once they separate.
TEST(SafetyApi, CoincidentFramedTargetsHoldTheLastFramingWithAWarning) {
  Ctx x;
  auto sync = dc_default_director_settings();
  sync.synchronous = 1;
  ASSERT_EQ(dc_director_set_settings(x.c, &sync), DC_OK) << x.error();
  dc_drone_state st{};
  st.position = {0, -4, 1.5};
  auto ds = dc_default_drone_settings();
  dc_drone_id drone;
  ASSERT_EQ(dc_drone_add(x.c, &ds, &st, &drone), DC_OK) << x.error();
  dc_target_id a, b;
  ASSERT_EQ(dc_target_add(x.c, {-1, 0, 1.6}, 0, &a), DC_OK);
  ASSERT_EQ(dc_target_add(x.c, {1, 0, 1.6}, 0, &b), DC_OK);
  auto v = dc_default_view_request();
  v.targets[0] = a;
  v.targets[1] = b;
  ASSERT_EQ(dc_drone_request_framing(x.c, drone, &v), DC_OK) << x.error();
  const dc_tracked_drone tracked{drone, st, 0};
  const dc_drone_output* out = nullptr;
  int32_t n = 0;
  const auto step = [&] {
    ASSERT_EQ(dc_step(x.c, 1.0 / 30, &tracked, 1), DC_OK) << x.error();
    ASSERT_EQ(dc_step_results(x.c, &out, &n), DC_OK);
    ASSERT_EQ(n, 1);
  };
  step();
  EXPECT_EQ(out[0].safety_flags & DC_SAFETY_FRAMING_HELD, 0);
  const dc_vec3 before = out[0].viewpoint;
  // Both actors walk into one point and stand there.
  for (dc_target_id t : {a, b}) ASSERT_EQ(dc_target_set_pose(x.c, t, {0, 0, 1.6}, 0, {0, 0, 0}), DC_OK) << x.error();
  for (int i = 0; i < 10; ++i) {
    step();
    EXPECT_NE(out[0].safety_flags & DC_SAFETY_FRAMING_HELD, 0) << "step " << i;
    EXPECT_DOUBLE_EQ(out[0].viewpoint.x, before.x);
    EXPECT_DOUBLE_EQ(out[0].viewpoint.y, before.y);
    EXPECT_DOUBLE_EQ(out[0].viewpoint.z, before.z);
    for (double c : {out[0].command.roll, out[0].command.pitch, out[0].command.vertical_speed})
      EXPECT_TRUE(std::isfinite(c) && std::abs(c) <= 1);
  }
  // Apart again: the framing follows them.
  ASSERT_EQ(dc_target_set_pose(x.c, a, {-1.5, 0, 1.6}, 0, {0, 0, 0}), DC_OK);
  ASSERT_EQ(dc_target_set_pose(x.c, b, {1.5, 0, 1.6}, 0, {0, 0, 0}), DC_OK);
  step();
  EXPECT_EQ(out[0].safety_flags & DC_SAFETY_FRAMING_HELD, 0);
  EXPECT_TRUE(std::isfinite(out[0].viewpoint.x) && std::isfinite(out[0].viewpoint.y));
}
