// The manipulate area of the C ABI: dc_manipulate against a loaded scene, its flags, and clear
// statuses on bad input with the context staying usable.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "api_context.hpp"
#include "box_mesh.hpp"
#include "dronecine/dronecine.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

using dctest::Ctx;

const dc_vec3 kA{8, 10, 1.7}, kB{12, 10, 1.7};

double dist(dc_vec3 a, dc_vec3 b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

// Zero-roll pose at p looking at `at`.
dc_manipulation_pose looking_at(dc_vec3 p, dc_vec3 at) {
  const double dx = at.x - p.x, dy = at.y - p.y, dz = at.z - p.z, n = std::sqrt(dx * dx + dy * dy + dz * dz);
  return {p, std::atan2(-dx / n, dy / n), std::asin(dz / n)};
}

dc_manipulation request(dc_manipulation_kind kind, dc_manipulation_pose start, dc_vec2 value) {
  dc_manipulation m = dc_default_manipulation();
  m.kind = kind;
  m.target_count = 2;
  m.targets[0] = kA;
  m.targets[1] = kB;
  m.fov_h = 80 * kPi / 180;
  m.tilt_min = -kPi / 3;
  m.tilt_max = kPi / 6;
  m.start = start;
  m.previous = start;
  m.value = value;
  return m;
}

dc_manipulation_result blank_result() {
  dc_manipulation_result r{};
  r.size = sizeof(dc_manipulation_result);
  return r;
}

dc_vec2 screen_of(Ctx& x, const dc_manipulation& m, const dc_manipulation_pose& p, dc_vec3 target) {
  dc_camera cam = dc_default_camera();
  cam.fov_h = m.fov_h;
  cam.aspect = m.aspect;
  const dc_drone_pose q{p.position, 0, 0, p.yaw, p.tilt};
  dc_vec2 s{};
  int32_t front = 0;
  EXPECT_EQ(dc_camera_project(x.c, &cam, &q, &target, 1, &s, &front), DC_OK) << x.error();
  EXPECT_EQ(front, 1);
  return s;
}

}  // namespace

TEST(ApiManipulate, DefaultsAreSizedAndAnIdentityDolly) {
  const dc_manipulation m = dc_default_manipulation();
  EXPECT_EQ(m.size, static_cast<int32_t>(sizeof(dc_manipulation)));
  EXPECT_EQ(m.kind, DC_MANIP_DOLLY);
  EXPECT_EQ(m.value.x, 1.0);
  EXPECT_GT(m.safety_distance, 0);
  EXPECT_LE(m.tilt_min, m.tilt_max);
  EXPECT_STREQ(dc_manipulation_kind_name(DC_MANIP_DOLLY), "dolly");
  EXPECT_STREQ(dc_manipulation_kind_name(DC_MANIP_GIMBAL_TILT), "gimbal_tilt");
  EXPECT_STREQ(dc_manipulation_kind_name(42), "unknown");
}

TEST(ApiManipulate, DollyAndItsInverseRoundTrip) {
  Ctx x;
  x.load_room();
  const dc_manipulation_pose q0 = looking_at({10, 4, 2.2}, {10, 10, 1.7});
  dc_manipulation m = request(DC_MANIP_DOLLY, q0, {1.25, 0});
  m.selected = 1;
  dc_manipulation_result r = blank_result();
  ASSERT_EQ(dc_manipulate(x.c, &m, &r), DC_OK) << x.error();
  EXPECT_EQ(r.moved, 1);
  EXPECT_EQ(r.blocked, 0);
  EXPECT_EQ(r.pushed, 0);
  EXPECT_EQ(r.exact, 1);
  EXPECT_EQ(r.control_space, -1) << "only the position manipulator reports a control space";
  // Size ratio 1.25: the distance to B shrinks by 1.25, B stays where it was on screen.
  EXPECT_NEAR(dist(r.pose.position, kB), dist(q0.position, kB) / 1.25, 1e-9);
  const dc_vec2 s0 = screen_of(x, m, q0, kB), s1 = screen_of(x, m, r.pose, kB);
  EXPECT_NEAR(s1.x, s0.x, 1e-9);
  EXPECT_NEAR(s1.y, s0.y, 1e-9);

  // The inverse from the new pose comes back to the start.
  dc_manipulation back = request(DC_MANIP_DOLLY, r.pose, {1 / 1.25, 0});
  back.selected = 1;
  dc_manipulation_result r2 = blank_result();
  ASSERT_EQ(dc_manipulate(x.c, &back, &r2), DC_OK) << x.error();
  EXPECT_LT(dist(r2.pose.position, q0.position), 1e-9);
  EXPECT_NEAR(std::remainder(r2.pose.yaw - q0.yaw, 2 * kPi), 0, 1e-12);
  EXPECT_NEAR(r2.pose.tilt, q0.tilt, 1e-12);
}

