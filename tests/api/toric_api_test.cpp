// The toric area of the C ABI: camera, DTS conversions, orientation, framing metrics, and
// clear statuses on bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "api_context.hpp"
#include "box_mesh.hpp"
#include "dronecine/dronecine.h"

namespace {

using dctest::Ctx;

double dist(dc_vec3 a, dc_vec3 b) { return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z)); }

}  // namespace

TEST(ApiToric, DtsRoundTripThroughTheAbi) {
  Ctx x;
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const dc_vec3 a{0, 0, 1.7}, b{3, 1, 1.6};
  dc_dts_surface_info info;
  ASSERT_EQ(dc_dts_get_surface_info(x.c, a, b, 1.0, 0.3, &info), DC_OK) << x.error();
  for (int i = 0; i < 500; ++i) {
    const dc_dts_coord c{info.max_alpha * (0.05 + 0.95 * (u(g) + 1) / 2), u(g), u(g)};
    dc_vec3 p;
    ASSERT_EQ(dc_dts_to_world(x.c, a, b, 1.0, c, &p), DC_OK) << x.error();
    EXPECT_GE(dist(p, a), 1.0 - 1e-9);
    dc_dts_coord back;
    int32_t on = 0;
    ASSERT_EQ(dc_dts_from_world(x.c, a, b, 1.0, p, &back, &on), DC_OK);
    EXPECT_EQ(on, 1);
    dc_vec3 q;
    ASSERT_EQ(dc_dts_to_world(x.c, a, b, 1.0, back, &q), DC_OK);
    EXPECT_LT(dist(p, q), 1e-9);
  }
  // One target.
  dc_vec3 p;
  ASSERT_EQ(dc_dts_single_to_world(x.c, a, 0.0, 1.0, {2.0, 0.0, 0.0}, &p), DC_OK);
  EXPECT_NEAR(p.y, 2.0, 1e-12) << "theta 0 is in front of a target facing +Y";
  dc_dts_coord c1;
  ASSERT_EQ(dc_dts_single_from_world(x.c, a, 0.0, 1.0, p, &c1), DC_OK);
  EXPECT_NEAR(c1.alpha, 2.0, 1e-12);
}

TEST(ApiToric, RegionsAlphaAndCamera) {
  Ctx x;
  int32_t r;
  double lo, hi;
  ASSERT_EQ(dc_dts_region(x.c, -0.5, &r, &lo, &hi), DC_OK);
  EXPECT_EQ(r, DC_REGION_APEX);
  EXPECT_NEAR(hi - lo, 0.25, 1e-15);
  EXPECT_EQ(dc_dts_region(x.c, 2.0, &r, nullptr, nullptr), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("theta"), std::string::npos);

  const dc_camera cam = dc_default_camera();
  double alpha;
  ASSERT_EQ(dc_dts_alpha_from_screen(x.c, {-1, 0}, {1, 0}, &cam, &alpha), DC_OK);
  EXPECT_NEAR(alpha, cam.fov_h, 1e-12);

  const dc_drone_pose pose{{0, 0, 0}, 0, 0, 0, 0};
  const dc_vec3 pts[3] = {{1, 1, 0}, {0, -1, 0}, {0, 2000, 0}};
  const dc_vec3 in_pts[3] = {{0.9, 1, 0}, {0, -1, 0}, {0, 2000, 0}};
  dc_vec2 s[3];
  int32_t front[3], inside[3];
  ASSERT_EQ(dc_camera_project(x.c, &cam, &pose, pts, 3, s, front), DC_OK);
  EXPECT_NEAR(s[0].x, 1.0, 1e-12);
  EXPECT_EQ(front[1], 0);
  ASSERT_EQ(dc_camera_frustum_contains(x.c, &cam, &pose, in_pts, 3, inside), DC_OK);
  EXPECT_EQ(inside[0], 1);
  EXPECT_EQ(inside[1], 0);
  EXPECT_EQ(inside[2], 0) << "beyond far_clip";

  dc_camera bad = cam;
  bad.size = 3;
  EXPECT_EQ(dc_camera_project(x.c, &bad, &pose, pts, 3, s, front), DC_ERROR_BAD_SETTINGS);
  x.error();
  bad = cam;
  bad.fov_h = -1;
  EXPECT_EQ(dc_camera_project(x.c, &bad, &pose, pts, 3, s, front), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("fov_h"), std::string::npos);
}