TEST(ApiManipulate, PositionAndViewAngleKeepTheFraming) {
  Ctx x;
  x.load_room();
  const dc_manipulation_pose q0 = looking_at({10, 3, 2.5}, {10, 10, 1.7});
  // Drag A a little to the left: it lands where it was dropped.
  dc_manipulation m = request(DC_MANIP_POSITION, q0, {0, 0});
  const dc_vec2 a0 = screen_of(x, m, q0, kA);
  m.value = {a0.x - 0.05, a0.y + 0.02};
  dc_manipulation_result r = blank_result();
  ASSERT_EQ(dc_manipulate(x.c, &m, &r), DC_OK) << x.error();
  EXPECT_EQ(r.moved, 1);
  EXPECT_GE(r.control_space, DC_REGION_EXTERNAL_A);
  EXPECT_LE(r.control_space, DC_REGION_EXTERNAL_B);
  const dc_vec2 a1 = screen_of(x, m, r.pose, kA);
  EXPECT_NEAR(a1.x, m.value.x, 1e-6);
  EXPECT_NEAR(a1.y, m.value.y, 1e-6);

  // A view-angle step and its inverse (both from the start, as during a drag).
  dc_manipulation v = request(DC_MANIP_VIEW_ANGLE, q0, {0.05, 0.04});
  ASSERT_EQ(dc_manipulate(x.c, &v, &r), DC_OK) << x.error();
  EXPECT_GT(dist(r.pose.position, q0.position), 0.05);
  v.previous = r.pose;
  v.value = {0, 0};
  ASSERT_EQ(dc_manipulate(x.c, &v, &r), DC_OK) << x.error();
  EXPECT_LT(dist(r.pose.position, q0.position), 1e-6) << "back to the start's features is the start";
}

TEST(ApiManipulate, BlockedLeavesThePreviousPose) {
  Ctx x;
  // A block filling the room from 0.9 m beyond B: along +x from B nothing is free.
  dctest::Soup block;
  block.box(12.9, 0, 0, 20, 20, 5);
  x.load_room(block);
  // Dolly out of a camera beside B, looking along -x: pulled back into the block.
  const dc_manipulation_pose q0 = looking_at({12.85, 10, 1.7}, kA);
  // The start itself is inside the block's margin; previous elsewhere shows what is returned.
  dc_manipulation m = request(DC_MANIP_DOLLY, q0, {0.5, 0});
  m.selected = 1;
  m.previous = looking_at({10, 13, 1.7}, {10, 10, 1.7});
  dc_manipulation_result r = blank_result();
  ASSERT_EQ(dc_manipulate(x.c, &m, &r), DC_OK) << x.error();
  EXPECT_EQ(r.blocked, 1);
  EXPECT_EQ(r.moved, 0);
  EXPECT_EQ(r.exact, 0);
  EXPECT_EQ(r.pose.position.x, m.previous.position.x);
  EXPECT_EQ(r.pose.position.y, m.previous.position.y);
  EXPECT_EQ(r.pose.position.z, m.previous.position.z);
  EXPECT_EQ(r.pose.yaw, m.previous.yaw);
  EXPECT_EQ(r.pose.tilt, m.previous.tilt);

  // A wall across the dolly's line: a viewpoint inside it is pushed back along the line from A.
  Ctx y;
  dctest::Soup wall;
  wall.box(0, 5.5, 0, 20, 5.7, 5);
  y.load_room(wall);
  const dc_manipulation_pose p0 = looking_at({10, 7, 2.0}, {10, 10, 1.7});
  // Along A + t (p0 - A): y = 10 - 3t; ratio 0.68 puts the viewpoint at y = 5.59, in the wall.
  dc_manipulation d = request(DC_MANIP_DOLLY, p0, {0.68, 0});
  const dc_vec3 a = kA;
  const auto on_line = [&](double t) {
    return dc_vec3{a.x + t * (p0.position.x - a.x), a.y + t * (p0.position.y - a.y), a.z + t * (p0.position.z - a.z)};
  };
  d.previous.position = on_line(1.2);  // the last output of the drag, y = 6.4
  ASSERT_EQ(dc_manipulate(y.c, &d, &r), DC_OK) << y.error();
  EXPECT_EQ(r.pushed, 1);
  EXPECT_EQ(r.blocked, 0);
  EXPECT_GT(r.pose.position.y, 5.7 + 0.3) << "stays in front of the wall, drone radius clear";
  double clearance = 0;
  ASSERT_EQ(dc_scene_clearance(y.c, r.pose.position, &clearance, nullptr), DC_OK);
  EXPECT_GE(clearance, 0.3);
  // Still on the half-line from A (the target keeps its screen position), at the free point
  // nearest to previous: previous is on that line and free, so the drone stays there.
  const double t = (r.pose.position.y - a.y) / (p0.position.y - a.y);
  EXPECT_LT(dist(r.pose.position, on_line(t)), 1e-9);
  EXPECT_LT(dist(r.pose.position, d.previous.position), 1e-9);
  // A previous pose behind the wall's blocked stretch: the free point nearest to it, the far
  // side of the wall (y = 5.5 - 0.3 - margin), wins over the near side.
  d.previous.position = on_line(1.5);  // y = 5.5, inside the blocked stretch, nearer the far side
  ASSERT_EQ(dc_manipulate(y.c, &d, &r), DC_OK) << y.error();
  EXPECT_EQ(r.pushed, 1);
  EXPECT_NEAR(r.pose.position.y, 5.5 - 0.3, 5e-3);
  EXPECT_EQ(r.pose.yaw, std::remainder(p0.yaw, 2 * kPi));
}