TEST(ApiToric, OrientationPutsTargetsOnScreen) {
  Ctx x;
  const dc_camera cam = dc_default_camera();
  dc_orientation_settings st = dc_default_orientation_settings();
  const dc_vec3 targets[2] = {{0, 0, 1.7}, {3, 0, 1.7}};
  const dc_vec2 want[2] = {{-0.33, 0}, {0.33, 0}};
  double alpha;
  ASSERT_EQ(dc_dts_alpha_from_screen(x.c, want[0], want[1], &cam, &alpha), DC_OK);
  dc_vec3 eye;
  ASSERT_EQ(dc_dts_to_world(x.c, targets[0], targets[1], 1.0, {alpha, 0.0, 0.5}, &eye), DC_OK) << x.error();
  dc_orientation_result res;
  dc_target_residual rs[2];
  ASSERT_EQ(dc_orientation_solve(x.c, eye, targets, want, 2, &cam, &st, &res, rs), DC_OK) << x.error();
  EXPECT_EQ(res.roll, 0.0);
  EXPECT_LT(rs[0].screen_error, 1e-6);
  EXPECT_LT(rs[1].screen_error, 1e-6);
  EXPECT_NEAR(rs[0].screen.x, -0.33, 1e-6);

  st.tilt_min = st.tilt_max = 0;
  const dc_vec3 high{1.5, 5, 4};
  const dc_vec2 centre{0, 0};
  ASSERT_EQ(dc_orientation_solve(x.c, eye, &high, &centre, 1, &cam, &st, &res, nullptr), DC_OK);
  EXPECT_EQ(res.tilt, 0.0) << "fixed camera";
  EXPECT_LE(res.mean_screen_error, res.initial_mean_screen_error);

  EXPECT_EQ(dc_orientation_solve(x.c, eye, targets, want, 0, &cam, &st, &res, nullptr), DC_ERROR_INVALID_ARGUMENT);
  x.error();
  EXPECT_EQ(dc_orientation_solve(x.c, eye, nullptr, want, 2, &cam, &st, &res, nullptr), DC_ERROR_NULL_ARGUMENT);
  x.error();
  st.size = 0;
  EXPECT_EQ(dc_orientation_solve(x.c, eye, targets, want, 2, &cam, &st, &res, nullptr), DC_ERROR_BAD_SETTINGS);
}

TEST(ApiToric, FramingWithAndWithoutAScene) {
  Ctx x;
  const dc_camera cam = dc_default_camera();
  const dc_drone_pose pose{{5, 2, 0.5}, 0, 0, 0, 0};
  const dc_framed_target t{{5, 8, 0.5}, 0.3, 3.14159265358979};
  const dc_framing_spec s{{0, 0}, 0.1, 0, 0};
  dc_framing_metrics m;
  dc_framing_target_metrics pt;
  ASSERT_EQ(dc_framing_evaluate(x.c, &cam, &pose, &t, &s, 1, &m, &pt), DC_OK) << x.error();
  EXPECT_EQ(pt.unoccluded, -1) << "no scene: not tested";
  EXPECT_EQ(pt.on_screen, 1);
  EXPECT_NEAR(m.position, 0.0, 1e-12);
  EXPECT_NEAR(m.view_angle, 0.0, 1e-12) << "seen from the front";

  auto soup = dctest::floor_and_cube();
  dc_scene_settings st = dc_default_scene_settings();
  ASSERT_EQ(dc_scene_load_arrays(x.c, soup.xyz.data(), soup.vertex_count(), soup.indices.data(), soup.triangle_count(), &st), DC_OK);
  ASSERT_EQ(dc_framing_evaluate(x.c, &cam, &pose, &t, &s, 1, &m, &pt), DC_OK);
  EXPECT_EQ(pt.unoccluded, 0) << "the cube hides the target";

  dc_framing_spec bad = s;
  bad.screen_size = -1;
  EXPECT_EQ(dc_framing_evaluate(x.c, &cam, &pose, &t, &bad, 1, &m, nullptr), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("screen_size"), std::string::npos);
}

TEST(ApiToric, BadDtsInputIsAStatusNeverNaN) {
  Ctx x;
  dc_vec3 p;
  EXPECT_EQ(dc_dts_to_world(x.c, {1, 1, 1}, {1, 1, 1}, 1.0, {0.3, 0, 0.5}, &p), DC_ERROR_DEGENERATE);
  EXPECT_NE(x.error().find("coincident"), std::string::npos);
  EXPECT_EQ(dc_dts_to_world(x.c, {0, 0, 0}, {1, 0, 0}, 1.0, {NAN, 0, 0.5}, &p), DC_ERROR_INVALID_ARGUMENT);
  x.error();
  EXPECT_EQ(dc_dts_to_world(x.c, {0, 0, 0}, {1, 0, 0}, -1.0, {0.2, 0, 0.5}, &p), DC_ERROR_INVALID_ARGUMENT);
  x.error();
  EXPECT_EQ(dc_dts_to_world(x.c, {0, 0, 0}, {1, 0, 0}, 1.0, {0.2, 0, 0.5}, nullptr), DC_ERROR_NULL_ARGUMENT);
  x.error();
  EXPECT_EQ(dc_dts_to_world(x.c, {0, 0, 0}, {1, 0, 0}, 1.0, {3.0, 0, 0.5}, &p), DC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(x.error().find("alpha"), std::string::npos);
  dc_dts_coord c;
  int32_t on = 1;
  ASSERT_EQ(dc_dts_from_world(x.c, {0, 0, 0}, {1, 0, 0}, 1.0, {0.5, 0, 0}, &c, &on), DC_OK);
  EXPECT_EQ(on, 0) << "the midpoint is on no surface";
  EXPECT_TRUE(std::isfinite(c.alpha) && std::isfinite(c.phi) && std::isfinite(c.theta));
}