TEST(ApiManipulate, BadInputsGiveAStatusAndASentence) {
  Ctx x;
  const dc_manipulation_pose q0 = looking_at({10, 4, 2.2}, {10, 10, 1.7});
  dc_manipulation_result r = blank_result();

  // No scene yet.
  dc_manipulation m = request(DC_MANIP_DOLLY, q0, {1.1, 0});
  EXPECT_EQ(dc_manipulate(x.c, &m, &r), DC_ERROR_NO_SCENE);
  EXPECT_NE(x.error().find("no scene"), std::string::npos);
  EXPECT_EQ(r.pose.position.y, q0.position.y) << "on error out->pose is the previous pose";
  x.load_room();

  EXPECT_EQ(dc_manipulate(x.c, nullptr, &r), DC_ERROR_NULL_ARGUMENT);
  EXPECT_NE(x.error().find("m is NULL"), std::string::npos);
  EXPECT_EQ(dc_manipulate(x.c, &m, nullptr), DC_ERROR_NULL_ARGUMENT);
  EXPECT_NE(x.error().find("out is NULL"), std::string::npos);
  EXPECT_EQ(dc_manipulate(nullptr, &m, &r), DC_ERROR_NULL_ARGUMENT);

  dc_manipulation bad = m;
  bad.size = 8;
  EXPECT_EQ(dc_manipulate(x.c, &bad, &r), DC_ERROR_BAD_SETTINGS);
  EXPECT_NE(x.error().find("m->size"), std::string::npos);
  dc_manipulation_result bad_out = blank_result();
  bad_out.size = 0;
  EXPECT_EQ(dc_manipulate(x.c, &m, &bad_out), DC_ERROR_BAD_SETTINGS);
  EXPECT_NE(x.error().find("out->size"), std::string::npos);

  bad = m;
  bad.kind = 9;
  EXPECT_EQ(dc_manipulate(x.c, &bad, &r), DC_ERROR_INVALID_ARGUMENT);
  const std::string kind_error = x.error();
  EXPECT_NE(kind_error.find("m->kind"), std::string::npos);
  EXPECT_NE(kind_error.find("got 9"), std::string::npos) << kind_error;

  bad = m;
  bad.target_count = 3;
  EXPECT_EQ(dc_manipulate(x.c, &bad, &r), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("target_count"), std::string::npos);

  bad = m;
  bad.targets[1].y = std::nan("");
  EXPECT_EQ(dc_manipulate(x.c, &bad, &r), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("m->targets[1]"), std::string::npos);

  bad = m;
  bad.start.yaw = std::nan("");
  EXPECT_EQ(dc_manipulate(x.c, &bad, &r), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("m->start.yaw"), std::string::npos);

  bad = m;
  bad.value.x = INFINITY;
  EXPECT_EQ(dc_manipulate(x.c, &bad, &r), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("m->value.x"), std::string::npos);

  bad = m;
  bad.value.x = -1;  // a negative size ratio
  EXPECT_EQ(dc_manipulate(x.c, &bad, &r), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("dolly"), std::string::npos);

  bad = m;
  bad.selected = 2;
  EXPECT_EQ(dc_manipulate(x.c, &bad, &r), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("selected"), std::string::npos);

  bad = m;
  bad.target_count = 0;  // dolly needs a target
  EXPECT_EQ(dc_manipulate(x.c, &bad, &r), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("dolly"), std::string::npos);

  bad = m;
  bad.tilt_min = 1.0, bad.tilt_max = 0.5;
  EXPECT_EQ(dc_manipulate(x.c, &bad, &r), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("tilt"), std::string::npos);

  bad = m;
  bad.start.position = kA;
  EXPECT_EQ(dc_manipulate(x.c, &bad, &r), DC_ERROR_DEGENERATE);
  EXPECT_NE(x.error().find("coincides"), std::string::npos);

  // The context still works after all of that.
  ASSERT_EQ(dc_manipulate(x.c, &m, &r), DC_OK) << x.error();
  EXPECT_EQ(r.moved, 1);
  EXPECT_STREQ(dc_last_error(x.c), "");
}

TEST(ApiManipulate, WorldSpaceMovesWithoutTargets) {
  Ctx x;
  x.load_room();
  dc_manipulation m = dc_default_manipulation();
  m.start = m.previous = {{10, 10, 2}, 0.0, 0.0};
  m.kind = DC_MANIP_FORWARD;
  m.value = {1.5, 0};
  dc_manipulation_result r = blank_result();
  ASSERT_EQ(dc_manipulate(x.c, &m, &r), DC_OK) << x.error();
  EXPECT_NEAR(r.pose.position.y, 11.5, 1e-12) << "yaw 0 heads along +Y";
  m.kind = DC_MANIP_UP;
  m.value = {10, 0};  // through the ceiling: no target, so nothing to slide along
  ASSERT_EQ(dc_manipulate(x.c, &m, &r), DC_OK) << x.error();
  EXPECT_EQ(r.blocked, 1);
  EXPECT_EQ(r.pose.position.z, 2.0);
  m.kind = DC_MANIP_TILT;
  m.value = {3.0, 0};
  ASSERT_EQ(dc_manipulate(x.c, &m, &r), DC_OK) << x.error();
  EXPECT_EQ(r.pose.tilt, m.tilt_max) << "clamped to the interval";
  EXPECT_EQ(r.exact, 0);
}
